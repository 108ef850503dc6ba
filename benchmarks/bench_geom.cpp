// Geometry benchmarks, on a 30k-face torus (15k vertices) and a 5k-face one: building G and L,
// the Poisson factorization, the solve of 32 frames x 3 columns and its backward, a single frame,
// and the WKS. The solve is compared, in the same run, with CHOLMOD's simplicial and supernodal
// factors (through Eigen's CholmodSupport) on the same right-hand sides, and with re-factorizing
// at every call (what the solver exists to avoid). The differentiable op is gradient-checked first.
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <random>
#include <string>

#include "bench_timer.hpp"
#include "smf/geom.hpp"
#include "smf/tensor.hpp"

using namespace smf;
using bench::median_seconds;

static void check_gradients() {
  Mesh m = torus(1.0, 0.4, 8, 6);
  auto solver = std::make_shared<const PoissonSolver>(m);
  std::mt19937 rng(1);
  auto r = gradcheck([&](const std::vector<Var<double>>& v) { return poisson_solve(solver, v[0]); },
                     {Tensor<double>::randn(Shape{2, m.F.rows(), 3, 3}, rng)});
  bench::require(r.ok, "poisson_solve", r.report);
}

static double ms(double s) { return s * 1e3; }

static void run(const char* name, const Mesh& m) {
  const Eigen::Index nv = m.V.rows(), nf = m.F.rows(), T = 32;
  std::printf("\n== %s: %ld vertices, %ld faces ==\n", name, long(nv), long(nf));
  const double tG = median_seconds([&] { gradient_operator(m.V, m.F); }, 5, 1);
  const double tL = median_seconds([&] { cotangent_laplacian(m.V, m.F); }, 5, 1);
  std::printf("build G                 %8.2f ms\n", ms(tG));
  std::printf("build L = G^T A G       %8.2f ms\n", ms(tL));

  std::mt19937 rng(2);
  std::normal_distribution<double> g;
  Eigen::MatrixXd X0 = m.V;
  std::vector<double> J(size_t(T * nf * 9)), X(size_t(T * nv * 3)), gJ(J.size());
  {
    Eigen::SparseMatrix<double> G = gradient_operator(m.V, m.F);
    for (Eigen::Index t = 0; t < T; ++t) {
      Eigen::MatrixXd Jt = jacobians(G, X0 * (1.0 + 0.01 * double(t)));
      for (Eigen::Index f = 0; f < nf; ++f)
        for (int k = 0; k < 9; ++k) J[size_t((t * nf + f) * 9 + k)] = Jt(f, k) + 0.01 * g(rng);
    }
  }
  std::vector<float> Jf(J.begin(), J.end()), Xf(X.size());

  struct Peer {
    const char* label;
    PoissonBackend backend;
  };
  std::vector<Peer> peers = {{"eigen ldlt + smf solve", PoissonBackend::Eigen}};
  if (poisson_backend_available(PoissonBackend::CholmodSimplicial)) {
    peers.push_back({"cholmod simplicial", PoissonBackend::CholmodSimplicial});
    peers.push_back({"cholmod supernodal", PoissonBackend::CholmodSupernodal});
  }
  std::vector<std::unique_ptr<PoissonSolver>> solvers;
  std::printf("%-24s %10s %12s %12s %12s\n", "factor / solve (ms)", "build", "solve 32x3", "backward", "solve 1x3");
  std::vector<double> fwd(peers.size()), bwd(peers.size()), one(peers.size());
  for (size_t p = 0; p < peers.size(); ++p) solvers.push_back(std::make_unique<PoissonSolver>(m, PoissonOptions{peers[p].backend}));
  // Interleaved repetitions so the peers see the same machine noise.
  for (int round = 0; round < 3; ++round)
    for (size_t p = 0; p < peers.size(); ++p) {
      const PoissonSolver& s = *solvers[p];
      double f = median_seconds([&] { s.solve(J.data(), T, X.data()); }, 5, 1);
      double b = median_seconds([&] { s.solve_adjoint(X.data(), T, gJ.data()); }, 5, 1);
      double o = median_seconds([&] { s.solve(J.data(), 1, X.data()); }, 9, 2);
      if (round == 0 || f < fwd[p]) fwd[p] = f;
      if (round == 0 || b < bwd[p]) bwd[p] = b;
      if (round == 0 || o < one[p]) one[p] = o;
    }
  for (size_t p = 0; p < peers.size(); ++p) {
    double tb = median_seconds([&] { PoissonSolver s(m, {peers[p].backend}); }, 3, 0);
    std::printf("%-24s %10.2f %12.2f %12.2f %12.3f\n", peers[p].label, ms(tb), ms(fwd[p]), ms(bwd[p]), ms(one[p]));
  }
  if (peers.size() == 3) {
    double best_fwd = std::min(fwd[1], fwd[2]), best_one = std::min(one[1], one[2]);
    double best_bwd = std::min(bwd[1], bwd[2]);
    std::printf("ratio smf / best cholmod: solve 32x3 %.2fx, backward %.2fx, solve 1x3 %.2fx (target <= 1.2x)\n", fwd[0] / best_fwd,
                bwd[0] / best_bwd, one[0] / best_one);
  }
  const double tf = median_seconds([&] { solvers[0]->solve(Jf.data(), T, Xf.data()); }, 5, 1);
  std::printf("solve 32x3 from float   %8.2f ms\n", ms(tf));
  // What not to do: factorize at every call.
  const double tre = median_seconds([&] { PoissonSolver s(m); s.solve(J.data(), T, X.data()); }, 3, 0);
  std::printf("re-factorize + solve    %8.2f ms  (%.1fx the reused factor)\n", ms(tre), tre / fwd[0]);
  // Factorization alone, of the same pinned matrix.
  const Eigen::Index n = nv - 1;
  Eigen::SparseMatrix<double> Kr = solvers[0]->system_matrix().topLeftCorner(n, n);
  const double tfe = median_seconds([&] { SparseLDLT f(Kr); }, 5, 1);
  std::printf("factorize: eigen ldlt %.2f ms", ms(tfe));
#ifdef SMF_HAVE_CHOLMOD
  const double tcs = median_seconds([&] { Eigen::CholmodSimplicialLDLT<Eigen::SparseMatrix<double>> f(Kr); }, 5, 1);
  const double tcn = median_seconds([&] { Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>> f(Kr); }, 5, 1);
  std::printf(", cholmod simplicial %.2f ms, supernodal %.2f ms", ms(tcs), ms(tcn));
#endif
  std::printf("\n");
  WksOptions wo;
  const double tw = median_seconds([&] { face_wks(m, wo); }, 3, 0);
  std::printf("WKS (k = %d, E = %d, no cache) %8.1f ms\n", wo.k, wo.energies, ms(tw));
  // Winding numbers at 1000 points just inside the surface (the keypoint skinning's visibility
  // samples lie there), the tree against the exact sum over every face (its peer), checked to agree.
  const Eigen::MatrixXd N = vertex_normals(m.V, m.F);
  std::vector<Eigen::Vector3d> q;
  for (Eigen::Index i = 0; i < 1000; ++i) {
    const Eigen::Index v = i * nv / 1000;
    q.push_back(m.V.row(v).transpose() - 0.02 * N.row(v).transpose());
  }
  const WindingNumber fast(m.V, m.F), exact(m.V, m.F, 1e30);
  double worst = 0;
  volatile double sink = 0;  // the timed queries' results go here, so that they are computed
  for (const Eigen::Vector3d& p : q) worst = std::max(worst, std::abs(fast(p) - exact(p)));
  if (!(worst < 0.02)) {
    std::fprintf(stderr, "WindingNumber: the tree and the exact sum differ by %g\n", worst);
    std::exit(1);
  }
  const double tbuild = median_seconds([&] { WindingNumber w(m.V, m.F); }, 3, 0);
  const double tq = median_seconds([&] { for (const Eigen::Vector3d& p : q) sink = sink + fast(p); }, 3, 0);
  const double te = median_seconds([&] { for (int i = 0; i < 100; ++i) sink = sink + exact(q[size_t(i)]); }, 3, 0) * 10;
  std::printf("winding number: tree %.1f ms to build, %.3f ms per 1000 points; exact sum %.1f ms per 1000 (%.0fx; worst difference %.4f)\n",
              ms(tbuild), ms(tq), ms(te), te / tq, worst);
}

// The machine is shared: the load average says how far to trust absolute times (ratios between
// peers timed interleaved in one run hold up better).
static void print_load() {
  std::FILE* f = std::fopen("/proc/loadavg", "r");
  double a = 0;
  if (f && std::fscanf(f, "%lf", &a) == 1) std::printf("load average (1 min): %.2f\n", a);
  if (f) std::fclose(f);
}

int main() {
  check_gradients();
  print_load();
#ifdef _OPENMP
  std::printf("OpenMP threads: %d\n", omp_get_max_threads());
#endif
#ifdef SMF_HAVE_CHOLMOD
  std::printf("CHOLMOD: found\n");
#else
  std::printf("CHOLMOD: not found (Eigen only)\n");
#endif
  run("torus 150x100", torus(2.0, 0.6, 150, 100));
  run("torus 50x50", torus(2.0, 0.6, 50, 50));
  print_load();
  return 0;
}
