#include "smf/geom/wks.hpp"

#include <doctest/doctest.h>

#include <Eigen/Geometry>
#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "smf/geom/primitives.hpp"
#include "support/temp_dir.hpp"

// Its own namespace: the layer's test files are compiled together (CMake UNITY_BUILD).
namespace geom_wks_test {

TEST_CASE("face_wks: invariant under rotation, translation and uniform scale") {
  smf::Mesh m = smf::genus2(2);
  smf::WksOptions opt;
  opt.k = 30;
  Eigen::MatrixXd W = smf::face_wks(m, opt);
  REQUIRE(W.rows() == m.F.rows());
  REQUIRE(W.cols() == 16);
  CHECK(W.allFinite());
  Eigen::Matrix3d R = Eigen::AngleAxisd(1.1, Eigen::Vector3d(0.3, -1, 2).normalized()).toRotationMatrix();
  smf::Mesh moved{((m.V * R.transpose()) * 3.7).rowwise() + Eigen::RowVector3d(5, -2, 9), m.F};
  Eigen::MatrixXd W2 = smf::face_wks(moved, opt);
  CHECK((W2 - W).cwiseAbs().maxCoeff() < 1e-6 * W.cwiseAbs().maxCoeff());
  // Not a constant: the descriptor tells faces apart (the slab's holes from its outer rim).
  CHECK((W.colwise().maxCoeff() - W.colwise().minCoeff()).minCoeff() > 1e-3 * W.maxCoeff());
}

TEST_CASE("face_wks: cached on disk under the mesh hash, damaged caches recomputed") {
  const smf::test::TempDir scratch("wks");
  const std::string dir = scratch.path.string();
  smf::Mesh m = smf::torus(2.0, 0.7, 24, 12);
  smf::WksOptions opt;
  opt.k = 20;
  opt.energies = 8;
  opt.cache_dir = dir;
  Eigen::MatrixXd W = smf::face_wks(m, opt);
  const std::string path = smf::wks_cache_path(m, opt);
  REQUIRE(std::filesystem::exists(path));
  CHECK_FALSE(smf::test::has_temporary(path));
  CHECK(smf::face_wks(m, opt) == W);
  // A different mesh has a different key.
  smf::Mesh other = m;
  other.V(0, 0) += 1e-3;
  CHECK(smf::wks_cache_path(other, opt) != path);
  // Truncate the file: the next call recomputes and rewrites it.
  std::filesystem::resize_file(path, 100);
  CHECK((smf::face_wks(m, opt) - W).cwiseAbs().maxCoeff() < 1e-12);
  CHECK(std::filesystem::file_size(path) > 100);
}

TEST_CASE("wks: rejects degenerate options") {
  smf::Eigenpairs e;
  e.values = Eigen::VectorXd::Constant(3, 1.0);
  e.vectors = Eigen::MatrixXd::Ones(4, 3);
  CHECK_THROWS_AS(smf::wks(e, 1), std::invalid_argument);
  CHECK_THROWS_AS(smf::wks(e, 4), std::invalid_argument);  // no energy range
}

}  // namespace geom_wks_test
