#pragma once
// A character that stands in an idle pose rather than its T-pose, as artist meshes do: arms down,
// elbows and knees bent, often unevenly (an MD2 character's first frame is a frame of its idle
// animation). The generator's bodies are built and skinned in the T-pose (the bind pose, which
// motions pose); posed_at_rest gives the character a rest surface skinned into another pose, so a
// model that learns from the rest mesh meets what it meets on such meshes: a bent elbow puts the
// upper arm's skin near the forearm's bone, and the rest surface is itself a skinned one.
//   Pose p = sample_rest_pose(BodyKind::Human, seed);
//   Character posed = posed_at_rest(make_character(shape, options), p);
//   posed.rest         the surface in pose p (vertex and face order of ch.bind)
//   posed.rest_joints  the joints of pose p (character_annotation places the keypoints there)
//   sample_a_pose(seed)  a human's A-pose, the bind pose many artist meshes ship in
#include <Eigen/Geometry>
#include <cstdint>

#include "smf/data/synth/character.hpp"
#include "smf/data/synth/pose.hpp"
#include "smf/io/rng.hpp"

namespace smf {

// An idle standing pose drawn from seed. Humans: arms lowered 30-85 degrees from the T-pose and
// swung -15..30 forward, elbows bent 0-145 degrees (each side its own; sydney.md2's left is at
// 140), legs spread -2..8 degrees, hips flexed -5..15 and knees bent 0-45 with the feet kept
// level, a lean of the spine and a turn of the head. Quadrupeds: the neck raised or lowered, the
// rear knees and the front shoulders turned 0-12 degrees.
inline Pose sample_rest_pose(BodyKind kind, uint64_t seed) {
  Rng rng(seed);
  Pose p;
  // One draw per statement: the order of a call's arguments is unspecified (as in character.hpp).
  if (kind == BodyKind::Quadruped) {
    const double neck = rng.uniform(-15.0, 20.0);
    p.rotation[12] = rot_x(neck);
    for (int joint : {4, 5, 16, 17}) {  // rear knees, front shoulders
      const double bend = rng.uniform(0.0, 12.0);
      p.rotation[size_t(joint)] = rot_x(joint < 16 ? bend : -bend);
    }
    return p;
  }
  for (int side = 0; side < 2; ++side) {
    const double s = side == 0 ? 1.0 : -1.0;  // left: +X
    const double down = rng.uniform(30.0, 85.0), forward = rng.uniform(-15.0, 30.0), elbow = rng.uniform(0.0, 145.0);
    p.rotation[size_t(16 + side)] = rot_y(-s * forward) * rot_z(-s * down);
    p.rotation[size_t(18 + side)] = rot_y(-s * elbow);  // the forearm bends forward
    const double spread = rng.uniform(-2.0, 8.0), hip = rng.uniform(-5.0, 15.0), knee = rng.uniform(0.0, 45.0);
    p.rotation[size_t(1 + side)] = rot_x(-hip) * rot_z(s * spread);
    p.rotation[size_t(4 + side)] = rot_x(knee);       // the shin bends back
    p.rotation[size_t(7 + side)] = rot_x(hip - knee);  // the foot stays level
  }
  const double lean = rng.uniform(-6.0, 6.0), turn = rng.uniform(-20.0, 20.0);
  p.rotation[3] = rot_x(lean);
  p.rotation[15] = rot_y(turn);
  return p;
}

// A human's A-pose drawn from seed: arms lowered 35-55 degrees from the T-pose and swung 0..10
// forward, elbows bent 0-20 (each side its own), legs spread 0..5 degrees, knees straight, head
// and spine upright. The idle poses above are its harder superset (elbows up to 145, hands on hips).
inline Pose sample_a_pose(uint64_t seed) {
  Rng rng(seed);
  Pose p;
  for (int side = 0; side < 2; ++side) {  // one draw per statement, as above
    const double s = side == 0 ? 1.0 : -1.0;  // left: +X
    const double down = rng.uniform(35.0, 55.0), forward = rng.uniform(0.0, 10.0), elbow = rng.uniform(0.0, 20.0);
    p.rotation[size_t(16 + side)] = rot_y(-s * forward) * rot_z(-s * down);
    p.rotation[size_t(18 + side)] = rot_y(-s * elbow);
    const double spread = rng.uniform(0.0, 5.0);
    p.rotation[size_t(1 + side)] = rot_z(s * spread);
  }
  return p;
}

// ch with its rest surface and rest joints skinned into pose p (its bind surface, weights and
// skeleton unchanged: motions still pose the bind skeleton).
inline Character posed_at_rest(Character ch, const Pose& p) {
  const PosedSkeleton posed = forward_kinematics(ch.skeleton, p);
  ch.rest.V = linear_blend_skinning(ch.bind.V, ch.weights, ch.skeleton, posed);
  ch.rest_joints = posed.joints;
  return ch;
}

}  // namespace smf
