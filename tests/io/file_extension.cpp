#include "smf/io/file_extension.hpp"

#include <doctest/doctest.h>

// Its own namespace: the layer's test files are compiled together (CMake UNITY_BUILD).
namespace io_file_extension_test {

TEST_CASE("file_extension: with its dot, lower case, empty where there is none") {
  CHECK(smf::file_extension("a/b/mesh.OBJ") == ".obj");
  CHECK(smf::file_extension("sydney.md2") == ".md2");
  CHECK(smf::file_extension("scene.tar.DAE") == ".dae");
  CHECK(smf::file_extension("dir.v2/README") == "");
  CHECK(smf::file_extension("") == "");
}

}  // namespace io_file_extension_test
