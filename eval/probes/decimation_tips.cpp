// How much of a generated human's extremities decimation gives up (it wore them away before the
// lost-extent bound of geom/decimate.hpp, eval/probes/README.md): make_character at several
// face counts (seed 1's x and y extents), and the bodies of human seeds 1-8 meshed at a grid of
// 1.2% of their height (as make_character meshes them, unrotated) then decimated to 1500 faces:
// the extent lost at each of the four extremes (x min/max: the hands; y min/max: soles, crown),
// cm at 1.7 m, mean and worst.
//   g++ -std=c++17 -O2 -march=native -DNDEBUG -fopenmp -Iinclude -I/usr/include/eigen3 \
//       eval/probes/decimation_tips.cpp -o build/decimation_tips
//   ./build/decimation_tips
#include <algorithm>
#include <cstdio>

#include "smf/data/synth/character.hpp"

using namespace smf;

int main() {
  for (int faces : {1200, 1500, 3000, 6000}) {
    CharacterOptions opt;
    opt.target_faces = faces, opt.seed = 1;
    const Mesh m = make_character(sample_body_shape(BodyKind::Human, 1), opt).rest;
    std::printf("make_character seed 1, %d faces: x [%.3f, %.3f] y [%.3f, %.3f] m\n", faces, m.V.col(0).minCoeff(), m.V.col(0).maxCoeff(),
                m.V.col(1).minCoeff(), m.V.col(1).maxCoeff());
  }
  double mean = 0, worst = 0;
  for (int seed = 1; seed <= 8; ++seed) {
    const BodyShape shape = sample_body_shape(BodyKind::Human, seed);
    const ImplicitBody body = body_solid(make_skeleton(shape));
    const double H = shape.height;
    const SampleGrid g = grid_covering(body.bounds(0.05 * H), 0.012 * H, Eigen::Matrix3d::Identity());
    const Mesh dense = largest_component(marching_tetrahedra(body, g));
    auto on_surface = [&](const Eigen::Vector3d& p) { return body.project(p, 1); };
    const Mesh m = decimate(dense, 1500, 7 + seed, 1.0, on_surface);
    const double lost[4] = {m.V.col(0).minCoeff() - dense.V.col(0).minCoeff(), dense.V.col(0).maxCoeff() - m.V.col(0).maxCoeff(),
                            m.V.col(1).minCoeff() - dense.V.col(1).minCoeff(), dense.V.col(1).maxCoeff() - m.V.col(1).maxCoeff()};
    std::printf("seed %d: dense %ld faces, to %ld: lost %.1f %.1f %.1f %.1f cm\n", seed, long(dense.F.rows()), long(m.F.rows()),
                lost[0] * 170 / H, lost[1] * 170 / H, lost[2] * 170 / H, lost[3] * 170 / H);
    for (double l : lost) mean += l * 170 / H / 32, worst = std::max(worst, l * 170 / H);
  }
  std::printf("decimated to 1500 faces: extremity loss %.2f cm mean, %.1f worst\n", mean, worst);
}
