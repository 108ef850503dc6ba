#pragma once
// mesh_hash(mesh) -> 64-bit FNV-1a hash of the sizes, the vertex coordinates' bytes and the face
// indices: the key of per-mesh caches (WKS). Any change of position or connectivity changes it.
#include <cstdint>
#include <cstring>

#include "smf/geom/mesh.hpp"

namespace smf {

inline uint64_t mesh_hash(const Mesh& m) {
  uint64_t h = 1469598103934665603ull;
  auto eat = [&](const void* p, size_t n) {
    const unsigned char* b = static_cast<const unsigned char*>(p);
    for (size_t i = 0; i < n; ++i) h = (h ^ b[i]) * 1099511628211ull;
  };
  const int64_t sizes[4] = {m.V.rows(), m.V.cols(), m.F.rows(), m.F.cols()};
  eat(sizes, sizeof(sizes));
  for (Eigen::Index i = 0; i < m.V.size(); ++i) {
    double x = m.V.data()[i] == 0.0 ? 0.0 : m.V.data()[i];  // -0 and +0 hash alike
    eat(&x, sizeof(x));
  }
  for (Eigen::Index i = 0; i < m.F.size(); ++i) {
    int32_t f = m.F.data()[i];
    eat(&f, sizeof(f));
  }
  return h;
}

}  // namespace smf
