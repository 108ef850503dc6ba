#pragma once
// What an evaluation runs (examples/evaluate): the sequences of a data set's evaluation sets, a
// genus-1 human generated here when the data set holds none out, an MD2 character (or a rigged
// asset) on its own animations; each target made ready once. Then, per sequence, its truth and driving keypoints.
//   EvaluationPlanOptions o;  o.sets = {"unseen_motion", "md2"};  o.md2 = "sydney.md2"; ...
//   EvaluationPlan plan = plan_evaluation(loader, o);
//   EvaluationFrames f = evaluation_frames(plan, loader, plan.jobs[j]);
//     f.truth: T frames, each #V(validated target) by 3;  f.keypoints: T by 66, target units
#include <Eigen/Core>
#include <algorithm>
#include <filesystem>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "smf/data/dataset/dataset_loader.hpp"
#include "smf/data/dataset/sequence.hpp"
#include "smf/data/formats/md2.hpp"
#include "smf/data/keypoints/keypoint_skinning.hpp"  // KeypointMatrix
#include "smf/data/synth/character.hpp"
#include "smf/data/synth/motion.hpp"
#include "smf/eval/evaluation_sets.hpp"
#include "smf/eval/evaluation_target.hpp"
#include "smf/io/file_extension.hpp"
#ifdef SMF_HAVE_ASSIMP
#include "smf/data/formats/assimp_scene.hpp"
#endif

namespace smf {

// The md2 set's character: an MD2 as read_md2 reads it or, with assimp, a rigged asset (FBX, glTF,
// COLLADA, X, ...) as MD2-like frames: frame 0 its rest pose, then each skeletal animation baked at
// `fps` (named as the file names it, else "animation_A"), scaled to 1.7 m; its faces are read_mesh's.
inline Md2Model read_animated_character(const std::string& path, double fps = 30) {
  if (file_extension(path) == ".md2") return read_md2(path);
#ifdef SMF_HAVE_ASSIMP
  const RiggedAsset asset(path, 1.7);
  if (asset.num_animations() == 0) throw std::invalid_argument(path + ": no animation to evaluate it on");
  Md2Model m;
  m.F = asset.rest().F;
  m.frames = {asset.rest().V};
  m.frame_names = {"rest"};
  m.scale = asset.scale();
  for (int a = 0; a < asset.num_animations(); ++a) {
    std::string name = asset.animation_name(a);
    if (name.empty() || m.find_animation(name) >= 0) name = "animation_" + std::to_string(a);
    const std::vector<Eigen::MatrixXd> frames = asset.bake(a, fps);
    m.animations.push_back(Md2Animation{name, m.num_frames(), int(frames.size())});
    for (size_t i = 0; i < frames.size(); ++i) m.frames.push_back(frames[i]), m.frame_names.push_back(name + std::to_string(i));
  }
  return m;
#else
  throw std::invalid_argument(path + ": not an MD2; a rigged asset needs smf built with assimp");
#endif
}

// One sequence to evaluate, from one of three sources: the data set, a generated sequence, or an
// MD2 animation.
struct EvaluationJob {
  std::string set, sequence, category;  // set id, sequence name, motion category of the tables
  std::string character, motion;        // as the sets' table names them
  int target = 0;                       // index into EvaluationPlan::targets
  int md2_first = -1, md2_count = 0;    // an MD2 animation's frames; -1: not from the MD2
  int generated = -1;                   // index into EvaluationPlan::generated; -1: not generated
};

struct EvaluationPlanOptions {
  std::set<std::string> sets = all_ids();  // which evaluation sets (evaluation_sets() ids); empty: none
  int max_sequences = 0;                   // per set at most, evenly spread; 0: all
  uint64_t genus1_seed = 20252;            // the generated genus-1 human's, when the data set holds none out
  std::string md2, md2_annotation;         // an MD2 character (or a rigged asset: read_animated_character) and its annotation; "": no md2 set
  std::string annotations;                 // a folder of CHARACTER.json: the data set's characters annotated
                                           // otherwise as targets (the motions keep their keypoints); "": none
  bool joints = false;                     // the motions as their skeletons' joints (joints.npy), as mocap measures
                                           // them, not the keypoints of the annotation they were made with; no md2 set

