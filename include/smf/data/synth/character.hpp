#pragma once
// A procedural skinned character: skeleton, one watertight manifold single-component surface and
// its skinning weights. The surface is the body's implicit field meshed by marching tetrahedra on
// a randomly rotated and offset grid finer than asked, decimated by randomized edge collapses to
// the face target, then its vertices and faces are shuffled: each character gets its own
// irregular triangulation, so per-face features cannot learn one tessellation.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <stdexcept>
#include <string>
#include <vector>

#include "smf/geom/decimate.hpp"
#include "smf/data/synth/implicit_surface.hpp"
#include "smf/geom/largest_component.hpp"
#include "smf/geom/marching_tetrahedra.hpp"
#include "smf/io/rng.hpp"
#include "smf/data/synth/skeleton.hpp"
#include "smf/data/synth/skinning.hpp"
#include "smf/geom/mesh.hpp"

namespace smf {

struct Character {
  std::string name;
  Skeleton skeleton;          // in its bind pose (the T-pose), which motions pose
  Mesh rest;                  // rest-pose surface: what a user gets (bind, unless posed_at_rest)
  Mesh bind;                  // the surface in the skeleton's bind pose, which motions skin
  Eigen::MatrixXd weights;    // #V by 22 skinning weights of bind's vertices, rows summing to 1
  Eigen::Matrix<double, kSkeletonJoints, 3> rest_joints;  // 22 by 3: the joints where rest stands
  ImplicitBody body;          // the solid the bind surface samples
};

// The solid of a body: tapered capsules along the limbs and neck, ellipsoids for trunk and head,
// and for BodyKind::HumanWithHole a cylinder bored front to back through the belly.
inline ImplicitBody body_solid(const Skeleton& sk) {
  const BodyShape& s = sk.shape;
  const double H = s.height, g = s.limb_girth, tg = s.torso_girth;
  ImplicitBody b;
  b.blend = 0.02 * H;
  auto J = [&](int i) { return Eigen::Vector3d(sk.joints.row(i).transpose()); };
  auto cap = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& c, double ra, double rc) { b.capsules.push_back({a, c, ra * H, rc * H}); };
  auto ell = [&](const Eigen::Vector3d& c, double rx, double ry, double rz) { b.ellipsoids.push_back({c, Eigen::Vector3d(rx, ry, rz) * H}); };
  if (s.kind != BodyKind::Quadruped) {
    for (int side = 0; side < 2; ++side) {
      cap(J(1 + side), J(4 + side), 0.05 * g, 0.033 * g);
      cap(J(4 + side), J(7 + side), 0.033 * g, 0.021 * g);
      cap(J(7 + side), J(10 + side) + Eigen::Vector3d(0, 0, 0.03 * H), 0.022 * g, 0.017 * g);
      cap(J(13 + side), J(16 + side), 0.032 * tg, 0.03 * g);
      cap(J(16 + side), J(18 + side), 0.03 * g, 0.023 * g);
      cap(J(18 + side), J(20 + side), 0.022 * g, 0.017 * g);
      const double sx = side == 0 ? 1 : -1;
      ell(J(20 + side) + Eigen::Vector3d(sx * 0.045 * H, 0, 0), 0.05, 0.02, 0.03);  // hand
    }
    cap(J(1), J(2), 0.05 * g, 0.05 * g);  // crotch: fills where the thighs meet, so they leave no tunnel
    ell(J(0), 0.1 * s.hip_width * tg, 0.075, 0.07 * tg);  // pelvis
    ell(0.5 * (J(3) + J(6)) + Eigen::Vector3d(0, 0, 0.03 * H * s.belly), 0.085 * tg, 0.095, (0.06 + 0.04 * s.belly) * tg);
    ell(J(9) + Eigen::Vector3d(0, -0.01 * H, 0.005 * H), 0.1 * s.shoulder_width * tg, 0.085, 0.065 * tg);  // chest
    cap(J(9), J(12), 0.04, 0.03);
    cap(J(12), J(15), 0.03, 0.028);
    ell(J(15) + Eigen::Vector3d(0, 0.045 * H * s.head_size, 0.01 * H), 0.058 * s.head_size, 0.07 * s.head_size, 0.066 * s.head_size);
    if (s.kind == BodyKind::HumanWithHole)
      b.holes.push_back({0.5 * (J(3) + J(6)), Eigen::Vector3d::UnitZ(), 0.035 * H * std::min(tg, 1.1)});
  } else {
    for (int side = 0; side < 2; ++side) {
      cap(J(1 + side), J(4 + side), 0.04 * g, 0.03 * g);
      cap(J(4 + side), J(7 + side), 0.028 * g, 0.02 * g);
      cap(J(7 + side), J(10 + side), 0.02 * g, 0.022 * g);
      cap(J(13 + side), J(16 + side), 0.045 * tg, 0.04 * g);
      cap(J(16 + side), J(18 + side), 0.04 * g, 0.028 * g);
      cap(J(18 + side), J(20 + side), 0.026 * g, 0.022 * g);
    }
    // Trunk: a capsule along the spine keeps it one piece; ellipsoids shape haunch, belly, chest,
    // each at least 1.6x as wide as the legs are apart so legs leave from the underside.
    const double belly = 1.0 + 0.3 * s.belly;
    const double haunch_x = std::max(0.1 * s.hip_width * tg, 1.6 * J(1).x() / H);
    const double chest_x = std::max(0.11 * s.shoulder_width * tg, 1.6 * J(16).x() / H);
    cap(J(0), J(9), 0.09 * tg, 0.1 * tg);
    ell(J(0), haunch_x, 0.1 * tg, 0.13);
    ell(0.5 * (J(3) + J(6)), std::max(0.11 * tg, 0.5 * (haunch_x + chest_x)), 0.11 * tg * belly, 0.25 * s.torso_length);
    ell(J(9), chest_x, 0.12 * tg, 0.12);
    cap(J(9), J(12), 0.07, 0.05);
    cap(J(12), J(15), 0.05, 0.04);
    ell(J(15) + Eigen::Vector3d(0, 0, 0.04 * H * s.head_size), 0.055 * s.head_size, 0.055 * s.head_size, 0.09 * s.head_size);
    cap(J(0), J(0) + Eigen::Vector3d(0, 0.1 * H, -0.25 * H), 0.025, 0.012);  // tail
  }
  return b;
}

