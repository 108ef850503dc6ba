// Where a generated human's shoulder joints lie across the body (T-pose): half the distance
// between them against the chest's half-width 12 cm below them (the rest mesh sliced there,
// within 30 cm of the pelvis's x), cm at 1.7 m, one row per seed, then the least-squares line
// x = a + b * half-width and its residuals. --auto puts a level arm's shoulder there
// (kShoulderOut, kShoulderOfChest in auto_annotation.hpp: set with seeds 1-8 and 41-80).
//   g++ -std=c++17 -O2 -march=native -DNDEBUG -fopenmp -Iinclude -I/usr/include/eigen3 \
//       eval/probes/shoulder_width.cpp -o build/shoulder_width -lassimp -ltinyobjloader
//   ./build/shoulder_width FIRST LAST [FIRST LAST ...]
#include <cstdio>
#include <vector>
#include "smf/data/synth/character.hpp"
using namespace smf;
int main(int argc, char** argv) {
  if (argc < 3 || argc % 2 == 0) return std::fprintf(stderr, "usage: shoulder_width FIRST LAST [FIRST LAST ...]\n"), 2;
  std::vector<double> hw, sx;
  std::printf("seed,shoulder_x,chest_half_width\n");
  for (int a = 1; a + 1 < argc; a += 2)
    for (int seed = atoi(argv[a]); seed <= atoi(argv[a + 1]); ++seed) {
      const Character ch = make_character(sample_body_shape(BodyKind::Human, seed), {2000, uint64_t(seed), false});
      const Mesh& m = ch.rest;
      const double cm = 170 / mesh_height(m.V), mid = ch.rest_joints(0, 0);
      const double y = 0.5 * (ch.rest_joints(16, 1) + ch.rest_joints(17, 1)) - 12 / cm;
      double lo = 1e9, hi = -1e9;
      for (int f = 0; f < m.num_faces(); ++f)
        for (int c = 0; c < 3; ++c) {
          const Eigen::RowVector3d p = m.V.row(m.F(f, c)), q = m.V.row(m.F(f, (c + 1) % 3));
          if ((p.y() - y) * (q.y() - y) >= 0) continue;
          const double x = p.x() + (q.x() - p.x()) * (y - p.y()) / (q.y() - p.y());
          if (std::abs(x - mid) * cm < 30) lo = std::min(lo, x), hi = std::max(hi, x);
        }
      hw.push_back(cm * 0.5 * (hi - lo));
      sx.push_back(cm * 0.5 * (ch.rest_joints(16, 0) - ch.rest_joints(17, 0)));
      std::printf("%d,%.2f,%.2f\n", seed, sx.back(), hw.back());
    }
  const double n = double(hw.size());
  double mh = 0, ms = 0, shh = 0, shs = 0;
  for (size_t i = 0; i < hw.size(); ++i) mh += hw[i] / n, ms += sx[i] / n;
  for (size_t i = 0; i < hw.size(); ++i) shh += (hw[i] - mh) * (hw[i] - mh), shs += (hw[i] - mh) * (sx[i] - ms);
  const double b = shs / shh, a = ms - b * mh;
  double mean = 0, worst = 0;
  for (size_t i = 0; i < hw.size(); ++i) mean += std::abs(a + b * hw[i] - sx[i]) / n, worst = std::max(worst, std::abs(a + b * hw[i] - sx[i]));
  std::printf("fit: shoulder x = %.2f cm + %.3f x chest half-width; residual mean %.2f, worst %.2f cm (%d bodies)\n", a, b, mean, worst, int(n));
}
