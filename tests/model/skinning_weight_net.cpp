#include <doctest/doctest.h>

#include <random>
#include <set>

#include "smf/data/synth/character.hpp"
#include "smf/data/synth/motion.hpp"
#include "smf/data/dataset/sequence.hpp"
#include "smf/geom/primitives.hpp"
#include "smf/model/skinning_weight_net.hpp"
#include "smf/model/smf_model.hpp"
#include "smf/nn/adam.hpp"
#include "smf/tensor/gradcheck.hpp"
#include "support/annotations.hpp"

// Its own namespace: the layer's test files are compiled together (CMake UNITY_BUILD).
namespace model_skinning_weight_net_test {

using namespace smf;

namespace {

using V = std::vector<Var<double>>;

// A generated human animated by its own (visibility-tested) skinning: the truth keypoint skinning
// misses, and its keypoint annotation.
struct Animated {
  Character ch;
  KeypointAnnotation a;
  Sequence s;
};
Animated animated_human(const std::string& motion, int frames, uint64_t seed) {
  Animated h{make_character(sample_body_shape(BodyKind::Human, seed), {600, seed, true}, "human"), {}, {}};
  h.a = character_annotation(h.ch);
  h.s = animate(h.ch, procedural_motion(motion, h.ch.skeleton, frames, 30, seed), h.a);
  return h;
}

// Every frame of s into a Gram matrix.
void add_frames(SkinningResidualGram& gram, const Sequence& s) {
  for (int t = 0; t < s.num_frames(); ++t) {
    const Eigen::RowVectorXd g = s.keypoints.row(t);  // keypoints.hpp layout, contiguous
    gram.add_frame(g.data(), 3, s.frames[size_t(t)]);
  }
}

// Mean squared vertex error of skinning s's frames with weights W (the loss's definition, directly).
double skinned_mse(const KeypointSkinning& ks, const Eigen::MatrixXd& W, const Sequence& s) {
  KeypointSkinning k = ks;
  k.set_weights(W);
  double sum = 0;
  for (int t = 0; t < s.num_frames(); ++t) {
    const Eigen::RowVectorXd g = s.keypoints.row(t);
    sum += (k.deform(g.data()) - s.frames[size_t(t)]).rowwise().squaredNorm().mean();
  }
  return sum / s.num_frames();
}

// Mean squared edge-vector error of the same (each undirected face edge once).
double skinned_edge_mse(const KeypointSkinning& ks, const Eigen::MatrixXd& W, const Sequence& s, const Eigen::MatrixXi& F) {
  KeypointSkinning k = ks;
  k.set_weights(W);
  std::set<std::pair<int, int>> edges;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int c = 0; c < 3; ++c) edges.emplace(std::min(F(f, c), F(f, (c + 1) % 3)), std::max(F(f, c), F(f, (c + 1) % 3)));
  double sum = 0;
  for (int t = 0; t < s.num_frames(); ++t) {
    const Eigen::RowVectorXd g = s.keypoints.row(t);
    const Eigen::MatrixXd X = k.deform(g.data()), &Y = s.frames[size_t(t)];
    for (const auto& [a, b] : edges) sum += ((X.row(a) - X.row(b)) - (Y.row(a) - Y.row(b))).squaredNorm();
  }
  return sum / double(s.num_frames() * edges.size());
}

Tensor<double> tensor_of(const Eigen::MatrixXd& m) { return to_tensor<double>(m, {m.rows(), m.cols()}); }

}  // namespace

