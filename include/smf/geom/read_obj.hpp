#pragma once
// read_obj(path, &report) -> a validated Mesh (see validate_mesh.hpp), polygons fan-triangulated.
// Parsing is tinyobjloader's (float precision); errors name the file and the OBJ line.
#include <tiny_obj_loader.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "smf/geom/validate_mesh.hpp"

namespace smf {

inline Mesh read_obj(const std::string& path, MeshReport* report = nullptr, ValidateOptions opt = {}) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open for reading");
  // A first pass records the line of every face and checks the coordinates, which tinyobjloader
  // would otherwise read as 0 when they are not numbers.
  std::vector<int> face_line;
  std::string line;
  for (int ln = 1; std::getline(in, line); ++ln) {
    std::istringstream ss(line);
    std::string tag;
    ss >> tag;
    if (tag == "f") {
      face_line.push_back(ln);
    } else if (tag == "v") {
      for (int k = 0; k < 3; ++k) {
        std::string tok;
        if (!(ss >> tok)) throw std::invalid_argument(path + ": line " + std::to_string(ln) + ": vertex with fewer than 3 coordinates");
        char* end = nullptr;
        double x = std::strtod(tok.c_str(), &end);
        if (end == tok.c_str() || *end != '\0' || !std::isfinite(x))
          throw std::invalid_argument(path + ": line " + std::to_string(ln) + ": vertex coordinate '" + tok + "' is not a finite number");
      }
    }
  }
  tinyobj::attrib_t attrib;
  std::vector<tinyobj::shape_t> shapes;
  std::vector<tinyobj::material_t> materials;
  std::string warn, err;
  std::ifstream obj(path);
  tinyobj::MaterialReader* no_materials = nullptr;  // geometry only: .mtl files are not read
  if (!tinyobj::LoadObj(&attrib, &shapes, &materials, &warn, &err, &obj, no_materials, /*triangulate=*/false))
    throw std::invalid_argument(path + ": " + (err.empty() ? std::string("not a readable OBJ file") : err));
  size_t polygons = 0, triangles = 0;
  for (const auto& s : shapes) {
    polygons += s.mesh.num_face_vertices.size();
    for (auto n : s.mesh.num_face_vertices) triangles += n >= 3 ? n - 2 : 1;
  }
  const bool lines_known = polygons == face_line.size();
  Mesh m;
  m.V.resize(Eigen::Index(attrib.vertices.size() / 3), 3);
  for (Eigen::Index v = 0; v < m.V.rows(); ++v)
    for (int k = 0; k < 3; ++k) m.V(v, k) = double(attrib.vertices[size_t(3 * v + k)]);
  m.F.resize(Eigen::Index(triangles), 3);
  std::vector<int> tri_line;
  Eigen::Index t = 0;
  size_t p = 0;
  for (const auto& s : shapes) {
    size_t offset = 0;
    for (auto n : s.mesh.num_face_vertices) {
      const int ln = lines_known ? face_line[p] : -1;
      if (n < 3)
        throw std::invalid_argument(path + ": " + (lines_known ? "line " + std::to_string(ln) : "polygon " + std::to_string(p)) +
                                    ": face with " + std::to_string(n) + " vertices");
      for (size_t k = 1; k + 1 < n; ++k) {  // fan around the first corner
        m.F(t, 0) = s.mesh.indices[offset].vertex_index;
        m.F(t, 1) = s.mesh.indices[offset + k].vertex_index;
        m.F(t, 2) = s.mesh.indices[offset + k + 1].vertex_index;
        tri_line.push_back(ln);
        ++t;
      }
      offset += n;
      ++p;
    }
  }
  if (lines_known) opt.lines = &tri_line;
  return validate_mesh(m, path, report, opt);
}

}  // namespace smf
