#pragma once
// read_mesh(path) -> Mesh: a target character from an OBJ (its triangles as the file has them), a
// Quake II MD2 (its frame 0), or, built with assimp (SMF_HAVE_ASSIMP), any other format assimp reads
// (FBX, glTF, COLLADA, X, ...: RiggedAsset's rest mesh, its meshes joined, in the file's units),
// chosen by the file extension: the faces an annotation of the file indexes, nothing dropped.
// validate_mesh (or prepare_inference_target, which renumbers the annotation to match) removes
// degenerate faces afterwards.
#include <algorithm>
#include <stdexcept>
#include <string>

#include "smf/data/formats/md2.hpp"
#include "smf/geom/read_obj.hpp"
#include "smf/io/file_extension.hpp"
#ifdef SMF_HAVE_ASSIMP
#include "smf/data/formats/assimp_scene.hpp"
#endif

namespace smf {

inline Mesh read_mesh(const std::string& path) {
  const std::string ext = file_extension(path);
  if (ext == ".obj") return read_obj_triangles(path);
  if (ext == ".md2") return read_md2(path).rest();
#ifdef SMF_HAVE_ASSIMP
  if (!ext.empty() && Assimp::Importer().IsExtensionSupported(ext)) return RiggedAsset(path, 0.0).rest();
  throw std::invalid_argument(path + ": unknown mesh format '" + ext + "' (.obj, .md2, or one assimp reads: .fbx, .gltf, .glb, .dae, .x, ...)");
#else
  throw std::invalid_argument(path + ": unknown mesh format '" + ext + "' (.obj or .md2; other formats need smf built with assimp)");
#endif
}

}  // namespace smf
