#include <doctest/doctest.h>

#include <cstring>
#include <filesystem>
#include <unistd.h>

#include "smf/geom/primitives.hpp"
#include "smf/model/model_checkpoint.hpp"

#include "support/ablations.hpp"
#include "support/temp_dir.hpp"

// Its own namespace: the layer's test files are compiled together (CMake UNITY_BUILD).
namespace model_model_checkpoint_test {

using namespace smf;

namespace {

std::string temp_path(const std::string& name) {
  static const smf::test::TempDir dir("model_checkpoint", true);  // removed when the tests end
  return (dir.path / name).string();
}

// Every parameter made nonzero (f_D's and W_p's last layers start at zero), so outputs depend on all.
void randomize(SmfModel<float>& model, uint64_t seed) {
  std::mt19937_64 rng(seed);
  for (auto& np : model.named_parameters()) np.second.mutable_value() = Tensor<float>::randn(np.second.shape(), rng, 0.3f);
}

// Two windows of the pipeline on an icosphere: X of both, concatenated.
std::vector<float> outputs(const SmfModel<float>& model) {
  NoGradGuard guard;
  const SmfConfig& c = model.config;
  Mesh mesh = icosphere(1);
  mesh.V.col(1) *= 1.7;
  Eigen::MatrixXd wks = Eigen::MatrixXd::Zero(mesh.F.rows(), c.wks_energies);
  for (int f = 0; f < wks.rows(); ++f)
    for (int e = 0; e < wks.cols(); ++e) wks(f, e) = std::sin(0.3 * f + e);
  auto m = make_mesh_inputs<float>(mesh, wks);
  std::mt19937_64 rng(7);
  Tensor<float> gamma = Tensor<float>::randn({2 * c.window, c.num_keypoints, c.keypoint_dim}, rng, 0.2f);
  Var<float> z = Var<float>::constant(model.motion_codes(gamma));
  auto mf = model.mesh_features(m);
  auto state = model.initial_state(m);
  std::vector<float> out;
  for (int w = 0; w < 2; ++w) {
    auto o = model.forward_window(m, mf, slice(z, 0, w * c.window, (w + 1) * c.window), state);
    out.insert(out.end(), o.X.value().data(), o.X.value().data() + o.X.numel());
  }
  return out;
}

}  // namespace

TEST_CASE("a model checkpoint round-trips: same config, bit-identical outputs, training state") {
  SmfConfig c = SmfConfig::preset("tiny");
  c.seed = 3;
  SmfModel<float> model(c);
  randomize(model, 11);
  const std::string path = temp_path("roundtrip.smfc");
  const nlohmann::json state = {{"stage", "motion_field"}, {"step", 42}, {"rng", "123 456"}};
  save_model_checkpoint(path, model, state);
  CHECK(config_to_json(read_model_checkpoint_config(path)) == config_to_json(c));

  nlohmann::json loaded_state;
  std::unique_ptr<SmfModel<float>> loaded = load_model_checkpoint(path, &loaded_state);
  CHECK(loaded_state == state);
  const std::vector<float> a = outputs(model), b = outputs(*loaded);
  REQUIRE(a.size() == b.size());
  CHECK(std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0);
  // And the outputs are not trivially the rest pose for both (the parameters matter).
  SmfModel<float> fresh(c);
  CHECK(outputs(fresh) != a);
  std::filesystem::remove(path);
}

TEST_CASE("the ablation configs round-trip too") {
  const std::vector<SmfConfig> ablations = smf::test::tiny_ablations();
  for (int variant = 0; variant < int(ablations.size()); ++variant) {
    const SmfConfig& c = ablations[size_t(variant)];
    SmfModel<float> model(c);
    randomize(model, 5 + variant);
    const std::string path = temp_path("ablation.smfc");
    save_model_checkpoint(path, model);
    auto loaded = load_model_checkpoint(path);
    CHECK(config_to_json(loaded->config) == config_to_json(c));
    CHECK(outputs(*loaded) == outputs(model));
    std::filesystem::remove(path);
  }
}

TEST_CASE("optimizer state is saved and restored with the model") {
  SmfConfig c = SmfConfig::preset("tiny");
  SmfModel<float> model(c);
  nn::Adam<float> adam(model.named_parameters(), nn::AdamOptions().with_lr(3e-3));
  for (int s = 0; s < 3; ++s) {
    for (auto& p : model.parameters()) p.grad().array() = 0.1f * float(s + 1);
    adam.step();
  }
  const std::string path = temp_path("optimizer.smfc");
  save_model_checkpoint(path, model, {{"step", 3}}, &adam);

  SmfModel<float> other(c);
  nn::Adam<float> other_adam(other.named_parameters());
  nlohmann::json st = load_model_checkpoint_into(path, other, &other_adam);
  CHECK(st["step"] == 3);
  CHECK(other_adam.step_count() == 3);
  CHECK(other_adam.lr() == doctest::Approx(3e-3));
  auto ta = adam.state_tensors(), tb = other_adam.state_tensors();
  REQUIRE(ta.size() == tb.size());
  for (std::size_t i = 0; i < ta.size(); ++i) CHECK(ta[i].second.array().isApprox(tb[i].second.array(), 0.0f));
  std::filesystem::remove(path);
}

TEST_CASE("a checkpoint of another config or of no SMF model is refused with a clear error") {
  SmfConfig c = SmfConfig::preset("tiny");
  SmfModel<float> model(c);
  const std::string path = temp_path("config.smfc");
  save_model_checkpoint(path, model);

  SmfConfig d = c;
  d.fd_hidden = {8, 8};
  SmfModel<float> other(d);
  const std::vector<float> before = outputs(other);
  try {
    load_model_checkpoint_into(path, other);
    FAIL("loading a checkpoint of another config must throw");
  } catch (const nn::CheckpointError& e) {
    const std::string msg = e.what();
    CHECK(msg.find(path) != std::string::npos);
    CHECK(msg.find("fd_hidden") != std::string::npos);
  }
  CHECK(outputs(other) == before);  // unchanged

  // No optimizer state in the file, but one was asked for.
  nn::Adam<float> adam(model.named_parameters());
  CHECK_THROWS_AS(load_model_checkpoint_into(path, model, &adam), nn::CheckpointError);

  // A plain nn checkpoint (no "smf" config) is not a model checkpoint.
  const std::string plain = temp_path("plain.smfc");
  nn::save_checkpoint(plain, model, nlohmann::json{{"something", 1}});
  CHECK_THROWS_WITH_AS(load_model_checkpoint(plain), doctest::Contains("not an SMF model checkpoint"), nn::CheckpointError);

  // A damaged file reports the damage, never crashes.
  const std::string cut = temp_path("cut.smfc");
  std::filesystem::copy_file(path, cut, std::filesystem::copy_options::overwrite_existing);
  std::filesystem::resize_file(cut, std::filesystem::file_size(cut) / 2);
  CHECK_THROWS_AS(load_model_checkpoint(cut), nn::CheckpointError);
  CHECK_THROWS_WITH_AS(load_model_checkpoint(temp_path("missing.smfc")), doctest::Contains("cannot open"), nn::CheckpointError);
  for (auto& p : {path, plain, cut}) std::filesystem::remove(p);
}

}  // namespace model_model_checkpoint_test
