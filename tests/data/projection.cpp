#include "smf/data/keypoints/projection.hpp"

#include <doctest/doctest.h>

// Its own namespace: the layer's test files are compiled together (CMake UNITY_BUILD).
namespace data_projection_test {

TEST_CASE("orthographic projection drops depth, with rotation, scale and offset") {
  Eigen::MatrixXd S(2, 6);
  S << 1, 2, 3, -1, 0, 5,  //
      0, 1, 0, 2, 2, 2;
  const Eigen::MatrixXd P = smf::project_orthographic(S);
  CHECK(P.rows() == 2);
  CHECK(P.cols() == 4);
  CHECK(P.row(0) == Eigen::RowVector4d(1, 2, -1, 0));
  smf::OrthographicCamera side;  // looking from +X: camera x = -world z
  side.rotation << 0, 0, -1, 0, 1, 0, 1, 0, 0;
  side.scale = 2;
  side.offset = Eigen::Vector2d(10, 20);
  const Eigen::MatrixXd Q = smf::project_orthographic(S, side);
  CHECK(Q.row(0) == Eigen::RowVector4d(10 - 6, 24, 10 - 10, 20));
  CHECK_THROWS_AS(smf::project_orthographic(Eigen::MatrixXd(1, 4)), std::invalid_argument);
}

TEST_CASE("pinhole projection: perspective division and look_at") {
  smf::PinholeCamera cam;
  cam.translation = Eigen::Vector3d(0, 0, 2);
  cam.fx = cam.fy = 100;
  cam.cx = 50;
  cam.cy = 40;
  Eigen::MatrixXd S(1, 6);
  S << 1, 0.5, 0, 2, 2, 2;
  const Eigen::MatrixXd P = smf::project_pinhole(S, cam);
  CHECK(P(0, 0) == doctest::Approx(100));  // 100 * 1 / 2 + 50
  CHECK(P(0, 1) == doctest::Approx(65));   // 100 * 0.5 / 2 + 40
  CHECK(P(0, 2) == doctest::Approx(100));  // 100 * 2 / 4 + 50
  S(0, 2) = -2;
  CHECK_THROWS_WITH_AS(smf::project_pinhole(S, cam), doctest::Contains("frame 0 keypoint 0 is at or behind"),
                       std::invalid_argument);

  // A camera in front of the character (+Z) looking back at it: world +X is image right, +Y image up.
  smf::look_at(Eigen::Vector3d(0, 1, 5), Eigen::Vector3d(0, 1, 0), Eigen::Vector3d::UnitY(), cam);
  Eigen::MatrixXd T(1, 9);
  T << 0, 1, 0, 0.5, 1, 0, 0, 1.5, 0;
  const Eigen::MatrixXd R = smf::project_pinhole(T, cam);
  CHECK(R(0, 0) == doctest::Approx(50));
  CHECK(R(0, 1) == doctest::Approx(40));
  CHECK(R(0, 2) == doctest::Approx(50 + 10));  // 100 * 0.5 / 5, to the right
  CHECK(R(0, 5) == doctest::Approx(40 - 10));  // up in the world is up in the image (smaller v)
  CHECK_THROWS_AS(smf::look_at(Eigen::Vector3d(0, 5, 0), Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitY(), cam),
                  std::invalid_argument);
}

TEST_CASE("pixels to the model's plane flip y and scale") {
  Eigen::MatrixXd S(1, 4);
  S << 10, 20, 30, 40;
  CHECK(smf::pixels_to_plane(S, 0.01) == Eigen::RowVector4d(0.1, -0.2, 0.3, -0.4));
  CHECK_THROWS_AS(smf::pixels_to_plane(S, 0), std::invalid_argument);
}

}  // namespace data_projection_test
