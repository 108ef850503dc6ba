#include "smf/data/formats/collada_counts.hpp"

#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "support/temp_dir.hpp"
#include "support/test_models.hpp"

// Its own namespace: the layer's test files are compiled together (CMake UNITY_BUILD).
namespace data_collada_counts_test {

// A square of two triangles, then the same as a one-polygon polylist; every count consistent.
const std::string kSquare = R"(<?xml version="1.0"?>
<COLLADA version="1.4.1">
  <!-- a comment with <p>x</p> in it is not an element -->
  <library_geometries><geometry id="g"><mesh>
    <source id="pos">
      <float_array id="pos-array" count="12">0 0 0 1 0 0 1 1 0 0 1 0</float_array>
      <technique_common><accessor count="4" source="#pos-array" stride="3">
        <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
      </accessor></technique_common>
    </source>
    <vertices id="v"><input semantic="POSITION" source="#pos"/></vertices>
    <triangles count="2"><input offset="0" semantic="VERTEX" source="#v"/><p>0 1 2 0 2 3</p></triangles>
    <polylist count="1"><input offset="0" semantic="VERTEX" source="#v"/><vcount>4</vcount><p>0 1 2 3</p></polylist>
  </mesh></geometry></library_geometries>
</COLLADA>
)";

std::string replaced(std::string s, const std::string& from, const std::string& to) {
  const size_t at = s.find(from);
  REQUIRE(at != std::string::npos);
  return s.replace(at, from.size(), to);
}

struct Scratch {
  smf::test::TempDir dir{"collada_counts", true};
  std::string write(const std::string& text, const std::string& name = "in.dae") const {
    const std::string p = (dir.path / name).string();
    std::ofstream(p, std::ios::binary) << text;
    return p;
  }
};

TEST_CASE("check_collada_counts: Debian's COLLADA test models and a consistent file pass") {
  Scratch s;
  CHECK_NOTHROW(smf::check_collada_counts(s.write(kSquare)));
  int checked = 0;
  for (const auto& e : std::filesystem::directory_iterator(assimp_model("Collada"))) {
    std::string ext = e.path().extension().string();
    for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
    if (ext != ".dae") continue;
    CHECK_NOTHROW(smf::check_collada_counts(e.path().string()));
    ++checked;
  }
  CHECK(checked >= 20);  // UTF-16, tristrips, polygons, skins and animations among them
}

TEST_CASE("check_collada_counts: what Debian's libassimp trusts is refused, naming the element and line") {
  Scratch s;
  auto refused = [&](const std::string& text, const std::string& message) {
    CHECK_THROWS_WITH_AS(smf::check_collada_counts(s.write(text)), doctest::Contains(message.c_str()), std::invalid_argument);
  };
  refused(replaced(kSquare, "<p>0 1 2 0 2 3", "<p>0 1 x 0 2 3"), "in.dae: damaged COLLADA: <p> on line 12 holds 'x', not an integer (value 2)");
  refused(replaced(kSquare, "<p>0 1 2 0 2 3", "<p>0 1\v2 0 2 3"), "<p> on line 12 holds '1\\x0B', not an integer");
  refused(replaced(kSquare, "<p>0 1 2 0 2 3", "<p>0 1 -2 0 2 3"), "holds index -2 outside [0, 2^31)");
  refused(replaced(kSquare, "<p>0 1 2 0 2 3", "<p>0 1 99999999999 0 2 3"), "holds a number beyond 2^31");
  refused(replaced(kSquare, "<p>0 1 2 0 2 3", "<p>0 1 2 0 2 4"), "<p> on line 12 holds index 4 (value 5) for input VERTEX, whose source #v has 4 elements");
  refused(replaced(kSquare, "count=\"12\"", "count=\"2000000000\""), "<float_array> on line 6 says count 2000000000 but holds 12 values");
  refused(replaced(kSquare, " count=\"12\"", ""), "<float_array> on line 6 has no count");
  refused(replaced(kSquare, "1 1 0 0 1 0<", "1 1 0 0 1\xa0" "0<"), "<float_array> on line 6 holds '\\xA0' in its numbers");
  refused(replaced(kSquare, "<accessor count=\"4\"", "<accessor count=\"5\""), "<accessor> on line 7 reads 5 elements of stride 3");
  refused(replaced(kSquare, "stride=\"3\"", "stride=\"2000000000\""), "reads 4 elements of stride 2000000000 from offset 0, past the 12 values");
  refused(replaced(kSquare, "stride=\"3\"", "stride=\"0\""), "has stride 0");
  refused(replaced(kSquare, "<triangles count=\"2\"", "<triangles count=\"2000000000\""),
          "<triangles> on line 12 has count 2000000000 but index lists for 6 vertices");
  refused(replaced(kSquare, "<vcount>4<", "<vcount>2000000000<"), "<polylist> on line 13 has vcount values that add up to 2000000000 but index lists for 4");
  refused(replaced(kSquare, "<polylist count=\"1\"", "<polylist count=\"7\""), "has count 7 but 1 vcount values");
  refused(replaced(kSquare, "<input offset=\"0\" semantic=\"VERTEX\" source=\"#v\"/><p>0 1 2 0", "<input offset=\"9\" semantic=\"VERTEX\" source=\"#v\"/><p>0 1 2 0"),
          "<input> on line 12 has offset 9 but <triangles> on line 12 has 1 inputs");
  refused(replaced(kSquare, "<triangles count=\"2\"", "<triangles count=\"two\""), "has count 'two', not an integer in [0, 2^31)");
  std::string deep;
  for (int i = 0; i < 300; ++i) deep += "<node>";
  refused(replaced(kSquare, "<library_geometries>", deep + "<library_geometries>"), "nests deeper than 256 elements");
  // UTF-16 (with its byte order mark) is read as text too
  std::string utf16 = "\xff\xfe";
  for (char c : replaced(kSquare, "<p>0 1 2 0 2 3", "<p>0 1 x 0 2 3")) utf16 += c, utf16 += '\0';
  refused(utf16, "<p> on line 12 holds 'x'");
  // and an 8-bit document behind a UTF-16 byte order mark is checked as 8-bit text as well
  refused("\xfe\xff" + replaced(kSquare, "<p>0 1 2 0 2 3", "<p>0 1 x 0 2 3"), "<p> on line 12 holds 'x'");
}

