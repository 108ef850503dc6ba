// Keypoint skinning's weights (the prior SMF (3D) learns from) on chosen faces: each keypoint's
// share above 0.05; with "seen", the weights of bones_seen.
//   g++ -std=c++17 -O2 -march=native -DNDEBUG -fopenmp -DSMF_HAVE_ASSIMP -Iinclude -I/usr/include/eigen3 \
//       eval/probes/face_weights.cpp -o build/face_weights -lassimp -ltinyobjloader
//   ./build/face_weights MESH ANNOTATION.json FACE,FACE,... [seen]
//   (BCN_Epileptic.X's left thumb: faces 1117,1119,1121)
#include "smf/data/formats/read_mesh.hpp"
#include "smf/data/keypoints/keypoint_skinning.hpp"
#include <cstdio>
#include <cstdlib>
#include <sstream>
int main(int argc, char** argv) {
  if (argc != 4 && argc != 5) return std::fprintf(stderr, "usage: face_weights MESH ANNOTATION.json FACE,FACE,... [seen]\n"), 2;
  const smf::Mesh m = smf::read_mesh(argv[1]);
  const smf::KeypointAnnotation a = smf::read_keypoint_annotation(argv[2], int(m.F.rows()));
  const smf::KeypointSkinning ks(m, a, argc == 5);
  const Eigen::MatrixXd W = ks.face_weights();
  std::stringstream faces(argv[3]);
  for (std::string item; std::getline(faces, item, ',');) {
    const int f = std::atoi(item.c_str());
    if (f < 0 || f >= W.rows()) return std::fprintf(stderr, "face %d outside [0, %ld)\n", f, long(W.rows())), 1;
    std::printf("face %d:", f);
    for (int k = 0; k < smf::kNumKeypoints; ++k)
      if (W(f, k) > 0.05) std::printf(" %s %.2f", smf::keypoint_names()[size_t(k)].c_str(), W(f, k));
    std::printf("\n");
  }
}
