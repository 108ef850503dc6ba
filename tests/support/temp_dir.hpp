#pragma once
// A scratch folder under the system's temporary directory, named per test and process, emptied
// when made and removed when the test ends.
#include <unistd.h>

#include <filesystem>
#include <string>

namespace smf::test {

struct TempDir {
  std::filesystem::path path;
  // create: make the (empty) folder; otherwise only make sure nothing is there
  explicit TempDir(const std::string& name, bool create = false)
      : path(std::filesystem::temp_directory_path() / ("smf_test_" + name + "_" + std::to_string(::getpid()))) {
    std::filesystem::remove_all(path);
    if (create) std::filesystem::create_directories(path);
  }
  ~TempDir() { std::filesystem::remove_all(path); }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
};

// Whether a temporary of `file` (io/atomic_file.hpp: "<file>.tmp.<pid>", or a writer's own
// "<file>.<part>.tmp") is left beside it.
inline bool has_temporary(const std::filesystem::path& file) {
  const std::string stem = file.filename().string();
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(file.parent_path(), ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind(stem + ".", 0) == 0 && name.find(".tmp") != std::string::npos) return true;
  }
  return false;
}

}  // namespace smf::test
