#pragma once
// A procedural skeleton in the 22-keypoint topology (SMPL body order and kinematic tree), with
// the body-shape parameters that place its joints, sampled from a seed. Joint i of every
// skeleton, human or quadruped, is keypoint i.
//
// Conventions: Y up, metres, the character faces +Z, its left side is +X, soles on y = 0. The rest
// pose has identity local rotations: humans stand in a T-pose (arms along ±X, legs down), the
// quadruped stands on four legs with its spine along Z.
#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "smf/io/rng.hpp"

namespace smf {

constexpr int kSkeletonJoints = 22;

// Parent of each joint in SMPL's kinematic tree (-1 for the pelvis, the root).
constexpr std::array<int, kSkeletonJoints> kSkeletonParents = {-1, 0, 0, 0, 1, 2, 3, 4, 5, 6, 7,
                                                               8, 9, 9, 9, 12, 13, 14, 16, 17, 18, 19};

enum class BodyKind { Human, HumanWithHole, Quadruped };

inline const char* body_kind_name(BodyKind k) {
  return k == BodyKind::Human ? "human" : k == BodyKind::HumanWithHole ? "human_hole" : "quadruped";
}

// Shape parameters. Lengths are fractions or multipliers of `height` so that any sample is a
// plausible body; girths multiply the default limb radii.
struct BodyShape {
  BodyKind kind = BodyKind::Human;
  double height = 1.75;        // metres: standing height (humans), withers height x 2.2 (quadruped)
  double leg_length = 1.0;     // multiplier of the default hip-to-ankle length
  double arm_length = 1.0;     // multiplier of the default shoulder-to-wrist length
  double torso_length = 1.0;   // multiplier of the pelvis-to-neck length
  double shoulder_width = 1.0; // multiplier
  double hip_width = 1.0;      // multiplier
  double limb_girth = 1.0;     // multiplier of arm and leg radii
  double torso_girth = 1.0;    // multiplier of chest and waist radii
  double belly = 0.0;          // 0 (flat) to 1 (big belly)
  double head_size = 1.0;      // multiplier of the head radius
};

// A body shape of the given kind drawn from `seed` (uniform within human-like ranges).
inline BodyShape sample_body_shape(BodyKind kind, uint64_t seed) {
  Rng rng(seed);
  BodyShape s;
  s.kind = kind;
  s.height = kind == BodyKind::Quadruped ? rng.uniform(1.2, 1.7) : rng.uniform(1.5, 1.9);
  s.leg_length = rng.uniform(0.9, 1.1);
  s.arm_length = rng.uniform(0.9, 1.1);
  s.torso_length = rng.uniform(0.9, 1.1);
  s.shoulder_width = rng.uniform(0.88, 1.15);
  s.hip_width = rng.uniform(0.9, 1.15);
  s.limb_girth = rng.uniform(0.8, 1.3);
  s.torso_girth = rng.uniform(0.85, 1.3);
  s.belly = rng.uniform(0.0, 1.0) < 0.4 ? rng.uniform(0.3, 1.0) : 0.0;
  s.head_size = rng.uniform(0.85, 1.2);
  return s;
}

struct Skeleton {
  Eigen::Matrix<double, kSkeletonJoints, 3> joints;  // 22 by 3 rest positions
  BodyShape shape;

