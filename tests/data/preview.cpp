#include "smf/data/formats/preview.hpp"

#include <doctest/doctest.h>

#include <fstream>

#include "smf/geom/face_centroids.hpp"
#include "smf/geom/primitives.hpp"
#include "support/temp_dir.hpp"

// Its own namespace: the layer's test files are compiled together (CMake UNITY_BUILD).
namespace data_preview_test {

using namespace smf;

namespace {
// Mean x of the body's pixels in one cell of the sheet (front view row).
double body_centre_x(const png_plot_detail::Canvas& c, int x0, int x1, int y0, int y1, int* count) {
  double sum = 0;
  *count = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x)
      if (c.px[size_t(y) * size_t(c.w) + size_t(x)] >= preview_detail::kShadeBase) sum += x, ++*count;
  return *count ? sum / *count : 0;
}
}  // namespace

TEST_CASE("preview: each frame is drawn in its own column, where the body is") {
  const Mesh m = icosphere(2);
  Eigen::MatrixXd moved = m.V;
  moved.col(0).array() += 1.0;  // one unit to the right (+x)
  PreviewOptions opt;
  opt.cell = 100;
  const auto c = preview_canvas(m.F, {m.V, moved}, {0, 7}, {}, opt);
  CHECK(c.w == 200);
  int n0 = 0, n1 = 0;
  const int top = 8;  // no title
  const double x0 = body_centre_x(c, 0, 100, top, top + 100, &n0), x1 = body_centre_x(c, 100, 200, top, top + 100, &n1);
  CHECK(n0 > 500);
  CHECK(n1 == doctest::Approx(n0).epsilon(0.1));  // the same sphere, the same size
  // The box spans x in [-1, 2]: scale 0.9 * 100 / 3 = 30 px per unit; the second sphere sits 1 unit
  // right of the first within its own cell.
  CHECK((x1 - 100) - x0 == doctest::Approx(30.0).epsilon(0.05));
}

TEST_CASE("preview: PreviewProjection is where the sheet draws (a keypoint's dot, in each column and view)") {
  const Mesh m = icosphere(2);
  Eigen::MatrixXd moved = m.V;
  moved.col(0).array() += 1.0;
  PreviewOptions opt;
  opt.cell = 100, opt.title = "with a title band";
  const Eigen::MatrixXd P = Eigen::RowVector3d(0.3, 1.2, 0.9), Q = Eigen::RowVector3d(1.3, -1.2, 0.9);  // outside the bodies
  const auto c = preview_canvas(m.F, {m.V, moved}, {0, 1}, {P, Q}, opt);
  const PreviewProjection at({m.V, moved}, opt);
  for (int column = 0; column < 2; ++column)
    for (int view = 0; view < 2; ++view) {
      const Eigen::Vector3d q = at((column == 0 ? P : Q).row(0), column, view);
      INFO("column " << column << ", view " << view << ": (" << q.x() << ", " << q.y() << ")");
      CHECK(c.px[size_t(q.y()) * size_t(c.w) + size_t(q.x())] == preview_detail::kDot);
    }
}

TEST_CASE("preview: written as a PNG; bad input is refused") {
  smf::test::TempDir dir("preview", true);
  const Mesh m = icosphere(1);
  const std::string path = (dir.path / "p.png").string();
  write_preview_png(path, m.F, {m.V}, {0}, {m.V.topRows(3)});
  std::ifstream in(path, std::ios::binary);
  char sig[8];
  in.read(sig, 8);
  CHECK(std::string(sig + 1, 3) == "PNG");
  CHECK_THROWS_AS(write_preview_png(path, m.F, {}, {}), std::invalid_argument);
  CHECK_THROWS_AS(write_preview_png(path, m.F, {m.V}, {0, 1}), std::invalid_argument);
  Eigen::MatrixXd bad = m.V;
  bad(0, 0) = NAN;
  CHECK_THROWS_WITH_AS(write_preview_png(path, m.F, {bad}, {0}), doctest::Contains("finite"), std::invalid_argument);
}

