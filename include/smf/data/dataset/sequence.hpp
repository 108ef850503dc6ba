#pragma once
// A mesh sequence: a rest mesh, T deformed frames, and the keypoints extracted from those frames
// through a face annotation (exactly as for a real mesh). On disk a folder holds rest.obj,
// frames.npy (T×|V|×3 float32), keypoints.npy (T×22×3 float32) and meta.json (fps, source,
// character, motion category, keypoint annotation, counts); a generated sequence also holds its
// skeleton's joints, joints.npy (T×22×3 float32) and meta.json's rest_joints (22×3, where the rest
// mesh stands): the motion as mocap measures it, joint centres rather than the annotation's keypoints.
#include <Eigen/Core>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "smf/io/atomic_file.hpp"
#include "smf/data/synth/character.hpp"
#include "smf/data/keypoints/keypoint_annotation.hpp"
#include "smf/data/keypoints/keypoint_skinning.hpp"  // KeypointMatrix
#include "smf/data/keypoints/keypoints.hpp"
#include "smf/data/synth/motion.hpp"
#include "smf/io/npy.hpp"
#include "smf/data/synth/secondary_motion.hpp"
#include "smf/io/read_json.hpp"
#include "smf/geom/read_obj.hpp"
#include "smf/geom/write_obj.hpp"

namespace smf {

struct Sequence {
  std::string character;  // character name
  std::string category;   // motion category
  std::string source;     // "procedural" or the mocap file
  double fps = 30;
  Mesh rest;
  KeypointAnnotation annotation;
  std::vector<Eigen::MatrixXd> frames;  // T poses, each #V by 3
  Eigen::MatrixXd keypoints;            // T by 66 (keypoints.hpp layout)
  Eigen::MatrixXd joints;               // T by 66, the skeleton's joints in SMPL order; 0 by 0 where unknown (an MD2)
  KeypointMatrix rest_joints = KeypointMatrix::Zero();  // 22 by 3, the joints at the rest mesh (with joints)
  nlohmann::json extra = nlohmann::json::object();  // more meta.json fields (kind, seeds, ...)