  // Hip-to-ankle length of the left leg in the rest pose (scales mocap root motion).
  double leg_length() const { return (joints.row(1) - joints.row(4)).norm() + (joints.row(4) - joints.row(7)).norm(); }
};

inline void check_body_shape(const BodyShape& s) {
  auto in = [](double v, double lo, double hi) { return v >= lo && v <= hi; };  // false for NaN
  if (!in(s.height, 0.3, 5.0)) throw std::invalid_argument("BodyShape: height " + std::to_string(s.height) + " m outside [0.3, 5]");
  const double m[] = {s.leg_length, s.arm_length, s.torso_length, s.shoulder_width, s.hip_width,
                      s.limb_girth, s.torso_girth, s.head_size};
  const char* names[] = {"leg_length", "arm_length", "torso_length", "shoulder_width", "hip_width",
                         "limb_girth", "torso_girth", "head_size"};
  for (int i = 0; i < 8; ++i)
    if (!in(m[i], 0.5, 2.0)) throw std::invalid_argument(std::string("BodyShape: ") + names[i] + " " + std::to_string(m[i]) + " outside [0.5, 2]");
  if (!in(s.belly, 0.0, 1.0)) throw std::invalid_argument("BodyShape: belly " + std::to_string(s.belly) + " outside [0, 1]");
}

// The rest skeleton of a body shape.
inline Skeleton make_skeleton(const BodyShape& s) {
  check_body_shape(s);
  Skeleton k;
  k.shape = s;
  auto& J = k.joints;
  const double H = s.height;
  auto set = [&](int i, double x, double y, double z) { J.row(i) << x, y, z; };
  if (s.kind != BodyKind::Quadruped) {
    const double ankle_y = 0.045 * H, leg = 0.48 * H * s.leg_length;
    const double hip_y = ankle_y + leg;
    // thighs stay 3% of the height apart: touching cones leave thin wedge gaps that a grid
    // aliases into tunnels
    const double hip_x = std::max(0.055 * s.hip_width, 0.05 * s.limb_girth + 0.015) * H;
    const double torso = 0.27 * H * s.torso_length;
    const double pelvis_y = hip_y + 0.03 * H;
    set(0, 0, pelvis_y, 0);
    for (int side = 0; side < 2; ++side) {
      const double sx = side == 0 ? 1 : -1;  // left = +X
      set(1 + side, sx * hip_x, hip_y, 0);
      // knees and ankles stay apart by more than their girth, so the legs never touch twice
      // (which would make a handle)
      const double knee_x = std::max(0.95 * hip_x, (0.033 * s.limb_girth + 0.014) * H);
      const double ankle_x = std::max(0.9 * hip_x, (0.022 * s.limb_girth + 0.016) * H);
      set(4 + side, sx * knee_x, hip_y - 0.53 * leg, 0.01 * H);
      set(7 + side, sx * ankle_x, ankle_y, 0);
      set(10 + side, sx * ankle_x * 1.05, 0.015 * H, 0.075 * H);
    }
    set(3, 0, pelvis_y + 0.26 * torso, -0.005 * H);
    set(6, 0, pelvis_y + 0.50 * torso, -0.005 * H);
    set(9, 0, pelvis_y + 0.74 * torso, -0.01 * H);
    set(12, 0, pelvis_y + torso, -0.01 * H);
    set(15, 0, pelvis_y + torso + 0.06 * H, 0.005 * H);
    const double sh_y = pelvis_y + 0.90 * torso, sh_x = 0.105 * H * s.shoulder_width;
    const double upper = 0.17 * H * s.arm_length, fore = 0.15 * H * s.arm_length;
    for (int side = 0; side < 2; ++side) {
      const double sx = side == 0 ? 1 : -1;
      set(13 + side, sx * 0.035 * H, sh_y + 0.01 * H, -0.01 * H);
      set(16 + side, sx * sh_x, sh_y, -0.01 * H);
      set(18 + side, sx * (sh_x + upper), sh_y, -0.015 * H);
      set(20 + side, sx * (sh_x + upper + fore), sh_y, -0.01 * H);
    }
  } else {
    // Quadruped: H is the nose-to-tail body scale; legs 0.45 H tall, trunk 0.6 H long.
    const double leg = 0.42 * H * s.leg_length, trunk = 0.6 * H * s.torso_length;
    const double hy = leg + 0.04 * H;
    // legs 3% of H apart, and well inside the trunk's width (see the human's thighs)
    const double hx = std::max(0.07 * s.hip_width, 0.04 * s.limb_girth + 0.016) * H;
    const double sx_f = std::max(0.07 * s.shoulder_width, 0.04 * s.limb_girth + 0.016) * H;
    const double z0 = -0.5 * trunk;
    set(0, 0, hy + 0.04 * H, z0);
    for (int side = 0; side < 2; ++side) {
      const double sx = side == 0 ? 1 : -1;
      // rear legs: hip, knee (stifle), ankle (hock), foot (paw)
      set(1 + side, sx * hx, hy, z0);
      set(4 + side, sx * hx, hy - 0.45 * leg, z0 + 0.03 * H);
      set(7 + side, sx * hx, 0.12 * leg, z0 - 0.02 * H);
      set(10 + side, sx * hx, 0.02 * H, z0 + 0.02 * H);
      // front legs: collar (withers side), shoulder, elbow, wrist (paw)
      const double zf = 0.5 * trunk;
      set(13 + side, sx * 0.5 * sx_f, hy + 0.03 * H, zf - 0.03 * H);
      set(16 + side, sx * sx_f, hy - 0.04 * H, zf);
      set(18 + side, sx * sx_f, hy - 0.5 * leg, zf - 0.01 * H);
      set(20 + side, sx * sx_f, 0.03 * H, zf + 0.01 * H);
    }
    set(3, 0, hy + 0.05 * H, z0 + 0.3 * trunk);
    set(6, 0, hy + 0.05 * H, z0 + 0.6 * trunk);
    set(9, 0, hy + 0.05 * H, z0 + 0.9 * trunk);
    set(12, 0, hy + 0.15 * H * s.torso_length, 0.5 * trunk + 0.08 * H);
    set(15, 0, hy + 0.24 * H * s.torso_length, 0.5 * trunk + 0.16 * H);
  }
  return k;
}

}  // namespace smf
