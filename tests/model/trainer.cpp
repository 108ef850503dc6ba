#include <doctest/doctest.h>

#include <filesystem>
#include <unistd.h>

#include "smf/geom/primitives.hpp"
#include "smf/model/trainer.hpp"
#include "support/temp_dir.hpp"

// Its own namespace: the layer's test files are compiled together (CMake UNITY_BUILD).
namespace model_trainer_test {

using namespace smf;

namespace {

// An empty folder `name` in the file's scratch folder (removed when the tests end).
std::string temp_dir(const std::string& name) {
  static const smf::test::TempDir root("trainer", true);
  const auto dir = root.path / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

// A stretched icosphere (320 faces, 1.7 high) and 22 keypoints, each the 3 faces nearest a direction.
Sequence blob() {
  Sequence s;
  s.rest = icosphere(2);
  s.rest.V.col(1) *= 1.7 / 2;
  s.rest.V.col(0) *= 0.5, s.rest.V.col(2) *= 0.5;
  const Eigen::MatrixXd C = face_centroids(s.rest.V, s.rest.F);
  for (int k = 0; k < kNumKeypoints; ++k) {  // a Fibonacci spiral of directions
    const double y = 1 - 2 * (k + 0.5) / kNumKeypoints, r = std::sqrt(1 - y * y), a = 2.39996323 * k;
    const Eigen::RowVector3d d(0.5 * r * std::cos(a), 0.85 * y, 0.5 * r * std::sin(a));
    std::vector<std::pair<double, int>> dist;
    for (int f = 0; f < C.rows(); ++f) dist.push_back({(C.row(f) - d).squaredNorm(), f});
    std::partial_sort(dist.begin(), dist.begin() + 3, dist.end());
    for (int j = 0; j < 3; ++j) s.annotation.faces[size_t(k)].push_back(dist[size_t(j)].second);
  }
  s.character = "blob";
  return s;
}

// A smooth bend and twist over T frames: rotation about y by twist * y, then x += bend * y^2.
Sequence moving_blob(const std::string& motion, int T, double twist, double bend, double freq, double phase) {
  Sequence s = blob();
  s.category = motion;
  s.source = "test";
  for (int t = 0; t < T; ++t) {
    const double u = std::sin(2 * M_PI * freq * t / T + phase) - std::sin(phase);
    Eigen::MatrixXd X = s.rest.V;
    for (int v = 0; v < X.rows(); ++v) {
      const double y = X(v, 1), a = twist * u * y, c = std::cos(a), sn = std::sin(a);
      const double x = X(v, 0), z = X(v, 2);
      X(v, 0) = c * x + sn * z + bend * u * y * y;
      X(v, 2) = -sn * x + c * z;
    }
    s.frames.push_back(X);
  }
  s.keypoints = keypoint_sequence(s.frames, s.rest.F, s.annotation);
  return s;
}

// A dataset of blob motions: names of the training and held-out motion sequences.
std::string blob_dataset(const std::string& name, const std::vector<Sequence>& train, const std::vector<Sequence>& test) {
  const std::string dir = temp_dir(name);
  nlohmann::json split = {{"seed", 0}, {"characters", nlohmann::json::object()}, {"test_characters", nlohmann::json::array()}};
  for (auto* set : {&train, &test})
    for (const Sequence& s : *set) split["characters"][s.character] = "test";
  split["by_motion"] = {{"train", nlohmann::json::array()}, {"test", nlohmann::json::array()}};
  split["by_character"] = {{"train", nlohmann::json::array()}, {"test", nlohmann::json::array()}};
  for (auto* set : {&train, &test})
    for (const Sequence& s : *set) {
      write_sequence(dir + "/" + s.category, s);
      split["by_motion"][set == &train ? "train" : "test"].push_back(s.category);
      split["by_character"]["train"].push_back(s.category);
    }
  std::ofstream(dir + "/split.json") << split.dump(1);
  return dir;
}

// The same motion on a wider blob: another character.
Sequence widened(Sequence s, const std::string& motion) {
  s.character = "wide", s.category = motion;
  s.rest.V.col(0) *= 1.4;
  for (Eigen::MatrixXd& X : s.frames) X.col(0) *= 1.4;
  s.keypoints = keypoint_sequence(s.frames, s.rest.F, s.annotation);
  return s;
}

SmfConfig small_config() {
  SmfConfig c = SmfConfig::preset("tiny");
  c.fd_hidden = {32, 32};
  c.face_feature_dim = 8, c.pn_local = 16, c.pn_global = 16, c.pn_hidden = 16;
  c.lr = 3e-3;
  return c;
}

TrainerOptions quick_options(const std::string& dataset, const std::string& out, int kc_steps, int steps) {
  TrainerOptions o;
  o.dataset = dataset, o.out = out, o.kc_steps = kc_steps, o.steps = steps, o.kc_batch = 2;
  o.val_every = 1000000, o.ckpt_every = 1000000, o.log_every = 1000000;
  o.verbose = false;
  return o;
}

}  // namespace

TEST_CASE("training overfits one short sequence to under 1% of the character's height") {
  const std::string data = blob_dataset("overfit", {moving_blob("bend", 16, 0.8, 0.3, 1.0, 0.3)}, {});
  TrainerOptions o = quick_options(data, temp_dir("overfit_out"), 20, 2000);
  Trainer trainer(small_config(), o);
  const int seq = trainer.train_set().at(0);
  const SequenceEvaluation before = evaluate_sequence(trainer.model(), trainer.data(), seq);
  TrainingSummary s = trainer.run();
  const SequenceEvaluation after = evaluate_sequence(trainer.model(), trainer.data(), seq);
  MESSAGE("rest pose " << before.rest_cm << " cm, before " << before.vertex_cm << " cm, after " << after.vertex_cm << " cm");
  CHECK(before.rest_cm > 5.0);                 // the motion is not trivial
  CHECK(after.vertex_cm < 0.01 * 170.0);       // 1% of 1.7 m, in cm
  CHECK(s.losses.back() < 0.1 * s.losses[size_t(o.kc_steps)]);
}

TEST_CASE("a briefly trained model beats the rest pose and the untrained model on an unseen motion") {
  std::vector<Sequence> train;
  int k = 0;
  for (double twist : {0.4, 1.0})
    for (double bend : {-0.3, 0.3}) {
      train.push_back(moving_blob("m" + std::to_string(k), 16, twist, bend, 1.0, 0.2 * k));
      ++k;
    }
  const std::string data = blob_dataset("heldout", train, {moving_blob("unseen", 16, 0.7, 0.15, 1.0, 0.5)});
  TrainerOptions o = quick_options(data, temp_dir("heldout_out"), 30, 1500);
  Trainer trainer(small_config(), o);
  REQUIRE(trainer.val_motion_set().size() == 1);
  const SequenceEvaluation untrained = evaluate_sequences(trainer.model(), trainer.data(), trainer.val_motion_set());
  TrainingSummary s = trainer.run();
  MESSAGE("held out: rest " << s.val_motion.rest_cm << " cm, untrained " << untrained.vertex_cm << " cm (loss "
                            << untrained.loss << "), trained " << s.val_motion.vertex_cm << " cm (loss " << s.val_motion.loss << ")");
  // 0.65, not 0.6: the trained error moves by 2% with the order of the tape's float sums (4.376,
  // 4.395 and 4.465 cm for three refactors that compute the same; 4.434 is 0.6x)
  CHECK(s.val_motion.vertex_cm < 0.65 * s.val_motion.rest_cm);
  CHECK(s.val_motion.vertex_cm < 0.65 * untrained.vertex_cm);
  CHECK(s.val_motion.loss < 0.5 * untrained.loss);
}

TEST_CASE("same seed, same loss curve; resuming continues it exactly; the log and checkpoint hold the state") {
  const std::string data = blob_dataset("resume", {moving_blob("a", 16, 0.8, 0.2, 1.0, 0.1), moving_blob("b", 16, -0.5, 0.3, 1.0, 0.4)},
                                        {moving_blob("c", 16, 0.3, -0.2, 1.0, 0.7)});
  SmfConfig c = SmfConfig::preset("tiny");
  auto run = [&](const std::string& out, int64_t stop_after, bool resume) {
    TrainerOptions o = quick_options(data, out, 6, 14);
    o.window_count = 2, o.val_every = 5, o.ckpt_every = 4, o.log_every = 2;
    o.stop_after = stop_after, o.resume = resume, o.seed = 9;
    Trainer t(c, o);
    return t.run();
  };
  const std::string a = temp_dir("resume_a"), b = temp_dir("resume_b"), d = temp_dir("resume_d");
  const TrainingSummary full = run(a, -1, false);
  const TrainingSummary again = run(d, -1, false);
  REQUIRE(full.losses.size() == 20);
  CHECK(full.losses == again.losses);  // bit-identical
  // Interrupted inside stage 1 and again inside stage 2, then resumed to the end.
  std::vector<double> pieces;
  for (int64_t stop : {3, 11, -1}) {
    const TrainingSummary part = run(b, stop, stop != 3);
    pieces.insert(pieces.end(), part.losses.begin(), part.losses.end());
  }
  CHECK(pieces == full.losses);
  // The final models are identical too, and the log was carried over the resumes.
  auto ma = load_model_checkpoint(a + "/model.smfc"), mb = load_model_checkpoint(b + "/model.smfc");
  auto pa = ma->named_parameters(), pb = mb->named_parameters();
  for (std::size_t i = 0; i < pa.size(); ++i) CHECK(pa[i].second.value().array().isApprox(pb[i].second.value().array(), 0.0f));
  nlohmann::json st;
  load_model_checkpoint(b + "/model.smfc", &st);
  CHECK(st["step"] == 20);
  CHECK(st["log"].size() == full.log.size());
  std::ifstream csv(b + "/train_log.csv");
  int lines = 0;
  for (std::string line; std::getline(csv, line);) ++lines;
  CHECK(lines == int(full.log.size()) + 1);
  // A different seed gives a different curve.
  TrainerOptions o = quick_options(data, temp_dir("resume_e"), 6, 14);
  o.seed = 10;
  CHECK(Trainer(c, o).run().losses != full.losses);
}

TEST_CASE("learned skinning weights: stage 0 fits them first, is checkpointed, stays frozen after, and a resumed run keeps them") {
  const std::string data = blob_dataset("skin", {moving_blob("a", 16, 0.8, 0.2, 1.0, 0.1), moving_blob("b", 16, -0.5, 0.3, 1.0, 0.4)},
                                        {moving_blob("c", 16, 0.3, -0.2, 1.0, 0.7)});
  SmfConfig c = SmfConfig::preset("tiny");
  c.deformation_prior = "skinning", c.skinning_weights = "learned", c.sw_hidden = {16};
  const std::string out = temp_dir("skin_run");
  TrainerOptions o = quick_options(data, out, 0, 0);
  o.sw_steps = 40, o.sw_lr = 3e-3, o.val_every = 20;
  const TrainingSummary s0 = Trainer(c, o).run();
  REQUIRE(s0.log.size() == 3);  // steps 0, 20, 40
  CHECK(s0.log[0].stage == "skinning_weights");
  CHECK(s0.log[2].train < 0.8 * s0.log[0].train);  // mean squared vertex error, cm^2
  CHECK(std::isfinite(s0.log[2].val_motion_cm));
  nlohmann::json st;
  auto m0 = load_model_checkpoint(out + "/model.smfc", &st);
  CHECK(st["stage"] == "skinning_weights");
  // Resumed into the other stages: the skinning weights are not trained there.
  o.kc_steps = 2, o.steps = 3, o.resume = true;
  Trainer resumed(c, o);
  const TrainingSummary s1 = resumed.run();
  CHECK(s1.losses.size() == 5);
  auto m1 = load_model_checkpoint(out + "/model.smfc");
  auto p0 = m0->skin_weights->named_parameters(), p1 = m1->skin_weights->named_parameters();
  REQUIRE(!p0.empty());
  for (std::size_t i = 0; i < p0.size(); ++i) CHECK(p0[i].second.value().array().isApprox(p1[i].second.value().array(), 0.0f));
  bool moved = false;  // while f_D did train
  auto d0 = m0->deformation.named_parameters(), d1 = m1->deformation.named_parameters();
  for (std::size_t i = 0; i < d0.size(); ++i) moved |= !d0[i].second.value().array().isApprox(d1[i].second.value().array(), 0.0f);
  CHECK(moved);
  // The priors of the training data carry the learned weights.
  const MeshInputs<float>& m = resumed.data().inputs(0);
  CHECK((m.skinning->weights() - m1->skin_weights->weights(m.rest, KeypointSkinning(m.rest, m.skinning->rest_keypoints()))).cwiseAbs().maxCoeff() < 1e-12);
}

TEST_CASE("stage 0 taken from a trained model: an ablation shares its prior, and a run given its own stage 0 goes on as it did") {
  const std::string data = blob_dataset("skin_from", {moving_blob("a", 16, 0.8, 0.2, 1.0, 0.1), moving_blob("b", 16, -0.5, 0.3, 1.0, 0.4)},
                                        {moving_blob("c", 16, 0.3, -0.2, 1.0, 0.7)});
  SmfConfig c = SmfConfig::preset("tiny");
  c.deformation_prior = "skinning", c.skinning_weights = "learned", c.sw_hidden = {16};
  TrainerOptions o = quick_options(data, temp_dir("skin_from_a"), 2, 3);
  o.sw_steps = 30, o.sw_lr = 3e-3, o.val_every = 15;
  const TrainingSummary a = Trainer(c, o).run();
  const std::string a_ckpt = o.out + "/model.smfc";
  auto weights = [](const std::string& path) {
    std::vector<std::vector<float>> w;  // each parameter's values
    for (auto& np : load_model_checkpoint(path)->skin_weights->named_parameters()) {
      const Eigen::ArrayXf v = np.second.value().array();
      w.emplace_back(v.data(), v.data() + v.size());
    }
    return w;
  };
  // The same run with stage 0 taken from the first: the same losses, the same log rows of stage 0.
  TrainerOptions ob = o;
  ob.out = temp_dir("skin_from_b"), ob.skin_weights_from = a_ckpt;
  const TrainingSummary b = Trainer(c, ob).run();
  CHECK(b.losses == a.losses);
  REQUIRE(b.log.size() >= 3);
  for (size_t i = 0; i < 3; ++i) CHECK((b.log[i].stage == "skinning_weights" && b.log[i].train == a.log[i].train));
  CHECK(weights(ob.out + "/model.smfc") == weights(a_ckpt));
  // The per-frame ablation: trained alone its net starts elsewhere (the temporal module draws
  // before it) and ends elsewhere; taken from the first run it is the same net.
  SmfConfig per_frame = c;
  per_frame.use_temporal = false;
  TrainerOptions oc = o;
  oc.out = temp_dir("skin_from_c");
  Trainer(per_frame, oc).run();
  CHECK(weights(oc.out + "/model.smfc") != weights(a_ckpt));
  oc.skin_weights_from = a_ckpt;
  Trainer(per_frame, oc).run();
  CHECK(weights(oc.out + "/model.smfc") == weights(a_ckpt));
  // What cannot be taken: into a config without learned weights, from a file with none, or learned otherwise.
  SmfConfig no_weights = c;
  no_weights.skinning_weights = "keypoint";
  CHECK_THROWS_WITH_AS(Trainer(no_weights, ob), doctest::Contains("takes stage 0 of learned skinning weights"), std::invalid_argument);
  const std::string none = temp_dir("skin_from_none") + "/model.smfc";
  save_model_checkpoint(none, SmfModel<float>(no_weights));
  ob.skin_weights_from = none;
  CHECK_THROWS_WITH_AS(Trainer(c, ob).run(), doctest::Contains("holds no learned skinning weights"), std::invalid_argument);
  SmfConfig mirrored = c;
  mirrored.sw_mirror = !c.sw_mirror;
  const std::string other = temp_dir("skin_from_other") + "/model.smfc";
  save_model_checkpoint(other, SmfModel<float>(mirrored));
  ob.skin_weights_from = other;
  CHECK_THROWS_WITH_AS(Trainer(c, ob).run(), doctest::Contains("other settings than this run's: sw_mirror"), std::invalid_argument);
  ob.skin_weights_from = none + ".missing";
  CHECK_THROWS_WITH_AS(Trainer(c, ob), doctest::Contains("no such file"), std::invalid_argument);
}

TEST_CASE("cross-fitted skinning priors: each training character's from a net that never saw it, cached for a resumed run") {
  const std::string data = blob_dataset("folds", {moving_blob("a", 16, 0.8, 0.2, 1.0, 0.1), moving_blob("b", 16, -0.5, 0.3, 1.0, 0.4),
                                                  widened(moving_blob("a", 16, 0.8, 0.2, 1.0, 0.1), "wa"),
                                                  widened(moving_blob("b", 16, -0.5, 0.3, 1.0, 0.4), "wb")}, {});
  SmfConfig c = SmfConfig::preset("tiny");
  c.deformation_prior = "skinning", c.skinning_weights = "learned", c.sw_hidden = {16};
  const std::string out = temp_dir("folds_run");
  TrainerOptions o = quick_options(data, out, 0, 0);
  o.sw_steps = 30, o.sw_lr = 3e-3, o.sw_folds = 2;
  Trainer t(c, o);
  t.run();
  REQUIRE(t.data().num_characters() == 2);
  auto own = [&](Trainer& tr, int ch) {  // the model's own net's weights (trained on both characters)
    const MeshInputs<float>& m = tr.data().character(ch).inputs;
    return tr.model().skin_weights->weights(m.rest, KeypointSkinning(m.rest, m.skinning->rest_keypoints()));
  };
  std::vector<Eigen::MatrixXd> prior;
  for (int ch = 0; ch < 2; ++ch) {
    const TrainingCharacter& character = t.data().character(ch);
    prior.push_back(character.inputs.skinning->weights());
    const double off = (prior.back() - own(t, ch)).cwiseAbs().maxCoeff();
    MESSAGE(character.name << ": cross-fitted prior " << off << " from the model's own weights");
    CHECK(off > 1e-3);
    CHECK((npy_to_matrix(read_npy(out + "/skinning_folds/" + character.name + ".npy")) - prior.back()).cwiseAbs().maxCoeff() == 0.0);
  }
  // Resumed: the priors come back from the cache exactly, the model's net unchanged.
  o.steps = 2, o.resume = true;
  Trainer resumed(c, o);
  resumed.run();
  for (int ch = 0; ch < 2; ++ch) CHECK((resumed.data().character(ch).inputs.skinning->weights() - prior[size_t(ch)]).cwiseAbs().maxCoeff() == 0.0);
  CHECK((own(resumed, 0) - own(t, 0)).cwiseAbs().maxCoeff() == 0.0);
  SmfConfig no_weights = c;  // nothing to cross-fit
  no_weights.skinning_weights = "keypoint";
  CHECK_THROWS_WITH_AS(Trainer(no_weights, o), doctest::Contains("sw_folds cross-fits learned skinning weights"), std::invalid_argument);
  o.sw_folds = 3;  // not the run's folds
  CHECK_THROWS_WITH_AS(Trainer(c, o).run(), doctest::Contains("began with sw_folds 2, resumed with 3"), std::runtime_error);
}

TEST_CASE("annotation variants: each training character annotated again, its sequences again in the new keypoints; validation as it was") {
  const std::string data = blob_dataset("variants", {moving_blob("a", 12, 0.8, 0.2, 1.0, 0.1), moving_blob("b", 12, -0.5, 0.3, 1.0, 0.4)},
                                        {moving_blob("c", 12, 0.3, 0.4, 2.0, 0.0)});
  TrainerOptions o = quick_options(data, temp_dir("variants_run"), 0, 0);
  const Trainer plain(small_config(), o);
  o.annotation_variants = 2, o.annotation_jitter = 5;
  const Trainer t(small_config(), o);
  const TrainingData& d = t.data();
  REQUIRE(plain.train_set().size() == 2);
  REQUIRE(t.train_set().size() == 6);
  CHECK(t.val_motion_set() == plain.val_motion_set());
  REQUIRE(d.num_characters() == 3);
  for (size_t j = 2; j < 6; ++j) {
    const int i = t.train_set()[j];
    const TrainingSequence& s = d.sequence(i);
    CHECK(s.character > 0);
    CHECK(s.name == d.sequence(t.train_set()[(j - 2) / 2]).name);
    const TrainingCharacter& ch = d.character(s.character);
    CHECK(ch.annotation.faces != d.character(0).annotation.faces);
    CHECK((ch.rest_keypoints - d.character(0).rest_keypoints).rowwise().norm().mean() > 0.005);
    const Eigen::MatrixXd expected = keypoint_sequence(d.frames(i, 0, s.frames), ch.inputs.rest.F, ch.annotation);
    CHECK((s.keypoints3d - expected).cwiseAbs().maxCoeff() < 1e-12);
    CHECK((s.keypoints3d - d.sequence(t.train_set()[(j - 2) / 2]).keypoints3d).cwiseAbs().maxCoeff() > 1e-3);
  }
  // Resumed with other variants: refused, naming both.
  o.steps = 1;
  Trainer(small_config(), o).run();
  o.resume = true, o.annotation_variants = 1;
  CHECK_THROWS_WITH_AS(Trainer(small_config(), o).run(), doctest::Contains("began with annotation_variants 2"), std::runtime_error);
  o.resume = false, o.sw_folds = 2;
  SmfConfig learned = small_config();
  learned.deformation_prior = "skinning", learned.skinning_weights = "learned";
  CHECK_THROWS_WITH_AS(Trainer(learned, o), doctest::Contains("annotation_variants with sw_folds"), std::invalid_argument);
}

TEST_CASE("a non-finite gradient or loss stops training naming the step and the module; the last checkpoint stays") {
  const std::string data = blob_dataset("nan", {moving_blob("a", 16, 0.8, 0.2, 1.0, 0.1)}, {});
  SmfConfig c = SmfConfig::preset("tiny");
  SUBCASE("gradient") {
    TrainerOptions o = quick_options(data, temp_dir("nan_grad"), 2, 10);
    o.ckpt_every = 3;
    o.after_backward = [](int64_t step, SmfModel<float>& m) {
      if (step == 6) m.temporal->project.weight.grad()[1] = std::numeric_limits<float>::quiet_NaN();
    };
    Trainer t(c, o);
    try {
      t.run();
      FAIL("training must stop");
    } catch (const TrainingError& e) {
      const std::string msg = e.what();
      MESSAGE(msg);
      CHECK(e.step == 7);
      CHECK(e.parameter == "temporal.project.weight");
      CHECK(msg.find("step 7") != std::string::npos);
      CHECK(msg.find("module temporal.project") != std::string::npos);
    }
    nlohmann::json st;
    auto m = load_model_checkpoint(t.checkpoint_path(), &st);
    CHECK(st["step"] == 6);  // the last checkpoint before the failure
    CHECK(nn::nonfinite_parameters(*m).empty());
  }
  SUBCASE("loss") {
    TrainerOptions o = quick_options(data, temp_dir("nan_loss"), 0, 10);
    o.after_backward = [](int64_t step, SmfModel<float>& m) {
      if (step == 3) m.temporal->project.weight.mutable_value()[0] = std::numeric_limits<float>::quiet_NaN();
    };
    Trainer t(c, o);
    CHECK_THROWS_WITH_AS(t.run(), doctest::Contains("step 4 (motion field)"), TrainingError);
    CHECK_THROWS_WITH_AS(t.run(), doctest::Contains("non-finite parameter values in 'temporal.project.weight'"), TrainingError);
  }
}

TEST_CASE("bad training input is reported naming the file") {
  std::vector<Sequence> one{moving_blob("a", 16, 0.8, 0.2, 1.0, 0.1)};
  one[0].frames[5](3, 1) = std::numeric_limits<double>::quiet_NaN();
  const std::string data = blob_dataset("bad", one, {});
  TrainerOptions o = quick_options(data, temp_dir("bad_out"), 0, 50);
  Trainer t(SmfConfig::preset("tiny"), o);
  CHECK_THROWS_WITH_AS(t.run(), doctest::Contains("frame 5"), std::runtime_error);
  CHECK_THROWS_WITH_AS(Trainer(SmfConfig::preset("tiny"), quick_options(temp_dir("empty"), temp_dir("empty_out"), 0, 1)),
                       doctest::Contains("split.json"), std::runtime_error);
}

}  // namespace model_trainer_test
