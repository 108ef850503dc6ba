#pragma once
// An artist-animated character as dataset sequences: each of an MD2 file's vertex animations
// becomes one sequence (its own frames, keypoints from the annotation on every frame), so training
// sees deformations that no linear blend skinning made — the generated characters' ground truth
// is skinning, and a correction learned on it alone has nothing beyond skinning to learn.
//
// The rest mesh is frame 0 (md2.hpp) scaled to 1.7 m; it must pass mesh validation unchanged,
// because a sequence folder's rest.obj is read back validated and its faces index the annotation.
#include <string>
#include <vector>

#include "smf/data/dataset/sequence.hpp"
#include "smf/data/formats/md2.hpp"
#include "smf/geom/validate_mesh.hpp"

namespace smf {

// MD2 animations play at 10 frames/s (Quake II's tick); the frames are used as they are.
constexpr double kMd2Fps = 10;

// One Sequence per animation of `md2_path`, character `name`, kind "md2" (evaluation sets hold no
// such kind: evaluation_sets.hpp). Categories are "md2_" + the animation name.
inline std::vector<Sequence> md2_sequences(const std::string& md2_path, const std::string& annotation_path, const std::string& name) {
  const Md2Model md2 = read_md2(md2_path);
  const Mesh rest = md2.rest();
  ValidateOptions quiet;
  quiet.quiet = true;
  MeshReport report;
  const Mesh valid = validate_mesh(rest, md2_path, &report, quiet);
  if (report.dropped_vertices > 0 || !report.dropped_faces.empty() || valid.num_faces() != rest.num_faces())
    throw std::invalid_argument(md2_path + ": frame 0 does not pass mesh validation unchanged (" + std::to_string(report.dropped_vertices) +
                                " vertices and " + std::to_string(report.dropped_faces.size()) +
                                " faces dropped), so its annotation's face indices would not survive the sequence folder");
  const KeypointAnnotation annotation = read_keypoint_annotation(annotation_path, rest.num_faces());
  std::vector<Sequence> out;
  for (const Md2Animation& an : md2.animations) {
    Sequence s;
    s.character = name;
    s.category = "md2_" + an.name;
    s.source = md2_path;
    s.fps = kMd2Fps;
    s.rest = rest;
    s.annotation = annotation;
    s.frames.assign(md2.frames.begin() + an.first, md2.frames.begin() + an.first + an.count);
    s.keypoints = keypoint_sequence(s.frames, rest.F, annotation);
    s.extra["kind"] = "md2";
    s.extra["animation"] = an.name;
    out.push_back(std::move(s));
  }
  if (out.empty()) throw std::invalid_argument(md2_path + ": no animations");
  return out;
}

}  // namespace smf