  int num_frames() const { return int(frames.size()); }
};

// The annotation of a procedural character, built once from its rest joints: each keypoint
// takes the faces around its joint within 1.35x the joint's distance to the surface (a ring
// whose mean centroid stays near the joint), using the readers' annotation_from_joints.
inline KeypointAnnotation character_annotation(const Character& ch) {
  return annotation_from_joints(ch.rest.V, ch.rest.F, ch.rest_joints, depth_radii(ch.rest.V, ch.rest_joints, kDepthRadiusScale, 1e-6));
}

// Deform a character by a motion (linear blend skinning of its bind surface, then the soft
// tissue's secondary motion when its amplitude is above 0) and extract its keypoints from the
// deformed surface.
inline Sequence animate(const Character& ch, const Motion& motion, const KeypointAnnotation& annotation,
                        const SecondaryMotionOptions& secondary = {}) {
  validate_keypoint_annotation(annotation, ch.rest.num_faces(), ch.name);
  Sequence s;
  s.character = ch.name;
  s.category = motion.category;
  s.source = motion.source;
  s.fps = motion.fps;
  s.rest = ch.rest;
  s.annotation = annotation;
  s.frames.reserve(size_t(motion.num_frames()));
  s.joints.resize(motion.num_frames(), 3 * kNumKeypoints);
  s.rest_joints = ch.rest_joints;
  for (const Pose& p : motion.poses) {
    const PosedSkeleton posed = forward_kinematics(ch.skeleton, p);
    s.frames.push_back(linear_blend_skinning(ch.bind.V, ch.weights, ch.skeleton, posed));
    for (int j = 0; j < kNumKeypoints; ++j) s.joints.block<1, 3>(Eigen::Index(s.frames.size()) - 1, 3 * j) = posed.joints.row(j);
  }
  if (secondary.amplitude > 0) {
    add_secondary_motion(s.frames, flesh_weights(ch.bind, ch.skeleton), motion.fps, secondary);
    s.extra["secondary_motion"] = {{"amplitude", secondary.amplitude}, {"frequency", secondary.frequency}, {"damping", secondary.damping}};
  }
  s.keypoints = keypoint_sequence(s.frames, ch.rest.F, annotation);
  s.extra["kind"] = body_kind_name(ch.skeleton.shape.kind);
  return s;
}

inline nlohmann::json rest_joints_json(const KeypointMatrix& J) {
  nlohmann::json out = nlohmann::json::array();
  for (int j = 0; j < kNumKeypoints; ++j) out.push_back({J(j, 0), J(j, 1), J(j, 2)});
  return out;
}
// meta.json's rest_joints (22 rows of 3 finite numbers); throws naming `where` and the row.
inline KeypointMatrix rest_joints_from_json(const nlohmann::json& j, const std::string& where) {
  if (!j.is_array() || j.size() != size_t(kNumKeypoints))
    throw std::runtime_error(where + ": 'rest_joints' must be 22 rows of x, y, z");
  KeypointMatrix J;
  for (int r = 0; r < kNumKeypoints; ++r) {
    const nlohmann::json& row = j[size_t(r)];
    if (!row.is_array() || row.size() != 3) throw std::runtime_error(where + ": 'rest_joints' row " + std::to_string(r) + " must be 3 numbers");
    for (int c = 0; c < 3; ++c) {
      if (!row[size_t(c)].is_number() || !std::isfinite(row[size_t(c)].get<double>()))
        throw std::runtime_error(where + ": 'rest_joints' row " + std::to_string(r) + " must be 3 finite numbers");
      J(r, c) = row[size_t(c)].get<double>();
    }
  }
  return J;
}
// A sequence folder's joints.npy, T by 66; throws naming the file if it is missing or misshapen.
inline Eigen::MatrixXd read_sequence_joints(const std::string& dir, int T) {
  const std::string path = dir + "/joints.npy";
  if (!std::filesystem::is_regular_file(path))
    throw std::runtime_error(path + ": missing (meta.json has rest_joints; a data set made before 2026-12-25 has neither: make it again)");
  int D = 0;
  Eigen::MatrixXd J = read_keypoints_npy(path, &D);
  if (D != 3 || J.rows() != T || J.cols() != 3 * kNumKeypoints)
    throw std::runtime_error(path + ": shape must be (" + std::to_string(T) + ", 22, 3)");
  if (!J.allFinite()) throw std::runtime_error(path + ": holds NaN or Inf");
  return J;
}

// Write a sequence folder (created if missing); each file atomically.
inline void write_sequence(const std::string& dir, const Sequence& s) {
  namespace fs = std::filesystem;
  fs::create_directories(dir);
  const int T = s.num_frames(), V = s.rest.num_vertices();
  if (T == 0) throw std::invalid_argument("write_sequence: " + dir + ": no frames");
  if (s.keypoints.rows() != T || s.keypoints.cols() != 3 * kNumKeypoints)
    throw std::invalid_argument("write_sequence: " + dir + ": keypoints are " + std::to_string(s.keypoints.rows()) + "x" +
                                std::to_string(s.keypoints.cols()) + ", expected " + std::to_string(T) + "x66");
  write_obj(dir + "/rest.obj", s.rest);
  std::vector<float> buf(size_t(T) * size_t(V) * 3);
  for (int t = 0; t < T; ++t) {
    if (s.frames[size_t(t)].rows() != V || s.frames[size_t(t)].cols() != 3)
      throw std::invalid_argument("write_sequence: " + dir + ": frame " + std::to_string(t) + " is not #V by 3");
    for (int v = 0; v < V; ++v)
      for (int c = 0; c < 3; ++c) buf[(size_t(t) * size_t(V) + size_t(v)) * 3 + size_t(c)] = float(s.frames[size_t(t)](v, c));
  }
  write_npy<float>(dir + "/frames.npy", buf.data(), {T, V, 3});
  write_keypoints_npy(dir + "/keypoints.npy", s.keypoints, 3);
  nlohmann::json meta = s.extra;
  if (s.joints.size() > 0) {
    if (s.joints.rows() != T || s.joints.cols() != 3 * kNumKeypoints)
      throw std::invalid_argument("write_sequence: " + dir + ": joints are " + std::to_string(s.joints.rows()) + "x" +
                                  std::to_string(s.joints.cols()) + ", expected " + std::to_string(T) + "x66");
    write_keypoints_npy(dir + "/joints.npy", s.joints, 3);
    meta["rest_joints"] = rest_joints_json(s.rest_joints);
  }
  meta["fps"] = s.fps;
  meta["source"] = s.source;
  meta["character"] = s.character;
  meta["motion"] = s.category;
  meta["frames"] = T;
  meta["vertices"] = V;
  meta["faces"] = s.rest.num_faces();
  meta["annotation"] = to_json(s.annotation);
  const std::string text = meta.dump(1) + "\n";
  write_file_atomic(dir + "/meta.json", [&](std::ostream& out) { out << text; });
}

// meta.json of a sequence folder, with its required fields checked.
inline nlohmann::json read_sequence_meta(const std::string& dir) {
  const std::string path = dir + "/meta.json";
  nlohmann::json meta = read_json_file(path, "sequence metadata");
  if (!meta.is_object()) throw std::runtime_error(path + ": expected a JSON object");
  for (const char* key : {"fps", "source", "character", "motion", "frames", "vertices", "faces", "annotation"})
    if (!meta.contains(key)) throw std::runtime_error(path + ": missing field '" + key + "'");
  if (!meta["fps"].is_number() || !(meta["fps"].get<double>() > 0)) throw std::runtime_error(path + ": 'fps' must be a positive number");
  for (const char* key : {"frames", "vertices", "faces"})
    if (!meta[key].is_number_integer() || meta[key].get<long long>() < 1) throw std::runtime_error(path + ": '" + key + "' must be a positive integer");
  return meta;
}

// Read a whole sequence folder back; shapes are checked against each other and meta.json.
inline Sequence read_sequence(const std::string& dir) {
  const nlohmann::json meta = read_sequence_meta(dir);
  Sequence s;
  s.fps = meta["fps"].get<double>();
  s.source = meta["source"].get<std::string>();
  s.character = meta["character"].get<std::string>();
  s.category = meta["motion"].get<std::string>();
  ValidateOptions quiet;
  quiet.quiet = true;
  MeshReport report;
  s.rest = read_obj(dir + "/rest.obj", &report, quiet);
  const int V = s.rest.num_vertices(), T = meta["frames"].get<int>();
  if (report.dropped_vertices > 0 || !report.dropped_faces.empty() || V != meta["vertices"].get<int>() ||
      s.rest.num_faces() != meta["faces"].get<int>())
    throw std::runtime_error(dir + "/rest.obj: " + std::to_string(V) + " vertices and " + std::to_string(s.rest.num_faces()) +
                             " faces after validation, meta.json says " + meta["vertices"].dump() + " and " + meta["faces"].dump());
  s.annotation = keypoint_annotation_from_json(meta["annotation"], s.rest.num_faces(), dir + "/meta.json annotation");
  const NpyArray fr = read_npy(dir + "/frames.npy");
  if (fr.rank() != 3 || fr.shape[0] != T || fr.shape[1] != V || fr.shape[2] != 3)
    throw std::runtime_error(dir + "/frames.npy: shape must be (" + std::to_string(T) + ", " + std::to_string(V) + ", 3) to match meta.json and rest.obj");
  const std::vector<double> x = fr.values<double>();
  s.frames.resize(size_t(T));
  for (int t = 0; t < T; ++t)
    s.frames[size_t(t)] = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>>(x.data() + size_t(t) * size_t(V) * 3, V, 3);
  int D = 0;
  s.keypoints = read_keypoints_npy(dir + "/keypoints.npy", &D);
  if (D != 3 || s.keypoints.rows() != T || s.keypoints.cols() != 3 * kNumKeypoints)
    throw std::runtime_error(dir + "/keypoints.npy: shape must be (" + std::to_string(T) + ", 22, 3)");
  if (meta.contains("rest_joints")) {
    s.rest_joints = rest_joints_from_json(meta["rest_joints"], dir + "/meta.json");
    s.joints = read_sequence_joints(dir, T);
  }
  for (auto it = meta.begin(); it != meta.end(); ++it)
    if (it.key() != "annotation" && it.key() != "rest_joints") s.extra[it.key()] = it.value();
  return s;
}

}  // namespace smf
