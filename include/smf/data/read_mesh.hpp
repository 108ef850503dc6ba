#pragma once
// read_mesh(path) -> Mesh: a target character from an OBJ (geom's reader, validated) or a Quake II
// MD2 (its frame 0, the frame annotations index), chosen by the file extension.
#include <algorithm>
#include <cctype>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "smf/data/md2.hpp"
#include "smf/geom/read_obj.hpp"

namespace smf {

inline Mesh read_mesh(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& ch : ext) ch = char(std::tolower(static_cast<unsigned char>(ch)));
  if (ext == ".obj") return read_obj(path);
  if (ext == ".md2") return read_md2(path).rest();
  throw std::invalid_argument(path + ": unknown mesh format '" + ext + "' (.obj or .md2)");
}

}  // namespace smf
