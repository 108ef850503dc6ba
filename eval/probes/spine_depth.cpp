// Where a generated human's spine joints lie in the trunk's cross-section at their height (the
// rest mesh sliced there, segments within 25 cm of the joint's x): the joint and the section's
// length-weighted centroid in front of the section's back (its lowest z), the section's depth
// (z extent) and width (x extent), cm at 1.7 m; one CSV row per seed and spine joint. --auto puts
// spine1 and spine2 kLowerSpineDepth x depth + kLowerSpineWidth x width in front of the back,
// spine3 kSpineBehind behind the centroid (auto_annotation.hpp); spine_depth_fit.py fits the rules.
//   g++ -std=c++17 -O2 -march=native -DNDEBUG -fopenmp -Iinclude -I/usr/include/eigen3 \
//       eval/probes/spine_depth.cpp -o build/spine_depth -lassimp -ltinyobjloader
//   ./build/spine_depth human|holed FIRST LAST [FIRST LAST ...] > spine.csv
#include <cstdio>
#include <string>
#include "smf/data/synth/character.hpp"
using namespace smf;
int main(int argc, char** argv) {
  if (argc < 4 || argc % 2) return std::fprintf(stderr, "usage: spine_depth human|holed FIRST LAST [FIRST LAST ...]\n"), 2;
  const BodyKind kind = std::string(argv[1]) == "holed" ? BodyKind::HumanWithHole : BodyKind::Human;
  std::printf("seed,k,joint_minus_back,centroid_minus_back,depth,width,belly\n");
  for (int a = 2; a + 1 < argc; a += 2)
    for (int seed = atoi(argv[a]); seed <= atoi(argv[a + 1]); ++seed) {
      const BodyShape shape = sample_body_shape(kind, seed);
      const Character ch = make_character(shape, {2000, uint64_t(seed), false});
      const Mesh& m = ch.rest;
      const double cm = 170 / mesh_height(m.V);
      for (int k : {3, 6, 9}) {
        const Eigen::RowVector3d j = ch.rest_joints.row(k);
        double zlo = 1e9, zhi = -1e9, xlo = 1e9, xhi = -1e9, cz = 0, w = 0;
        for (int f = 0; f < m.num_faces(); ++f) {
          std::vector<Eigen::RowVector3d> pts;  // the face's edges crossing the joint's height
          for (int c = 0; c < 3; ++c) {
            const Eigen::RowVector3d p = m.V.row(m.F(f, c)), q = m.V.row(m.F(f, (c + 1) % 3));
            if ((p.y() - j.y()) * (q.y() - j.y()) < 0) pts.push_back(p + (q - p) * (j.y() - p.y()) / (q.y() - p.y()));
          }
          if (pts.size() != 2 || std::abs(0.5 * (pts[0].x() + pts[1].x()) - j.x()) * cm > 25) continue;
          const double l = (pts[0] - pts[1]).norm();
          cz += l * 0.5 * (pts[0].z() + pts[1].z()), w += l;
          for (const auto& p : pts) zlo = std::min(zlo, p.z()), zhi = std::max(zhi, p.z()), xlo = std::min(xlo, p.x()), xhi = std::max(xhi, p.x());
        }
        std::printf("%d,%d,%.2f,%.2f,%.2f,%.2f,%.2f\n", seed, k, cm * (j.z() - zlo), cm * (cz / w - zlo), cm * (zhi - zlo), cm * (xhi - xlo), shape.belly);
      }
    }
}
