#pragma once
// validate_mesh(mesh, source, &report) -> a clean copy of the mesh, or throws.
//   Errors (std::invalid_argument naming `source` and the face or vertex, plus `lines` when given):
//     not #V by 3 / #F by 3, empty mesh, vertex index out of range, NaN or Inf coordinates, no
//     face left after dropping.
//   Repairs (warnings in report.warnings, also passed to smf::warn unless quiet):
//     degenerate faces are dropped: an index repeated in the face (real files have polygons that
//     revisit a corner), or zero area (<= 1e-14 diag^2, diag = bounding-box diagonal); the
//     warning names the first one (face and line);
//     vertices in no face are dropped, report.vertex_map maps old -> new index (-1: dropped);
//     consistently wound components of negative volume that are closed or nearly so (see
//     orient_outward.hpp) are flipped outward.
//   Reported: number of components, edges with inconsistent winding (not repaired).
#include <Eigen/Core>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "smf/geom/connected_components.hpp"
#include "smf/geom/face_normals.hpp"
#include "smf/geom/mesh.hpp"
#include "smf/geom/mesh_of_faces.hpp"
#include "smf/geom/orient_outward.hpp"
#include "smf/io/warning.hpp"

namespace smf {

struct MeshReport {
  std::vector<int> dropped_faces;     // indices (in the input) of degenerate faces removed
  std::vector<int> vertex_map;        // input vertex -> output vertex, -1 when dropped
  int dropped_vertices = 0;           // unreferenced vertices removed
  int num_components = 0;
  int inconsistent_edges = 0;         // edges wound the same way by two faces (not repaired)
  std::vector<int> flipped_components;
  std::vector<std::string> warnings;
};

struct ValidateOptions {
  bool quiet = false;                     // no warnings through smf::warn (io/warning.hpp)
  const std::vector<int>* lines = nullptr;  // source line of each face, for messages (OBJ)
};

inline Mesh validate_mesh(const Mesh& in, const std::string& source, MeshReport* report = nullptr, ValidateOptions opt = {}) {
  auto face_name = [&](Eigen::Index f) {
    std::string s = source + ": face " + std::to_string(f);
    if (opt.lines && size_t(f) < opt.lines->size()) s += " (line " + std::to_string((*opt.lines)[size_t(f)]) + ")";
    return s;
  };
  MeshReport rep;
  auto warn = [&](const std::string& w) {
    rep.warnings.push_back(w);
    if (!opt.quiet) smf::warn(w);
  };
  if (in.V.rows() == 0 || in.F.rows() == 0)
    throw std::invalid_argument(source + ": empty mesh (" + std::to_string(in.V.rows()) + " vertices, " + std::to_string(in.F.rows()) + " faces)");
  if (in.V.cols() != 3 || in.F.cols() != 3)
    throw std::invalid_argument(source + ": expected #V by 3 vertices and #F by 3 faces, got " + std::to_string(in.V.rows()) + " by " +
                                std::to_string(in.V.cols()) + " and " + std::to_string(in.F.rows()) + " by " + std::to_string(in.F.cols()));
  const Eigen::Index nv = in.V.rows();
  for (Eigen::Index v = 0; v < nv; ++v)
    if (!in.V.row(v).allFinite()) throw std::invalid_argument(source + ": vertex " + std::to_string(v) + " has a NaN or Inf coordinate");
  for (Eigen::Index f = 0; f < in.F.rows(); ++f) {
    for (int k = 0; k < 3; ++k)
      if (in.F(f, k) < 0 || in.F(f, k) >= nv)
        throw std::invalid_argument(face_name(f) + ": vertex index " + std::to_string(in.F(f, k)) + " out of range [0, " + std::to_string(nv) + ")");
  }
  // Zero-area faces, relative to the mesh size.
  const double diag = (in.V.colwise().maxCoeff() - in.V.colwise().minCoeff()).norm();
  const Eigen::VectorXd dbl_area = face_area_vectors(in.V, in.F).rowwise().norm();
  std::vector<int> keep;
  int repeated = 0;
  std::string first;
  for (Eigen::Index f = 0; f < in.F.rows(); ++f) {
    const bool rep_index = in.F(f, 0) == in.F(f, 1) || in.F(f, 1) == in.F(f, 2) || in.F(f, 0) == in.F(f, 2);
    if (rep_index || dbl_area[f] <= 2e-14 * diag * diag) {
      if (rep.dropped_faces.empty())
        first = face_name(f) + (rep_index ? " repeats a vertex index (" + std::to_string(in.F(f, 0)) + " " + std::to_string(in.F(f, 1)) + " " +
                                                std::to_string(in.F(f, 2)) + ")"
                                          : " has zero area");
      repeated += rep_index;
      rep.dropped_faces.push_back(int(f));
    } else {
      keep.push_back(int(f));
    }
  }
  if (keep.empty()) throw std::invalid_argument(source + ": every face is degenerate (zero area or a repeated index), e.g. " + first);
  if (!rep.dropped_faces.empty())
    warn(source + ": dropped " + std::to_string(rep.dropped_faces.size()) + " degenerate face(s) (" + std::to_string(repeated) +
         " with a repeated index, the others of zero area); first: " + first);
  // Unreferenced vertices.
  Mesh out = mesh_of_faces(in, keep, VertexOrder::input, &rep.vertex_map);
  rep.dropped_vertices = int(nv) - out.num_vertices();
  if (rep.dropped_vertices > 0) warn(source + ": dropped " + std::to_string(rep.dropped_vertices) + " vertex(es) in no face");
  // Winding.
  Components comps = connected_components(out.F, out.V.rows());
  rep.num_components = comps.count;
  for (const auto& o : orientation(out.V, out.F, comps)) rep.inconsistent_edges += o.inconsistent_edges;
  if (rep.inconsistent_edges > 0)
    warn(source + ": " + std::to_string(rep.inconsistent_edges) + " edge(s) with inconsistent winding or in more than two faces");
  rep.flipped_components = orient_outward(out.V, out.F, comps);
  if (!rep.flipped_components.empty())
    warn(source + ": flipped " + std::to_string(rep.flipped_components.size()) + " closed component(s) wound inward");
  if (report) *report = std::move(rep);
  return out;
}

}  // namespace smf
