#include <doctest/doctest.h>

#include "support/annotations.hpp"

#include <filesystem>
#include <cstring>
#include <fstream>
#include <iterator>

#include "smf/io/npy.hpp"
#include "smf/data/formats/read_mesh.hpp"
#include "smf/geom/primitives.hpp"
#include "smf/geom/read_obj.hpp"
#include "smf/model/streaming_inference.hpp"
#include "support/random_tensor.hpp"
#include "support/temp_dir.hpp"

// Its own namespace: the layer's test files are compiled together (CMake UNITY_BUILD).
namespace model_streaming_inference_test {

using namespace smf;
namespace fs = std::filesystem;

namespace {

// A squashed icosphere in centimetres, off the origin (80 faces), so that scaling and placement matter.
Mesh target_mesh() {
  Mesh m = icosphere(1);
  m.V.col(1) *= 1.7;
  m.V *= 60.0;
  m.V.rowwise() += Eigen::RowVector3d(10, 100, -30);
  return m;
}

// A tiny model whose every parameter is random (the zero-initialized last layers would make
// J = J0 and hide any mistake).
std::unique_ptr<SmfModel<double>> random_model(SmfConfig c) {
  auto model = std::make_unique<SmfModel<double>>(c);
  for (auto& np : model->named_parameters()) {
    Tensor<double>& v = np.second.mutable_value();
    v.array() += test::randn(v.shape(), 0.3).array();
  }
  return model;
}

Tensor<double> random_motion(int64_t n, int D) { return test::randn({n, kNumKeypoints, D}, 0.2); }

// Collects the frames a sink gets.
struct Collect {
  std::vector<Eigen::MatrixXd> frames;
  FrameSink sink() {
    return [this](int64_t t, const Eigen::MatrixXd& V) {
      REQUIRE(t == int64_t(frames.size()));
      frames.push_back(V);
    };
  }
};

// The skinning prior of frames [s, s + w) (undefined for the rest prior).
Var<double> window_prior(const SmfModel<double>& model, const InferenceTarget<double>& t, const Tensor<double>& gamma, int64_t s, int64_t w) {
  const SmfConfig& c = model.config;
  return skinning_jacobians(t.inputs, gamma.data() + s * c.motion_dim(), w, int(c.keypoint_dim), c.local_corrective());
}

// The model's own path: forward_window per window (state carried), then placement and scaling back.
std::vector<Eigen::MatrixXd> reference(const SmfModel<double>& model, const InferenceTarget<double>& t, const Tensor<double>& gamma,
                                       int64_t window) {
  NoGradGuard guard;
  const int64_t n = gamma.size(0), KD = model.config.motion_dim(), V = t.num_vertices();
  Var<double> z = Var<double>::constant(model.motion_codes(gamma, &t.rest_keypoints));
  Var<double> d = Var<double>::constant(model.displacements(gamma, &t.rest_keypoints));
  MeshFeatures<double> mf = model.mesh_features(t.inputs);
  TemporalState<double> state = model.initial_state(t.inputs);
  std::vector<Eigen::MatrixXd> out;
  for (int64_t s = 0; s < n; s += window) {
    const int64_t w = std::min(window, n - s);
    Tensor<double> X = model.forward_window(t.inputs, mf, slice(z, 0, s, s + w), state, window_prior(model, t, gamma, s, w), slice(d, 0, s, s + w)).X.value();
    for (int64_t f = 0; f < w; ++f) {
      ConstMatrixMap<double> Xf(X.data() + f * V * 3, V, 3);
      out.push_back(t.placement.place(Xf, gamma.data() + (s + f) * KD, gamma.data()) / t.scale);
    }
  }
  return out;
}

double max_diff(const std::vector<Eigen::MatrixXd>& a, const std::vector<Eigen::MatrixXd>& b) {
  REQUIRE(a.size() == b.size());
  double d = 0;
  for (size_t i = 0; i < a.size(); ++i) d = std::max(d, (a[i] - b[i]).cwiseAbs().maxCoeff());
  return d;
}

}  // namespace

TEST_CASE("streaming inference: two windows streamed in face chunks equal forward_window window by window") {
  SmfConfig c = SmfConfig::preset("tiny");
  auto model_ptr = random_model(c);
  const SmfModel<double>& model = *model_ptr;
  Mesh mesh = target_mesh();
  const KeypointAnnotation a = test::spread_annotation(int(mesh.F.rows()), 5);
  for (int64_t n : {int64_t(2 * c.window), int64_t(2 * c.window - 1)}) {
    CAPTURE(n);
    const Tensor<double> gamma = random_motion(n, 3);
    InferenceOptions opt;
    opt.face_chunk = 7;  // 80 faces: 12 chunks, the last one short
    opt.fd_rows = 15;    // f_D two frames at a time
    opt.cross_fade_windows = false;
    StreamingInference<double> chunked(model, mesh, a, opt);
    REQUIRE(chunked.target().features.size() == 12);
    Collect got;
    chunked.run(gamma, got.sink());
    const auto want = reference(model, chunked.target(), gamma, c.window);
    CHECK(max_diff(got.frames, want) < 1e-9);
    // The frames really move (the check above is not vacuous).
    CHECK((got.frames.back() - got.frames.front()).cwiseAbs().maxCoeff() > 1.0);
  }
}

// Two chains of forward_window windows, the second starting at W/2, blended per frame with
// triangle weights over each window (the placed frames are affine in the Jacobians).
std::vector<Eigen::MatrixXd> cross_faded_reference(const SmfModel<double>& model, const InferenceTarget<double>& t,
                                                   const Tensor<double>& gamma) {
  NoGradGuard guard;
  const int64_t n = gamma.size(0), KD = model.config.motion_dim(), V = t.num_vertices(), W = model.config.window, H = W / 2;
  Var<double> z = Var<double>::constant(model.motion_codes(gamma, &t.rest_keypoints));
  Var<double> d = Var<double>::constant(model.displacements(gamma, &t.rest_keypoints));
  MeshFeatures<double> mf = model.mesh_features(t.inputs);
  std::vector<Eigen::MatrixXd> sum(size_t(n), Eigen::MatrixXd::Zero(V, 3));
  std::vector<double> weight(size_t(n), 0.0);
  for (int64_t first : {int64_t(0), H}) {
    TemporalState<double> state = model.initial_state(t.inputs);
    for (int64_t s = first; s < n; s += W) {
      const int64_t w = std::min(W, n - s);
      Tensor<double> X = model.forward_window(t.inputs, mf, slice(z, 0, s, s + w), state, window_prior(model, t, gamma, s, w), slice(d, 0, s, s + w)).X.value();
      for (int64_t f = 0; f < w; ++f) {
        const double tri = std::min(double(f) + 0.5, double(W - f) - 0.5) / double(H);
        ConstMatrixMap<double> Xf(X.data() + f * V * 3, V, 3);
        sum[size_t(s + f)] += tri * t.placement.place(Xf, gamma.data() + (s + f) * KD, gamma.data()) / t.scale;
        weight[size_t(s + f)] += tri;
      }
    }
  }
  for (int64_t f = 0; f < n; ++f) sum[size_t(f)] /= weight[size_t(f)];
  return sum;
}

TEST_CASE("streaming inference: cross-faded windows equal two shifted chains of forward_window, blended (f_C with the frame and motion inputs too)") {
  for (bool driven : {false, true}) {
    CAPTURE(driven);
    SmfConfig c = SmfConfig::preset("tiny");  // window 4
    c.temporal_frame_input = c.temporal_motion_input = driven;
    auto model_ptr = random_model(c);
    const SmfModel<double>& model = *model_ptr;
    Mesh mesh = target_mesh();
    const KeypointAnnotation a = test::spread_annotation(int(mesh.F.rows()), 5);
    for (int64_t n : {int64_t(1), int64_t(3), int64_t(2 * c.window), int64_t(3 * c.window - 1)}) {
      CAPTURE(n);
      const Tensor<double> gamma = random_motion(n, 3);
      InferenceOptions opt;
      opt.face_chunk = 7;
      StreamingInference<double> inf(model, mesh, a, opt);
      Collect got;
      inf.run(gamma, got.sink());
      CHECK(max_diff(got.frames, cross_faded_reference(model, inf.target(), gamma)) < 1e-9);
      if (n > c.window) {  // not the single chain's frames: the second chain takes part
        opt.cross_fade_windows = false;
        StreamingInference<double> plain(model, mesh, a, opt);
        Collect one;
        plain.run(gamma, one.sink());
        CHECK(max_diff(got.frames, one.frames) > 1e-6);
      }
    }
  }
}

// The skinning prior and the rest gate, 3D and 2D keypoints: streaming (cross-faded or not) equals
// the model's own path, and the target's rest keypoints give its rest mesh whatever the corrective.
TEST_CASE("streaming inference: skinning prior with the rest gate equals forward_window; the rest keypoints give the rest mesh") {
  for (int D : {3, 2}) {
    CAPTURE(D);
    SmfConfig c = SmfConfig::preset("tiny");
    c.keypoint_dim = D;
    c.deformation_prior = "skinning";
    c.rest_gate = 0.05;
    auto model_ptr = random_model(c);
    const SmfModel<double>& model = *model_ptr;
    Mesh mesh = target_mesh();
    const KeypointAnnotation a = test::spread_annotation(int(mesh.F.rows()), 5);
    InferenceOptions opt;
    opt.face_chunk = 7;
    opt.fd_rows = 21;    // f_D three frames at a time: the window is 3 + 1
    const int64_t n = 3 * c.window - 1;
    for (bool cross_fade : {true, false}) {
      CAPTURE(cross_fade);
      opt.cross_fade_windows = cross_fade;
      StreamingInference<double> inf(model, mesh, a, opt);
      const InferenceTarget<double>& t = inf.target();
      Tensor<double> gamma = random_motion(n, D);
      for (int64_t i = 0; i < gamma.numel(); ++i) gamma[i] += t.rest_keypoints(i / D % kNumKeypoints, i % D);
      Collect got;
      inf.run(gamma, got.sink());
      CHECK(max_diff(got.frames, cross_fade ? cross_faded_reference(model, t, gamma) : reference(model, t, gamma, c.window)) < 1e-9);
      Tensor<double> still = Tensor<double>::empty({n, kNumKeypoints, D});
      for (int64_t i = 0; i < still.numel(); ++i) still[i] = t.rest_keypoints(i / D % kNumKeypoints, i % D);
      Collect rest;
      inf.run(still, rest.sink());
      for (const Eigen::MatrixXd& X : rest.frames) CHECK((X - mesh.V).cwiseAbs().maxCoeff() < 1e-9 * 100.0);
    }
    // Not vacuous: ungated, the same random corrective moves the mesh away from its rest pose.
    c.rest_gate = 0;
    SmfModel<double> ungated(c);
    ungated.set_parameters(model.parameters());
    StreamingInference<double> inf(ungated, mesh, a, opt);
    Tensor<double> still = Tensor<double>::empty({n, kNumKeypoints, D});
    for (int64_t i = 0; i < still.numel(); ++i) still[i] = inf.target().rest_keypoints(i / D % kNumKeypoints, i % D);
    Collect moved;
    inf.run(still, moved.sink());
    CHECK((moved.frames[0] - mesh.V).cwiseAbs().maxCoeff() > 0.1);
  }
}

TEST_CASE("streaming inference: corrective_scale and corrective_smoothing scale and filter the gated correction over frames, never the prior; rest keypoints give the rest mesh") {
  SmfConfig c = SmfConfig::preset("tiny");
  c.deformation_prior = "skinning";
  c.rest_gate = 0.05;
  auto model_ptr = random_model(c);
  const SmfModel<double>& model = *model_ptr;
  const double smoothing = 0.8, scale = 0.6;
  c.corrective_smoothing = smoothing, c.corrective_scale = scale;
  SmfModel<double> smooth(c);
  smooth.set_parameters(model.parameters());
  Mesh mesh = target_mesh();
  const KeypointAnnotation a = test::spread_annotation(int(mesh.F.rows()), 5);
  InferenceOptions opt;
  opt.face_chunk = 7;
  opt.cross_fade_windows = false;
  StreamingInference<double> inf(smooth, mesh, a, opt), plain(model, mesh, a, opt);
  const InferenceTarget<double>& t = inf.target();
  const int64_t n = 3 * c.window - 1, F = t.num_faces(), V = t.num_vertices(), KD = c.motion_dim();
  Tensor<double> gamma = random_motion(n, 3);
  for (int64_t i = 0; i < gamma.numel(); ++i) gamma[i] += t.rest_keypoints(i / 3 % kNumKeypoints, i % 3);
  Collect got, unfiltered;
  inf.run(gamma, got.sink());
  plain.run(gamma, unfiltered.sink());
  // The reference: the plain model's gated Jacobians window by window, c = scale (J - J^S) filtered
  // from c_s(0) = c(0), then the Poisson solve and the placement.
  NoGradGuard guard;
  Var<double> z = Var<double>::constant(model.motion_codes(gamma, &t.rest_keypoints));
  MeshFeatures<double> mf = model.mesh_features(t.inputs);
  TemporalState<double> state = model.initial_state(t.inputs);
  std::vector<double> cs;
  std::vector<Eigen::MatrixXd> want;
  for (int64_t s0 = 0; s0 < n; s0 += c.window) {
    const int64_t w = std::min(int64_t(c.window), n - s0);
    const Var<double> prior = window_prior(model, t, gamma, s0, w);
    const Tensor<double> J = model.forward_window(t.inputs, mf, slice(z, 0, s0, s0 + w), state, prior).J.value();
    for (int64_t f = 0; f < w; ++f) {
      Tensor<double> Jf = Tensor<double>::empty({1, F, 3, 3});
      for (int64_t j = 0; j < F * 9; ++j) {
        const double js = prior.value()[f * F * 9 + j], corr = scale * (J[f * F * 9 + j] - js);
        if (cs.size() < size_t(F * 9)) cs.push_back(corr);
        cs[size_t(j)] = smoothing * cs[size_t(j)] + (1 - smoothing) * corr;
        Jf[j] = js + cs[size_t(j)];
      }
      const Tensor<double> X = poisson_solve(t.inputs.solver, Var<double>::constant(Jf)).value();
      ConstMatrixMap<double> Xf(X.data(), V, 3);
      want.push_back(t.placement.place(Xf, gamma.data() + (s0 + f) * KD, gamma.data()) / t.scale);
    }
  }
  CHECK(max_diff(got.frames, want) < 1e-9);
  CHECK(max_diff(got.frames, unfiltered.frames) > 1e-4);  // the filter and the scale did something
  {  // the filter alone starts from c_s(0) = c(0): its frame 0 is the unfiltered model's
    SmfConfig filter_only = c;
    filter_only.corrective_scale = 1;
    SmfModel<double> filtered(filter_only);
    filtered.set_parameters(model.parameters());
    Collect first;
    StreamingInference<double>(filtered, mesh, a, opt).run(gamma, first.sink());
    CHECK((first.frames[0] - unfiltered.frames[0]).cwiseAbs().maxCoeff() < 1e-9);  // from c_s(0) = c(0)
    CHECK(max_diff(first.frames, unfiltered.frames) > 1e-4);  // the filter did something
  }
  Tensor<double> still = Tensor<double>::empty({n, kNumKeypoints, 3});
  for (int64_t i = 0; i < still.numel(); ++i) still[i] = t.rest_keypoints(i / 3 % kNumKeypoints, i % 3);
  Collect rest;
  inf.run(still, rest.sink());
  for (const Eigen::MatrixXd& X : rest.frames) CHECK((X - mesh.V).cwiseAbs().maxCoeff() < 1e-9 * 100.0);
  c.deformation_prior = "rest", c.rest_gate = 0;
  CHECK_THROWS_WITH_AS(SmfModel<double>{c}, doctest::Contains("corrective_smoothing needs the skinning prior"), std::invalid_argument);
  c.corrective_smoothing = 0;
  CHECK_THROWS_WITH_AS(SmfModel<double>{c}, doctest::Contains("corrective_scale needs the skinning prior"), std::invalid_argument);
  c.corrective_scale = -0.5;
  CHECK_THROWS_WITH_AS(SmfModel<double>{c}, doctest::Contains("corrective_scale must be finite and >= 0"), std::invalid_argument);
}

TEST_CASE("streaming inference: without the temporal module, streaming equals one forward_window on the whole motion") {
  SmfConfig c = SmfConfig::preset("tiny");
  c.use_temporal = false;
  auto model_ptr = random_model(c);
  const SmfModel<double>& model = *model_ptr;
  Mesh mesh = target_mesh();
  const Tensor<double> gamma = random_motion(2 * c.window + 1, 3);
  StreamingInference<double> inf(model, mesh, test::spread_annotation(int(mesh.F.rows()), 5));
  Collect got;
  inf.run(gamma, got.sink());
  const auto want = reference(model, inf.target(), gamma, gamma.size(0));  // one piece
  CHECK(max_diff(got.frames, want) < 1e-9);
}

TEST_CASE("streaming inference: an untrained model keeps the rest shape, scaled back and placed by the keypoints") {
  // Zero-initialized last layers: J = J0, so every frame is the rest mesh, translated (relative
  // placement) by the keypoints' mean displacement (metres) in units of the target (here
  // centimetres, 1.7 m tall), or (absolute) with its anchor on the keypoints' mean.
  for (int D : {3, 2}) {
    CAPTURE(D);
    SmfConfig c = SmfConfig::preset("tiny");
    c.keypoint_dim = D;
    SmfModel<double> model(c);
    Mesh mesh = target_mesh();
    const double height = mesh_height(mesh.V);
    Tensor<double> gamma = random_motion(5, D);
    const Eigen::RowVector3d step(0.1, -0.05, 0.2);
    for (int64_t t = 0; t < 5; ++t)
      for (int k = 0; k < kNumKeypoints; ++k)
        for (int d = 0; d < D; ++d) gamma[(t * kNumKeypoints + k) * D + d] = gamma[k * D + d] + double(t) * step[d];
    InferenceOptions relative;
    relative.placement = Placement::relative;
    StreamingInference<double> inf(model, mesh, test::spread_annotation(int(mesh.F.rows()), 5), relative);
    CHECK(inf.target().scale == doctest::Approx(c.character_height / height));
    Collect got;
    inf.run(gamma, got.sink());
    REQUIRE(got.frames.size() == 5);
    for (int64_t t = 0; t < 5; ++t) {
      Eigen::RowVector3d shift = double(t) * step * (height / c.character_height);
      if (D == 2) shift.z() = 0;
      CHECK((got.frames[size_t(t)].rowwise() - shift - mesh.V).cwiseAbs().maxCoeff() < 1e-6 * height);
    }
    StreamingInference<double> absolute(model, mesh, test::spread_annotation(int(mesh.F.rows()), 5));
    const KeypointPlacement& p = absolute.target().placement;
    Collect abs_got;
    absolute.run(gamma, abs_got.sink());
    for (int64_t t = 0; t < 5; ++t) {
      const Eigen::MatrixXd X = abs_got.frames[size_t(t)] * absolute.target().scale;  // network units
      Eigen::RowVector3d want = p.keypoint_mean(gamma.data() + t * kNumKeypoints * D);
      if (D == 2) want.z() = p.rest_anchor().z();
      CHECK((p.anchor(X) - want).norm() < 1e-6);
      CHECK((abs_got.frames[size_t(t)] - got.frames[size_t(t)]).rowwise().norm().maxCoeff() -
                (abs_got.frames[size_t(t)] - got.frames[size_t(t)]).rowwise().norm().minCoeff() < 1e-6 * height);  // a translation apart
    }
  }
}

TEST_CASE("streaming inference: float model, same result as double within float precision") {
  SmfConfig c = SmfConfig::preset("tiny");
  auto md_ptr = random_model(c);
  SmfModel<double>& md = *md_ptr;
  SmfModel<float> mf(c);
  auto pd = md.named_parameters();
  auto pf = mf.named_parameters();
  REQUIRE(pd.size() == pf.size());
  for (size_t i = 0; i < pd.size(); ++i) pf[i].second.mutable_value() = pd[i].second.value().cast<float>();
  Mesh mesh = target_mesh();
  const KeypointAnnotation a = test::spread_annotation(int(mesh.F.rows()), 5);
  const Tensor<double> gamma = random_motion(2 * c.window, 3);
  const Eigen::MatrixXd wks = Eigen::MatrixXd::Random(mesh.F.rows(), c.wks_energies);
  StreamingInference<double> id(md, prepare_inference_target(md, mesh, a, {}, &wks));
  StreamingInference<float> iff(mf, prepare_inference_target(mf, mesh, a, {}, &wks));
  Collect gd, gf;
  id.run(gamma, gd.sink());
  iff.run(gamma.cast<float>(), gf.sink());
  CHECK(max_diff(gd.frames, gf.frames) < 1e-3 * 100.0);  // centimetres
}

TEST_CASE("streaming inference: bad input is refused before any work") {
  SmfConfig c = SmfConfig::preset("tiny");
  SmfModel<double> model(c);
  Mesh mesh = target_mesh();
  const KeypointAnnotation a = test::spread_annotation(int(mesh.F.rows()), 5);
  StreamingInference<double> inf(model, mesh, a);
  int calls = 0;
  FrameSink count = [&](int64_t, const Eigen::MatrixXd&) { ++calls; };
  CHECK_THROWS_WITH_AS(inf.run(test::randn({4, 17, 3}), count), doctest::Contains("[T >= 1, 22, 3]"), std::invalid_argument);
  CHECK_THROWS_AS(inf.run(test::randn({4, 22, 2}), count), std::invalid_argument);  // 2D motion, 3D model
  CHECK_THROWS_AS(inf.run_codes(test::randn({3, 66}), test::randn({4, 22, 3}), count), std::invalid_argument);
  CHECK(calls == 0);
  KeypointAnnotation bad = a;
  bad.faces[5] = {int(mesh.F.rows()) + 3};
  CHECK_THROWS_WITH(StreamingInference<double>(model, mesh, bad), doctest::Contains("out of range"));
  Mesh nan = mesh;
  nan.V(3, 1) = std::nan("");
  CHECK_THROWS_AS(StreamingInference<double>(model, nan, a), std::invalid_argument);
}

TEST_CASE("streaming inference: degenerate faces are dropped and the annotation follows them") {
  Mesh mesh = target_mesh();
  // Face 0 made degenerate (a repeated vertex): later faces move down by one.
  mesh.F(0, 1) = mesh.F(0, 0);
  KeypointAnnotation a = test::spread_annotation(int(mesh.F.rows()), 5);
  a.faces[0] = {0, 10};
  SmfModel<double> model(SmfConfig::preset("tiny"));
  StreamingInference<double> inf(model, mesh, a);
  CHECK(inf.target().num_faces() == mesh.F.rows() - 1);
  a.faces[0] = {0};  // only the dropped face
  CHECK_THROWS_WITH_AS(StreamingInference<double>(model, mesh, a), doctest::Contains("pelvis"), std::invalid_argument);
}

TEST_CASE("streaming inference: keypoints in other units than metres are refused, naming the factor") {
  SmfModel<double> model(SmfConfig::preset("tiny"));
  Mesh mesh = target_mesh();
  StreamingInference<double> inf(model, mesh, test::spread_annotation(int(mesh.F.rows()), 5));
  Collect got;
  Tensor<double> gamma = random_motion(3, 3);
  inf.run(gamma, got.sink());  // about a metre across: fine
  CHECK(got.frames.size() == 3);
  for (double unit : {40.0, 100.0, 0.01}) {
    CAPTURE(unit);
    Tensor<double> g = gamma;
    for (int64_t i = 0; i < g.numel(); ++i) g[i] *= unit;
    Collect none;
    CHECK_THROWS_WITH_AS(inf.run(g, none.sink()), doctest::Contains("keypoints must be in metres"), std::invalid_argument);
    CHECK(none.frames.empty());
  }
  // A target lying down (flat along Y) is scaled by its Y extent; the refusal says so.
  Tensor<double> g = gamma;
  for (int64_t i = 0; i < g.numel(); ++i) g[i] *= 40;
  Collect none;
  try {
    inf.run(g, none.sink());
    FAIL("a motion 40 x too large was accepted");
  } catch (const std::invalid_argument& e) {
    CHECK(std::string(e.what()).find("lying down") == std::string::npos);  // an upright target: no such hint
  }
  Mesh lying = mesh;
  lying.V.col(1) *= 0.2;
  StreamingInference<double> flat(model, lying, test::spread_annotation(int(lying.F.rows()), 5));
  CHECK_THROWS_WITH_AS(flat.run(g, none.sink()), doctest::Contains("; the target mesh is 34% as tall along Y as it is wide: is it lying down? Rotate it so that Y is up"), std::invalid_argument);
}

TEST_CASE("streaming inference: an OBJ's annotation means the file's faces, degenerate ones included") {
  // Face 0 of the file has zero area; read_mesh keeps it, so the annotation's face ids are the
  // file's, and the target drops it and renumbers: the keypoints sit on the faces the user named.
  Mesh mesh = target_mesh();
  mesh.F.conservativeResize(mesh.F.rows() + 1, 3);
  mesh.F.bottomRows(mesh.F.rows() - 1) = mesh.F.topRows(mesh.F.rows() - 1).eval();
  mesh.F.row(0) << 0, 0, 1;  // a repeated index
  const smf::test::TempDir scratch("degenerate_face", true);
  const fs::path path = scratch.path / "degenerate_face.obj";
  {
    std::ofstream out(path);
    for (Eigen::Index v = 0; v < mesh.V.rows(); ++v) out << "v " << mesh.V(v, 0) << " " << mesh.V(v, 1) << " " << mesh.V(v, 2) << "\n";
    for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) out << "f " << mesh.F(f, 0) + 1 << " " << mesh.F(f, 1) + 1 << " " << mesh.F(f, 2) + 1 << "\n";
  }
  const Mesh file = read_mesh(path.string());
  REQUIRE(file.F.rows() == mesh.F.rows());
  KeypointAnnotation a = test::spread_annotation(int(file.F.rows()), 5);
  a.faces[0] = {5, 12};  // no keypoint on face 0: each sits on faces after it
  SmfModel<double> model(SmfConfig::preset("tiny"));
  const InferenceTarget<double> t = prepare_inference_target(model, file, a);
  CHECK(t.num_faces() == mesh.F.rows() - 1);
  const Eigen::MatrixXd want = keypoint_positions(file, a) * t.scale;
  CHECK((t.rest_keypoints - want).cwiseAbs().maxCoeff() < 1e-4);  // float precision of the OBJ text
}

