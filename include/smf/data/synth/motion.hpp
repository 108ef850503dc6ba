#pragma once
// Skeletal motions (a pose per frame) and procedural motion categories with randomized
// amplitude, frequency, phase and heading, of any length.
//
// Angles follow the rest pose's axes (identity local rotations = T-pose for humans, standing on
// four legs for the quadruped): a leg pointing down swings forward under a negative rotation about
// X, the left arm (+X) goes up under a positive rotation about Z, and so on. Root motion scales with
// the skeleton's leg length so that each body moves in proportion.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "smf/data/synth/pose.hpp"
#include "smf/io/rng.hpp"
#include "smf/data/synth/skeleton.hpp"

namespace smf {

struct Motion {
  std::string category;  // e.g. "walk", or "mocap_01_01"
  std::string source;    // "procedural" or the BVH file
  double fps = 30;
  std::vector<Pose> poses;  // [frame]

  int num_frames() const { return int(poses.size()); }
};

namespace motion_detail {

constexpr double kDeg = kRadiansPerDegree;

// Random parameters of one motion instance.
struct Params {
  double amp;    // amplitude multiplier, ~[0.7, 1.2]
  double freq;   // cycles per second
  double phase;  // radians
  int side;      // 0 left, 1 right (one-sided motions)
  double leg;    // leg length, metres
};

// Writes the pose at time t (seconds) for phase phi = 2 pi freq t + phase.
using Generator = std::function<void(double phi, const Params&, Pose&)>;

// sign for the left (+1) or right (-1) side in rotations about Y and Z
inline double s(int side) { return side == 0 ? 1.0 : -1.0; }
inline void arms_down(Pose& p, double deg = 75) {
  p.rotation[16] = rot_z(-deg);
  p.rotation[17] = rot_z(deg);
}
// 0 -> 1 -> 0 over a cycle
inline double bump(double phi) { return 0.5 - 0.5 * std::cos(phi); }

inline const std::map<std::string, Generator>& human_generators() {
  static const std::map<std::string, Generator> g = {
      {"walk",
       [](double phi, const Params& q, Pose& p) {
         const double A = 28 * q.amp, sn = std::sin(phi);
         p.rotation[1] = rot_x(-A * sn);
         p.rotation[2] = rot_x(A * sn);
         p.rotation[4] = rot_x(40 * q.amp * std::max(0.0, std::sin(phi + 1.2)));
         p.rotation[5] = rot_x(40 * q.amp * std::max(0.0, std::sin(phi + 1.2 + M_PI)));
         p.rotation[7] = rot_x(10 * sn);
         p.rotation[8] = rot_x(-10 * sn);
         p.rotation[3] = rot_y(6 * sn);
         p.rotation[16] = rot_x(20 * q.amp * sn) * rot_z(-75);
         p.rotation[17] = rot_x(-20 * q.amp * sn) * rot_z(75);
         p.rotation[18] = rot_y(-15);
         p.rotation[19] = rot_y(15);
         const double stride = 2 * q.leg * std::sin(A * kDeg);
         p.root_translation = Eigen::Vector3d(0, 0.02 * q.leg * std::cos(2 * phi) - 0.02 * q.leg, stride * phi / M_PI);
       }},
      {"jumping_jacks",
       [](double phi, const Params& q, Pose& p) {
         const double b = bump(phi);
         p.rotation[16] = rot_z(-75 + b * 140 * q.amp);
         p.rotation[17] = rot_z(75 - b * 140 * q.amp);
         p.rotation[1] = rot_z(b * 15 * q.amp);
         p.rotation[2] = rot_z(-b * 15 * q.amp);
         p.root_translation.y() = 0.08 * q.leg * q.amp * std::abs(std::sin(phi));
       }},
      {"squat",
       [](double phi, const Params& q, Pose& p) {
         const double a = bump(phi) * 75 * q.amp;
         for (int h : {1, 2}) p.rotation[size_t(h)] = rot_x(-a);
         for (int k : {4, 5}) p.rotation[size_t(k)] = rot_x(2 * a);
         for (int f : {7, 8}) p.rotation[size_t(f)] = rot_x(-a);
         p.rotation[3] = rot_x(0.4 * a);
         const double u = std::min(1.0, a / 75);  // arms from hanging to pointing forward
         p.rotation[16] = rot_y(-80 * u) * rot_z(-75 * (1 - u));
         p.rotation[17] = rot_y(80 * u) * rot_z(75 * (1 - u));
         p.root_translation.y() = -q.leg * (1 - std::cos(a * kDeg));
       }},
      {"arm_raises",
       [](double phi, const Params& q, Pose& p) {
         const double l = bump(phi), r = q.side == 0 ? l : bump(phi + M_PI);  // side 0: both, 1: alternate
         p.rotation[16] = rot_z(-75 + l * 150 * q.amp);
         p.rotation[17] = rot_z(75 - r * 150 * q.amp);
       }},
      {"kicks",
       [](double phi, const Params& q, Pose& p) {
         arms_down(p, 60);
         const double b = bump(phi), hip = 1 + q.side, knee = 4 + q.side;
         p.rotation[size_t(hip)] = rot_x(-80 * q.amp * b);
         p.rotation[size_t(knee)] = rot_x(90 * q.amp * 4 * b * (1 - b) * (std::sin(phi) > 0 ? 1 : 0.3));
         p.rotation[3] = rot_x(-10 * b);
       }},
      {"punches",
       [](double phi, const Params& q, Pose& p) {
         const double l = bump(phi), r = bump(phi + M_PI);
         p.rotation[16] = rot_y(-80) * rot_z(-20);
         p.rotation[17] = rot_y(80) * rot_z(20);
         p.rotation[18] = rot_y(-120 * (1 - l * q.amp * 0.8));
         p.rotation[19] = rot_y(120 * (1 - r * q.amp * 0.8));
         p.rotation[6] = rot_y(15 * (l - r));
         p.rotation[1] = rot_x(-10), p.rotation[4] = rot_x(20);
       }},
      {"shake_hips",
       [](double phi, const Params& q, Pose& p) {
         const double a = 12 * q.amp * std::sin(phi);
         arms_down(p, 70);
         p.rotation[0] = rot_z(a);
         p.rotation[3] = rot_z(-a);
         p.rotation[1] = rot_z(-a);
         p.rotation[2] = rot_z(-a);
         p.root_translation.x() = 0.06 * q.leg * q.amp * std::sin(phi);
       }},
      {"one_leg_jump",
       [](double phi, const Params& q, Pose& p) {
         const size_t hip = size_t(1 + q.side), knee = size_t(4 + q.side), stance_knee = size_t(5 - q.side);
         p.rotation[hip] = rot_x(-30);
         p.rotation[knee] = rot_x(75);
         p.rotation[16] = rot_z(-30);
         p.rotation[17] = rot_z(30);
         const double up = std::max(0.0, std::sin(phi));
         p.rotation[stance_knee] = rot_x(20 * (1 - up));
         p.rotation[size_t(1 + (1 - q.side))] = rot_x(-10 * (1 - up));
         p.root_translation.y() = 0.12 * q.leg * q.amp * up - 0.03 * q.leg * (1 - up);
       }},
      {"chicken_wings",
       [](double phi, const Params& q, Pose& p) {
         const double b = bump(phi);
         p.rotation[16] = rot_z(-70 + b * 55 * q.amp);
         p.rotation[17] = rot_z(70 - b * 55 * q.amp);
         p.rotation[18] = rot_y(-140);
         p.rotation[19] = rot_y(140);
         p.rotation[12] = rot_x(12 * std::sin(2 * phi));
       }},
      {"wave",
       [](double phi, const Params& q, Pose& p) {
         const size_t sh = size_t(16 + q.side), el = size_t(18 + q.side), other = size_t(17 - q.side);
         const double sg = s(q.side);
         p.rotation[sh] = rot_z(sg * 60);
         p.rotation[el] = rot_z(sg * (40 + 30 * q.amp * std::sin(phi)));
         p.rotation[other] = rot_z(sg * 75);
       }},
  };
  return g;
}

inline const std::map<std::string, Generator>& quadruped_generators() {
  // Legs: rear hips 1/2 and knees 4/5, front shoulders 16/17 and elbows 18/19; all point down.
  static const std::map<std::string, Generator> g = {
      {"walk",
       [](double phi, const Params& q, Pose& p) {
         const double A = 22 * q.amp;
         // lateral-sequence gait: each leg a quarter cycle after the previous
         const double ph[4] = {phi, phi + M_PI, phi + M_PI / 2, phi + 3 * M_PI / 2};
         const int hips[4] = {1, 2, 16, 17}, knees[4] = {4, 5, 18, 19};
         for (int i = 0; i < 4; ++i) {
           p.rotation[size_t(hips[i])] = rot_x(-A * std::sin(ph[i]));
           p.rotation[size_t(knees[i])] = rot_x((i < 2 ? 1 : -1) * 30 * q.amp * std::max(0.0, std::sin(ph[i] + 1.2)));
         }
         p.rotation[12] = rot_x(5 * std::sin(2 * phi));
         p.root_translation = Eigen::Vector3d(0, 0.01 * q.leg * std::cos(2 * phi), 2 * q.leg * std::sin(A * kDeg) * phi / M_PI);
       }},
      {"trot",
       [](double phi, const Params& q, Pose& p) {
         const double A = 30 * q.amp;
         const double ph[4] = {phi, phi + M_PI, phi + M_PI, phi};  // diagonal pairs together
         const int hips[4] = {1, 2, 16, 17}, knees[4] = {4, 5, 18, 19};
         for (int i = 0; i < 4; ++i) {
           p.rotation[size_t(hips[i])] = rot_x(-A * std::sin(ph[i]));
           p.rotation[size_t(knees[i])] = rot_x((i < 2 ? 1 : -1) * 45 * q.amp * std::max(0.0, std::sin(ph[i] + 1.2)));
         }
         p.root_translation = Eigen::Vector3d(0, 0.03 * q.leg * std::abs(std::sin(phi)), 2.5 * q.leg * std::sin(A * kDeg) * phi / M_PI);
       }},
      {"jump",
       [](double phi, const Params& q, Pose& p) {
         const double up = std::max(0.0, std::sin(phi)), crouch = std::max(0.0, -std::sin(phi));
         for (int h : {1, 2}) p.rotation[size_t(h)] = rot_x(-30 * crouch + 20 * up);
         for (int k : {4, 5}) p.rotation[size_t(k)] = rot_x(50 * crouch);
         for (int h : {16, 17}) p.rotation[size_t(h)] = rot_x(20 * crouch - 30 * up);
         for (int k : {18, 19}) p.rotation[size_t(k)] = rot_x(-40 * crouch);
         p.root_translation.y() = 0.25 * q.leg * q.amp * up - 0.15 * q.leg * crouch;
       }},
      {"look_around",
       [](double phi, const Params& q, Pose& p) {
         p.rotation[12] = rot_y(35 * q.amp * std::sin(phi)) * rot_x(15 * std::sin(2 * phi));
         p.rotation[15] = rot_z(10 * std::sin(phi + 1));
         p.rotation[9] = rot_y(8 * q.amp * std::sin(phi));
       }},
  };
  return g;
}

inline const std::map<std::string, Generator>& generators(BodyKind kind) {
  return kind == BodyKind::Quadruped ? quadruped_generators() : human_generators();
}

}  // namespace motion_detail

// The procedural categories a body kind can perform.
inline std::vector<std::string> motion_categories(BodyKind kind) {
  std::vector<std::string> names;
  for (const auto& kv : motion_detail::generators(kind)) names.push_back(kv.first);
  return names;
}

// A procedural motion of `frames` frames at `fps`.
// category  one of motion_categories(skeleton kind)
// seed      draws amplitude (0.7-1.2), frequency (category-typical range), phase, side, heading
inline Motion procedural_motion(const std::string& category, const Skeleton& skel, int frames, double fps, uint64_t seed) {
  const auto& gens = motion_detail::generators(skel.shape.kind);
  const auto it = gens.find(category);
  if (it == gens.end()) {
    std::string valid;
    for (const auto& kv : gens) valid += (valid.empty() ? "" : ", ") + kv.first;
    throw std::invalid_argument("procedural_motion: unknown category '" + category + "' for a " +
                                body_kind_name(skel.shape.kind) + " (valid: " + valid + ")");
  }
  if (frames < 1) throw std::invalid_argument("procedural_motion: frames must be >= 1, got " + std::to_string(frames));
  if (!(fps > 0 && fps <= 1000)) throw std::invalid_argument("procedural_motion: fps must be in (0, 1000], got " + std::to_string(fps));
  Rng rng(seed);
  motion_detail::Params q;
  q.amp = rng.uniform(0.7, 1.2);
  q.freq = rng.uniform(0.5, 1.1);
  q.phase = rng.uniform(0, 2 * M_PI);
  q.side = rng.below(2);
  q.leg = skel.leg_length();
  // A random heading (yaw about Y), applied to the whole body and its root motion.
  const Eigen::Matrix3d yaw = rot_y(rng.uniform(-40, 40));
  Motion m;
  m.category = category;
  m.source = "procedural";
  m.fps = fps;
  m.poses.resize(size_t(frames));
  // Root motion relative to the first frame, so every sequence starts where the body stands.
  Eigen::Vector3d start = Eigen::Vector3d::Zero();
  for (int t = 0; t < frames; ++t) {
    Pose& p = m.poses[size_t(t)];
    it->second(2 * M_PI * q.freq * t / fps + q.phase, q, p);
    if (t == 0) start = Eigen::Vector3d(p.root_translation.x(), 0, p.root_translation.z());
    p.rotation[0] = yaw * p.rotation[0];
    p.root_translation = yaw * (p.root_translation - start);
  }
  return m;
}

}  // namespace smf
