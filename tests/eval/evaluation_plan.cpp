#include "smf/eval/evaluation_plan.hpp"

#include <doctest/doctest.h>

#include <algorithm>

#include "support/small_dataset.hpp"
#include "support/test_models.hpp"

using namespace smf;


TEST_CASE("evaluation plan: every untrained sequence in its set, each character a target once, the truth as the loader reads it") {
  const DatasetLoader loader(smf::test::small_dataset());
  EvaluationPlanOptions o;
  o.genus1_seed = 11;
  const EvaluationPlan plan = plan_evaluation(loader, o);
  REQUIRE(!plan.info.empty());
  int expected = 0;
  for (const auto& entry : plan.info) expected += !evaluation_set_of(entry.second).empty();
  int from_dataset = 0;
  std::set<int> targets;
  for (const EvaluationJob& job : plan.jobs) {
    CAPTURE(job.sequence);
    REQUIRE(job.target >= 0);
    REQUIRE(job.target < int(plan.targets.size()));
    targets.insert(job.target);
    if (job.generated >= 0) {
      CHECK(job.set == "unseen_genus1");
      CHECK(job.character == "genus1_human");
      continue;
    }
    ++from_dataset;
    const DatasetSequenceInfo& i = plan.info.at(job.sequence);
    CHECK(job.set == evaluation_set_of(i));
    CHECK(job.character == i.character);
    CHECK(job.motion == i.motion);
    CHECK(job.category == i.category());
    for (const EvaluationJob& other : plan.jobs)  // one target per character
      if (other.generated < 0 && other.character == job.character) CHECK(other.target == job.target);
  }
  CHECK(from_dataset == expected);
  CHECK(targets.size() == plan.targets.size());
  REQUIRE(plan.motion_rest.size() == plan.targets.size());
  for (size_t t = 0; t < plan.targets.size(); ++t)  // the data set's own annotation: the targets' rest keypoints
    CHECK((plan.motion_rest[t] - keypoint_positions(plan.targets[t].rest, plan.targets[t].annotation)).cwiseAbs().maxCoeff() < 1e-12);

  // A sequence's truth and keypoints: its frames as the loader reads them, one keypoint row each.
  const EvaluationJob& job = plan.jobs.front();
  REQUIRE(job.generated < 0);
  const EvaluationFrames f = evaluation_frames(plan, loader, job);
  const SequenceWindow w = loader.window(job.sequence, 0, loader.num_frames(job.sequence));
  REQUIRE(f.truth.size() == w.frames.size());
  CHECK(f.keypoints == w.keypoints);
  for (size_t t = 0; t < f.truth.size(); ++t) CHECK(f.truth[t].rows() == plan.targets[size_t(job.target)].rest.V.rows());
  CHECK(f.truth.back() == target_frame(plan.targets[size_t(job.target)], w.frames.back(), "w"));

  // Keypoints from the truth through the target's annotation: the data set's own (stored as
  // float32) when the annotation is the one it was made with; another annotation, other keypoints.
  const EvaluationFrames g = evaluation_frames(plan, loader, job, true);
  CHECK((g.keypoints - f.keypoints).cwiseAbs().maxCoeff() < 1e-6);
  EvaluationPlan other = plan;
  KeypointAnnotation& a = other.targets[size_t(job.target)].annotation;
  std::swap(a.faces[0], a.faces[1]);  // pelvis and left hip traded
  const EvaluationFrames h = evaluation_frames(other, loader, job, true);
  CHECK((h.keypoints.leftCols(3) - f.keypoints.middleCols(3, 3)).cwiseAbs().maxCoeff() < 1e-6);
  CHECK((h.keypoints.leftCols(3) - f.keypoints.leftCols(3)).cwiseAbs().maxCoeff() > 1e-3);
}

