#include "smf/io/read_json.hpp"

#include <doctest/doctest.h>

#include "support/temp_dir.hpp"

TEST_CASE("read_json_file: the document, or one wording naming the file and what it should hold") {
  smf::test::TempDir dir("read_json", true);
  const std::string good = (dir.path / "good.json").string(), bad = (dir.path / "bad.json").string();
  std::ofstream(good) << R"({"a": [1, 2]})";
  std::ofstream(bad) << R"({"a": [1, 2)";
  CHECK(smf::read_json_file(good, "test file")["a"][1] == 2);
  CHECK_THROWS_WITH_AS(smf::read_json_file(bad, "test file"), doctest::Contains("bad.json: test file is not valid JSON ("), std::runtime_error);
  CHECK_THROWS_WITH_AS(smf::read_json_file((dir.path / "none.json").string(), "test file"), doctest::Contains("none.json: cannot open test file"),
                       std::runtime_error);
}
