#pragma once
// body_faces(V, F) -> the faces of a character's body, for reading its skeleton from the geometry:
// its largest component (by area) and every other component that is a part of the body modelled
// apart (a head, a hand): one that touches the body (a vertex within kBodyTouch of the body's
// height from one of its vertices), has kBodyPartArea of its area or more and is no sheet (its
// vertices span kBodyPartThickness of the height or more along every direction). Left out: wings
// and capes as sheets, hair strands and buttons too small, a hat or glasses that float off the
// body. Their extremities were taken for hands and a head (faerie.md2: two wings, hair pieces).
// Returns the face indices in increasing order.
#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <vector>

#include "smf/geom/connected_components.hpp"
#include "smf/geom/face_areas.hpp"

namespace smf {

constexpr double kBodyTouch = 0.01, kBodyPartArea = 0.01, kBodyPartThickness = 0.02;

// V  #V by 3 vertices, F  #F by 3 faces
inline std::vector<int> body_faces(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F) {
  const Components c = connected_components(F, V.rows());
  if (c.count == 0) return {};
  const Eigen::VectorXd A = face_areas(V, F);
  std::vector<double> area(size_t(c.count), 0);
  std::vector<std::vector<int>> members(size_t(c.count));  // each component's vertices
  for (Eigen::Index f = 0; f < F.rows(); ++f) area[size_t(c.face[f])] += A[f];
  for (Eigen::Index v = 0; v < V.rows(); ++v)
    if (c.vertex[v] >= 0) members[size_t(c.vertex[v])].push_back(int(v));
  const int body = int(std::max_element(area.begin(), area.end()) - area.begin());
  std::vector<char> keep(size_t(c.count), 0);
  keep[size_t(body)] = 1;
  const std::vector<int>& core = members[size_t(body)];
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (int v : core) lo = std::min(lo, V(v, 1)), hi = std::max(hi, V(v, 1));
  const double height = hi - lo, touch = std::max(kBodyTouch * height, 1e-12);
  // the body's vertices in cells of the touching distance: a part's vertex looks in 27 cells
  const Eigen::RowVector3d origin = V.row(core[0]);
  auto cell = [&](const Eigen::RowVector3d& p, int dx, int dy, int dz) {
    auto at = [&](int axis) { return (long long)std::clamp(std::floor((p[axis] - origin[axis]) / touch), -1e15, 1e15); };
    return std::array<long long, 3>{at(0) + dx, at(1) + dy, at(2) + dz};
  };
  std::map<std::array<long long, 3>, std::vector<int>> grid;
  for (int v : core) grid[cell(V.row(v), 0, 0, 0)].push_back(v);
  auto near_body = [&](const Eigen::RowVector3d& p) {
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          const auto it = grid.find(cell(p, dx, dy, dz));
          if (it != grid.end())
            for (int v : it->second)
              if ((V.row(v) - p).norm() <= touch) return true;
        }
    return false;
  };
  for (int k = 0; k < c.count; ++k) {
    if (k == body || area[size_t(k)] < kBodyPartArea * area[size_t(body)]) continue;
    // its thinnest extent: along the smallest principal axis of its vertices
    const std::vector<int>& mine = members[size_t(k)];
    Eigen::MatrixXd P(mine.size(), 3);
    for (size_t i = 0; i < mine.size(); ++i) P.row(Eigen::Index(i)) = V.row(mine[i]);
    const Eigen::MatrixXd Q = P.rowwise() - P.colwise().mean();
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(Q.transpose() * Q);
    const Eigen::VectorXd along = Q * eig.eigenvectors().col(0);  // eigenvalues ascending
    if (along.maxCoeff() - along.minCoeff() < kBodyPartThickness * height) continue;
    keep[size_t(k)] = std::any_of(mine.begin(), mine.end(), [&](int v) { return near_body(V.row(v)); });
  }
  std::vector<int> faces;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    if (keep[size_t(c.face[f])]) faces.push_back(int(f));
  return faces;
}

}  // namespace smf