TEST_CASE("SkinningWeightNet with mirror: gradcheck, and a mirrored body gets mirrored weights") {
  const Character ch = make_character(sample_body_shape(BodyKind::Human, 6), {500, 6, true}, "human");
  const KeypointAnnotation a = character_annotation(ch);
  Mesh mirrored = ch.rest;  // x -> -x, faces turned so that they still face out
  mirrored.V.col(0) *= -1;
  mirrored.F.col(1).swap(mirrored.F.col(2));
  KeypointAnnotation am;
  for (int j = 0; j < kNumKeypoints; ++j) am.faces[size_t(j)] = a.faces[size_t(keypoint_mirror()[size_t(j)])];
  for (bool bones_seen : {false, true}) {
    const KeypointSkinning ks(ch.rest, a, bones_seen), ksm(mirrored, am, bones_seen);
    for (bool mirror : {false, true}) {
      INFO("bones seen " << bones_seen << ", mirror " << mirror);
      nn::Rng rng(5);
      SkinningWeightNet<double> net({16}, 2, rng, mirror);
      std::mt19937_64 g(6);
      std::vector<Var<double>> params;  // random: the zero last layer would make any net symmetric
      for (auto& np : net.named_parameters()) params.push_back(Var<double>::constant(Tensor<double>::randn(np.second.shape(), g, 0.5)));
      net.set_parameters(params);
      const Eigen::MatrixXd W = net.weights(ch.rest, ks), Wm = net.weights(mirrored, ksm);
      double worst = 0;
      for (int j = 0; j < kNumKeypoints; ++j) worst = std::max(worst, (Wm.col(j) - W.col(keypoint_mirror()[size_t(j)])).cwiseAbs().maxCoeff());
      if (mirror) CHECK(worst < 1e-9);
      else CHECK(worst > 0.01);  // without it the two sides are learned apart
    }
  }
  // The gradient through both passes.
  Mesh mesh = icosphere(1);
  mesh.V.col(1) *= 1.7;
  const KeypointSkinning ks(mesh, test::spread_annotation(int(mesh.F.rows())));
  nn::Rng rng(3);
  SkinningWeightNet<double> net({12, 8}, 2, rng, true);
  const VertexSmoothing<double> graph(mesh.F, mesh.num_vertices());
  const Var<double> features = Var<double>::constant(tensor_of(skinning_weight_features(mesh, ks)));
  const Var<double> base = Var<double>::constant(tensor_of(skinning_base_logits(ks.weights())));
  std::mt19937_64 g(4);
  const Tensor<double> target = Tensor<double>::randn({mesh.num_vertices(), kNumKeypoints}, g, 1.0);
  std::vector<Tensor<double>> params;
  for (auto& np : net.named_parameters()) params.push_back(Tensor<double>::randn(np.second.shape(), g, 0.3));
  auto f = [&](const V& p) {
    net.set_parameters(p);
    return sum(mul(net.forward(features, base, graph), Var<double>::constant(target)));
  };
  GradcheckOptions opt;
  opt.max_points_per_input = 12;
  const GradcheckResult r = gradcheck(f, params, opt);
  CHECK_MESSAGE(r.ok, r.report);
  CHECK_MESSAGE(r.checked > 40, r.report);
}

