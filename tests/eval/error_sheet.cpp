#include "smf/eval/error_sheet.hpp"

#include <doctest/doctest.h>

#include "smf/eval/metric_text.hpp"
#include "smf/geom/primitives.hpp"
#include "support/temp_dir.hpp"

using namespace smf;

TEST_CASE("error sheet: truth and each method per shown frame; mismatched inputs refused") {
  smf::test::TempDir dir("error_sheet", true);
  const Mesh m = icosphere(2);
  Eigen::MatrixXd off = m.V;
  off.col(0).array() += 0.01;
  const std::string png = (dir.path / "sheet.png").string();
  write_error_sheet_png(png, "sphere", m.F, 100.0, {0, 5}, {m.V, m.V}, {"good", "off"}, {{m.V, m.V}, {off, off}});
  CHECK(std::filesystem::file_size(png) > 1000);
  CHECK_THROWS_WITH_AS(write_error_sheet_png(png, "s", m.F, 100.0, {0, 5}, {m.V}, {"good"}, {{m.V, m.V}}),
                       doctest::Contains("2 frames shown, 1 truth frames"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(write_error_sheet_png(png, "s", m.F, 100.0, {0}, {m.V}, {"good"}, {{m.V, m.V}}),
                       doctest::Contains("good has 2 frames, 1 are shown"), std::invalid_argument);
}

TEST_CASE("metric text: printf-formatted, non-finite values kept visible") {
  CHECK(metric_text(0.4348) == "0.43");
  CHECK(metric_text(0.4348, "%.3f") == "0.435");
  CHECK(metric_text(NAN) == "nan");
  CHECK(metric_text(-INFINITY) == "-inf");
  CHECK(metric_text(2.5e7) == "2.5e+07");
}
