// The non-recursive check of URDF text: what it accepts (every URDF of the project), the
// depth bound that keeps TinyXML's recursion off the end of the stack, and each kind of text
// on which TinyXML would read past the end of its buffer or tokenise differently from the
// check, all refused with the line and column of the problem.

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "common/error.h"
#include "kinematics/urdf_chain.h"
#include "kinematics/xml_check.h"
#include "test_util.h"

namespace cogbaxter::kinematics {
namespace {

// The message of the cogbaxter::Error that check_xml throws for `xml` ("" if none).
std::string failure(const std::string& xml, const XmlLimits& limits = {}) {
  try {
    check_xml(xml, "t.urdf", limits);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

std::string nested(int depth) {
  std::string xml;
  for (int i = 0; i < depth; ++i) xml += "<a>";
  for (int i = 0; i < depth; ++i) xml += "</a>";
  return xml;
}

TEST(XmlCheck, AcceptsTheBaxterUrdfAndOrdinaryXml) {
  std::ifstream file(testing::baxter_urdf());
  std::ostringstream text;
  text << file.rdbuf();
  ASSERT_GT(text.str().size(), 10000u);
  EXPECT_EQ(failure(text.str()), "");
  EXPECT_EQ(failure("\xEF\xBB\xBF<?xml version='1.0' encoding=\"UTF-8\"?>\n"
                    "<!DOCTYPE robot>\n<!-- a <comment> & more -->\n<?pi data?>\n"
                    "<robot name=\"r\" a = 'x &amp; &#65; &#x4A; <>'>text &lt; &#1234;"
                    "<![CDATA[ <not-a-tag> ]]><link name=\"\xC3\xA9\xE2\x82\xAC\xF0\x9F\x98\x80\"/>"
                    "</robot >\n<!-- after -->\n"),
            "");
}

TEST(XmlCheck, DeepNestingIsRefusedAtTheFirstElementTooDeep) {
  EXPECT_EQ(failure(nested(100)), "");
  EXPECT_EQ(failure(nested(101)), "t.urdf:1:301: malformed XML: elements nested deeper than 100");
  XmlLimits shallow;
  shallow.max_depth = 3;
  EXPECT_EQ(failure("<a><b/><b><c/></b></a>", shallow), "");
  EXPECT_NE(failure("<a><b><c><d/></c></b></a>", shallow).find("1:10:"), std::string::npos);
}

TEST(XmlCheck, FiftyThousandNestedElementsFromAFileAreAnErrorNotACrash) {
  // 350 KB that overflowed the stack in TinyXML's recursive parser.
  std::string xml = "<robot name=\"deep\">\n";
  for (int i = 0; i < 50000; ++i) xml += "<link>";
  const std::string path = ::testing::TempDir() + "/deep.urdf";
  std::ofstream(path) << xml;
  try {
    chain_from_urdf_file(path, "a", "b");
    ADD_FAILURE() << "no exception";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()),
              path + ":2:595: malformed XML: elements nested deeper than 100");
  }
}

TEST(XmlCheck, UnterminatedConstructsAreRefusedWhereTheyStart) {
  // TinyXML steps past the end of its buffer on each of these.
  EXPECT_EQ(failure("<r>\n  <!-- open"), "t.urdf:2:3: malformed XML: unterminated comment");
  EXPECT_EQ(failure("<r><![CDATA[ x"), "t.urdf:1:4: malformed XML: unterminated CDATA section");
  EXPECT_EQ(failure("<r a=\"x"), "t.urdf:1:6: malformed XML: unterminated value of attribute 'a'");
  EXPECT_EQ(failure("<r a='x'"), "t.urdf:1:1: malformed XML: unterminated start tag <r>");
  EXPECT_EQ(failure("<r><!DOCTYPE"), "t.urdf:1:4: malformed XML: unterminated declaration");
  EXPECT_EQ(failure("<?xml version='1'"),
            "t.urdf:1:1: malformed XML: unterminated XML declaration");
  EXPECT_EQ(failure("<r><?pi"), "t.urdf:1:4: malformed XML: unterminated processing instruction");
  EXPECT_EQ(failure("<r><a></a>"), "t.urdf:1:1: malformed XML: element <r> is never closed");
}

TEST(XmlCheck, TextOnWhichTinyXmlWouldSkipMarkupIsRefused) {
  // A character reference makes TinyXML jump to the next ';' wherever it is: here over the
  // closing quote and the nested elements.
  EXPECT_NE(failure("<r a=\"&#x\";\"><a><a></a></a>x1;\"</r>")
                .find("1:7: malformed XML: malformed "
                      "character reference"),
            std::string::npos);
  EXPECT_NE(failure("<r>&#12a;</r>").find("1:4:"), std::string::npos);
  // A UTF-8 lead byte makes it skip the bytes after it, here a closing quote.
  EXPECT_EQ(failure("<r a=\"\xF0\"\"></r>"),
            "t.urdf:1:7: malformed XML: not UTF-8 (a malformed byte sequence)");
  EXPECT_EQ(failure("<r>\xC0\xAF</r>"),
            "t.urdf:1:4: malformed XML: not UTF-8 (a malformed byte sequence)");
  EXPECT_EQ(failure(std::string("<r>\0</r>", 8)), "t.urdf:1:4: malformed XML: NUL character");
  // Every "<?xml..." is a declaration to TinyXML, read with its own rules.
  EXPECT_NE(failure("<r><?xml-a version=\"?><!--\"><a></a>--></r>").find("reserved"),
            std::string::npos);
  EXPECT_NE(failure("<r/><?xml version='1'?>").find("must come first"), std::string::npos);
  EXPECT_NE(failure("<?xml version='1' other='2'?><r/>")
                .find("unknown XML declaration attribute 'other'"),
            std::string::npos);
  EXPECT_NE(failure("<r><?php if (a > b) ?></r>").find("first '>'"), std::string::npos);
  EXPECT_NE(failure("<!DOCTYPE r [ <!ENTITY e 'x'> ]><r/>").find("text outside the root"),
            std::string::npos);
}

TEST(XmlCheck, StructureErrorsNameBothEnds) {
  EXPECT_EQ(failure("<r>\n<a></b></r>"),
            "t.urdf:2:4: malformed XML: end tag </b> does not match <a> at 2:1");
  EXPECT_EQ(failure("</r>"), "t.urdf:1:1: malformed XML: end tag </r> without a start tag");
  EXPECT_EQ(failure("<r/>\n<r/>"),
            "t.urdf:2:1: malformed XML: a second root element (the first starts at 1:1)");
  EXPECT_EQ(failure("x<r/>"), "t.urdf:1:1: malformed XML: text outside the root element");
  EXPECT_EQ(failure("<r a=1/>"),
            "t.urdf:1:6: malformed XML: the value of attribute 'a' must be quoted");
  EXPECT_EQ(failure("<r a/>"), "t.urdf:1:5: malformed XML: attribute 'a' has no '=' value");
  EXPECT_EQ(failure("<r \"a\"/>"),
            "t.urdf:1:4: malformed XML: expected an attribute name, '>' or '/>' in <r>");
  EXPECT_EQ(failure("<r><1/></r>"),
            "t.urdf:1:4: malformed XML: '<' must start a tag, a comment or a declaration");
  EXPECT_EQ(failure("  "), "t.urdf:1:3: malformed XML: no root element");
  // Columns count characters: the 'é' is two bytes.
  EXPECT_EQ(failure("<r>\xC3\xA9</x>"),
            "t.urdf:1:5: malformed XML: end tag </x> does not match <r> at 1:1");
}

TEST(XmlCheck, SizeAndAttributeCountAreBounded) {
  XmlLimits limits;
  limits.max_attributes = 2;
  EXPECT_EQ(failure("<r a='1' b='2'/>", limits), "");
  EXPECT_EQ(failure("<r a='1' b='2' c='3'/>", limits),
            "t.urdf:1:1: malformed XML: element <r> has more than 2 attributes");
  limits.max_bytes = 10;
  EXPECT_EQ(failure("<robot name='r'/>", limits),
            "t.urdf: 17 bytes, more than the 10 a URDF may have");
}

}  // namespace
}  // namespace cogbaxter::kinematics
