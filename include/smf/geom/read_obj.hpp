#pragma once
// read_obj_triangles(path, &lines) -> the file's polygons fan-triangulated, nothing dropped (the
//   faces an annotation of this file indexes), with the OBJ line of each triangle.
// read_obj(path, &report) -> the same, validated (validate_mesh.hpp: degenerate faces dropped, ...).
// Parsing is tinyobjloader's (float precision); errors name the file and the OBJ line.
#include <tiny_obj_loader.h>

#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "smf/geom/validate_mesh.hpp"

namespace smf {

inline Mesh read_obj_triangles(const std::string& path, std::vector<int>* lines = nullptr) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open for reading");
  // A first pass records the line of every face and checks every number tinyobjloader parses: a
  // coordinate that is not a number it reads as 0, an infinite one or an index out of int's range
  // it converts with undefined behaviour.
  std::vector<int> face_line;
  std::string line;
  auto bad = [&](int ln, const std::string& what) { return std::invalid_argument(path + ": line " + std::to_string(ln) + ": " + what); };
  for (int ln = 1; std::getline(in, line); ++ln) {
    std::istringstream ss(line);
    std::string tag, tok;
    ss >> tag;
    if (tag == "f" || tag == "l" || tag == "p") {
      if (tag == "f") face_line.push_back(ln);
      while (ss >> tok) {
        std::istringstream parts(tok);
        for (std::string part; std::getline(parts, part, '/');) {
          if (part.empty()) continue;  // v//vn
          char* end = nullptr;
          errno = 0;
          const long long i = std::strtoll(part.c_str(), &end, 10);
          if (end == part.c_str() || *end != '\0' || errno == ERANGE || i < -INT32_MAX || i > INT32_MAX)
            throw bad(ln, "index '" + tok + "' is not an integer in range");
        }
      }
    } else if (tag == "v" || tag == "vt" || tag == "vn" || tag == "vp" || tag == "vw") {
      int count = 0;
      for (; ss >> tok; ++count) {
        if (tok[0] == '#') break;
        char* end = nullptr;
        const double x = std::strtod(tok.c_str(), &end);
        if (end == tok.c_str() || *end != '\0' || !std::isfinite(x))
          throw bad(ln, (tag == "v" ? "vertex coordinate '" : "'" + tag + "' value '") + tok + "' is not a finite number");
      }
      if (tag == "v" && count < 3) throw bad(ln, "vertex with fewer than 3 coordinates");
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
  const Eigen::Index nv = m.V.rows();
  for (Eigen::Index f = 0; f < m.F.rows(); ++f)
    for (int k = 0; k < 3; ++k)
      if (m.F(f, k) < 0 || m.F(f, k) >= nv)
        throw std::invalid_argument(path + ": face " + std::to_string(f) + (lines_known ? " (line " + std::to_string(tri_line[size_t(f)]) + ")" : "") +
                                    ": vertex index " + std::to_string(m.F(f, k)) + " out of range [0, " + std::to_string(nv) + ")");
  if (lines && lines_known) *lines = std::move(tri_line);
  return m;
}

inline Mesh read_obj(const std::string& path, MeshReport* report = nullptr, ValidateOptions opt = {}) {
  std::vector<int> lines;
  const Mesh m = read_obj_triangles(path, &lines);
  if (!lines.empty()) opt.lines = &lines;
  return validate_mesh(m, path, report, opt);
}

}  // namespace smf