TEST_CASE("SkinningWeightNet: gradcheck through the MLP, the smoothing of its logits, the softmax and the loss") {
  Mesh mesh = icosphere(1);
  mesh.V.col(1) *= 1.7;
  const KeypointAnnotation a = test::spread_annotation(int(mesh.F.rows()));
  const KeypointSkinning ks(mesh, a);
  const int64_t nv = mesh.num_vertices();
  nn::Rng rng(3);
  SkinningWeightNet<double> net({12, 8}, 2, rng);
  const VertexSmoothing<double> graph(mesh.F, nv);
  const Var<double> features = Var<double>::constant(tensor_of(skinning_weight_features(mesh, ks)));
  const Var<double> base = Var<double>::constant(tensor_of(skinning_base_logits(ks.weights())));
  Tensor<double> gram = Tensor<double>::empty({nv, kNumKeypoints, kNumKeypoints});
  std::mt19937_64 g(4);
  for (int64_t v = 0; v < nv; ++v) {  // PSD, like a real Gram matrix
    const Eigen::MatrixXd E = Eigen::MatrixXd::Random(5, kNumKeypoints);
    const Eigen::MatrixXd G = E.transpose() * E;
    for (int i = 0; i < kNumKeypoints * kNumKeypoints; ++i) gram[v * kNumKeypoints * kNumKeypoints + i] = G(i / kNumKeypoints, i % kNumKeypoints);
  }
  std::vector<Tensor<double>> params;  // random, so the zero-initialized last layer passes gradients on
  for (auto& np : net.named_parameters()) params.push_back(Tensor<double>::randn(np.second.shape(), g, 0.3));
  auto f = [&](const V& p) {
    net.set_parameters(p);
    return skinning_weight_loss(net.forward(features, base, graph), Var<double>::constant(gram));
  };
  GradcheckOptions opt;
  opt.max_points_per_input = 12;
  const GradcheckResult r = gradcheck(f, params, opt);
  CHECK_MESSAGE(r.ok, r.report);
  CHECK_MESSAGE(r.checked > 40, r.report);

  // The smoothing and the loss w.r.t. their inputs.
  const GradcheckResult rs = gradcheck([&](const V& x) { return graph(graph(x[0])); }, {Tensor<double>::randn({nv, 3}, g, 1.0)});
  CHECK_MESSAGE(rs.ok, rs.report);
  const GradcheckResult rl = gradcheck([&](const V& x) { return skinning_weight_loss(x[0], Var<double>::constant(gram)); },
                                       {Tensor<double>::randn({nv, kNumKeypoints}, g, 1.0)});
  CHECK_MESSAGE(rl.ok, rl.report);
  CHECK_THROWS_AS(skinning_weight_loss(Var<double>::constant(Tensor<double>({nv, 3})), Var<double>::constant(gram)), ShapeError);
  // The edge loss w.r.t. the weights, on a Gram built from frames.
  SkinningResidualGram frames_gram(ks, mesh.F);
  for (int t = 0; t < 3; ++t) {
    Eigen::MatrixXd P = ks.rest_keypoints() + 0.05 * Eigen::MatrixXd::Random(kNumKeypoints, 3);
    Eigen::RowVectorXd gp(3 * kNumKeypoints);
    for (int k = 0; k < kNumKeypoints; ++k) gp.segment<3>(3 * k) = P.row(k);
    frames_gram.add_frame(gp.data(), 3, mesh.V + 0.02 * Eigen::MatrixXd::Random(nv, 3));
  }
  const SkinningEdgeGram<double> edges = frames_gram.edges<double>();
  const GradcheckResult re = gradcheck([&](const V& x) { return skinning_edge_loss(softmax(x[0], -1), edges); },
                                       {Tensor<double>::randn({nv, kNumKeypoints}, g, 1.0)});
  CHECK_MESSAGE(re.ok, re.report);
  CHECK_THROWS_AS(skinning_edge_loss(Var<double>::constant(Tensor<double>({nv, 3})), edges), ShapeError);
  CHECK_THROWS_AS(net.forward(base, base, graph), ShapeError);
}

