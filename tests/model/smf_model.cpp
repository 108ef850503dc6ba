#include <doctest/doctest.h>

#include <filesystem>

#include "smf/geom/primitives.hpp"
#include "smf/model/losses.hpp"
#include "smf/model/smf_model.hpp"
#include "support/annotations.hpp"
#include "support/random_tensor.hpp"

#include "support/ablations.hpp"
#include "support/temp_dir.hpp"

// Its own namespace: the layer's test files are compiled together (CMake UNITY_BUILD).
namespace model_smf_model_test {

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
    Var<double> l = smf_loss(out.X, Xg, out.J, Jg, m.bases, model.config.jacobian_weight, model.config.velocity_weight);
    total = total.defined() ? total + l : l;
  }
  return total;
}

}  // namespace

TEST_CASE("velocity loss: the mean squared error of the frame-to-frame displacements; gradcheck; one frame gives 0") {
  const Tensor<double> X0 = smf::test::randn({4, 5, 3}), G = smf::test::randn({4, 5, 3});
  const Tensor<double> X = centre_frames(Var<double>::constant(X0)).value(), Gc = centre_frames(Var<double>::constant(G)).value();
  double want = 0;
  for (int t = 1; t < 4; ++t)
    for (int v = 0; v < 5; ++v)
      for (int d = 0; d < 3; ++d) {
        auto at = [&](const Tensor<double>& A, int k) { return A[(k * 5 + v) * 3 + d]; };
        want += std::pow((at(X, t) - at(X, t - 1)) - (at(Gc, t) - at(Gc, t - 1)), 2);
      }
  want /= 3 * 5;
  CHECK(velocity_loss(Var<double>::constant(X), Var<double>::constant(G)).value()[0] == doctest::Approx(want).epsilon(1e-12));
  auto r = gradcheck([&](const V& p) { return velocity_loss(p[0], Var<double>::constant(G)); }, {X});
  CHECK_MESSAGE(r.ok, r.report);
  CHECK(velocity_loss(Var<double>::constant(slice(Var<double>::constant(X), 0, 0, 1).value()),
                      Var<double>::constant(slice(Var<double>::constant(G), 0, 0, 1).value())).value()[0] == 0.0);
  CHECK_THROWS_WITH_AS(velocity_loss(Var<double>::constant(X), Var<double>::constant(smf::test::randn({4, 6, 3}))),
                       doctest::Contains("velocity_loss"), ShapeError);
}

