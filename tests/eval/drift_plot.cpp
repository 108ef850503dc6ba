#include "smf/eval/drift_plot.hpp"

#include <doctest/doctest.h>

#include <fstream>

#include "support/temp_dir.hpp"

using namespace smf;

TEST_CASE("drift plot: first-quarter median of the finite values") {
  CHECK(first_quarter_median({3, NAN, 1, 2, 100, 100, 100, 100, 100, 100, 100, 100, 100, 100, 100, 100}) == 2);  // of 3, 1, 2
  CHECK(std::isnan(first_quarter_median({NAN, NAN, 1, 1})));
  CHECK(first_quarter_median({7}) == 7);
}

TEST_CASE("drift plot: drift.csv read back per model; a bad file names its line") {
  smf::test::TempDir dir("drift_plot", true);
  const std::string good = (dir.path / "drift.csv").string();
  std::ofstream(good) << "frame,model,l2_v_cm\n1,\"SMF, 3D\",0.5\n2,\"SMF, 3D\",0.75\n1,\"rest pose\",nan\n";
  const auto s = read_drift_csv(good);
  REQUIRE(s.size() == 2);
  CHECK(s[0].name == "SMF, 3D");
  CHECK(s[0].x == std::vector<double>{1, 2});
  CHECK(s[0].y == std::vector<double>{0.5, 0.75});
  CHECK(std::isnan(s[1].y[0]));
  const std::string bad = (dir.path / "bad.csv").string();
  std::ofstream(bad) << "frame,model,l2_v_cm\n1,\"a\",0.5\n2,a,0.5\n";
  CHECK_THROWS_WITH_AS(read_drift_csv(bad), doctest::Contains("bad.csv: line 3 is not"), std::runtime_error);
  std::ofstream(bad) << "frame,model,l2_v_cm\n1,\"a\",half\n";
  CHECK_THROWS_WITH_AS(read_drift_csv(bad), doctest::Contains("line 2 holds a value that is not a number"), std::runtime_error);
  std::ofstream(bad) << "t,m,v\n";
  CHECK_THROWS_WITH_AS(read_drift_csv(bad), doctest::Contains("expected the header"), std::runtime_error);
  CHECK_THROWS_WITH_AS(read_drift_csv((dir.path / "none.csv").string()), doctest::Contains("cannot open"), std::runtime_error);
}

TEST_CASE("drift plot: the y axis stops at 4x the smallest first-quarter median when a curve diverges") {
  smf::test::TempDir dir("drift_cap", true);
  std::vector<double> x, flat, diverging;
  for (int t = 0; t < 40; ++t) x.push_back(t), flat.push_back(1.0), diverging.push_back(t < 10 ? 2.0 : 50.0 * t);
  diverging.back() = INFINITY;
  const std::string png = (dir.path / "drift.png").string();
  CHECK(write_drift_plot_png({{"flat", x, flat}, {"diverging", x, diverging}}, png, "t") == doctest::Approx(4.0));
  CHECK(std::filesystem::file_size(png) > 100);
  CHECK(std::isnan(write_drift_plot_png({{"flat", x, flat}}, png, "t")));
  CHECK(write_drift_plot_png({{"flat", x, flat}}, png, "t", 3.0) == 3.0);
}
