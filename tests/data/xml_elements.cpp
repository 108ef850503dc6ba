#include "smf/data/formats/xml_elements.hpp"

#include <doctest/doctest.h>

#include <string>
#include <vector>

// Its own namespace: the layer's test files are compiled together (CMake UNITY_BUILD).
namespace data_xml_elements_test {

using smf::XmlElement;

TEST_CASE("scan_xml: elements, attributes, text and lines; comments, CDATA and declarations skipped") {
  const std::string doc = "<?xml version=\"1.0\"?>\n<!DOCTYPE x>\n<a k=\"1\" q='two'>\n  <!-- <b>not</b> -->\n"
                          "  <b>3 4</b><![CDATA[<c>no</c>]]>\n  <d e=\"x > y\"/>\n</a>\n";
  std::vector<XmlElement> e;
  const smf::XmlScan r = smf::scan_xml(doc, e, 8);
  CHECK(r.followed);
  CHECK(r.too_deep == -1);
  REQUIRE(e.size() == 3);
  CHECK(e[0].name == "a");
  CHECK(e[0].attributes.at("k") == "1");
  CHECK(e[0].attributes.at("q") == "two");
  CHECK(e[0].line == 3);
  CHECK(e[0].children == std::vector<int>{1, 2});
  CHECK(e[1].name == "b");
  CHECK(e[1].text == "3 4");
  CHECK(e[1].line == 5);
  CHECK(e[2].attributes.at("e") == "x > y");
  CHECK(e[2].line == 6);
}

TEST_CASE("scan_xml: a document it cannot follow, and one nested too deep, are reported") {
  std::vector<XmlElement> e;
  CHECK_FALSE(smf::scan_xml("<a k=1>x</a>", e, 8).followed);
  e.clear();
  CHECK_FALSE(smf::scan_xml("<a><!-- never closed", e, 8).followed);
  e.clear();
  const smf::XmlScan deep = smf::scan_xml("<a><b><c><d>", e, 3);
  CHECK(deep.followed);
  REQUIRE(deep.too_deep == 3);
  CHECK(e[3].name == "d");
}

TEST_CASE("xml_elements helpers: white space, printable bytes, UTF-16") {
  CHECK(smf::is_xml_space(' '));
  CHECK(smf::is_xml_space('\r'));
  CHECK_FALSE(smf::is_xml_space('\v'));  // C's isspace says yes; XML (and libassimp) say no
  CHECK(smf::printable_bytes("a\xa0\x0b") == "a\\xA0\\x0B");
  CHECK(smf::utf16_byte_order_mark(std::string("\xff\xfe<\0", 4)) == 1);
  CHECK(smf::utf16_byte_order_mark(std::string("\xfe\xff\0<", 4)) == 2);
  CHECK(smf::utf16_byte_order_mark("<a/>") == 0);
  CHECK(smf::utf16_as_text(std::string("\xff\xfe<\0a\0\xe9\0>\0", 10)) == "<a?>");
  CHECK(smf::utf16_as_text(std::string("\xfe\xff\0<\0a\0>", 8)) == "<a>");
}

}  // namespace data_xml_elements_test
