#pragma once
// Wave Kernel Signature (Aubry et al. 2011), DESIGN.md "WKS".
//   wks(eig, E)               -> #V by E: WKS(x, e) = sum_k phi_k(x)^2 g_e(lambda_k) / sum_k g_e(lambda_k),
//                                g_e(l) = exp(-(e - log l)^2 / (2 sigma^2)), E energies e evenly spaced
//                                in [log lambda_2, log lambda_max] (lambda_2: the first non-zero one),
//                                sigma = 7 delta (delta: the energy step)
//   vertex_to_face(F, Xv)     -> #F by cols: the mean over each face's vertices
//   face_wks(mesh, opt)       -> #F by E for a mesh: scaled to unit area first (so the result does
//                                not depend on scale, rotation or translation), k eigenpairs; cached
//                                in opt.cache_dir (when not empty) under the mesh's hash, written to a
//                                temporary file and renamed; a damaged cache file is recomputed.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <stdexcept>
#include <string>

#include "smf/geom/face_areas.hpp"
#include "smf/geom/laplace_eigenpairs.hpp"
#include "smf/geom/mesh.hpp"
#include "smf/geom/mesh_hash.hpp"
#include "smf/io/atomic_file.hpp"

namespace smf {

inline Eigen::MatrixXd wks(const Eigenpairs& eig, int E) {
  const Eigen::Index k = eig.values.size();
  if (E < 2 || k < 2) throw std::invalid_argument("wks: need at least 2 energies and 2 eigenpairs, got E = " + std::to_string(E) + ", k = " + std::to_string(k));
  const Eigen::ArrayXd loglam = eig.values.array().log();
  const double e0 = loglam[0], e1 = loglam[k - 1], delta = (e1 - e0) / double(E - 1), sigma = 7 * delta;
  if (!(delta > 0)) throw std::invalid_argument("wks: eigenvalues span no energy range");
  const Eigen::ArrayXXd phi2 = eig.vectors.array().square();
  Eigen::MatrixXd W(eig.vectors.rows(), E);
  for (int j = 0; j < E; ++j) {
    const double e = e0 + j * delta;
    const Eigen::VectorXd g = (-(e - loglam).square() / (2 * sigma * sigma)).exp().matrix();
    W.col(j) = phi2.matrix() * g / g.sum();
  }
  return W;
}

// F  #F by 3, Xv  #V by cols
inline Eigen::MatrixXd vertex_to_face(const Eigen::MatrixXi& F, const Eigen::MatrixXd& Xv) {
  Eigen::MatrixXd Xf(F.rows(), Xv.cols());
  for (Eigen::Index f = 0; f < F.rows(); ++f) Xf.row(f) = (Xv.row(F(f, 0)) + Xv.row(F(f, 1)) + Xv.row(F(f, 2))) / 3.0;
  return Xf;
}

struct WksOptions {
  int k = 50;             // eigenpairs (non-zero ones)
  int energies = 16;      // E
  std::string cache_dir;  // empty: no cache
};

namespace detail {
constexpr char kWksMagic[8] = {'S', 'M', 'F', 'W', 'K', 'S', '1', '\0'};

inline bool read_wks_cache(const std::string& path, uint64_t hash, Eigen::Index rows, int k, int E, Eigen::MatrixXd& out) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  char magic[8];
  uint64_t h = 0;
  int64_t r = 0, c = 0, kk = 0;
  in.read(magic, 8).read(reinterpret_cast<char*>(&h), 8).read(reinterpret_cast<char*>(&r), 8).read(reinterpret_cast<char*>(&c), 8).read(reinterpret_cast<char*>(&kk), 8);
  if (!in || std::memcmp(magic, kWksMagic, 8) != 0 || h != hash || r != rows || c != E || kk != k) return false;
  out.resize(rows, E);
  in.read(reinterpret_cast<char*>(out.data()), std::streamsize(sizeof(double) * size_t(out.size())));
  uint64_t sum = 0, expected = 0;
  in.read(reinterpret_cast<char*>(&expected), 8);
  if (!in) return false;
  for (Eigen::Index i = 0; i < out.size(); ++i) {
    uint64_t b;
    std::memcpy(&b, out.data() + i, 8);
    sum = (sum ^ b) * 1099511628211ull;
  }
  return sum == expected && out.allFinite();
}

inline void write_wks_cache(const std::string& path, uint64_t hash, int k, const Eigen::MatrixXd& W) {
  write_file_atomic(path, [&](std::ostream& out) {
    const int64_t r = W.rows(), c = W.cols(), kk = k;
    out.write(kWksMagic, 8).write(reinterpret_cast<const char*>(&hash), 8).write(reinterpret_cast<const char*>(&r), 8);
    out.write(reinterpret_cast<const char*>(&c), 8).write(reinterpret_cast<const char*>(&kk), 8);
    out.write(reinterpret_cast<const char*>(W.data()), std::streamsize(sizeof(double) * size_t(W.size())));
    uint64_t sum = 0;
    for (Eigen::Index i = 0; i < W.size(); ++i) {
      uint64_t b;
      std::memcpy(&b, W.data() + i, 8);
      sum = (sum ^ b) * 1099511628211ull;
    }
    out.write(reinterpret_cast<const char*>(&sum), 8);
  });
}
}  // namespace detail

// Path of the cache file face_wks uses for this mesh and options.
inline std::string wks_cache_path(const Mesh& mesh, const WksOptions& opt) {
  char name[96];
  std::snprintf(name, sizeof(name), "wks_%016llx_k%d_e%d.bin", static_cast<unsigned long long>(mesh_hash(mesh)), opt.k, opt.energies);
  return (std::filesystem::path(opt.cache_dir) / name).string();
}

inline Eigen::MatrixXd face_wks(const Mesh& mesh, const WksOptions& opt = {}) {
  const uint64_t hash = mesh_hash(mesh);
  std::string path;
  Eigen::MatrixXd W;
  if (!opt.cache_dir.empty()) {
    path = wks_cache_path(mesh, opt);
    if (detail::read_wks_cache(path, hash, mesh.F.rows(), opt.k, opt.energies, W)) return W;
  }
  const double area = face_areas(mesh.V, mesh.F).sum();
  if (!(area > 0)) throw std::invalid_argument("face_wks: mesh has no area");
  const Eigen::MatrixXd V = (mesh.V.rowwise() - mesh.V.colwise().mean()) / std::sqrt(area);
  W = vertex_to_face(mesh.F, wks(laplace_eigenpairs(V, mesh.F, opt.k), opt.energies));
  if (!path.empty()) {
    std::filesystem::create_directories(opt.cache_dir);
    detail::write_wks_cache(path, hash, opt.k, W);
  }
  return W;
}

}  // namespace smf
