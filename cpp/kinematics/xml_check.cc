#include "kinematics/xml_check.h"

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "common/error.h"

namespace cogbaxter::kinematics {

namespace {

// TinyXML's character classes (tinyxmlparser.cpp): white space is isspace() of the C locale,
// and every byte from 127 up counts as a letter. Written out so that the process's locale
// cannot change them.
bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f';
}

bool is_letter(char c) {
  const auto u = static_cast<unsigned char>(c);
  return u >= 127 || (u >= 'a' && u <= 'z') || (u >= 'A' && u <= 'Z');
}

bool is_digit(char c) { return c >= '0' && c <= '9'; }

bool is_hex_digit(char c) {
  return is_digit(c) || (c >= 'a' && c <= 'f') || (c >= 'A' && c <= 'F');
}

bool is_name_start(char c) { return is_letter(c) || c == '_'; }

bool is_name_char(char c) {
  return is_letter(c) || is_digit(c) || c == '_' || c == '-' || c == '.' || c == ':';
}

// Length of the UTF-8 sequence that starts at `i`, or 0 if it is not a well-formed one
// (a stray continuation byte, an overlong form, a surrogate, a code point past U+10FFFF, or
// a sequence cut short). TinyXML skips a lead byte's whole length without looking, so only
// well-formed sequences keep it in step with this scan.
std::size_t utf8_length(std::string_view s, std::size_t i) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(s[k]); };
  const unsigned char lead = byte(i);
  if (lead < 0x80) return 1;
  std::size_t length = 0;
  unsigned char low = 0x80, high = 0xBF;  // range of the first continuation byte
  if (lead >= 0xC2 && lead <= 0xDF) {
    length = 2;
  } else if (lead >= 0xE0 && lead <= 0xEF) {
    length = 3;
    if (lead == 0xE0) low = 0xA0;
    if (lead == 0xED) high = 0x9F;
  } else if (lead >= 0xF0 && lead <= 0xF4) {
    length = 4;
    if (lead == 0xF0) low = 0x90;
    if (lead == 0xF4) high = 0x8F;
  } else {
    return 0;
  }
  if (i + length > s.size()) return 0;
  if (byte(i + 1) < low || byte(i + 1) > high) return 0;
  for (std::size_t k = 2; k < length; ++k) {
    if (byte(i + k) < 0x80 || byte(i + k) > 0xBF) return 0;
  }
  return length;
}

class Scanner {
 public:
  Scanner(std::string_view xml, const std::string& source, const XmlLimits& limits)
      : xml_(xml), source_(source), limits_(limits) {}

  void run() {
    if (xml_.size() > limits_.max_bytes) {
      throw Error(source_ + ": " + std::to_string(xml_.size()) + " bytes, more than the " +
                  std::to_string(limits_.max_bytes) + " a URDF may have");
    }
    check_encoding();
    if (xml_.compare(0, 3, "\xEF\xBB\xBF") == 0) i_ = 3;  // byte order mark
    for (bool first = true;; first = false) {
      text();
      if (i_ >= xml_.size()) break;
      if (at("</")) {
        end_tag();
      } else if (at_ignoring_case("<?xml")) {
        // TinyXML takes every "<?xml..." for the declaration, whatever follows.
        if (is_name_char(peek(5)))
          fail(i_, "processing instruction names starting 'xml' are reserved");
        if (!first) fail(i_, "the XML declaration must come first in the file");
        declaration();
      } else if (at("<!--")) {
        skip_to("-->", 4, "comment");
      } else if (at("<![CDATA[")) {
        if (open_.empty()) fail(i_, "CDATA section outside the root element");
        skip_to("]]>", 9, "CDATA section");
      } else if (at("<!")) {
        // <!DOCTYPE ...>: TinyXML reads it to the first '>', so an internal subset would leave
        // "]>" behind as text outside the root, which text() refuses.
        skip_to(">", 2, "declaration");
      } else if (at("<?")) {
        processing_instruction();
      } else if (is_name_start(peek(1))) {
        start_tag();
      } else {
        fail(i_, "'<' must start a tag, a comment or a declaration");
      }
    }
    if (!open_.empty()) {
      const auto& [name, where] = open_.back();
      fail(where, "element <" + std::string(name) + "> is never closed");
    }
    if (!root_seen_) fail(xml_.size(), "no root element");
  }