TEST_CASE("evaluation plan: a folder of other annotations makes the targets', the motions keep theirs") {
  const DatasetLoader loader(smf::test::small_dataset());
  smf::test::TempDir dir("eval_plan_annotations", true);
  EvaluationPlanOptions o;
  o.sets = {"unseen_character", "unseen_both"};
  const EvaluationPlan plain = plan_evaluation(loader, o);
  REQUIRE(!plain.jobs.empty());
  const EvaluationJob& job = plain.jobs.front();
  KeypointAnnotation other = plain.targets[size_t(job.target)].annotation;  // no face dropped: the file's faces
  std::swap(other.faces[0], other.faces[1]);
  write_keypoint_annotation((dir.path / (job.character + ".json")).string(), other);
  o.annotations = dir.path.string();
  const EvaluationPlan swapped = plan_evaluation(loader, o);
  CHECK(plain.annotations_replaced == 0);
  CHECK(swapped.annotations_replaced == 1);
  const size_t t = size_t(swapped.jobs.front().target);
  CHECK(swapped.targets[t].annotation.faces[0] == other.faces[0]);
  CHECK((swapped.motion_rest[t] - plain.motion_rest[t]).cwiseAbs().maxCoeff() == 0);  // the motion's own
  CHECK((keypoint_positions(swapped.targets[t].rest, swapped.targets[t].annotation).row(0) - plain.motion_rest[t].row(1)).norm() < 1e-12);
}

TEST_CASE("evaluation plan: a genus-1 human generated when none is held out, in the seen motion categories") {
  const DatasetLoader loader(smf::test::small_dataset());
  EvaluationPlanOptions o;
  o.sets = {"unseen_genus1"}, o.genus1_seed = 11, o.max_sequences = 2;
  const EvaluationPlan plan = plan_evaluation(loader, o);
  bool holed_held_out = false;
  for (const auto& entry : plan.info) holed_held_out |= entry.second.unseen_character && entry.second.kind == "human_hole";
  REQUIRE(!holed_held_out);  // the small data set trains on its holed human
  const auto held_out = loader.split().value("test_motions", std::vector<std::string>());
  REQUIRE(plan.generated.size() == 2);  // max_sequences
  REQUIRE(plan.jobs.size() == 2);
  CHECK(plan.targets.size() == 1);
  CHECK(plan.sets[3].note.find("seed 11") != std::string::npos);
  for (const EvaluationJob& job : plan.jobs) {
    CAPTURE(job.sequence);
    CHECK(job.set == "unseen_genus1");
    CHECK(job.generated >= 0);
    CHECK(std::count(held_out.begin(), held_out.end(), job.category) == 0);
    const EvaluationFrames f = evaluation_frames(plan, loader, job);
    CHECK(int(f.truth.size()) == loader.num_frames(plan.info.begin()->first));
    CHECK(f.keypoints.rows() == int(f.truth.size()));
    CHECK(f.keypoints.cols() == 3 * kNumKeypoints);
    CHECK(f.truth[0].rows() == plan.targets[0].rest.V.rows());
  }
  // The same seed, the same character and motions.
  const EvaluationPlan again = plan_evaluation(loader, o);
  REQUIRE(again.generated.size() == plan.generated.size());
  for (size_t g = 0; g < plan.generated.size(); ++g) CHECK(again.generated[g].keypoints == plan.generated[g].keypoints);
}

TEST_CASE("evaluation plan: driven by the skeletons' joints, as mocap measures a motion") {
  const DatasetLoader loader(smf::test::small_dataset());
  EvaluationPlanOptions o;
  o.genus1_seed = 11, o.max_sequences = 1, o.joints = true;
  const EvaluationPlan plan = plan_evaluation(loader, o);
  EvaluationPlanOptions by_keypoints = o;
  by_keypoints.joints = false;
  const EvaluationPlan keyed = plan_evaluation(loader, by_keypoints);
  REQUIRE(plan.jobs.size() == keyed.jobs.size());
  bool generated = false, from_dataset = false;
  for (size_t j = 0; j < plan.jobs.size(); ++j) {
    const EvaluationJob& job = plan.jobs[j];
    CAPTURE(job.sequence);
    const size_t t = size_t(job.target);
    const EvaluationFrames f = evaluation_frames(plan, loader, job), k = evaluation_frames(keyed, loader, keyed.jobs[j]);
    CHECK(f.truth == k.truth);  // the same truth, other driving points
    if (job.generated >= 0) {
      generated = true;
      CHECK(f.keypoints == plan.generated[size_t(job.generated)].joints);
      CHECK(plan.motion_rest[t] == plan.generated[size_t(job.generated)].rest_joints);
    } else {
      from_dataset = true;
      CHECK((f.keypoints - loader.joints(job.sequence)).norm() == 0);
      CHECK(plan.motion_rest[t] == loader.rest_joints(job.sequence));
    }
    // joints lie inside the body, within a few cm of the keypoints (rings around them, patches on the trunk)
    const double d = (f.keypoints - k.keypoints).cwiseAbs().maxCoeff();
    CHECK(d > 1e-4);
    CHECK(d * plan.targets[t].cm < 30);
    CHECK((plan.motion_rest[t] - keyed.motion_rest[t]).cwiseAbs().maxCoeff() > 1e-4);
  }
  CHECK(generated);
  CHECK(from_dataset);
  CHECK_THROWS_WITH_AS(evaluation_frames(plan, loader, plan.jobs.front(), true), doctest::Contains("not both"), std::invalid_argument);
  o.sets = {"md2"};
  o.md2 = assimp_model("MD2/faerie.md2"), o.md2_annotation = std::string(SMF_SOURCE_DIR) + "/data/annotations/faerie.json";
  CHECK_THROWS_WITH_AS(plan_evaluation(loader, o), doctest::Contains("no skeleton's joints"), std::invalid_argument);
}

