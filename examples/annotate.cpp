// annotate: build a keypoint annotation (22 face sets) for a mesh from hand-placed joints.
//
//   annotate <mesh.md2|mesh.obj> <joints.json> <annotation.json> [--radius R]
//
// joints.json gives all 22 keypoints, each as [x, y, z] or {"position": [x, y, z], "radius": r},
// in the mesh's coordinates as smf loads it (MD2: frame 0, Y up, scaled to 1.7 m; OBJ: the file's).
// Each keypoint gets the faces whose centroid lies within its radius (default R = 0.06) of its
// joint, at least the nearest one (annotation_from_joints). The program prints, per keypoint, the
// face count and how far the resulting keypoint (mean face centroid) lies from the joint, so the
// joints and radii can be adjusted until every keypoint sits where it should.
#include <cstdlib>
#include <iomanip>
#include <iostream>
#include <string>

#include "smf/data/keypoint_annotation.hpp"
#include "smf/data/md2.hpp"
#include "smf/data/read_mesh.hpp"
#include "smf/geom/read_obj.hpp"

int main(int argc, char** argv) {
  if (argc < 4) {
    std::cerr << "usage: annotate <mesh.md2|mesh.obj> <joints.json> <annotation.json> [--radius R]\n";
    return 2;
  }
  double default_radius = 0.06;
  for (int i = 4; i + 1 < argc; i += 2)
    if (std::string(argv[i]) == "--radius") default_radius = std::atof(argv[i + 1]);
  try {
    const smf::Mesh mesh = smf::read_mesh(argv[1]);
    const smf::KeypointJoints kj = smf::read_keypoint_joints(argv[2], default_radius);
    const Eigen::MatrixXd& joints = kj.positions;
    const smf::KeypointAnnotation a = smf::annotation_from_joints(mesh.V, mesh.F, joints, kj.radii);
    const Eigen::MatrixXd P = smf::keypoint_positions(mesh, a);
    std::cout << std::fixed << std::setprecision(3) << mesh.num_faces() << " faces\n";
    for (int k = 0; k < smf::kNumKeypoints; ++k)
      std::cout << std::setw(16) << smf::keypoint_names()[size_t(k)] << "  faces " << std::setw(3) << a.faces[size_t(k)].size()
                << "  keypoint (" << P(k, 0) << ", " << P(k, 1) << ", " << P(k, 2) << ")  off by "
                << (P.row(k) - joints.row(k)).norm() << "\n";
    smf::write_keypoint_annotation(argv[3], a);
    std::cout << "wrote " << argv[3] << "\n";
  } catch (const std::exception& e) {
    std::cerr << "annotate: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