TEST_CASE("frame sinks: frames.npy written frame by frame, renamed only when complete; OBJ per frame") {
  const smf::test::TempDir scratch("frame_sinks", true);
  const fs::path dir = scratch.path;
  const std::string path = (dir / "frames.npy").string();
  Mesh m = icosphere(0);
  {
    NpyFrameSink npy(path, 3, m.V.rows());
    ObjFrameSink obj(dir.string(), m.F);
    for (int t = 0; t < 3; ++t) {
      Eigen::MatrixXd V = m.V * double(t + 1);
      npy(t, V);
      obj(t, V);
      CHECK_FALSE(fs::exists(path));  // still the temporary
    }
    CHECK_THROWS_AS(npy(3, m.V), std::logic_error);
    npy.finish();
  }
  NpyArray arr = read_npy(path);
  REQUIRE(arr.shape == std::vector<int64_t>{3, m.V.rows(), 3});
  std::vector<double> vals = arr.values<double>();
  CHECK(vals[size_t((2 * m.V.rows() + 4) * 3 + 1)] == doctest::Approx(3.0 * m.V(4, 1)).epsilon(1e-6));
  Mesh back = read_obj((dir / "frame_0002.obj").string());
  CHECK((back.V - 3.0 * m.V).cwiseAbs().maxCoeff() < 1e-6);
  {  // the point cache: header as Blender's Mesh Cache reads it, then the frames
    const std::string pc2_path = (dir / "motion.pc2").string();
    Pc2FrameSink pc2(pc2_path, 2, m.V.rows());
    for (int t = 0; t < 2; ++t) pc2(t, m.V * double(t + 1));
    CHECK_FALSE(fs::exists(pc2_path));
    pc2.finish();
    std::ifstream in(pc2_path, std::ios::binary);
    std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    REQUIRE(bytes.size() == size_t(32 + 2 * m.V.rows() * 3 * 4));
    CHECK(std::string(bytes.data(), 12) == std::string("POINTCACHE2\0", 12));
    auto field = [&](size_t at, auto v) {
      std::memcpy(&v, bytes.data() + at, 4);
      return v;
    };
    CHECK(field(12, int32_t()) == 1);
    CHECK(field(16, int32_t()) == m.V.rows());
    CHECK(field(20, float()) == 0.0f);
    CHECK(field(24, float()) == 1.0f);
    CHECK(field(28, int32_t()) == 2);
    CHECK(field(32 + size_t((m.V.rows() + 4) * 3 + 1) * 4, float()) == doctest::Approx(2.0 * m.V(4, 1)).epsilon(1e-6));
  }
  {
    NpyFrameSink unfinished((dir / "partial.npy").string(), 4, m.V.rows());
    unfinished(0, m.V);
    CHECK_THROWS_AS(unfinished.finish(), std::logic_error);
  }
  CHECK_FALSE(fs::exists(dir / "partial.npy"));
  CHECK_FALSE(smf::test::has_temporary(dir / "partial.npy"));
}

}  // namespace model_streaming_inference_test