TEST_CASE("the whole pipeline passes gradcheck w.r.t. the parameters of every module") {
  SmfConfig c = SmfConfig::preset("tiny");
  c.velocity_weight = 0.5;  // the loss with every term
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
  // Some sixty ops and two Poisson solves deep: analytic and central differences agree to ~2e-6
  // at the worst of ~470 points (a wrong gradient is off by O(1)), above the default 1e-6.
  opt.rtol = 1e-5;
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

TEST_CASE("temporal_frame_input and temporal_motion_input: f_C driven frame by frame passes gradcheck (midpoint's sub-steps between frames)") {
  struct Case {
    bool frame, motion;
    const char* method;
  };
  for (const Case k : {Case{true, false, "euler"}, Case{true, false, "midpoint"}, Case{false, true, "euler"}, Case{true, true, "midpoint"}}) {
    CAPTURE(k.frame);
    CAPTURE(k.motion);
    CAPTURE(k.method);
    SmfConfig c = SmfConfig::preset("tiny");
    c.temporal_frame_input = k.frame, c.temporal_motion_input = k.motion, c.ode_method = k.method;
    nn::Rng init(3);
    TemporalModule<double> tm(c, init);
    const int64_t F = 3, W = c.window;
    auto J0 = Var<double>::constant(smf::test::randn({F, 9}, 0.5));
    auto weights = Var<double>::constant(smf::test::randn({W, F, 9}));
    std::mt19937_64 rng(7);
    std::vector<Tensor<double>> inputs{smf::test::randn({W, F, 9}, 0.5), smf::test::randn({W, c.motion_dim()}, 0.05)};
    for (auto& np : tm.named_parameters()) inputs.push_back(Tensor<double>::randn(np.second.shape(), rng, 0.3));
    auto f = [&](const V& p) {
      tm.set_parameters(V(p.begin() + 2, p.end()));
      TemporalState<double> state = tm.initial_state(F);
      const Var<double> motion = k.motion ? p[1] : Var<double>();
      Var<double> first = tm.forward(p[0], J0, state, motion);  // two windows: the state and E_C carry
      return sum(mul(first + tm.forward(p[0], J0, state, motion), weights));
    };
    GradcheckOptions opt;
    opt.max_points_per_input = 6;
    auto r = gradcheck(f, inputs, opt);
    CHECK_MESSAGE(r.ok, r.report);
    CHECK_MESSAGE(r.checked > 100, r.report);
  }
  SmfConfig c = SmfConfig::preset("tiny");
  c.temporal_motion_input = true;
  nn::Rng init(3);
  TemporalModule<double> tm(c, init);
  TemporalState<double> state = tm.initial_state(3);
  auto J = Var<double>::constant(smf::test::randn({c.window, 3, 9})), J0 = Var<double>::constant(smf::test::randn({3, 9}));
  CHECK_THROWS_WITH_AS(tm.forward(J, J0, state), doctest::Contains("needs the window's keypoint displacements"), ShapeError);
}

TEST_CASE("chunk_features: PointNet's features chunk by chunk, and f_D's per-face part from them, equal mesh_features' rows, with and without the skinning prior") {
  for (const char* prior : {"rest", "skinning"}) {
    SmfConfig c = SmfConfig::preset("tiny");
    c.deformation_prior = prior;
    SmfModel<double> model(c);
    for (auto& np : model.named_parameters()) np.second.mutable_value().array() += smf::test::randn(np.second.shape(), 0.3).array();
    const Mesh mesh = tiny_mesh();
    const Eigen::MatrixXd wks = Eigen::MatrixXd::Random(mesh.F.rows(), c.wks_energies);
    const KeypointAnnotation a = smf::test::spread_annotation(int(mesh.F.rows()));
    MeshInputs<double> m = make_mesh_inputs<double>(mesh, wks, nullptr, c.skinning_prior() ? &a : nullptr);
    const int64_t F = m.num_faces();
    const Tensor<double> whole = model.mesh_features(m).fd_part.value();
    const std::vector<int64_t> chunks{0, 3, F / 2, F};
    const auto features = model.chunk_features(m, chunks);
    std::vector<Var<double>> parts;
    for (size_t i = 0; i < features.size(); ++i) parts.push_back(model.deformation.mesh_part(slice(m.J0, 0, chunks[i], chunks[i + 1]), features[i]));
    REQUIRE(parts.size() == 3);
    const int64_t h0 = whole.shape()[1];
    double diff = 0;
    for (size_t i = 0; i < 3; ++i) {
      REQUIRE(parts[i].shape() == Shape{chunks[i + 1] - chunks[i], h0});
      for (int64_t j = 0; j < parts[i].numel(); ++j) diff = std::max(diff, std::abs(parts[i].value()[j] - whole[chunks[i] * h0 + j]));
    }
    CAPTURE(prior);
    CHECK(diff < 1e-12);
  }
}

TEST_CASE("a temporal state that keeps E_C's encoding (inference) gives the same windows") {
  SmfConfig c = SmfConfig::preset("tiny");
  nn::Rng init(4);
  TemporalModule<double> tm(c, init);
  for (auto& np : tm.named_parameters()) np.second.mutable_value().array() += smf::test::randn(np.second.shape(), 0.3).array();
  const int64_t F = 3;
  auto J = Var<double>::constant(smf::test::randn({c.window, F, 9})), J0 = Var<double>::constant(smf::test::randn({F, 9}));
  TemporalState<double> recorded = tm.initial_state(F), plain = tm.initial_state(F);
  plain.keep_encoded = true;
  Tensor<double> a[3], b[3];
  for (int w = 0; w < 3; ++w) a[w] = tm.forward(J, J0, recorded).value();
  CHECK(recorded.correctives.defined());
  CHECK(!recorded.encoded.defined());
  for (int w = 0; w < 3; ++w) b[w] = tm.forward(J, J0, plain).value();
  // without gradients the correctives are kept by default, for training's warm-up windows
  TemporalState<double> warm = tm.initial_state(F);
  {
    NoGradGuard guard;
    tm.forward(J, J0, warm);
  }
  CHECK(warm.correctives.defined());
  CHECK(!plain.correctives.defined());
  REQUIRE(plain.encoded.shape() == Shape{F, c.enc_dim});
  for (int w = 0; w < 3; ++w) CHECK((a[w].array() - b[w].array()).abs().maxCoeff() < 1e-14);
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
  const std::vector<SmfConfig> ablations = smf::test::tiny_ablations();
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

TEST_CASE("displacement_origin rest: zero for the rest keypoints wherever they stand, the first pose kept") {
  for (int D : {3, 2}) {
    SmfConfig c = SmfConfig::preset("tiny");
    c.keypoint_dim = D;
    c.use_kinetic_codes = false;  // the codes are the displacements themselves
    c.displacement_origin = "rest";
    SmfModel<float> model(c);
    KeypointMatrix rest;
    for (int k = 0; k < kNumKeypoints; ++k) rest.row(k) << 0.1 * k, 1.0 - 0.03 * k, 0.02 * (k % 3);
    // frame 0: the rest keypoints moved by (0.5, 0.2, -0.3); frame 1: keypoint 5 raised by 0.1 more
    Eigen::MatrixXd S(2, 3 * kNumKeypoints);
    for (int k = 0; k < kNumKeypoints; ++k) S.block<1, 3>(0, 3 * k) = rest.row(k) + Eigen::RowVector3d(0.5, 0.2, -0.3);
    S.row(1) = S.row(0);
    S(1, 3 * 5 + 1) += 0.1;
    if (D == 2) S = project_orthographic(S);
    const Tensor<float> gamma = to_tensor<float>(S, {2, kNumKeypoints, D});
    const Tensor<float> z = model.motion_codes(gamma, &rest);
    for (int64_t j = 0; j < kNumKeypoints * D; ++j) {
      CHECK(std::abs(z[j]) < 1e-6f);
      CHECK(z[kNumKeypoints * D + j] == doctest::Approx(j == 5 * D + 1 ? 0.1 : 0.0).epsilon(1e-5));
    }
    // a first pose that differs from the rest pose shows in frame 0's codes (first_frame: zero)
    S(0, D * 7) += 0.2;
    const Tensor<float> z2 = model.motion_codes(to_tensor<float>(S, {2, kNumKeypoints, D}), &rest);
    CHECK(z2[D * 7] == doctest::Approx(0.2).epsilon(1e-5));
    CHECK_THROWS_AS(model.motion_codes(gamma), std::invalid_argument);  // "rest" needs the rest keypoints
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
  // The Kinetic Codes stage's lr: lr unless kc_lr is set.
  CHECK(c.stage_lr(true) == c.lr);
  c.kc_lr = 3e-3, c.lr = 1e-4;
  CHECK(config_from_json(config_to_json(c)).stage_lr(true) == 3e-3);
  CHECK(c.stage_lr(false) == 1e-4);
  CHECK_THROWS_WITH_AS(config_from_json({{"kc_lr", -1.0}}), doctest::Contains("kc_lr"), std::invalid_argument);
}

TEST_CASE("a crafted config is refused before anything is built: every field bounded, no overflowing conversion") {
  using nlohmann::json;
  const std::vector<std::pair<json, std::string>> bad = {
      {{{"fd_hidden", {2e9}}}, "field 'fd_hidden' must be a list of integers"},
      {{{"fd_hidden", {1 << 20}}}, "fd_hidden must be in [1, 2048]"},
      {{{"fd_hidden", std::vector<int>(7, 8)}}, "fd_hidden needs 1 to 6 widths"},
      {{{"num_keypoints", 2000000}}, "num_keypoints must be in [1, 256]"},
      {{{"num_keypoints", 1e9}}, "field 'num_keypoints' must be number"},
      {{{"kc_layers", 100000}}, "kc_layers must be in [1, 6]"},
      {{{"augment", 4294967296LL}}, "field 'augment' must be number (32-bit integer)"},
      {{{"window", "32"}}, "field 'window' must be number"},
      {{{"use_temporal", 1}}, "field 'use_temporal' must be boolean"},
      {{{"lr", -1.0}}, "lr must be finite and > 0"},
      {{{"character_height", 0}}, "character_height must be finite and > 0"},
      {{{"ode_method", "rk45"}}, "ode_method must be euler, midpoint or rk4"},
      {{{"seed", -3}}, "field 'seed' must be number"},
  };
  for (const auto& entry : bad) {
    const auto& j = entry.first;  // not a structured binding: CAPTURE's lambda takes it (C++20 in clang)
    const auto& message = entry.second;
    CAPTURE(j.dump());
    CHECK_THROWS_WITH_AS(config_from_json(j), doctest::Contains(message.c_str()), std::invalid_argument);
  }
  CHECK(config_from_json({{"lr", 1}, {"seed", 7}}).lr == 1.0);  // an integer where a float goes is fine
}

TEST_CASE("prepare_mesh_inputs computes the WKS features, cached on disk") {
  SmfConfig c = SmfConfig::preset("tiny");
  Mesh mesh = icosphere(2);
  const smf::test::TempDir scratch("wks_cache");
  const std::string dir = scratch.path.string();
  auto a = prepare_mesh_inputs<double>(mesh, c, dir);
  CHECK(a.face_inputs.shape() == Shape{mesh.F.rows(), c.face_input_dim()});
  CHECK(!std::filesystem::is_empty(dir));
  auto b = prepare_mesh_inputs<double>(mesh, c, dir);  // from the cache
  CHECK((a.face_inputs.value().array() == b.face_inputs.value().array()).all());
  // The WKS part is not constant over faces.
  auto in = a.face_inputs.value().matrix();
  CHECK(in.col(6).maxCoeff() > in.col(6).minCoeff());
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

namespace {
// The tiny config with the skinning prior, on the tiny mesh with keypoints spread over it, and
// a window of keypoints moved off the rest ones.
struct SkinningCase {
  SmfConfig c;
  MeshInputs<double> m;
  Tensor<double> gamma;  // [T, K, 3]
};
SkinningCase skinning_case(int T, const std::string& frame = "world") {
  SkinningCase s;
  s.c = SmfConfig::preset("tiny");
  s.c.deformation_prior = "skinning";
  s.c.corrective_frame = frame;
  Mesh mesh = tiny_mesh();
  const KeypointAnnotation a = smf::test::spread_annotation(int(mesh.F.rows()));
  s.m = make_mesh_inputs<double>(mesh, Eigen::MatrixXd::Random(mesh.F.rows(), s.c.wks_energies), nullptr, &a);
  const Eigen::MatrixXd P = keypoint_positions(mesh, a);
  s.gamma = Tensor<double>::empty({T, kNumKeypoints, 3});
  std::mt19937_64 rng(11);
  std::normal_distribution<double> n(0.0, 0.1);
  for (int t = 0; t < T; ++t)
    for (int k = 0; k < kNumKeypoints; ++k)
      for (int d = 0; d < 3; ++d) s.gamma[(t * kNumKeypoints + k) * 3 + d] = P(k, d) + n(rng);
  return s;
}
}  // namespace

TEST_CASE("skinning prior: the face inputs carry the skinning weights; the prior must be given exactly when configured") {
  SkinningCase s = skinning_case(4);
  CHECK(s.m.face_inputs.shape() == Shape{s.m.num_faces(), s.c.face_input_dim()});
  CHECK(s.c.face_input_dim() == 6 + s.c.wks_energies + 22);
  SmfModel<double> model(s.c);
  auto state = model.initial_state(s.m);
  auto z = Var<double>::constant(model.motion_codes(s.gamma));
  auto mf = model.mesh_features(s.m);
  CHECK_THROWS_WITH_AS(model.forward_window(s.m, mf, z, state), doctest::Contains("needs the prior Jacobians"), std::invalid_argument);
  CHECK_THROWS_AS(model.forward_window(s.m, mf, z, state, Var<double>::constant(Tensor<double>({3, s.m.num_faces(), 9}))), ShapeError);
  SmfConfig bad = s.c;
  bad.num_keypoints = 17;
  CHECK_THROWS_AS(bad.validate(), std::invalid_argument);
  bad = s.c;
  bad.corrective_frame = "local";
  bad.keypoint_dim = 2;
  CHECK_THROWS_WITH_AS(bad.validate(), doctest::Contains("3D keypoints"), std::invalid_argument);
  bad.keypoint_dim = 3;
  bad.deformation_prior = "rest";
  CHECK_THROWS_WITH_AS(bad.validate(), doctest::Contains("skinning prior"), std::invalid_argument);
  // A local model refuses the world prior's 9 values per face, and the other way round.
  SkinningCase l = skinning_case(3, "local");
  SmfModel<double> local(l.c);
  auto ls = local.initial_state(l.m);
  auto lz = Var<double>::constant(local.motion_codes(l.gamma));
  CHECK_THROWS_AS(local.forward_window(l.m, local.mesh_features(l.m), lz, ls, skinning_jacobians(l.m, l.gamma.data(), 3, 3)), ShapeError);
  CHECK_THROWS_AS(model.forward_window(s.m, mf, z, state, skinning_jacobians(s.m, s.gamma.data(), 4, 3, true)), ShapeError);
}

TEST_CASE("local corrective prior: R is a rotation, R S is the skinning's Jacobian, the bones are seen from the face") {
  SkinningCase s = skinning_case(2, "local");
  const Tensor<double> P = skinning_jacobians(s.m, s.gamma.data(), 2, 3, true).value();
  const Tensor<double> J = skinning_jacobians(s.m, s.gamma.data(), 2, 3).value();
  const int64_t F = s.m.num_faces();
  REQUIRE(P.shape() == Shape{2, F, 90});
  const auto& parent = keypoint_parents();
  for (int64_t t = 0; t < 2; ++t)
    for (int64_t f = 0; f < F; ++f) {
      using M3 = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>;
      const double* p = P.data() + (t * F + f) * 90;
      const M3 JS(p), R(p + 9), S(p + 18), J9(J.data() + (t * F + f) * 9);
      CHECK((JS - J9).norm() < 1e-12);
      CHECK((R.transpose() * R - Eigen::Matrix3d::Identity()).norm() < 1e-9);
      CHECK(R.determinant() == doctest::Approx(1.0));
      CHECK((R * S - JS).norm() < 1e-9);
      const double* g = s.gamma.data() + t * kNumKeypoints * 3;
      for (int k = 1; k < kNumKeypoints; ++k) {
        const int q = parent[size_t(k)];
        const Eigen::Vector3d b(g[3 * k] - g[3 * q], g[3 * k + 1] - g[3 * q + 1], g[3 * k + 2] - g[3 * q + 2]);
        CHECK((R * Eigen::Map<const Eigen::Vector3d>(p + 27 + 3 * (k - 1)) - b).norm() < 1e-9);
      }
    }
  CHECK_THROWS_WITH_AS(skinning_jacobians(s.m, s.gamma.data(), 2, 2, true), doctest::Contains("3D keypoints"), std::invalid_argument);
}

TEST_CASE("skinning prior: untrained, the pipeline returns the keypoint skinning (through the Poisson solve)") {
  for (const std::string frame : {"world", "local"}) {
  CAPTURE(frame);
  SkinningCase s = skinning_case(5, frame);
  SmfModel<double> model(s.c);
  auto state = model.initial_state(s.m);
  auto out = model.forward_window(s.m, model.mesh_features(s.m), Var<double>::constant(model.motion_codes(s.gamma)), state,
                                  skinning_jacobians(s.m, s.gamma.data(), 5, 3, s.c.local_corrective()));
  const int64_t V = s.m.num_vertices();
  for (int t = 0; t < 5; ++t) {
    Eigen::MatrixXd X = s.m.skinning->deform(s.gamma.data() + t * kNumKeypoints * 3);
    X = X.rowwise() - X.colwise().mean();
    const Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>> Y(out.X.value().data() + t * V * 3, V, 3);
    CHECK((Y - X).cwiseAbs().maxCoeff() < 1e-9);
  }
  }
}

TEST_CASE("skinning prior: the whole pipeline passes gradcheck w.r.t. the parameters (corrective in the world and in each face's frame)") {
  for (const std::string frame : {"world", "local"}) {
  CAPTURE(frame);
  SkinningCase s = skinning_case(2 * SmfConfig::preset("tiny").window, frame);
  if (frame == "world") s.c.rest_gate = 0.05;  // the gated correction
  SmfModel<double> model(s.c);
  const int W = s.c.window, T = 2 * W;
  const Var<double> prior = skinning_jacobians(s.m, s.gamma.data(), T, 3, s.c.local_corrective());
  const Var<double> z = Var<double>::constant(model.motion_codes(s.gamma));
  auto X_gt = smf::test::randn({T, s.m.num_vertices(), 3});
  auto J_gt = smf::test::randn({T, s.m.num_faces(), 9});
  std::mt19937_64 rng(6);
  std::vector<Tensor<double>> params;  // every parameter but the (frozen) Kinetic Codes
  for (auto& np : model.named_parameters())
    if (np.first.rfind("codes.", 0) != 0) params.push_back(Tensor<double>::randn(np.second.shape(), rng, 0.3));
  auto f = [&](const V& p) {
    std::vector<Var<double>> all;
    size_t i = 0;
    for (auto& np : model.named_parameters()) all.push_back(np.first.rfind("codes.", 0) == 0 ? np.second : p[i++]);
    model.set_parameters(all);
    MeshFeatures<double> mf = model.mesh_features(s.m);
    TemporalState<double> state = model.initial_state(s.m);
    Var<double> total;
    for (int w = 0; w < 2; ++w) {
      auto out = model.forward_window(s.m, mf, slice(z, 0, w * W, (w + 1) * W), state, slice(prior, 0, w * W, (w + 1) * W));
      Var<double> l = smf_loss(out.X, slice(Var<double>::constant(X_gt), 0, w * W, (w + 1) * W), out.J,
                               slice(Var<double>::constant(J_gt), 0, w * W, (w + 1) * W), s.m.area_bases, 0.5);
      total = total.defined() ? total + l : l;
    }
    return total;
  };
  GradcheckOptions opt;
  opt.max_points_per_input = 6;
  auto r = gradcheck(f, params, opt);
  CHECK_MESSAGE(r.ok, r.report);
  CHECK_MESSAGE(r.checked > 200, r.report);
  }
}

TEST_CASE("skinning prior with the rest gate: held at its rest keypoints a target is its rest mesh, whatever the corrective") {
  SkinningCase s = skinning_case(SmfConfig::preset("tiny").window);
  Mesh rest = tiny_mesh();
  const Eigen::MatrixXd P = keypoint_positions(rest, smf::test::spread_annotation(int(rest.F.rows())));
  const int T = int(s.gamma.size(0));
  for (int t = 0; t < T; ++t)
    for (int k = 0; k < kNumKeypoints; ++k)
      for (int d = 0; d < 3; ++d) s.gamma[(t * kNumKeypoints + k) * 3 + d] = P(k, d);
  const Eigen::MatrixXd centred = rest.V.rowwise() - rest.V.colwise().mean();
  for (double gate : {0.0, 0.05}) {
    CAPTURE(gate);
    s.c.rest_gate = gate;
    SmfModel<double> model(s.c);
    std::mt19937_64 rng(8);
    std::vector<Var<double>> params;  // random, so that the corrective is far from zero
    for (auto& np : model.named_parameters()) params.push_back(Var<double>::constant(Tensor<double>::randn(np.second.shape(), rng, 0.3)));
    model.set_parameters(params);
    NoGradGuard guard;
    TemporalState<double> state = model.initial_state(s.m);
    const auto out = model.forward_window(s.m, model.mesh_features(s.m), Var<double>::constant(model.motion_codes(s.gamma)), state,
                                          skinning_jacobians(s.m, s.gamma.data(), T, 3));
    double worst = 0;
    for (int t = 0; t < T; ++t)
      for (Eigen::Index v = 0; v < rest.V.rows(); ++v)
        for (int d = 0; d < 3; ++d) worst = std::max(worst, std::abs(out.X.value()[(t * rest.V.rows() + v) * 3 + d] - centred(v, d)));
    if (gate > 0) CHECK(worst < 1e-9);
    else CHECK(worst > 1e-3);  // without the gate the random corrective moves it
  }
  SmfConfig bad = SmfConfig::preset("tiny");
  bad.rest_gate = 0.05;
  CHECK_THROWS_WITH_AS(bad.validate(), doctest::Contains("rest_gate"), std::invalid_argument);
}

}  // namespace model_smf_model_test
