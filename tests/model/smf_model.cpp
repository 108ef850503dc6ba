#include <doctest/doctest.h>

#include <filesystem>

#include "smf/geom/primitives.hpp"
#include "smf/model/losses.hpp"
#include "smf/model/smf_model.hpp"
#include "support/random_tensor.hpp"

#include "ablations.hpp"

using namespace smf;
using V = std::vector<Var<double>>;

namespace {

// A squashed icosphere (80 faces), so that the rest Jacobians are not all alike.
Mesh tiny_mesh() {
  Mesh m = icosphere(1);
  m.V.col(1) *= 1.7;
  return m;
}

MeshInputs<double> tiny_inputs(const SmfConfig& c) {
  Mesh m = tiny_mesh();
  Eigen::MatrixXd wks = Eigen::MatrixXd::Random(m.F.rows(), c.wks_energies);
  return make_mesh_inputs<double>(m, wks);
}

// Runs `windows` windows of the config's length on codes z [windows * W, K*D] and returns the
// summed loss against targets.
Var<double> pipeline_loss(const SmfModel<double>& model, const MeshInputs<double>& m, const Var<double>& z,
                          const Tensor<double>& X_gt, const Tensor<double>& J_gt, int windows) {
  const int W = model.config.window;
  MeshFeatures<double> mf = model.mesh_features(m);
  TemporalState<double> state = model.initial_state(m);
  Var<double> total;
  for (int w = 0; w < windows; ++w) {
    auto out = model.forward_window(m, mf, slice(z, 0, w * W, (w + 1) * W), state);
    auto Xg = slice(Var<double>::constant(X_gt), 0, w * W, (w + 1) * W);
    auto Jg = slice(Var<double>::constant(J_gt), 0, w * W, (w + 1) * W);
    Var<double> l = smf_loss(out.X, Xg, out.J, Jg, m.bases, model.config.jacobian_weight);
    total = total.defined() ? total + l : l;
  }
  return total;
}

}  // namespace

TEST_CASE("the whole pipeline passes gradcheck w.r.t. the parameters of every module") {
  SmfConfig c = SmfConfig::preset("tiny");
  SmfModel<double> model(c);
  MeshInputs<double> m = tiny_inputs(c);
  const int windows = 2, T = windows * c.window;
  auto gamma_delta = smf::test::randn({1, T, c.motion_dim()}, 0.1);
  auto X_gt = smf::test::randn({T, m.num_vertices(), 3});
  auto J_gt = smf::test::randn({T, m.num_faces(), 9});

  // Every parameter becomes a gradcheck input. The zero-initialized last layers (f_D's output,
  // W_p) are made nonzero first, so gradients reach the layers behind them.
  std::mt19937_64 rng(5);
  std::vector<Tensor<double>> params;
  for (auto& np : model.named_parameters()) params.push_back(Tensor<double>::randn(np.second.shape(), rng, 0.3));
  auto f = [&](const V& p) {
    model.set_parameters(p);
    Var<double> z = reshape(model.codes->encode(Var<double>::constant(gamma_delta)), {T, c.motion_dim()});
    return pipeline_loss(model, m, z, X_gt, J_gt, windows) + model.codes->loss(Var<double>::constant(gamma_delta));
  };
  GradcheckOptions opt;
  opt.max_points_per_input = 6;
  auto r = gradcheck(f, params, opt);
  CHECK_MESSAGE(r.ok, r.report);
  CHECK_MESSAGE(r.checked > 400, r.report);  // most points are away from ReLU and max kinks
  // Every module got checked: KC encoder/decoder, PointNet, f_D and all temporal parts.
  for (const char* prefix : {"codes.encoder.", "codes.decoder.", "features.", "deformation.", "temporal.encode_pose.",
                             "temporal.encode_correctives.", "temporal.field.", "temporal.project."}) {
    bool found = false;
    for (auto& np : model.named_parameters()) found |= np.first.rfind(prefix, 0) == 0;
    CHECK_MESSAGE(found, prefix);
  }
}

TEST_CASE("at initialization f_D and W_p are zero: the pipeline reproduces the rest pose") {
  SmfConfig c = SmfConfig::preset("tiny");
  SmfModel<double> model(c);
  MeshInputs<double> m = tiny_inputs(c);
  auto z = Var<double>::constant(smf::test::randn({c.window, c.motion_dim()}));
  auto state = model.initial_state(m);
  auto out = model.forward_window(m, model.mesh_features(m), z, state);
  Eigen::MatrixXd rest = m.rest.V.rowwise() - m.rest.V.colwise().mean();
  for (int t = 0; t < c.window; ++t)
    for (int v = 0; v < m.num_vertices(); ++v)
      for (int k = 0; k < 3; ++k) REQUIRE(out.X.value()[(t * m.num_vertices() + v) * 3 + k] == doctest::Approx(rest(v, k)).epsilon(1e-9));
}

