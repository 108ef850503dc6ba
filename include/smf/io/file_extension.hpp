#pragma once
// A file's extension as readers dispatch on it: with its dot, lower case ("mesh.OBJ" -> ".obj";
// none -> "").
#include <cctype>
#include <filesystem>
#include <string>

namespace smf {

inline std::string file_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

}  // namespace smf
