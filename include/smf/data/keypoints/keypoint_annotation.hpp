#pragma once
// Keypoints on any mesh: an annotation lists, per keypoint, a set of faces; the keypoint is the
// mean centroid of those faces in every frame (as in the paper, keypoints are always extracted
// from the mesh). On disk: JSON {"pelvis": [face indices], "left_hip": [...], ...}, all 22 names.
#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "smf/io/read_json.hpp"
#include "smf/io/atomic_file.hpp"
#include "smf/data/keypoints/keypoints.hpp"
#include "smf/geom/face_centroids.hpp"
#include "smf/geom/mesh.hpp"

namespace smf {

struct KeypointAnnotation {
  std::array<std::vector<int>, kNumKeypoints> faces;  // per keypoint, face indices (non-empty)
};

// Check every keypoint has at least one face and all indices are in [0, num_faces).
// `source` names the file (or object) in the message.
inline void validate_keypoint_annotation(const KeypointAnnotation& a, int num_faces, const std::string& source) {
  for (int k = 0; k < kNumKeypoints; ++k) {
    const auto& fs = a.faces[size_t(k)];
    const std::string& name = keypoint_names()[size_t(k)];
    if (fs.empty()) throw std::runtime_error(source + ": keypoint '" + name + "' has no faces");
    for (size_t i = 0; i < fs.size(); ++i)
      if (fs[i] < 0 || (num_faces >= 0 && fs[i] >= num_faces))
        throw std::runtime_error(source + ": keypoint '" + name + "' entry " + std::to_string(i) + ": face " +
                                 std::to_string(fs[i]) + " out of range [0, " + std::to_string(num_faces) + ")");
  }
}

// From a parsed JSON object. num_faces < 0 skips the range check.
inline KeypointAnnotation keypoint_annotation_from_json(const nlohmann::json& j, int num_faces = -1,
                                                        const std::string& source = "keypoint annotation") {
  if (!j.is_object()) throw std::runtime_error(source + ": expected a JSON object {keypoint name: [face indices]}");
  KeypointAnnotation a;
  std::array<bool, kNumKeypoints> seen{};
  for (auto it = j.begin(); it != j.end(); ++it) {
    const int k = find_keypoint(it.key());
    if (k < 0) throw std::runtime_error(source + ": unknown keypoint name '" + it.key() + "'");
    if (!it.value().is_array()) throw std::runtime_error(source + ": keypoint '" + it.key() + "' is not a list of face indices");
    for (size_t i = 0; i < it.value().size(); ++i) {
      const auto& v = it.value()[i];
      if (!v.is_number_integer())
        throw std::runtime_error(source + ": keypoint '" + it.key() + "' entry " + std::to_string(i) + " is not an integer");
      a.faces[size_t(k)].push_back(v.get<int>());
    }
    seen[size_t(k)] = true;
  }
  for (int k = 0; k < kNumKeypoints; ++k)
    if (!seen[size_t(k)]) throw std::runtime_error(source + ": keypoint '" + keypoint_names()[size_t(k)] + "' is missing");
  validate_keypoint_annotation(a, num_faces, source);
  return a;
}

// As a JSON object (e.g. to embed in a sequence's meta.json).
inline nlohmann::json to_json(const KeypointAnnotation& a) {
  nlohmann::json j = nlohmann::json::object();
  for (int k = 0; k < kNumKeypoints; ++k) j[keypoint_names()[size_t(k)]] = a.faces[size_t(k)];
  return j;
}

inline KeypointAnnotation read_keypoint_annotation(const std::string& path, int num_faces = -1) {
  const nlohmann::json j = read_json_file(path, "keypoint annotation");
  return keypoint_annotation_from_json(j, num_faces, path);
}

// Written in SMPL order, one keypoint per line, atomically.
inline void write_keypoint_annotation(const std::string& path, const KeypointAnnotation& a) {
  validate_keypoint_annotation(a, -1, path);
  write_file_atomic(path, [&](std::ostream& out) {
    out << "{\n";
    for (int k = 0; k < kNumKeypoints; ++k)
      out << "  \"" << keypoint_names()[size_t(k)] << "\": " << nlohmann::json(a.faces[size_t(k)]).dump()
          << (k + 1 < kNumKeypoints ? ",\n" : "\n");
    out << "}\n";
  });
}

namespace annotation_detail {
// One face's centroid (keypoint_positions needs only the annotated faces, not face_centroids' all).
inline Eigen::RowVector3d centroid(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, int f) {
  return (V.row(F(f, 0)) + V.row(F(f, 1)) + V.row(F(f, 2))) / 3.0;
}
}  // namespace annotation_detail

// V  #V by 3 vertex positions of one frame
// F  #F by 3 faces
// returns 22 by 3 keypoint positions
inline Eigen::MatrixXd keypoint_positions(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                                          const KeypointAnnotation& a) {
  if (V.cols() != 3 || F.cols() != 3) throw std::invalid_argument("keypoint_positions: V and F must have 3 columns");
  validate_keypoint_annotation(a, int(F.rows()), "keypoint_positions");
  Eigen::MatrixXd P(kNumKeypoints, 3);
  for (int k = 0; k < kNumKeypoints; ++k) {
    Eigen::RowVector3d s = Eigen::RowVector3d::Zero();
    for (int f : a.faces[size_t(k)]) {
      for (int c = 0; c < 3; ++c)
        if (F(f, c) < 0 || F(f, c) >= V.rows())
          throw std::invalid_argument("keypoint_positions: face " + std::to_string(f) + " has vertex index " +
                                      std::to_string(F(f, c)) + " outside [0, " + std::to_string(V.rows()) + ")");
      s += annotation_detail::centroid(V, F, f);
    }
    P.row(k) = s / double(a.faces[size_t(k)].size());
  }
  return P;
}

inline Eigen::MatrixXd keypoint_positions(const Mesh& mesh, const KeypointAnnotation& a) {
  return keypoint_positions(mesh.V, mesh.F, a);
}

// frames  T poses (#V by 3 each) of the mesh with faces F
// returns T by 66 keypoint sequence (row t = keypoints of frame t, see keypoints.hpp)
inline Eigen::MatrixXd keypoint_sequence(const std::vector<Eigen::MatrixXd>& frames, const Eigen::MatrixXi& F,
                                         const KeypointAnnotation& a) {
  Eigen::MatrixXd S(Eigen::Index(frames.size()), 3 * kNumKeypoints);
  for (size_t t = 0; t < frames.size(); ++t) {
    const Eigen::MatrixXd P = keypoint_positions(frames[t], F, a);
    for (int k = 0; k < kNumKeypoints; ++k) S.block<1, 3>(Eigen::Index(t), 3 * k) = P.row(k);
  }
  return S;
}

// Build an annotation from 3D joint positions on the rest mesh: each keypoint gets the faces
// whose centroid lies within its radius of its joint, or the nearest face when none does. Joints
// usually sit inside the body, so a radius a little above the local half-thickness gives a
// ring of faces whose mean centroid stays near the joint.
// V       #V by 3 rest vertices
// F       #F by 3 faces
// joints  22 by 3 joint positions in SMPL order
// radii   per keypoint search radius
inline KeypointAnnotation annotation_from_joints(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                                                 const Eigen::MatrixXd& joints,
                                                 const std::array<double, kNumKeypoints>& radii) {
  if (joints.rows() != kNumKeypoints || joints.cols() != 3)
    throw std::invalid_argument("annotation_from_joints: joints must be 22 by 3, got " + std::to_string(joints.rows()) +
                                " by " + std::to_string(joints.cols()));
  if (F.rows() == 0) throw std::invalid_argument("annotation_from_joints: mesh has no faces");
  for (int k = 0; k < kNumKeypoints; ++k)
    if (!(radii[size_t(k)] >= 0))
      throw std::invalid_argument("annotation_from_joints: radius of '" + keypoint_names()[size_t(k)] + "' must be >= 0");
  const Eigen::MatrixXd C = face_centroids(V, F);
  KeypointAnnotation a;
  for (int k = 0; k < kNumKeypoints; ++k) {
    const Eigen::RowVector3d j = joints.row(k);
    const double r = radii[size_t(k)];
    Eigen::Index nearest = 0;
    const Eigen::VectorXd d2 = (C.rowwise() - j).rowwise().squaredNorm();
    d2.minCoeff(&nearest);
    for (int f = 0; f < F.rows(); ++f)
      if (d2(f) <= r * r) a.faces[size_t(k)].push_back(f);
    if (a.faces[size_t(k)].empty()) a.faces[size_t(k)].push_back(int(nearest));
  }
  return a;
}

// The radius rule of the generated characters (character_annotation) and of auto_annotate_humanoid:
// each joint's radius is `scale` (kDepthRadiusScale there) x its depth (its distance to the nearest
// vertex; of those marked in `used` when it is not empty) plus `pad`, so the faces it takes ring a
// limb or cap the back.
// V       #V by 3 vertices
// joints  22 by 3 joint positions
// used    #V flags, or empty for every vertex
constexpr double kDepthRadiusScale = 1.35;
inline std::array<double, kNumKeypoints> depth_radii(const Eigen::MatrixXd& V, const Eigen::MatrixXd& joints, double scale, double pad,
                                                     const std::vector<char>& used = {}) {
  if (joints.rows() != kNumKeypoints || joints.cols() != 3)
    throw std::invalid_argument("depth_radii: joints must be 22 by 3, got " + std::to_string(joints.rows()) + " by " + std::to_string(joints.cols()));
  if (!used.empty() && used.size() != size_t(V.rows()))
    throw std::invalid_argument("depth_radii: " + std::to_string(used.size()) + " vertex flags for " + std::to_string(V.rows()) + " vertices");
  std::array<double, kNumKeypoints> radii;
  for (int k = 0; k < kNumKeypoints; ++k) {
    double depth2 = std::numeric_limits<double>::infinity();
    for (Eigen::Index v = 0; v < V.rows(); ++v)
      if (used.empty() || used[size_t(v)]) depth2 = std::min(depth2, (V.row(v) - joints.row(k)).squaredNorm());
    if (!std::isfinite(depth2)) throw std::invalid_argument("depth_radii: no vertex to measure a depth from");
    radii[size_t(k)] = scale * std::sqrt(depth2) + pad;
  }
  return radii;
}

// The same radius for every keypoint.
inline KeypointAnnotation annotation_from_joints(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                                                 const Eigen::MatrixXd& joints, double radius) {
  std::array<double, kNumKeypoints> radii;
  radii.fill(radius);
  return annotation_from_joints(V, F, joints, radii);
}

// Keep, of each keypoint's faces, those that move with it over an animation: a face stays when its
// centroid's distance to the keypoint's core face (the face nearest the joint at rest) changes by at
// most `tolerance` in every frame. At rest two parts that touch (legs pressed together, hair lying
// on the back) fall within one radius and part once the character moves; the keypoint, their mean,
// would then float between them. The core face always stays.
// a        annotation of the rest mesh frames[0]
// joints   22 by 3 joint positions the annotation was made from
// frames   T poses (#V by 3 each), frames[0] the rest
// F        #F by 3 faces
inline KeypointAnnotation coherent_annotation(const KeypointAnnotation& a, const Eigen::MatrixXd& joints,
                                              const std::vector<Eigen::MatrixXd>& frames, const Eigen::MatrixXi& F,
                                              double tolerance = 0.1) {
  if (frames.empty()) throw std::invalid_argument("coherent_annotation: no frames");
  if (joints.rows() != kNumKeypoints || joints.cols() != 3)
    throw std::invalid_argument("coherent_annotation: joints must be 22 by 3, got " + std::to_string(joints.rows()) + " by " +
                                std::to_string(joints.cols()));
  validate_keypoint_annotation(a, int(F.rows()), "coherent_annotation");
  if (!(tolerance >= 0) || !std::isfinite(tolerance))
    throw std::invalid_argument("coherent_annotation: tolerance must be a finite distance >= 0, got " + std::to_string(tolerance));
  const Eigen::Index vertices = frames[0].rows();
  if (F.size() > 0 && (F.minCoeff() < 0 || F.maxCoeff() >= vertices))
    throw std::invalid_argument("coherent_annotation: faces index vertices 0.." + std::to_string(F.maxCoeff()) +
                                " but frame 0 has " + std::to_string(vertices));
  for (size_t t = 0; t < frames.size(); ++t)
    if (frames[t].rows() != vertices || frames[t].cols() != 3)
      throw std::invalid_argument("coherent_annotation: frame " + std::to_string(t) + " is " + std::to_string(frames[t].rows()) +
                                  " by " + std::to_string(frames[t].cols()) + ", frame 0 " + std::to_string(vertices) + " by 3");
  using annotation_detail::centroid;
  KeypointAnnotation out;
  for (int k = 0; k < kNumKeypoints; ++k) {
    const std::vector<int>& faces = a.faces[size_t(k)];
    int core = faces.front();
    for (int f : faces)
      if ((centroid(frames[0], F, f) - joints.row(k)).squaredNorm() < (centroid(frames[0], F, core) - joints.row(k)).squaredNorm()) core = f;
    for (int f : faces) {
      const double rest = (centroid(frames[0], F, f) - centroid(frames[0], F, core)).norm();
      bool keep = true;
      for (size_t t = 1; t < frames.size() && keep; ++t)
        keep = std::abs((centroid(frames[t], F, f) - centroid(frames[t], F, core)).norm() - rest) <= tolerance;
      if (keep) out.faces[size_t(k)].push_back(f);
    }
  }
  return out;
}

// Hand-placed joints for annotation_from_joints, as read from JSON: all 22 keypoints, each
// [x, y, z] or {"position": [x, y, z], "radius": r} (radius defaults to `default_radius`).
struct KeypointJoints {
  Eigen::MatrixXd positions = Eigen::MatrixXd::Zero(kNumKeypoints, 3);  // 22 by 3
  std::array<double, kNumKeypoints> radii{};
};

inline KeypointJoints keypoint_joints_from_json(const nlohmann::json& j, double default_radius,
                                                const std::string& source = "joints") {
  if (!j.is_object()) throw std::runtime_error(source + ": expected a JSON object {keypoint name: position}");
  for (auto it = j.begin(); it != j.end(); ++it)
    if (find_keypoint(it.key()) < 0) throw std::runtime_error(source + ": unknown keypoint name '" + it.key() + "'");
  KeypointJoints out;
  out.radii.fill(default_radius);
  for (int k = 0; k < kNumKeypoints; ++k) {
    const std::string& name = keypoint_names()[size_t(k)];
    if (!j.contains(name)) throw std::runtime_error(source + ": keypoint '" + name + "' is missing");
    const nlohmann::json* p = &j[name];
    if (p->is_object()) {
      if (p->contains("radius")) {
        if (!(*p)["radius"].is_number()) throw std::runtime_error(source + ": keypoint '" + name + "': radius is not a number");
        out.radii[size_t(k)] = (*p)["radius"].get<double>();
      }
      if (!p->contains("position")) throw std::runtime_error(source + ": keypoint '" + name + "' has no \"position\"");
      p = &(*p)["position"];
    }
    if (!p->is_array() || p->size() != 3)
      throw std::runtime_error(source + ": keypoint '" + name + "' needs a position [x, y, z]");
    for (int c = 0; c < 3; ++c) {
      if (!(*p)[size_t(c)].is_number()) throw std::runtime_error(source + ": keypoint '" + name + "': coordinate is not a number");
      out.positions(k, c) = (*p)[size_t(c)].get<double>();
    }
  }
  return out;
}

inline KeypointJoints read_keypoint_joints(const std::string& path, double default_radius) {
  const nlohmann::json j = read_json_file(path, "joints file");
  return keypoint_joints_from_json(j, default_radius, path);
}

// a (face indices into a mesh of input_faces faces) onto the faces left after validate_mesh dropped
// `dropped`; throws, naming source, when a keypoint loses all its faces.
inline KeypointAnnotation renumber_annotation(const KeypointAnnotation& a, const std::vector<int>& dropped, int input_faces,
                                              const std::string& source) {
  if (dropped.empty()) return a;
  std::vector<int> map(size_t(input_faces), 0);
  for (int f : dropped) map[size_t(f)] = -1;
  for (int f = 0, n = 0; f < input_faces; ++f)
    if (map[size_t(f)] >= 0) map[size_t(f)] = n++;
  KeypointAnnotation out;
  for (int k = 0; k < kNumKeypoints; ++k) {
    for (int f : a.faces[size_t(k)])
      if (map[size_t(f)] >= 0) out.faces[size_t(k)].push_back(map[size_t(f)]);
    if (out.faces[size_t(k)].empty())
      throw std::invalid_argument(source + ": every face annotated for keypoint '" + keypoint_names()[size_t(k)] +
                                  "' is degenerate and was dropped");
  }
  return out;
}

}  // namespace smf