TEST_CASE("VertexSmoothing: each vertex half itself, half its neighbours' mean; rows summing to 1 keep doing so") {
  Mesh m = icosphere(1);
  const int64_t nv = m.num_vertices();
  Eigen::MatrixXi F = m.F;
  const VertexSmoothing<double> graph(F, nv + 1);  // one vertex in no face
  std::mt19937_64 g(2);
  Tensor<double> x = Tensor<double>::uniform({nv + 1, 4}, g, 0.0, 1.0);
  for (int64_t v = 0; v <= nv; ++v) {
    double s = 0;
    for (int c = 0; c < 4; ++c) s += x[v * 4 + c];
    for (int c = 0; c < 4; ++c) x[v * 4 + c] /= s;
  }
  const Tensor<double> y = graph(Var<double>::constant(x)).value();
  for (int64_t v = 0; v <= nv; ++v) {
    double s = 0;
    for (int c = 0; c < 4; ++c) s += y[v * 4 + c];
    CHECK(s == doctest::Approx(1.0).epsilon(1e-12));
  }
  for (int c = 0; c < 4; ++c) CHECK(y[nv * 4 + c] == doctest::Approx(x[nv * 4 + c]));  // the isolated vertex
  // Vertex 0 by hand: every face edge at it, counted per face.
  std::vector<double> sum(4, 0);
  int deg = 0;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int c = 0; c < 3; ++c)
      for (int e : {F(f, (c + 1) % 3), F(f, (c + 2) % 3)})
        if (F(f, c) == 0) {
          ++deg;
          for (int k = 0; k < 4; ++k) sum[size_t(k)] += x[e * 4 + k];
        }
  for (int k = 0; k < 4; ++k) CHECK(y[k] == doctest::Approx(0.5 * x[k] + 0.5 * sum[size_t(k)] / deg));
}

TEST_CASE("skinning_weight_loss of a Gram built from frames is their mean squared skinning error") {
  const Animated h = animated_human("wave", 12, 41);
  const KeypointSkinning ks(h.ch.rest, h.a);
  SkinningResidualGram gram(ks, h.ch.rest.F);
  add_frames(gram, h.s);
  CHECK(gram.frames() == 12);
  const SkinningEdgeGram<double> edges = gram.edges<double>();
  for (const Eigen::MatrixXd& W : {ks.weights(), h.ch.weights}) {
    const Var<double> w = Var<double>::constant(tensor_of(W));
    CHECK(skinning_weight_loss(w, Var<double>::constant(gram.tensor<double>())).item() == doctest::Approx(skinned_mse(ks, W, h.s)).epsilon(1e-9));
    CHECK(skinning_edge_loss(w, edges).item() == doctest::Approx(skinned_edge_mse(ks, W, h.s, h.ch.rest.F)).epsilon(1e-9));
  }
  CHECK_THROWS_WITH_AS(SkinningResidualGram(ks).edges<double>(), doctest::Contains("faces"), std::invalid_argument);
  Eigen::MatrixXi bad_faces = h.ch.rest.F;
  bad_faces(2, 1) = -1;
  CHECK_THROWS_WITH_AS(SkinningResidualGram(ks, bad_faces), doctest::Contains("face 2"), std::invalid_argument);
  Eigen::RowVectorXd nan_frame = h.s.keypoints.row(0);
  nan_frame[4] = NAN;
  CHECK_THROWS_WITH_AS(gram.add_frame(nan_frame.data(), 3, h.s.frames[0]), doctest::Contains("non-finite"), std::invalid_argument);
  const Eigen::RowVectorXd g0 = h.s.keypoints.row(0);
  CHECK_THROWS_AS(gram.add_frame(g0.data(), 3, Eigen::MatrixXd::Zero(5, 3)), std::invalid_argument);
}

