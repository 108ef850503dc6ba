#pragma once
// write_obj(path, mesh): vertices and triangles only, full double precision, written atomically
// (io/atomic_file.hpp).
#include <limits>
#include <stdexcept>
#include <string>

#include "smf/geom/mesh.hpp"
#include "smf/io/atomic_file.hpp"

namespace smf {

inline void write_obj(const std::string& path, const Mesh& mesh) {
  if (mesh.V.cols() != 3 || mesh.F.cols() != 3) throw std::invalid_argument("write_obj: " + path + ": mesh is not #V by 3 / #F by 3");
  write_file_atomic(path, [&](std::ostream& out) {
    out.precision(std::numeric_limits<double>::max_digits10);
    for (Eigen::Index v = 0; v < mesh.V.rows(); ++v) out << "v " << mesh.V(v, 0) << ' ' << mesh.V(v, 1) << ' ' << mesh.V(v, 2) << '\n';
    for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) out << "f " << mesh.F(f, 0) + 1 << ' ' << mesh.F(f, 1) + 1 << ' ' << mesh.F(f, 2) + 1 << '\n';
  });
}

}  // namespace smf
