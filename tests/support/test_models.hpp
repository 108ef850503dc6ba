#pragma once
// Paths to Debian's assimp-testmodels (real CMU mocap, Quake II characters) for the tests:
// missing, they fail (the README's install command installs them); they never pass silently.
#include <doctest/doctest.h>

#include <filesystem>
#include <string>

// The file under /usr/share/assimp/models, or a test failure telling how to get it.
inline std::string assimp_model(const std::string& relative) {
  const std::string path = "/usr/share/assimp/models/" + relative;
  if (!std::filesystem::exists(path))
    FAIL_CHECK(path << " is missing: install Debian's assimp-testmodels package (apt-get install assimp-testmodels)");
  return path;
}