struct CharacterOptions {
  int target_faces = 2000;  // the surface has at most this many faces and at least 90% of it
  uint64_t seed = 0;        // tessellation randomness (grid pose, collapse order, shuffles)
  bool shuffle = true;      // permute vertex and face order
};

inline Character make_character(const BodyShape& shape, const CharacterOptions& opt, const std::string& name = "character") {
  if (opt.target_faces < 200 || opt.target_faces > 1000000)
    throw std::invalid_argument("make_character: target_faces " + std::to_string(opt.target_faces) + " outside [200, 1000000]");
  Character ch;
  ch.name = name;
  ch.skeleton = make_skeleton(shape);
  ch.body = body_solid(ch.skeleton);
  const ImplicitBody& body = ch.body;
  Rng rng(opt.seed);
  const double H = shape.height;
  const Eigen::AlignedBox3d box = body.bounds(0.05 * H);
  // A random grid orientation and offset: a different triangulation per character.
  // One draw per statement: the order of a call's arguments is unspecified (gcc's, right to left,
  // kept: the same seed gives the same character with every compiler).
  const double qz = rng.normal(), qy = rng.normal(), qx = rng.normal(), qw = rng.normal();
  const Eigen::Quaterniond q(qw, qx, qy, qz);
  const Eigen::Matrix3d R = q.normalized().toRotationMatrix();
  // The largest component; a grid too coarse for a thin part (a wrist) splits it off, so refine
  // until (almost) nothing is dropped.
  auto mesh_at = [&](double h) {
    for (int attempt = 0;; ++attempt, h *= 0.8) {
      SampleGrid g = grid_covering(box, h, R);
      const double oz = rng.uniform(), oy = rng.uniform(), ox = rng.uniform();  // (as q's)
      g.origin -= R * (h * Eigen::Vector3d(ox, oy, oz));
      g.n[0] += 1, g.n[1] += 1, g.n[2] += 1;
      const Mesh all = marching_tetrahedra(body, g);
      Mesh one = largest_component(all);
      if (one.num_faces() >= 0.998 * all.num_faces() || attempt == 4) return one;
    }
  };
  // Faces scale as 1/h^2: calibrate on a coarse grid, then mesh at 1.5-3x the target (never
  // coarser than thin parts allow) and collapse down to it.
  const double h0 = 0.03 * H;
  const Mesh trial = mesh_at(h0);
  const double want = opt.target_faces * rng.uniform(1.5, 3.0);
  const double h = std::min(0.012 * H, h0 * std::sqrt(double(trial.num_faces()) / want));
  Mesh dense = h == h0 ? trial : mesh_at(h);
  const double jitter = rng.uniform(0.0, 2.0);
  auto on_surface = [&](const Eigen::Vector3d& p) { return body.project(p, 1); };
  Mesh m = dense.num_faces() > opt.target_faces ? decimate(dense, opt.target_faces, rng.next(), jitter, on_surface) : dense;
  if (m.num_faces() > opt.target_faces || m.num_faces() < 0.9 * opt.target_faces)
    throw std::runtime_error("make_character: meshing gave " + std::to_string(m.num_faces()) + " faces for target " +
                             std::to_string(opt.target_faces));
  if (opt.shuffle) {
    std::vector<int> vp(size_t(m.num_vertices())), fp(size_t(m.num_faces()));
    std::iota(vp.begin(), vp.end(), 0);
    std::iota(fp.begin(), fp.end(), 0);
    for (size_t i = vp.size(); i > 1; --i) std::swap(vp[i - 1], vp[size_t(rng.below(int(i)))]);
    for (size_t i = fp.size(); i > 1; --i) std::swap(fp[i - 1], fp[size_t(rng.below(int(i)))]);
    Mesh s;
    s.V.resize(m.V.rows(), 3);
    for (int v = 0; v < m.num_vertices(); ++v) s.V.row(vp[size_t(v)]) = m.V.row(v);
    s.F.resize(m.F.rows(), 3);
    for (int f = 0; f < m.num_faces(); ++f) {
      const int r = rng.below(3);  // cyclic rotation keeps the winding
      for (int c = 0; c < 3; ++c) s.F(fp[size_t(f)], c) = vp[size_t(m.F(f, (c + r) % 3))];
    }
    m = s;
  }
  ch.rest = ch.bind = m;
  ch.rest_joints = ch.skeleton.joints;
  ch.weights = skinning_weights(ch.rest, ch.skeleton, [&](const Eigen::Vector3d& p) { return body(p); });
  return ch;
}

}  // namespace smf
