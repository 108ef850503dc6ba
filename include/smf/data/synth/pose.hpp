#pragma once
// A skeletal pose (root translation + 22 local rotations) and its forward kinematics.
// Local rotation i turns joint i's subtree about joint i, in its parent's posed frame; identity
// rotations and zero translation give the rest skeleton.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>

#include "smf/data/synth/skeleton.hpp"

namespace smf {

// Rotations by an angle in degrees about the X, Y and Z axes (the generator writes poses in degrees).
constexpr double kRadiansPerDegree = 3.14159265358979323846 / 180.0;
inline Eigen::Matrix3d rotation_about(const Eigen::Vector3d& axis, double degrees) {
  return Eigen::AngleAxisd(degrees * kRadiansPerDegree, axis).toRotationMatrix();
}
inline Eigen::Matrix3d rot_x(double degrees) { return rotation_about(Eigen::Vector3d::UnitX(), degrees); }
inline Eigen::Matrix3d rot_y(double degrees) { return rotation_about(Eigen::Vector3d::UnitY(), degrees); }
inline Eigen::Matrix3d rot_z(double degrees) { return rotation_about(Eigen::Vector3d::UnitZ(), degrees); }

struct Pose {
  Eigen::Vector3d root_translation = Eigen::Vector3d::Zero();  // pelvis displacement from rest, metres
  std::array<Eigen::Matrix3d, kSkeletonJoints> rotation;       // local rotations

  Pose() { rotation.fill(Eigen::Matrix3d::Identity()); }
};

// Posed joints: global rotation of each joint and its posed position.
struct PosedSkeleton {
  std::array<Eigen::Matrix3d, kSkeletonJoints> rotation;  // global rotations
  Eigen::Matrix<double, kSkeletonJoints, 3> joints;       // 22 by 3 posed positions
};

inline PosedSkeleton forward_kinematics(const Skeleton& skel, const Pose& pose) {
  PosedSkeleton out;
  for (int j = 0; j < kSkeletonJoints; ++j) {  // parents precede children in SMPL order
    const int p = kSkeletonParents[size_t(j)];
    if (p < 0) {
      out.rotation[0] = pose.rotation[0];
      out.joints.row(0) = skel.joints.row(0) + pose.root_translation.transpose();
    } else {
      out.rotation[size_t(j)] = out.rotation[size_t(p)] * pose.rotation[size_t(j)];
      out.joints.row(j) = out.joints.row(p) + (out.rotation[size_t(p)] * (skel.joints.row(j) - skel.joints.row(p)).transpose()).transpose();
    }
  }
  return out;
}

}  // namespace smf