  static std::set<std::string> all_ids() {
    std::set<std::string> ids;
    for (const EvaluationSet& s : evaluation_sets()) ids.insert(s.id);
    return ids;
  }
};

struct EvaluationPlan {
  std::map<std::string, DatasetSequenceInfo> info;  // every sequence of the data set
  std::vector<EvaluationSet> sets;                  // table order, with this run's notes
  std::vector<EvaluationTarget> targets;            // each character once
  std::vector<KeypointMatrix> motion_rest;          // per target: the rest keypoints in the motions' own
                                                    // annotation (the data set's, the generator's, the MD2's),
                                                    // or with options.joints the skeleton's rest joints
  bool joints = false;                              // options.joints: jobs driven by joints
  int annotations_replaced = 0;                     // targets annotated from options.annotations
  std::vector<EvaluationJob> jobs;                  // in set order
  std::vector<Sequence> generated;                  // the generated sequences' truth and keypoints
  std::string md2_path;                             // the MD2 set's character ("" none), its frames and annotation
  Md2Model md2;
  KeypointAnnotation md2_annotation;
};

// The face count of a held-out human of the data set (1500 if it holds none): the size of the
// characters evaluate generates.
inline int held_out_human_faces(const DatasetLoader& loader, const std::map<std::string, DatasetSequenceInfo>& info) {
  for (const auto& [s, i] : info)
    if (i.unseen_character && i.kind == "human") return loader.meta(s)["faces"].get<int>();
  return 1500;
}

inline EvaluationPlan plan_evaluation(const DatasetLoader& loader, const EvaluationPlanOptions& o) {
  const std::set<std::string> known = EvaluationPlanOptions::all_ids();
  for (const std::string& id : o.sets)
    if (!known.count(id)) throw std::invalid_argument("no evaluation set '" + id + "' (unseen_motion, unseen_character, unseen_both, unseen_genus1, quadruped, md2)");
  if (o.md2.empty() != o.md2_annotation.empty()) throw std::invalid_argument("an MD2 character and its annotation go together");
  if (o.joints && !o.md2.empty() && o.sets.count("md2"))
    throw std::invalid_argument("an MD2 character's animation has no skeleton's joints to drive it by: leave out the md2 set or the joints");
  EvaluationPlan plan;
  plan.joints = o.joints;
  plan.info = dataset_sequence_info(loader);
  plan.sets = evaluation_sets();
  auto evaluated = [&](const std::string& id) { return o.sets.count(id) > 0; };

  // The data set's sets, each character a target once.
  std::map<std::string, std::vector<std::string>> members;
  bool quad_trained = false, holed_held_out = false;
  for (const auto& [s, i] : plan.info) {
    const std::string set = evaluation_set_of(i);
    if (!set.empty()) members[set].push_back(s);
    quad_trained |= i.kind == "quadruped" && i.trained;
    holed_held_out |= i.unseen_character && i.kind == "human_hole";
  }
  for (EvaluationSet& si : plan.sets)
    if (si.id == "quadruped" && !members["quadruped"].empty())
      si.note = quad_trained ? "the quadruped's other motions were in training: not a pure human-to-quadruped transfer"
                             : "no quadruped sequence was in training: human-to-quadruped transfer";
  std::map<std::string, int> target_of_character;
  for (const EvaluationSet& si : plan.sets) {
    if (si.id == "md2" || !evaluated(si.id)) continue;
    for (const std::string& s : spread_evenly(members[si.id], o.max_sequences)) {
      const DatasetSequenceInfo& i = plan.info.at(s);
      auto it = target_of_character.find(i.character);
      if (it == target_of_character.end()) {
        it = target_of_character.emplace(i.character, int(plan.targets.size())).first;
        const Mesh rest = loader.rest(s);
        const KeypointAnnotation own = loader.annotation(s);
        const std::string other = o.annotations.empty() ? "" : o.annotations + "/" + i.character + ".json";
        const bool replaced = !other.empty() && std::filesystem::is_regular_file(other);
        plan.annotations_replaced += replaced;
        plan.targets.push_back(make_evaluation_target(loader.root() + "/" + s + "/rest.obj", rest,
                                                      replaced ? read_keypoint_annotation(other, int(rest.F.rows())) : own));
        plan.motion_rest.push_back(o.joints ? loader.rest_joints(s) : KeypointMatrix(keypoint_positions(rest.V, rest.F, own)));
      }
      plan.jobs.push_back(EvaluationJob{si.id, s, i.category(), i.character, i.motion, it->second});
    }
  }

  // A genus-1 human the model never saw, when the data set holds out none: the seen human motion
  // categories at the data set's frame count and rate.
  if (evaluated("unseen_genus1") && !holed_held_out && !plan.info.empty()) {
    const uint64_t seed = o.genus1_seed;
    const std::string first = plan.info.begin()->first;
    const int frames = loader.num_frames(first);
    const double fps = loader.meta(first).value("fps", 30.0);
    const Character ch =
        make_character(sample_body_shape(BodyKind::HumanWithHole, seed), {held_out_human_faces(loader, plan.info), seed + 1, true}, "genus1_human");
    const KeypointAnnotation ann = character_annotation(ch);
    const int t = int(plan.targets.size());
    plan.targets.push_back(make_evaluation_target("genus1_human (generated, seed " + std::to_string(seed) + ")", ch.rest, ann));
    plan.motion_rest.push_back(o.joints ? KeypointMatrix(ch.rest_joints) : KeypointMatrix(keypoint_positions(ch.rest.V, ch.rest.F, ann)));
    const auto held_out = loader.split().value("test_motions", std::vector<std::string>());
    std::vector<std::string> cats;
    for (const std::string& c : motion_categories(BodyKind::HumanWithHole))
      if (std::count(held_out.begin(), held_out.end(), c) == 0) cats.push_back(c);
    for (const std::string& c : spread_evenly(cats, o.max_sequences)) {
      const uint64_t motion_seed = seed + 2 + plan.generated.size();
      plan.generated.push_back(animate(ch, procedural_motion(c, ch.skeleton, frames, fps, motion_seed), ann, loader.secondary_motion()));
      plan.jobs.push_back(EvaluationJob{"unseen_genus1", "genus1_human-" + c, c, ch.name, c, t, -1, 0, int(plan.generated.size()) - 1});
    }
    for (EvaluationSet& si : plan.sets)
      if (si.id == "unseen_genus1")
        si.note = "the dataset holds out no genus-1 character: one generated by evaluate (seed " + std::to_string(seed) + ", " +
                  std::to_string(ch.rest.F.rows()) + " faces), seen motion categories";
  }

  // An MD2 character on its own animations, each from its own first frame.
  if (!o.md2.empty() && evaluated("md2")) {
    plan.md2_path = o.md2;
    plan.md2 = read_animated_character(o.md2);
    plan.md2_annotation = read_keypoint_annotation(o.md2_annotation, int(plan.md2.F.rows()));
    const int t = int(plan.targets.size());
    const Mesh rest = plan.md2.rest();
    plan.targets.push_back(make_evaluation_target(o.md2, rest, plan.md2_annotation));
    plan.motion_rest.push_back(keypoint_positions(rest.V, rest.F, plan.md2_annotation));
    const std::string stem = std::filesystem::path(o.md2).stem().string();
    std::vector<std::string> anims;
    for (const auto& an : plan.md2.animations) anims.push_back(an.name);
    for (const std::string& name : spread_evenly(anims, o.max_sequences)) {
      const Md2Animation& an = plan.md2.animations[size_t(plan.md2.find_animation(name))];
      plan.jobs.push_back(EvaluationJob{"md2", stem + "-" + an.name, "md2/" + an.name, stem, an.name, t, an.first, an.count});
    }
    EvaluationSet& md2_set = plan.sets.back();
    md2_set.title = std::filesystem::path(o.md2).filename().string() + (file_extension(o.md2) == ".md2" ? " on its MD2 animations" : " on its animations");
    md2_set.note = "keypoints from " + o.md2_annotation + "; each animation starts at its own first frame";
  }
  return plan;
}

struct EvaluationFrames {
  std::vector<Eigen::MatrixXd> truth;  // T frames, each #V(validated target) by 3
  Eigen::MatrixXd keypoints;           // T by 66, target units: what drives the predictors
};

// A job's truth and keypoints, read (or taken) from its source; throws naming the sequence when
// its keypoints are not finite or a frame does not fit the target. keypoints_from_truth: the
// keypoints extracted from the truth frames through the target's annotation instead (a data set's
// keypoints.npy came from the annotation it was made with, which another annotation of the same
// character does not reproduce). With plan.joints, the skeleton's joints drive it instead.
inline EvaluationFrames evaluation_frames(const EvaluationPlan& plan, const DatasetLoader& loader, const EvaluationJob& job,
                                          bool keypoints_from_truth = false) {
  const EvaluationTarget& target = plan.targets.at(size_t(job.target));
  if (plan.joints && keypoints_from_truth) throw std::invalid_argument(job.sequence + ": driven by joints or by keypoints from the truth, not both");
  EvaluationFrames f;
  if (job.generated >= 0) {
    const Sequence& g = plan.generated.at(size_t(job.generated));
    for (const Eigen::MatrixXd& X : g.frames) f.truth.push_back(target_frame(target, X, job.sequence));
    f.keypoints = plan.joints ? g.joints : g.keypoints;
  } else if (job.md2_first >= 0) {
    const auto first = plan.md2.frames.begin() + job.md2_first;
    const std::vector<Eigen::MatrixXd> raw(first, first + job.md2_count);
    f.keypoints = keypoint_sequence(raw, plan.md2.F, plan.md2_annotation);
    for (const Eigen::MatrixXd& X : raw) f.truth.push_back(target_frame(target, X, plan.md2_path));
  } else {
    SequenceWindow w = loader.window(job.sequence, 0, loader.num_frames(job.sequence));
    for (const Eigen::MatrixXd& X : w.frames) f.truth.push_back(target_frame(target, X, loader.root() + "/" + job.sequence + "/frames.npy"));
    f.keypoints = plan.joints ? loader.joints(job.sequence) : std::move(w.keypoints);
  }
  if (keypoints_from_truth) f.keypoints = keypoint_sequence(f.truth, target.rest.F, target.annotation);
  if (!f.keypoints.allFinite()) throw std::runtime_error(job.sequence + ": keypoints hold NaN or Inf");
  return f;
}

}  // namespace smf