TEST_CASE("preview: per-face values colour their faces on the heat ramp, NaN faces shaded") {
  const Mesh m = icosphere(2);
  const Eigen::MatrixXd C = face_centroids(m.V, m.F);
  Eigen::VectorXd heat = Eigen::VectorXd::Constant(m.F.rows(), std::nan(""));
  for (Eigen::Index f = 0; f < m.F.rows(); ++f)
    if (C(f, 0) > 0.3) heat[f] = 0;  // a cap on the right: green
  PreviewOptions opt;
  opt.cell = 100;
  opt.face_heat = {heat};
  opt.vertex_errors = {Eigen::VectorXd::Constant(m.V.rows(), 5.0)};  // face values win over these
  opt.error_max = 1;
  const auto c = preview_canvas(m.F, {m.V}, {0}, {}, opt);
  const PreviewProjection at({m.V}, opt);
  const double x_mid = at(Eigen::RowVector3d(0, 0, 0), 0, 0).x(), x_cap = at(Eigen::RowVector3d(0.45, 0, 0), 0, 0).x();
  int shaded_left = 0, green_right = 0, other = 0;
  for (int y = at.top; y < at.top + 100; ++y)
    for (int x = 0; x < 100; ++x) {  // the front view
      const int p = c.px[size_t(y) * size_t(c.w) + size_t(x)];
      if (p < preview_detail::kShadeBase) continue;
      const bool is_heat = p >= preview_detail::kHeatBase, green = is_heat && (p - preview_detail::kHeatBase) / preview_detail::kHeatLights == 0;
      if (x < x_mid) shaded_left += !is_heat, other += is_heat;
      else if (x > x_cap) green_right += green, other += !green;
    }
  CHECK(shaded_left > 1000);
  CHECK(green_right > 300);
  CHECK(other == 0);
  opt.face_heat = {heat.head(3)};
  CHECK_THROWS_WITH_AS(preview_canvas(m.F, {m.V}, {0}, {}, opt), doctest::Contains("3 face values for"), std::invalid_argument);
}

TEST_CASE("preview: vertex errors colour a column on the heat ramp (green at 0, red at error_max and above)") {
  const Mesh m = icosphere(2);
  Eigen::VectorXd err(m.V.rows());
  for (Eigen::Index v = 0; v < err.size(); ++v) err[v] = m.V(v, 0) < 0 ? 0.0 : 5.0;  // left half right, right half wrong
  PreviewOptions opt;
  opt.cell = 100;
  opt.vertex_errors = {Eigen::VectorXd(), err};  // the first column shaded as usual
  opt.error_max = 2;
  opt.labels = {"truth", "a method with a long name"};
  const auto c = preview_canvas(m.F, {m.V, m.V}, {0, 0}, {}, opt);
  const int top = 8;
  int shaded = 0, heat_low = 0, heat_high = 0, other = 0;
  for (int y = top; y < top + 100; ++y)
    for (int x = 0; x < 200; ++x) {
      const int p = c.px[size_t(y) * size_t(c.w) + size_t(x)];
      if (p < preview_detail::kShadeBase) continue;
      if (x < 100) {
        shaded += p < preview_detail::kHeatBase;
        other += p >= preview_detail::kHeatBase;
        continue;
      }
      const int level = (p - preview_detail::kHeatBase) / preview_detail::kHeatLights;
      if (p < preview_detail::kHeatBase) ++other;
      else if (x < 150 - 15 && level == 0) ++heat_low;  // the left half of the sphere: error 0
      else if (x > 150 + 15 && level == preview_detail::kHeatLevels - 1) ++heat_high;  // error 5 > error_max
      else if (std::abs(x - 150) > 15) ++other;  // faces across x = 0 (about 14 px) mix both
    }
  CHECK(shaded > 500);
  CHECK(heat_low > 200);
  CHECK(heat_high > 200);
  CHECK(other == 0);
  CHECK(preview_palette().size() == 256);
  opt.vertex_errors = {err.head(5), err};
  CHECK_THROWS_WITH_AS(preview_canvas(m.F, {m.V, m.V}, {0, 0}, {}, opt), doctest::Contains("column 0 has 5 vertex errors"), std::invalid_argument);
}

}  // namespace data_preview_test
