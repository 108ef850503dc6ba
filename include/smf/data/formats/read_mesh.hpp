#pragma once
// read_mesh(path) -> Mesh: a target character from an OBJ (its triangles as the file has them) or a
// Quake II MD2 (its frame 0), chosen by the file extension: the faces an annotation of the file
// indexes, nothing dropped. validate_mesh (or prepare_inference_target, which renumbers the
// annotation to match) removes degenerate faces afterwards.
#include <algorithm>
#include <stdexcept>
#include <string>

#include "smf/data/formats/md2.hpp"
#include "smf/geom/read_obj.hpp"
#include "smf/io/file_extension.hpp"

namespace smf {

inline Mesh read_mesh(const std::string& path) {
  const std::string ext = file_extension(path);
  if (ext == ".obj") return read_obj_triangles(path);
  if (ext == ".md2") return read_md2(path).rest();
  throw std::invalid_argument(path + ": unknown mesh format '" + ext + "' (.obj or .md2)");
}

}  // namespace smf