TEST_CASE("SkinningWeightNet untrained is keypoint skinning; trained on one character it fits better, and held at the rest keypoints it is the rest mesh") {
  const Animated h = animated_human("kicks", 48, 43);
  const KeypointSkinning ks(h.ch.rest, h.a);
  nn::Rng rng(1);
  SkinningWeightNet<float> net({64, 64}, 4, rng);
  const Eigen::MatrixXd W0 = net.weights(h.ch.rest, ks);
  CHECK((W0 - ks.weights()).cwiseAbs().maxCoeff() < 1e-4);  // up to the 1e-6 floor of the logits

  // Overfit: full batch on the character's frames, as the Trainer's stage 0 does.
  SkinningResidualGram gram(ks);
  add_frames(gram, h.s);
  const int64_t nv = h.ch.rest.num_vertices();
  const double cm = 100 * 1.7 / mesh_height(h.ch.rest.V);
  const Var<float> features = Var<float>::constant(to_tensor<float>(skinning_weight_features(h.ch.rest, ks), {nv, 88}));
  const Var<float> base = Var<float>::constant(to_tensor<float>(skinning_base_logits(ks.weights()), {nv, 22}));
  const Var<float> G = Var<float>::constant(gram.tensor<float>(cm * cm));
  const VertexSmoothing<float> graph(h.ch.rest.F, nv);
  nn::Adam<float> adam(net, nn::AdamOptions().with_lr(3e-3));
  double first = 0, last = 0;
  for (int step = 0; step < 150; ++step) {
    tape<float>().clear();
    Var<float> loss = skinning_weight_loss(net.forward(features, base, graph), G);
    (step == 0 ? first : last) = loss.item();
    backward(loss);
    adam.step();
    net.zero_grad();
  }
  tape<float>().clear();
  last = skinning_weight_loss(net.forward(features, base, graph), G).item();  // the loss of the final weights
  tape<float>().clear();
  const Eigen::MatrixXd W = net.weights(h.ch.rest, ks);
  const double ks_mse = skinned_mse(ks, ks.weights(), h.s), learned_mse = skinned_mse(ks, W, h.s);
  INFO("rms " << std::sqrt(first) << " -> " << std::sqrt(last) << " cm; keypoint skinning " << std::sqrt(ks_mse) * cm << " cm, learned "
              << std::sqrt(learned_mse) * cm << " cm");
  CHECK(learned_mse < 0.7 * ks_mse);
  CHECK(std::abs(last - learned_mse * cm * cm) < 0.02 * last);  // the float loss is the error it reports

  // Identity: at the rest keypoints any weights give back the rest mesh.
  KeypointSkinning learned = ks;
  learned.set_weights(W);
  CHECK((learned.deform(ks.rest_keypoints()) - h.ch.rest.V).cwiseAbs().maxCoeff() < 1e-9);
  Eigen::MatrixXd bad = W;
  bad(3, 0) += 0.5;
  CHECK_THROWS_WITH_AS(learned.set_weights(bad), doctest::Contains("row 3"), std::invalid_argument);
}

TEST_CASE("a model's prior with bones seen (config skinning_bones): its skinning sees through the body, and learned weights start from it") {
  const Animated h = animated_human("kicks", 8, 43);
  SmfConfig c = SmfConfig::preset("tiny");
  c.deformation_prior = "skinning", c.skinning_weights = "learned", c.skinning_bones = "seen";
  const SmfModel<float> model(c);
  MeshInputs<float> m = prepare_mesh_inputs<float>(h.ch.rest, c, "", &h.a);
  REQUIRE(m.skinning);
  CHECK(m.skinning->bones_seen());
  const KeypointSkinning seen(h.ch.rest, h.a, true), all(h.ch.rest, h.a);
  CHECK((m.skinning->weights() - seen.weights()).cwiseAbs().maxCoeff() == 0);
  CHECK((seen.weights() - all.weights()).cwiseAbs().maxCoeff() > 0.01);  // the two differ on this body
  model.apply_skinning_weights(m);  // untrained: the seen weights, to within the logits' floor
  CHECK(m.skinning->bones_seen());
  CHECK((m.skinning->weights() - seen.weights()).cwiseAbs().maxCoeff() < 1e-4);
  const Eigen::MatrixXd once = m.skinning->weights();
  model.apply_skinning_weights(m);  // idempotent: the net starts from the skinning's own weights again
  CHECK((m.skinning->weights() - once).cwiseAbs().maxCoeff() == 0);
  CHECK_THROWS_WITH_AS(config_from_json({{"skinning_bones", "visible"}}), doctest::Contains("skinning_bones must be all or seen"), std::invalid_argument);
  CHECK(config_from_json(nlohmann::json::object()).skinning_bones == "all");  // a checkpoint from before the field
}

}  // namespace model_skinning_weight_net_test