 private:
  [[noreturn]] void fail(std::size_t offset, const std::string& what) const {
    throw Error(source_ + ":" + text_position(xml_, offset) + ": malformed XML: " + what);
  }

  char peek(std::size_t ahead) const { return i_ + ahead < xml_.size() ? xml_[i_ + ahead] : '\0'; }

  bool at(std::string_view s) const { return xml_.compare(i_, s.size(), s) == 0; }

  bool at_ignoring_case(std::string_view s) const {
    if (xml_.size() - i_ < s.size()) return false;
    for (std::size_t k = 0; k < s.size(); ++k) {
      char c = xml_[i_ + k];
      if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
      if (c != s[k]) return false;
    }
    return true;
  }

  void check_encoding() const {
    for (std::size_t k = 0; k < xml_.size();) {
      if (xml_[k] == '\0') fail(k, "NUL character");
      const std::size_t length = utf8_length(xml_, k);
      if (length == 0) fail(k, "not UTF-8 (a malformed byte sequence)");
      k += length;
    }
  }

  void skip_space() {
    while (i_ < xml_.size() && is_space(xml_[i_])) ++i_;
  }

  // Moves past `end`, searched from `skip` bytes after the construct's start.
  void skip_to(std::string_view end, std::size_t skip, const char* what) {
    const std::size_t found = xml_.find(end, i_ + skip);
    if (found == std::string_view::npos) fail(i_, std::string("unterminated ") + what);
    i_ = found + end.size();
  }

  std::string_view name() {
    const std::size_t start = i_;
    while (i_ < xml_.size() && is_name_char(xml_[i_])) ++i_;
    return xml_.substr(start, i_ - start);
  }

  // A character reference at i_ ("&#"): decimal or hexadecimal digits, then ';'. TinyXML
  // jumps to the next ';' anywhere in the text and only then checks what it skipped.
  void character_reference() {
    const std::size_t start = i_;
    i_ += 2;
    const bool hex = peek(0) == 'x';
    if (hex) ++i_;
    const std::size_t digits = i_;
    while (i_ < xml_.size() && (hex ? is_hex_digit(xml_[i_]) : is_digit(xml_[i_]))) ++i_;
    if (i_ == digits || peek(0) != ';') {
      fail(start, "malformed character reference (expected &#digits; or &#xhex;)");
    }
    ++i_;
  }

  // Character data up to the next '<'.
  void text() {
    while (i_ < xml_.size() && xml_[i_] != '<') {
      if (open_.empty() && !is_space(xml_[i_])) fail(i_, "text outside the root element");
      if (at("&#")) {
        character_reference();
      } else {
        ++i_;
      }
    }
  }

  // A quoted attribute value; i_ is at the opening quote.
  void quoted_value(std::string_view attribute) {
    const char quote = xml_[i_];
    const std::size_t start = i_++;
    while (i_ < xml_.size() && xml_[i_] != quote) {
      if (at("&#")) {
        character_reference();
      } else {
        ++i_;
      }
    }
    if (i_ >= xml_.size()) {
      fail(start, "unterminated value of attribute '" + std::string(attribute) + "'");
    }
    ++i_;
  }

  // name = "value", with i_ at the name.
  std::string_view attribute() {
    const std::string_view attribute = name();
    skip_space();
    if (peek(0) != '=') fail(i_, "attribute '" + std::string(attribute) + "' has no '=' value");
    ++i_;
    skip_space();
    if (peek(0) != '"' && peek(0) != '\'') {
      fail(i_, "the value of attribute '" + std::string(attribute) + "' must be quoted");
    }
    quoted_value(attribute);
    return attribute;
  }