TEST_CASE("check_collada_counts: the fuzzer's findings are refused; other files are left alone") {
  const std::string dir = std::string(SMF_SOURCE_DIR) + "/tests/fuzz/reproducers/";
  // a no-break space and vertical tabs in <p>: libassimp 5.2.5 appended indices until memory ran out
  CHECK_THROWS_WITH_AS(smf::check_collada_counts(dir + "assimp_dae_endless_indices.dae"),
                       doctest::Contains("<p> on line 38 holds '0\\xA0', not an integer (value 8)"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(smf::check_collada_counts(dir + "assimp_dae_vertical_tab.dae"),
                       doctest::Contains("<p> on line 116 holds '\\x0B', not an integer (value 35)"), std::invalid_argument);
  // a float_array without its count: libassimp read it through a null pointer
  CHECK_THROWS_WITH_AS(smf::check_collada_counts(dir + "assimp_dae_array_without_count.dae"),
                       doctest::Contains("<float_array> on line 99 has no count"), std::invalid_argument);
  // a weight index past the skin's weights: libassimp's assertion aborted the program
  CHECK_THROWS_WITH_AS(smf::check_collada_counts(dir + "assimp_dae_weight_index.dae"),
                       doctest::Contains("<v> on line 116 holds index 14 (value 3) for input WEIGHT, whose source #Armature_Cube-skin-weights has 8 elements"),
                       std::invalid_argument);
  // 0xFE 0xFF before an 8-bit document (which libassimp read as such) and a no-break space in <p>
  CHECK_THROWS_WITH_AS(smf::check_collada_counts(dir + "assimp_dae_false_byte_order_mark.dae"),
                       doctest::Contains("<p> on line 353 holds '2\\xA0', not an integer (value 94)"), std::invalid_argument);
  Scratch s;
  CHECK_NOTHROW(smf::check_collada_counts(s.write(replaced(kSquare, "<p>0 1 2 0 2 3", "<p>0 1 x 0 2 3"), "in.xml")));  // not .dae
  CHECK_NOTHROW(smf::check_collada_counts(s.write("<COLLADA><p a=1>0 x</p></COLLADA>", "odd.dae")));  // XML the scan cannot follow
                                                                                                    // (an unquoted attribute): assimp's to refuse
  CHECK_NOTHROW(smf::check_collada_counts((s.dir.path / "missing.dae").string()));  // assimp says it cannot open it
}

}  // namespace data_collada_counts_test
