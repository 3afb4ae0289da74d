#pragma once
// A non-recursive check of URDF text, run before any XML parser sees it. TinyXML, which both
// this module and urdfdom parse with, recurses once per nested element (a deep file overflows
// the stack), reads past the end of the text on an unterminated comment, CDATA section or
// attribute value, and jumps over arbitrary text on some malformed character references and
// UTF-8 sequences. Text that passes this check has none of those: it is well-formed XML of
// the kind URDFs are written in, tokenised the same way by this scan and by TinyXML, so the
// element depth measured here bounds TinyXML's recursion.

#include <cstddef>
#include <string>
#include <string_view>

namespace cogbaxter::kinematics {

struct XmlLimits {
  /// Longest text accepted, in bytes (TinyXML keeps about ten times the text in memory).
  std::size_t max_bytes = std::size_t{16} << 20;
  /// Deepest element nesting accepted (the root element is depth 1). URDFs need about 6; the
  /// bound keeps TinyXML's recursion to a few tens of kilobytes of stack.
  int max_depth = 100;
  /// Most attributes on one element (TinyXML's duplicate check is quadratic in them).
  int max_attributes = 256;
};

/// Checks that `xml` is at most `limits.max_bytes` long, UTF-8 without NUL characters and is
/// well-formed XML in the subset URDFs use: an optional XML declaration (version, encoding,
/// standalone), comments, processing instructions, <!DOCTYPE ...> without an internal subset, CDATA
/// sections, and elements whose attribute values are quoted, whose end tags match their start tags
/// and whose character references (&#...;) are well formed, nested at most `limits.max_depth` deep
/// under a single root, with nothing but white space, comments and processing instructions outside
/// the root.
/// @throws cogbaxter::Error "<source>:<line>:<column>: malformed XML: <what>", the position
///   (1-based, columns in characters) being where the problem starts.
void check_xml(std::string_view xml, const std::string& source, const XmlLimits& limits = {});

/// 1-based line and column (in UTF-8 characters) of byte `offset` of `text`, for messages.
std::string text_position(std::string_view text, std::size_t offset);

}  // namespace cogbaxter::kinematics