  void start_tag() {
    const std::size_t start = i_;
    if (open_.empty() && root_seen_) {
      fail(start, "a second root element (the first starts at " + text_position(xml_, root_) + ")");
    }
    if (static_cast<int>(open_.size()) >= limits_.max_depth) {
      fail(start, "elements nested deeper than " + std::to_string(limits_.max_depth));
    }
    ++i_;
    const std::string_view element = name();
    int attributes = 0;
    while (true) {
      skip_space();
      if (i_ >= xml_.size()) fail(start, "unterminated start tag <" + std::string(element) + ">");
      if (at("/>")) {
        i_ += 2;
        break;
      }
      if (xml_[i_] == '>') {
        ++i_;
        open_.emplace_back(element, start);
        break;
      }
      if (!is_name_start(xml_[i_])) {
        fail(i_, "expected an attribute name, '>' or '/>' in <" + std::string(element) + ">");
      }
      attribute();
      if (++attributes > limits_.max_attributes) {
        fail(start, "element <" + std::string(element) + "> has more than " +
                        std::to_string(limits_.max_attributes) + " attributes");
      }
    }
    if (!root_seen_) {
      root_seen_ = true;
      root_ = start;
    }
  }

  void end_tag() {
    const std::size_t start = i_;
    i_ += 2;
    const std::string_view element = name();
    skip_space();
    if (peek(0) != '>') fail(start, "malformed end tag </" + std::string(element) + ">");
    ++i_;
    if (open_.empty()) fail(start, "end tag </" + std::string(element) + "> without a start tag");
    const auto& [open, where] = open_.back();
    if (open != element) {
      fail(start, "end tag </" + std::string(element) + "> does not match <" + std::string(open) +
                      "> at " + text_position(xml_, where));
    }
    open_.pop_back();
  }

  // <?xml version="..." encoding="..." standalone="..."?>; TinyXML reads other pseudo-
  // attributes its own way, so they are refused rather than guessed at.
  void declaration() {
    const std::size_t start = i_;
    i_ += 5;
    while (true) {
      skip_space();
      if (i_ >= xml_.size()) fail(start, "unterminated XML declaration");
      if (at("?>")) {
        i_ += 2;
        return;
      }
      const std::size_t where = i_;
      if (!is_name_start(xml_[i_])) fail(where, "expected '?>' to end the XML declaration");
      const std::string_view attribute = this->attribute();
      if (attribute != "version" && attribute != "encoding" && attribute != "standalone") {
        fail(where, "unknown XML declaration attribute '" + std::string(attribute) + "'");
      }
    }
  }

  // <?target ...?>: TinyXML ends it at the first '>', so that must be the one of "?>".
  void processing_instruction() {
    const std::size_t start = i_;
    const std::size_t end = xml_.find('>', i_ + 2);
    if (end == std::string_view::npos) fail(start, "unterminated processing instruction");
    if (xml_[end - 1] != '?' || end < i_ + 3) {
      fail(start, "processing instruction not ended by the first '>' as '?>'");
    }
    i_ = end + 1;
  }

  std::string_view xml_;
  const std::string& source_;
  const XmlLimits& limits_;
  std::size_t i_ = 0;
  std::vector<std::pair<std::string_view, std::size_t>> open_;  // element name, offset
  bool root_seen_ = false;
  std::size_t root_ = 0;
};

}  // namespace

std::string text_position(std::string_view text, std::size_t offset) {
  if (offset > text.size()) offset = text.size();
  std::size_t line = 1, column = 1;
  for (std::size_t k = 0; k < offset; ++k) {
    const auto c = static_cast<unsigned char>(text[k]);
    if (c == '\n') {
      ++line;
      column = 1;
    } else if ((c & 0xC0) != 0x80) {  // count characters, not continuation bytes
      ++column;
    }
  }
  return std::to_string(line) + ":" + std::to_string(column);
}

void check_xml(std::string_view xml, const std::string& source, const XmlLimits& limits) {
  Scanner(xml, source, limits).run();
}

}  // namespace cogbaxter::kinematics