TEST_CASE("evaluation plan: an MD2 character on its animations, with its own name") {
  const DatasetLoader loader(smf::test::small_dataset());
  EvaluationPlanOptions o;
  o.sets = {"md2"}, o.max_sequences = 3;
  o.md2 = assimp_model("MD2/faerie.md2"), o.md2_annotation = std::string(SMF_SOURCE_DIR) + "/data/annotations/faerie.json";
  const EvaluationPlan plan = plan_evaluation(loader, o);
  REQUIRE(plan.jobs.size() == 3);
  REQUIRE(plan.targets.size() == 1);
  for (const EvaluationJob& job : plan.jobs) {
    CHECK(job.set == "md2");
    CHECK(job.character == "faerie");
    CHECK(job.category == "md2/" + job.motion);
    const EvaluationFrames f = evaluation_frames(plan, loader, job);
    CHECK(int(f.truth.size()) == job.md2_count);
    CHECK(f.keypoints.rows() == job.md2_count);
  }
  CHECK(plan.sets.back().title == "faerie.md2 on its MD2 animations");
}

#ifdef SMF_HAVE_ASSIMP
TEST_CASE("evaluation plan: a rigged asset on its skeletal animations, its rest pose first") {
  const std::string path = assimp_model("X/BCN_Epileptic.X");
  const Md2Model m = read_animated_character(path);
  const RiggedAsset asset(path, 1.7);
  REQUIRE(m.animations.size() == size_t(asset.num_animations()));
  CHECK(m.F == asset.rest().F);
  CHECK((m.frames[0] - asset.rest().V).norm() == 0);
  const Md2Animation& an = m.animations[0];
  CHECK(an.first == 1);
  CHECK(an.count == int(asset.bake(0, 30).size()));
  CHECK(m.num_frames() == 1 + an.count);
  CHECK((m.frames[size_t(an.first + an.count / 2)] - asset.bake(0, 30)[size_t(an.count / 2)]).norm() == 0);
  CHECK_THROWS_WITH_AS(read_animated_character(assimp_model("OBJ/box.obj")), doctest::Contains("no animation"), std::invalid_argument);
}
#endif

TEST_CASE("evaluation plan: no sets, an unknown set, an MD2 without its annotation") {
  const DatasetLoader loader(smf::test::small_dataset());
  EvaluationPlanOptions none;
  none.sets.clear();
  const EvaluationPlan plan = plan_evaluation(loader, none);
  CHECK(plan.jobs.empty());
  CHECK(plan.targets.empty());
  CHECK(!plan.info.empty());  // still there for the Kinetic Codes table and the drift character
  CHECK(held_out_human_faces(loader, plan.info) > 0);
  EvaluationPlanOptions unknown;
  unknown.sets = {"unseen_motion", "unseen_moton"};
  CHECK_THROWS_WITH_AS(plan_evaluation(loader, unknown), doctest::Contains("no evaluation set 'unseen_moton'"), std::invalid_argument);
  EvaluationPlanOptions half;
  half.md2 = "sydney.md2";
  CHECK_THROWS_AS(plan_evaluation(loader, half), std::invalid_argument);
}
