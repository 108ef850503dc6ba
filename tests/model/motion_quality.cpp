// Does a model move the mesh? The three checks a model that returns the rest pose fails:
//   identity  driven by the target's own rest keypoints, a bundled model returns the rest mesh
//             (within 0.5 cm, characters at 1.7 m) on a generated character and on sydney.md2,
//             both bundled models;
//   motion    on a character and a motion category it never saw, the bundled 3D model's vertex
//             error is at most half the rest pose's (and below keypoint skinning's: not yet, marked
//             should_fail);
//   overfit   a small model trained on one sequence drives its error below 1 cm (and well below
//             where it started) within a bounded number of steps.
#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>

#include "smf/data/synth/character.hpp"
#include "smf/data/synth/motion.hpp"
#include "smf/data/formats/read_mesh.hpp"
#include "smf/data/dataset/sequence.hpp"
#include "smf/model/evaluation.hpp"
#include "smf/model/model_checkpoint.hpp"
#include "smf/model/streaming_inference.hpp"
#include "smf/model/trainer.hpp"
#include "support/temp_dir.hpp"

// Its own namespace: the layer's test files are compiled together (CMake UNITY_BUILD).
namespace model_motion_quality_test {

using namespace smf;

namespace {

const std::string kModels = std::string(SMF_SOURCE_DIR) + "/models/";
const std::string kSydney = "/usr/share/assimp/models/MD2/sydney.md2";  // Debian's assimp-testmodels

struct Target {
  std::string name;
  Mesh mesh;
  KeypointAnnotation annotation;
};

Target generated_human(uint64_t seed, int faces) {
  Character ch = make_character(sample_body_shape(BodyKind::Human, seed), {faces, seed, true}, "human");
  return {"generated human " + std::to_string(seed), ch.rest, character_annotation(ch)};
}

Target sydney() {
  REQUIRE_MESSAGE(std::filesystem::exists(kSydney), kSydney << " is missing: install Debian's assimp-testmodels (scripts/install_deps.sh)");
  Mesh m = read_mesh(kSydney);
  return {"sydney.md2", m, read_keypoint_annotation(std::string(SMF_SOURCE_DIR) + "/data/annotations/sydney.json", int(m.F.rows()))};
}

// Runs `model` on keypoints S (T by 66, the target's units) -> mean vertex distance (cm at 1.7 m)
// to `truth(t)` (the validated mesh's vertices), over the frames.
template <class Truth>
double model_error_cm(const SmfModel<float>& model, const Target& t, const Eigen::MatrixXd& S, Truth truth) {
  InferenceOptions o;
  o.source = t.name;
  StreamingInference<float> inf(model, t.mesh, t.annotation, o);
  const Eigen::MatrixXd g = model_keypoints(S, inf.target().scale, model.config.keypoint_dim);
  const double cm = centimetre_scale(inf.target().rest);
  double sum = 0;
  inf.run(to_tensor<float>(g, {g.rows(), kNumKeypoints, model.config.keypoint_dim}), [&](int64_t f, const Eigen::MatrixXd& X) {
    sum += cm * (X - truth(f, inf.target().rest)).rowwise().norm().mean();
  });
  return sum / double(S.rows());
}

// The target's rest keypoints (its annotation on the validated mesh, as inference reads it) held
// for T frames (T by 66, the target's units).
Eigen::MatrixXd still_keypoints(const SmfModel<float>& model, const Target& t, int T) {
  const InferenceTarget<float> target = prepare_inference_target(model, t.mesh, t.annotation);
  Eigen::MatrixXd S(T, 3 * kNumKeypoints);
  for (int k = 0; k < kNumKeypoints; ++k) S.middleCols(3 * k, 3).rowwise() = target.rest_keypoints.row(k) / target.scale;
  return S;
}

}  // namespace

void check_identity(const std::string& file) {
  const auto model = load_model_checkpoint(kModels + file);
  for (const Target& t : {generated_human(77, 1500), sydney()}) {
    const double e = model_error_cm(*model, t, still_keypoints(*model, t, 40), [](int64_t, const Mesh& rest) { return rest.V; });
    INFO(file << " on " << t.name << ": " << e << " cm from the rest mesh");
    CHECK(e <= 0.5);
  }
}

TEST_CASE("motion quality: the bundled 3D model driven by the target's rest keypoints returns the rest mesh (identity)") {
  check_identity("smf_3d.smfc");
}

// The 2D model is trained with the rest gate (config rest_gate): where its lifted prior leaves a
// face as at rest the correction is zero, so this holds exactly (measured 0.000 cm on both; the
// model before the gate, 0.94 / 0.82 cm).
TEST_CASE("motion quality: the bundled 2D model driven by the target's rest keypoints returns the rest mesh (identity)") {
  check_identity("smf_2d.smfc");
}

// The bundled 3D model, the rest pose and keypoint skinning on an unseen human's held-out motions
// (mean vertex error in cm at 1.7 m), computed once for the tests below.
struct HeldOutErrors {
  std::string category;
  double model = 0, still = 0, skinned = 0;
};
const std::vector<HeldOutErrors>& held_out_errors() {
  static const std::vector<HeldOutErrors> errors = [] {
    const auto model = load_model_checkpoint(kModels + "smf_3d.smfc");
    Character ch = make_character(sample_body_shape(BodyKind::Human, 4242), {1400, 4242, true}, "human");
    const KeypointAnnotation a = character_annotation(ch);
    const KeypointSkinning ks(ch.rest, a);
    const double cm = centimetre_scale(ch.rest), scale = 1.7 / mesh_height(ch.rest.V);
    std::vector<HeldOutErrors> out;
    for (const char* category : {"punches", "arm_raises"}) {  // held out of the bundled model's training
      const Sequence s = animate(ch, procedural_motion(category, ch.skeleton, 64, 30, 9), a);
      HeldOutErrors e{category};
      e.model = model_error_cm(*model, {"unseen human", ch.rest, a}, s.keypoints, [&](int64_t f, const Mesh&) { return s.frames[size_t(f)]; });
      BaselineMotion(ch.rest, a, scale, 3).run(model_keypoints(s.keypoints, scale, 3), [&](int64_t f, const Eigen::MatrixXd& X) {
        e.still += cm * (X - s.frames[size_t(f)]).rowwise().norm().mean();
      });
      for (int f = 0; f < s.num_frames(); ++f) {
        const Eigen::RowVectorXd g = s.keypoints.row(f);
        e.skinned += cm * (ks.deform(g.data()) - s.frames[size_t(f)]).rowwise().norm().mean();
      }
      e.still /= s.num_frames(), e.skinned /= s.num_frames();
      out.push_back(e);
    }
    return out;
  }();
  return errors;
}

TEST_CASE("motion quality: on an unseen character and motion the bundled 3D model moves the limbs (half the rest pose's error)") {
  for (const HeldOutErrors& e : held_out_errors()) {
    INFO(e.category << ": model " << e.model << " cm, rest pose " << e.still << " cm");
    CHECK(e.model <= 0.5 * e.still);
  }
}

// Measured with the models of 2026-12-24 (trained on characters whose hands decimation kept):
// punches 0.865, arm raises 0.207 cm against keypoint skinning's 0.870 / 0.226 (a 0.5% margin on
// punches); those of 2026-12-22 0.846 / 0.255 against 0.907 / 0.258 (on the character of the
// generator of then); those of 2026-12-18 failed it (arm raises 0.317).
TEST_CASE("motion quality: on an unseen character's held-out motions the bundled 3D model beats keypoint skinning") {
  double model = 0, skinned = 0;
  for (const HeldOutErrors& e : held_out_errors()) {
    MESSAGE(e.category << ": model " << e.model << " cm, keypoint skinning " << e.skinned << " cm");
    CHECK(e.model < e.skinned);
    model += e.model, skinned += e.skinned;
  }
  CHECK(model < skinned);
}

TEST_CASE("motion quality: a small model overfits one sequence below 1 cm") {
  smf::test::TempDir dir("overfit", true);
  Character ch = make_character(sample_body_shape(BodyKind::Human, 31), {700, 31, true}, "human");
  const Sequence s = animate(ch, procedural_motion("kicks", ch.skeleton, 64, 30, 5), character_annotation(ch));
  const std::string root = dir.path.string();
  write_sequence(root + "/seq", s);
  nlohmann::json split = {{"seed", 0}, {"characters", {{"human", "test"}}}, {"test_characters", nlohmann::json::array()}};
  split["by_motion"] = {{"train", {"seq"}}, {"test", nlohmann::json::array()}};
  split["by_character"] = {{"train", {"seq"}}, {"test", nlohmann::json::array()}};
  std::ofstream(root + "/split.json") << split.dump(1);

  SmfConfig c = SmfConfig::preset("tiny");
  c.deformation_prior = "skinning", c.area_weighted_jacobian_loss = true, c.use_kinetic_codes = false;
  c.fd_hidden = {64, 64}, c.face_feature_dim = 16, c.pn_local = 32, c.pn_global = 32, c.pn_hidden = 32;
  c.window = 16, c.lr = 3e-3, c.lr_min = 1e-4;
  TrainerOptions o;
  o.dataset = root, o.out = root + "/run", o.steps = 400, o.kc_steps = 0, o.val_every = 1000, o.ckpt_every = 1000, o.verbose = false;
  Trainer trainer(c, o);
  const double before = evaluate_sequence(trainer.model(), trainer.data(), trainer.train_set()[0]).vertex_cm;
  trainer.run();
  const double after = evaluate_sequence(trainer.model(), trainer.data(), trainer.train_set()[0]).vertex_cm;
  INFO("training error " << before << " cm -> " << after << " cm in " << o.steps << " steps");
  CHECK(after < 1.0);
  CHECK(after < 0.6 * before);
}

}  // namespace model_motion_quality_test
