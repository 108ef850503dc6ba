#pragma once
// read_json_file(path, what) -> the parsed document, or std::runtime_error in one wording:
//   "<path>: cannot open <what>"   "<path>: <what> is not valid JSON (<parser's message>)"
// `what` says what the file should hold ("keypoint annotation", "sequence metadata", ...).
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

namespace smf {

inline nlohmann::json read_json_file(const std::string& path, const std::string& what) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open " + what);
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(path + ": " + what + " is not valid JSON (" + e.what() + ")");
  }
}

}  // namespace smf
