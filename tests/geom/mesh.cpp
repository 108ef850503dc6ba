#include "smf/geom/mesh.hpp"

#include <doctest/doctest.h>

#include <Eigen/Geometry>

#include "smf/geom/primitives.hpp"

using namespace smf;

TEST_CASE("mesh_height and upright_ratio: a standing box, the same box lying down, no points") {
  Mesh box = icosphere(1);
  box.V.col(1) *= 3;  // 6 tall, 2 wide and deep
  CHECK(mesh_height(box.V) == doctest::Approx(6));
  CHECK(upright_ratio(box.V) == doctest::Approx(3));
  const Eigen::Matrix3d down = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const Eigen::MatrixXd lying = box.V * down.transpose();  // Y up -> Z up
  CHECK(mesh_height(lying) == doctest::Approx(2));
  CHECK(upright_ratio(lying) == doctest::Approx(1.0 / 3));
  CHECK(upright_ratio(lying) < kLyingDown);
  CHECK(lying_down_note(box.V).empty());
  CHECK(lying_down_note(lying, "the box") == "the box is 33% as tall along Y as it is wide: is it lying down? Rotate it so that Y is up");
  CHECK(mesh_height(Eigen::MatrixXd(0, 3)) == 0);
  CHECK(upright_ratio(Eigen::MatrixXd(0, 3)) == 1);
}
