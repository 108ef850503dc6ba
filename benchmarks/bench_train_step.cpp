// One SMF training step on a 2k-face mesh (a torus; a character's cost depends only on its size):
// one window of W frames, forward + backward + Adam, for the default and fast presets. The whole
// pipeline is gradient-checked first on a tiny mesh (tests/model does it exhaustively).
#include <cstdio>
#include <string>

#include "bench_timer.hpp"
#include "command_line.hpp"
#include "smf/geom/primitives.hpp"
#include "smf/model.hpp"
#include "smf/nn.hpp"

using namespace smf;

template <class T>
static Var<T> window_loss(const SmfModel<T>& model, const MeshInputs<T>& m, const Tensor<T>& z, const Tensor<T>& X_gt,
                          const Tensor<T>& J_gt) {
  auto state = model.initial_state(m);
  auto mf = model.mesh_features(m);
  auto out = model.forward_window(m, mf, Var<T>::constant(z), state);
  return smf_loss(out.X, Var<T>::constant(X_gt), out.J, Var<T>::constant(J_gt), m.bases, model.config.jacobian_weight);
}

// The timed case: a torus of about `faces` faces (WKS random), one window of random codes z
// [W, K*D] and targets X [W, V, 3], J [W, F, 9].
struct TrainStepCase {
  MeshInputs<float> m;
  Tensor<float> z, X, J;
};
static TrainStepCase train_step_case(const SmfConfig& c, int faces) {
  const Mesh mesh = torus(1.0, 0.4, faces / 50, 25);
  TrainStepCase k{make_mesh_inputs<float>(mesh, Eigen::MatrixXd::Random(mesh.F.rows(), c.wks_energies)), {}, {}, {}};
  std::mt19937_64 rng(3);
  k.z = Tensor<float>::randn({c.window, c.motion_dim()}, rng, 0.1f);
  k.X = Tensor<float>::randn({c.window, k.m.num_vertices(), 3}, rng);
  k.J = Tensor<float>::randn({c.window, k.m.num_faces(), 9}, rng);
  return k;
}

int main(int argc, char** argv) {
  int faces_target = 2000;
  CLI::App app{"One training step (forward, backward, Adam) of the default and fast presets on a torus.", "bench_train_step"};
  app.add_option("FACES", faces_target, "about this many faces")->check(smf_examples::positive())->capture_default_str();
  if (const int rc = smf_examples::parse(app, argc, argv); rc >= 0) return rc;
  {  // gradient check of one window on a tiny mesh, w.r.t. f_D's first layer and the temporal field
    SmfConfig c = SmfConfig::preset("tiny");
    SmfModel<double> model(c);
    Mesh mesh = icosphere(1);
    auto m = make_mesh_inputs<double>(mesh, Eigen::MatrixXd::Random(mesh.F.rows(), c.wks_energies));
    std::mt19937_64 rng(2);
    auto z = Tensor<double>::randn({c.window, c.motion_dim()}, rng);
    auto X = Tensor<double>::randn({c.window, m.num_vertices(), 3}, rng);
    auto J = Tensor<double>::randn({c.window, m.num_faces(), 9}, rng);
    std::vector<Tensor<double>> params;
    for (auto& p : model.parameters()) params.push_back(Tensor<double>::randn(p.shape(), rng, 0.3));
    GradcheckOptions opt;
    opt.max_points_per_input = 3;
    auto r = gradcheck([&](const std::vector<Var<double>>& p) {
      model.set_parameters(p);
      return window_loss(model, m, z, X, J);
    }, params, opt);
    bench::require(r.ok, "pipeline", r.report);
  }
  for (const char* preset : {"default", "fast"}) {
    SmfConfig c = SmfConfig::preset(preset);
    SmfModel<float> model(c);
    const TrainStepCase k = train_step_case(c, faces_target);
    const MeshInputs<float>& m = k.m;
    nn::Adam<float> adam(model.named_parameters());
    std::size_t tape_bytes = 0;
    auto& pool = BufferPool::local();
    double t = bench::median_seconds([&] {
      model.zero_grad();
      Var<float> loss = window_loss(model, m, k.z, k.X, k.J);
      tape_bytes = tape<float>().bytes();
      backward(loss);
      adam.step();
      std::printf("  pool: %zu fresh blocks, %.0f MB fresh so far\n", pool.fresh_allocations(), pool.fresh_bytes() / 1e6);
    }, 5, 1);
    std::printf("train step %-7s %ld faces, window %d: %.3f s (%.2f steps/s), tape %.0f MB, %ld parameters\n", preset,
                long(m.num_faces()), c.window, t, 1 / t, tape_bytes / 1e6, long(model.num_parameters()));
  }
  return 0;
}
