// Where a generated human's spine joint lies in its trunk's cross-section: the rest mesh sliced at
// the joint's height, the joint's depth (z) against the section's centroid (segments within 25 cm
// of the midline, length-weighted) and against the back at the midline, cm at 1.7 m. --auto
// places spine joints kSpineBehind (0.6 cm) behind the centroid (eval/annotation/README.md).
//   g++ -std=c++17 -O2 -march=native -DNDEBUG -fopenmp -Iinclude -I/usr/include/eigen3 \
//       eval/probes/spine_depth.cpp -o build/spine_depth
//   ./build/spine_depth FIRST_SEED LAST_SEED KEYPOINT      (KEYPOINT 3: spine1, 6: spine2, 9: spine3)
#include <cstdio>
#include "smf/data/synth/character.hpp"
using namespace smf;
int main(int argc, char** argv) {
  const int k = atoi(argv[3]);
  for (int seed = atoi(argv[1]); seed <= atoi(argv[2]); ++seed) {
    const Character ch = make_character(sample_body_shape(BodyKind::Human, seed), {2000, uint64_t(seed), false});
    const Mesh& m = ch.rest;
    const double s = 1.7 / mesh_height(m.V);
    const Eigen::RowVector3d j = ch.rest_joints.row(k);
    const double y = j.y();
    double zb = 1e9, zf = -1e9, cz = 0, w = 0;
    for (int f = 0; f < m.num_faces(); ++f) {
      std::vector<Eigen::RowVector3d> pts;
      for (int c = 0; c < 3; ++c) {
        Eigen::RowVector3d a = m.V.row(m.F(f, c)), b = m.V.row(m.F(f, (c + 1) % 3));
        if ((a.y() - y) * (b.y() - y) < 0) pts.push_back(a + (b - a) * (y - a.y()) / (b.y() - a.y()));
      }
      if (pts.size() != 2) continue;
      const Eigen::RowVector3d mid = 0.5 * (pts[0] + pts[1]);
      if (std::abs(mid.x() - j.x()) > 0.25 / s) continue;
      const double l = (pts[0] - pts[1]).norm();
      cz += l * mid.z(), w += l;
      if (std::abs(mid.x() - j.x()) < 0.03 / s) zb = std::min(zb, mid.z()), zf = std::max(zf, mid.z());
    }
    cz /= w;
    std::printf("seed %2d: joint z - centroid z %6.1f cm, (joint - back) / depth %.3f, joint - back %5.1f cm, depth %5.1f cm\n", seed,
                100 * s * (j.z() - cz), (j.z() - zb) / (zf - zb), 100 * s * (j.z() - zb), 100 * s * (zf - zb));
  }
}
