#include "smf/geom/rotation_between.hpp"

#include <doctest/doctest.h>

#include <Eigen/Geometry>

// Its own namespace: the layer's test files are compiled together (CMake UNITY_BUILD).
namespace geom_rotation_between_test {

void check_rotation(const Eigen::Matrix3d& R) {
  CHECK((R.transpose() * R - Eigen::Matrix3d::Identity()).norm() < 1e-12);
  CHECK(R.determinant() == doctest::Approx(1).epsilon(1e-12));
}

TEST_CASE("rotation_between: Eigen's FromTwoVectors, without its compile cost") {
  const Eigen::Vector3d pairs[][2] = {{{1, 0, 0}, {0, 1, 0}},          {{0.3, -2, 0.5}, {4, 1, -1}},
                                      {{1, 2, 3}, {1, 2, 3.0001}},    {{0, 0, 2}, {0, 0, 5}},
                                      {{1, 1, 0}, {-1, -1, 1e-3}}};
  for (const auto& p : pairs) {
    const Eigen::Matrix3d R = smf::rotation_between(p[0], p[1]);
    check_rotation(R);
    CHECK((R * p[0].normalized() - p[1].normalized()).norm() < 1e-9);
    CHECK((R - Eigen::Quaterniond::FromTwoVectors(p[0], p[1]).toRotationMatrix()).norm() < 1e-8);  // Eigen's loses digits near antiparallel
  }
}

TEST_CASE("rotation_between: antiparallel directions give a half turn about a perpendicular axis") {
  for (const Eigen::Vector3d a : {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0.2, -0.7, 3), Eigen::Vector3d(0, 0, -1)}) {
    const Eigen::Matrix3d R = smf::rotation_between(a, -2 * a);
    check_rotation(R);
    CHECK((R * a + a).norm() < 1e-12);
    CHECK(R.trace() == doctest::Approx(-1));  // a half turn: 1 + 2 cos(pi)
  }
}

}  // namespace geom_rotation_between_test
