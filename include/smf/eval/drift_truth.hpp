#pragma once
// The drift test's ground truth (the paper's Figure 9, examples/evaluate --drift-bvh): a long BVH
// clip retargeted onto a procedural human no data set holds, skinned as make_dataset skins (with
// the data set's secondary motion), and the target made ready to be evaluated on.
//   DriftOptions o;  o.bvh = "01_03.bvh";  o.faces = held_out_human_faces(loader, info);
//   DriftTruth d = make_drift_truth(o, loader.secondary_motion());
//   d.truth.frames[t] #V by 3, d.truth.keypoints T by 66; d.start, d.frames: the clip's frames used
#include <cstdint>
#include <stdexcept>
#include <string>

#include "smf/data/dataset/sequence.hpp"
#include "smf/data/formats/bvh.hpp"
#include "smf/data/keypoints/bvh_keypoints.hpp"
#include "smf/data/keypoints/retarget.hpp"
#include "smf/data/synth/character.hpp"
#include "smf/eval/evaluation_target.hpp"

namespace smf {

struct DriftOptions {
  std::string bvh;        // the clip
  double fps = 0;         // resampled to this rate; 0: the clip's own
  int start = 1;          // its first frame (CMU clips open with a T-pose frame the motion leaves in one frame)
  int frames = 0;         // at most this many; 0: to the clip's end
  int faces = 1500;       // the human's face count
  uint64_t seed = 20251;  // the human's
};

struct DriftTruth {
  BvhClip clip;             // as played (resampled)
  int start = 0, frames = 0;
  EvaluationTarget target;  // the generated human
  Sequence truth;           // its frames and keypoints
};

inline DriftTruth make_drift_truth(const DriftOptions& o, const SecondaryMotionOptions& secondary = {}) {
  if (o.faces < 1) throw std::invalid_argument("drift: the human's face count must be positive, got " + std::to_string(o.faces));
  DriftTruth d;
  d.clip = read_bvh(o.bvh);
  if (o.fps > 0) d.clip = resample(d.clip, o.fps);
  if (o.start < 0 || o.start >= d.clip.num_frames())
    throw std::invalid_argument("drift: start frame " + std::to_string(o.start) + " outside " + o.bvh + "'s " + std::to_string(d.clip.num_frames()) + " frames");
  d.start = o.start;
  d.frames = (o.frames <= 0 || o.frames > d.clip.num_frames() - o.start) ? d.clip.num_frames() - o.start : o.frames;
  const Character ch = make_character(sample_body_shape(BodyKind::Human, o.seed), {o.faces, o.seed + 1, true}, "drift_human");
  const KeypointAnnotation ann = character_annotation(ch);
  d.truth = animate(ch, retarget_bvh(d.clip, cmu_joint_map(), ch.skeleton, d.start, d.frames), ann, secondary);
  d.target = make_evaluation_target("drift_human (seed " + std::to_string(o.seed) + ")", ch.rest, ann);
  return d;
}

}  // namespace smf
