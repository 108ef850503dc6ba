// Each keypoint's faces cut to those near its joint along the surface: a face stays when one of its
// vertices lies within FACTOR x the radius rule's ball (1.35 x the joint's depth) of the vertex
// nearest the joint, along vertex_graph on the welded surface (--auto's joints). A ball that takes
// a hand hanging by the thigh loses the hand's faces (BCN_Epileptic.X's left hip at FACTOR 3: 73 ->
// 18 faces of its rig's annotation, 60 -> 29 of --auto's); then evaluate with the result.
//   g++ -std=c++17 -O2 -march=native -DNDEBUG -fopenmp -DSMF_HAVE_ASSIMP -Iinclude -I/usr/include/eigen3 \
//       eval/probes/faces_along_surface.cpp -o build/faces_along_surface -lassimp -ltinyobjloader
//   ./build/faces_along_surface MESH IN.json OUT.json FACTOR
#include "smf/data/formats/read_mesh.hpp"
#include "smf/data/keypoints/auto_annotation.hpp"
#include "smf/data/keypoints/vertex_graph.hpp"
#include "smf/geom/weld_vertices.hpp"
#include <cstdio>
int main(int argc, char** argv) {
  if (argc != 5) return std::fprintf(stderr, "usage: faces_along_surface MESH IN.json OUT.json FACTOR\n"), 2;
  smf::Mesh m = smf::read_mesh(argv[1]);
  smf::KeypointAnnotation a = smf::read_keypoint_annotation(argv[2], m.F.rows());
  double factor = atof(argv[4]);
  smf::AutoAnnotation aa = smf::auto_annotate_humanoid(m.V, m.F);
  double h = m.V.col(1).maxCoeff() - m.V.col(1).minCoeff();
  Eigen::MatrixXi W = smf::weld_vertices(m.V, m.F, 1e-5 * h);
  smf::VertexGraph G = smf::vertex_graph(m.V, W, false);
  std::vector<char> used(m.V.rows(), 0); for (int f = 0; f < W.rows(); ++f) for (int c = 0; c < 3; ++c) used[W(f,c)] = 1;
  auto radii = smf::depth_radii(m.V, aa.joints, smf::kDepthRadiusScale, 0, used);
  for (int k = 0; k < 22; ++k) {
    int near = -1; double best = 1e18;
    for (int v = 0; v < m.V.rows(); ++v) if (used[v]) { double d = (m.V.row(v) - aa.joints.row(k)).squaredNorm(); if (d < best) best = d, near = v; }
    Eigen::VectorXd d = smf::graph_distances(G, {near});
    std::vector<int> keep;
    for (int f : a.faces[k]) { double dm = std::min({d[W(f,0)], d[W(f,1)], d[W(f,2)]}); if (dm <= factor * radii[k]) keep.push_back(f); }
    if (keep.empty()) keep = a.faces[k];
    if (keep.size() != a.faces[k].size()) printf("%-15s %zu -> %zu faces\n", smf::keypoint_names()[k].c_str(), a.faces[k].size(), keep.size());
    a.faces[k] = keep;
  }
  smf::write_keypoint_annotation(argv[3], a);
}
