#pragma once
// Edge-collapse decimation of a closed manifold mesh, cheapest edges first: cost = quadric error
// of the collapsed point (Garland-Heckbert, unit face planes) plus a randomly weighted squared
// length (keeps triangles regular, and varies the triangulation). A collapse may not give up more
// than a bound of the surface's extent (the input vertices merged into its two ends, their
// distance to the faces around the new point), which keeps tips and thin parts.
// A collapse is done only when it keeps the mesh manifold (the link condition), flips no face
// and makes none degenerate, so a watertight manifold input stays one. Randomizing the order
// gives irregular, per-character triangulations.
#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <queue>
#include <stdexcept>
#include <vector>

#include "smf/io/rng.hpp"
#include "smf/geom/mesh.hpp"
#include "smf/geom/mesh_of_faces.hpp"
#include "smf/geom/point_triangle_distance.hpp"

namespace smf {

// mesh          closed manifold triangle mesh
// target_faces  stop at or below this many faces (or when no legal collapse is left)
// seed, jitter  edge cost = quadric + 0.05 length^2 (1 + jitter u), u uniform in [0, 1) from seed
// place         new position of a collapsed edge from its midpoint (e.g. a projection onto the
//               surface the mesh samples); identity when empty
inline Mesh decimate(const Mesh& mesh, int target_faces, uint64_t seed, double jitter = 1.0,
                     const std::function<Eigen::Vector3d(const Eigen::Vector3d&)>& place = {}) {
  const int nv = mesh.num_vertices(), nf = mesh.num_faces();
  std::vector<Eigen::Vector3d> X(static_cast<size_t>(nv));
  for (int v = 0; v < nv; ++v) X[size_t(v)] = mesh.V.row(v).transpose();
  std::vector<std::array<int, 3>> F(static_cast<size_t>(nf));
  std::vector<std::vector<int>> vf(static_cast<size_t>(nv));  // faces around each vertex (alive ones filtered lazily)
  for (int f = 0; f < nf; ++f) {
    for (int c = 0; c < 3; ++c) {
      const int v = mesh.F(f, c);
      if (v < 0 || v >= nv) throw std::invalid_argument("decimate: face " + std::to_string(f) + " has an out-of-range index");
      F[size_t(f)][size_t(c)] = v;
      vf[size_t(v)].push_back(f);
    }
  }
  std::vector<char> face_alive(static_cast<size_t>(nf), 1), vert_alive(static_cast<size_t>(nv), 1);
  std::vector<uint32_t> version(static_cast<size_t>(nv), 0);
  // Per-vertex quadrics: sum of (n.x - n.x0)^2 over the planes of its faces.
  std::vector<Eigen::Matrix4d> Q(static_cast<size_t>(nv), Eigen::Matrix4d::Zero());
  for (int f = 0; f < nf; ++f) {
    const Eigen::Vector3d& x0 = X[size_t(F[size_t(f)][0])];
    Eigen::Vector3d n = (X[size_t(F[size_t(f)][1])] - x0).cross(X[size_t(F[size_t(f)][2])] - x0);
    if (n.norm() == 0) continue;
    n.normalize();
    const Eigen::Vector4d pl(n.x(), n.y(), n.z(), -n.dot(x0));
    for (int v : F[size_t(f)]) Q[size_t(v)] += pl * pl.transpose();
  }
  auto quadric = [&](int a, int b, const Eigen::Vector3d& p) {
    const Eigen::Vector4d h(p.x(), p.y(), p.z(), 1.0);
    return std::max(0.0, h.dot((Q[size_t(a)] + Q[size_t(b)]) * h));
  };
  // The input vertices each vertex stands for, and the largest squared distance of those of a
  // and b to the faces around p after collapsing (a, b) to p: the extent the collapse gives up.
  std::vector<std::vector<int>> members(static_cast<size_t>(nv));
  for (int v = 0; v < nv; ++v) members[size_t(v)] = {v};
  std::vector<std::array<Eigen::Vector3d, 3>> around;  // reused by every candidate collapse
  auto lost_extent = [&](int a, int b, const Eigen::Vector3d& p) {
    around.clear();
    for (int v : {a, b})
      for (int f : vf[size_t(v)]) {
        if (!face_alive[size_t(f)]) continue;
        const auto& t = F[size_t(f)];
        if (std::count(t.begin(), t.end(), a) && std::count(t.begin(), t.end(), b)) continue;  // removed by the collapse
        std::array<Eigen::Vector3d, 3> q;
        for (int c = 0; c < 3; ++c) q[size_t(c)] = t[size_t(c)] == a || t[size_t(c)] == b ? p : X[size_t(t[size_t(c)])];
        around.push_back(q);
      }
    double worst = 0;
    for (int v : {a, b})
      for (int m : members[size_t(v)]) {
        const Eigen::Vector3d x = mesh.V.row(m).transpose();
        double best = (x - p).squaredNorm();
        for (const auto& q : around) best = std::min(best, point_triangle_squared_distance(x, q[0], q[1], q[2]));
        worst = std::max(worst, best);
      }
    return worst;
  };
  Rng rng(seed);
  struct Item {
    double cost;
    int a, b;
    uint32_t va, vb;
    bool operator<(const Item& o) const { return cost > o.cost; }  // min-heap
  };
  std::priority_queue<Item> heap;
  auto push_edges_of = [&](int a) {
    for (int f : vf[size_t(a)]) {
      if (!face_alive[size_t(f)]) continue;
      for (int c = 0; c < 3; ++c) {
        const int b = F[size_t(f)][size_t(c)];
        if (b == a) continue;
        const Eigen::Vector3d mid = 0.5 * (X[size_t(a)] + X[size_t(b)]);
        const double cost = quadric(a, b, mid) + 0.05 * (X[size_t(a)] - X[size_t(b)]).squaredNorm() * (1.0 + jitter * rng.uniform());
        heap.push({cost, a, b, version[size_t(a)], version[size_t(b)]});
      }
    }
  };
  // Quality thresholds, relaxed pass by pass when the strict ones stall above the target:
  // minimum cosine between a face's normal before and after, minimum area / longest edge^2, and
  // the most extent a collapse may give up (of the mesh's largest side). Without the last, a thin
  // part's tip is among the cheapest collapses once the mesh is coarse (its few unit planes cost
  // little) and hands and feet wear away: 2.6 cm of each extremity of a 1.7 m human at 1500 faces
  // on average, 8.6 at worst (eval/probes/decimation_tips.cpp; with it 0.1 and 0.7).
  const double min_cos[4] = {0.5, 0.2, 0.0, 0.0}, min_shape[4] = {0.05, 0.02, 0.005, 0.005};
  const double size = (mesh.V.colwise().maxCoeff() - mesh.V.colwise().minCoeff()).maxCoeff();
  const double max_extent[4] = {0.005 * size, 0.01 * size, 0.02 * size, std::numeric_limits<double>::infinity()};
  int faces_left = nf;
  for (int pass = 0; pass < 4 && faces_left > target_faces; ++pass) {
  heap = {};
  for (int v = 0; v < nv; ++v)
    if (vert_alive[size_t(v)]) push_edges_of(v);

  auto normal = [&](const std::array<int, 3>& t, int moved, const Eigen::Vector3d& p) {
    auto pos = [&](int v) { return v == moved ? p : X[size_t(v)]; };
    return Eigen::Vector3d((pos(t[1]) - pos(t[0])).cross(pos(t[2]) - pos(t[0])));
  };
  auto neighbours = [&](int a) {
    std::vector<int> n;
    for (int f : vf[size_t(a)])
      if (face_alive[size_t(f)])
        for (int v : F[size_t(f)])
          if (v != a) n.push_back(v);
    std::sort(n.begin(), n.end());
    n.erase(std::unique(n.begin(), n.end()), n.end());
    return n;
  };
  while (faces_left > target_faces && !heap.empty()) {
    const Item it = heap.top();
    heap.pop();
    const int a = it.a, b = it.b;
    if (!vert_alive[size_t(a)] || !vert_alive[size_t(b)] || version[size_t(a)] != it.va || version[size_t(b)] != it.vb) continue;
    // Faces on the edge, and the link condition.
    std::vector<int> shared;
    for (int f : vf[size_t(a)])
      if (face_alive[size_t(f)] && std::find(F[size_t(f)].begin(), F[size_t(f)].end(), b) != F[size_t(f)].end()) shared.push_back(f);
    if (shared.size() != 2) continue;
    const std::vector<int> na = neighbours(a), nb = neighbours(b);
    std::vector<int> common;
    std::set_intersection(na.begin(), na.end(), nb.begin(), nb.end(), std::back_inserter(common));
    if (common.size() != 2) continue;
    // ... and the edge between the two opposite vertices must not be in both links (a face
    // (a, c, d) and a face (b, c, d) would collapse onto each other).
    auto has_face_with = [&](int v, int c, int d) {
      for (int f : vf[size_t(v)])
        if (face_alive[size_t(f)] && std::count(F[size_t(f)].begin(), F[size_t(f)].end(), c) && std::count(F[size_t(f)].begin(), F[size_t(f)].end(), d))
          return true;
      return false;
    };
    if (has_face_with(a, common[0], common[1]) && has_face_with(b, common[0], common[1])) continue;
    if (faces_left <= 4 + 2) break;  // never collapse towards a tetrahedron or below
    Eigen::Vector3d p = 0.5 * (X[size_t(a)] + X[size_t(b)]);
    if (place) p = place(p);
    // No flipped or degenerate face among those that survive around a and b.
    bool ok = true;
    double scale = (X[size_t(a)] - X[size_t(b)]).squaredNorm();
    for (int v : {a, b}) {
      for (int f : vf[size_t(v)]) {
        if (!ok) break;
        if (!face_alive[size_t(f)] || f == shared[0] || f == shared[1]) continue;
        const Eigen::Vector3d n0 = normal(F[size_t(f)], -1, p);
        const Eigen::Vector3d n1 = normal(F[size_t(f)], v, p);
        const double l1 = n1.norm();
        if (l1 < 1e-6 * scale || n1.dot(n0) <= min_cos[pass] * l1 * n0.norm()) ok = false;
        // keep triangles from getting needle-thin: area / (longest edge)^2 bounded below
        std::array<Eigen::Vector3d, 3> q;
        for (int c = 0; c < 3; ++c) q[size_t(c)] = F[size_t(f)][size_t(c)] == v ? p : X[size_t(F[size_t(f)][size_t(c)])];
        const double e2 = std::max({(q[0] - q[1]).squaredNorm(), (q[1] - q[2]).squaredNorm(), (q[2] - q[0]).squaredNorm()});
        if (l1 < min_shape[pass] * e2) ok = false;
      }
    }
    if (!ok || lost_extent(a, b, p) > max_extent[pass] * max_extent[pass]) continue;
    // Collapse b into a.
    for (int f : shared) face_alive[size_t(f)] = 0;
    faces_left -= 2;
    for (int f : vf[size_t(b)]) {
      if (!face_alive[size_t(f)]) continue;
      for (int& v : F[size_t(f)])
        if (v == b) v = a;
      vf[size_t(a)].push_back(f);
    }
    vert_alive[size_t(b)] = 0;
    Q[size_t(a)] += Q[size_t(b)];
    members[size_t(a)].insert(members[size_t(a)].end(), members[size_t(b)].begin(), members[size_t(b)].end());
    X[size_t(a)] = p;
    vf[size_t(a)].erase(std::remove_if(vf[size_t(a)].begin(), vf[size_t(a)].end(), [&](int f) { return !face_alive[size_t(f)]; }),
                        vf[size_t(a)].end());
    // Only edges at a changed length; others keep their heap entries (legality is checked on pop).
    ++version[size_t(a)];
    push_edges_of(a);
  }
  }
  // Compact.
  Mesh all;
  all.V.resize(nv, 3);
  all.F.resize(nf, 3);
  std::vector<int> alive;
  for (int v = 0; v < nv; ++v) all.V.row(v) = X[size_t(v)].transpose();
  for (int f = 0; f < nf; ++f) {
    for (int c = 0; c < 3; ++c) all.F(f, c) = F[size_t(f)][size_t(c)];
    if (face_alive[size_t(f)]) alive.push_back(f);
  }
  return mesh_of_faces(all, alive, VertexOrder::first_use);
}

}  // namespace smf
