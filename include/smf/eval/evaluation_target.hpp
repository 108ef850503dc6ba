#pragma once
// A mesh made ready to be evaluated on: validated once (as inference validates it), its annotation
// renumbered onto the validated faces, and the map that brings ground-truth frames, given in the
// file's vertex order, into the validated one.
//   EvaluationTarget t = make_evaluation_target(name, mesh, annotation);
//   Eigen::MatrixXd Y = target_frame(t, X, where);   X #V(file) by 3 -> #V(validated) by 3
#include <Eigen/Core>
#include <stdexcept>
#include <string>
#include <vector>

#include "smf/data/keypoints/keypoint_annotation.hpp"
#include "smf/geom/metrics.hpp"
#include "smf/geom/validate_mesh.hpp"

namespace smf {

struct EvaluationTarget {
  std::string name;
  Mesh rest;                       // validated
  KeypointAnnotation annotation;   // of the validated faces
  std::vector<int> vertex_map;     // file vertex -> validated vertex (-1 dropped); empty: identity
  double cm = 1;                   // centimetre_scale(rest): target units -> cm at 1.7 m
};

// name  names the mesh in messages; mesh and annotation as the file holds them.
inline EvaluationTarget make_evaluation_target(const std::string& name, const Mesh& mesh, const KeypointAnnotation& annotation) {
  ValidateOptions quiet;
  quiet.quiet = true;
  MeshReport report;
  EvaluationTarget t;
  t.name = name;
  t.rest = validate_mesh(mesh, name, &report, quiet);
  t.annotation = renumber_annotation(annotation, report.dropped_faces, int(mesh.F.rows()), name);
  if (report.dropped_vertices > 0) t.vertex_map = report.vertex_map;
  t.cm = centimetre_scale(t.rest);
  return t;
}

// A ground-truth frame X (the file's vertex order) in the validated order; where names the frame's
// source in the error when its vertex count is not the file's.
inline Eigen::MatrixXd target_frame(const EvaluationTarget& t, const Eigen::MatrixXd& X, const std::string& where) {
  const Eigen::Index expected = t.vertex_map.empty() ? t.rest.V.rows() : Eigen::Index(t.vertex_map.size());
  if (X.rows() != expected || X.cols() != 3)
    throw std::runtime_error(where + ": a frame is " + std::to_string(X.rows()) + " by " + std::to_string(X.cols()) + ", the rest mesh has " +
                             std::to_string(expected) + " vertices");
  if (t.vertex_map.empty()) return X;
  Eigen::MatrixXd Y(t.rest.V.rows(), 3);
  for (size_t i = 0; i < t.vertex_map.size(); ++i)
    if (t.vertex_map[i] >= 0) Y.row(t.vertex_map[i]) = X.row(Eigen::Index(i));
  return Y;
}

}  // namespace smf