TEST_CASE("ablations build and run; shape errors are named") {
  const std::vector<SmfConfig> ablations = smf_test::tiny_ablations();
  for (int variant = 0; variant < int(ablations.size()); ++variant) {
    const SmfConfig& c = ablations[size_t(variant)];
    SmfModel<float> model(c);
    CHECK((model.codes != nullptr) == c.use_kinetic_codes);
    CHECK((model.temporal != nullptr) == c.use_temporal);
    Mesh mesh = tiny_mesh();
    auto m = make_mesh_inputs<float>(mesh, Eigen::MatrixXd::Zero(mesh.F.rows(), c.wks_energies));
    Tensor<float> gamma({10, c.num_keypoints, c.keypoint_dim});
    Tensor<float> z = model.motion_codes(gamma);
    CHECK(z.shape() == Shape{10, c.motion_dim()});
    auto state = model.initial_state(m);
    auto out = model.forward_window(m, model.mesh_features(m), slice(Var<float>::constant(z), 0, 0, c.window), state);
    CHECK(out.X.shape() == Shape{c.window, m.num_vertices(), 3});
    CHECK_THROWS_AS(model.motion_codes(Tensor<float>({10, 5, c.keypoint_dim})), ShapeError);
  }
}

TEST_CASE("the config round-trips through JSON and rejects unknown fields") {
  SmfConfig c = SmfConfig::preset("fast");
  c.use_temporal = false;
  SmfConfig d = config_from_json(config_to_json(c));
  CHECK(config_to_json(d) == config_to_json(c));
  CHECK_THROWS_WITH_AS(config_from_json({{"windw", 32}}), "SmfConfig: unknown field 'windw'", std::invalid_argument);
  CHECK_THROWS_AS(config_from_json({{"window", -1}}), std::invalid_argument);
  CHECK_THROWS_AS(SmfConfig::preset("huge"), std::invalid_argument);
}

TEST_CASE("prepare_mesh_inputs computes the WKS features, cached on disk") {
  SmfConfig c = SmfConfig::preset("tiny");
  Mesh mesh = icosphere(2);
  const std::string dir = std::filesystem::temp_directory_path() / "smf_test_wks_cache";
  std::filesystem::remove_all(dir);
  auto a = prepare_mesh_inputs<double>(mesh, c, dir);
  CHECK(a.face_inputs.shape() == Shape{mesh.F.rows(), c.face_input_dim()});
  CHECK(!std::filesystem::is_empty(dir));
  auto b = prepare_mesh_inputs<double>(mesh, c, dir);  // from the cache
  CHECK((a.face_inputs.value().array() == b.face_inputs.value().array()).all());
  // The WKS part is not constant over faces.
  auto in = a.face_inputs.value().matrix();
  CHECK(in.col(6).maxCoeff() > in.col(6).minCoeff());
  std::filesystem::remove_all(dir);
}

TEST_CASE("window_state reset starts every window's ODE state from zero; carry runs it on") {
  SmfConfig c = SmfConfig::preset("tiny");
  for (const char* mode : {"carry", "reset"}) {
    c.window_state = mode;
    SmfModel<double> model(c);
    for (auto& np : model.named_parameters()) np.second.mutable_value().array() += smf::test::randn(np.second.shape(), 0.3).array();
    MeshInputs<double> m = tiny_inputs(c);
    auto z = Var<double>::constant(smf::test::randn({c.window, c.motion_dim()}));
    auto mf = model.mesh_features(m);
    // The second window after a first one, against the same window given only the first one's
    // correctives (h = 0): identical under reset, different under carry.
    auto state = model.initial_state(m);
    model.forward_window(m, mf, z, state);
    auto second = model.forward_window(m, mf, z, state);
    auto s2 = model.initial_state(m);
    model.forward_window(m, mf, z, s2);     // s2 now equals the state before `second`
    TemporalState<double> only_ec = model.initial_state(m);
    only_ec.correctives = s2.correctives;   // the same E_C input, but h = 0
    auto again = model.forward_window(m, mf, z, only_ec);
    const double diff = (second.X.value().array() - again.X.value().array()).abs().maxCoeff();
    CAPTURE(mode);
    if (std::string(mode) == "reset") CHECK(diff == 0.0);
    else CHECK(diff > 1e-9);
  }
  c.window_state = "sometimes";
  CHECK_THROWS_AS(c.validate(), std::invalid_argument);
}
