// What make_character's decimation gives up and how regular its triangles are: humans, holed humans
// and quadrupeds of seeds 1-6 at 1000 and 1600 faces, against the same characters at 8000 faces
// (extremity loss: each of the six bounding-box extremes, cm at 1.7 m), the share of faces of
// quality < 0.2 (twice the area over the longest edge squared, 1 for an equilateral triangle) and
// the seconds per character. The table in eval/probes/README.md ("Generated hands worn away") set
// the decimation of before (git show 6f67109:include/smf/geom/decimate.hpp, placed first on the
// include path) beside the present one:
//   g++ -std=c++17 -O2 -march=native -DNDEBUG -fopenmp -Iinclude -I/usr/include/eigen3 \
//       eval/probes/decimation_quality.cpp -o build/decimation_quality
//   mkdir -p /tmp/olddec/smf/geom && git show 6f67109:include/smf/geom/decimate.hpp > /tmp/olddec/smf/geom/decimate.hpp
//   g++ ... -I/tmp/olddec -Iinclude ... -o build/decimation_quality_old
//   OMP_NUM_THREADS=1 ./build/decimation_quality          (about a minute)
#include <chrono>
#include <cstdio>
#include "smf/data/synth/character.hpp"
using namespace smf;
int main() {
  for (BodyKind kind : {BodyKind::Human, BodyKind::HumanWithHole, BodyKind::Quadruped}) {
    double loss = 0, worst_loss = 0, bad = 0, minq = 1, secs = 0; int n = 0;
    for (int seed = 1; seed <= 6; ++seed) for (int faces : {1000, 1600}) {
      const BodyShape shape = sample_body_shape(kind, seed);
      CharacterOptions big; big.target_faces = 8000; big.seed = seed;
      const Mesh ref = make_character(shape, big).rest;
      CharacterOptions opt; opt.target_faces = faces; opt.seed = seed;
      auto t0 = std::chrono::steady_clock::now();
      const Mesh m = make_character(shape, opt).rest;
      secs += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      for (int c = 0; c < 3; ++c) {
        double l1 = (m.V.col(c).minCoeff() - ref.V.col(c).minCoeff()) * 170 / shape.height, l2 = (ref.V.col(c).maxCoeff() - m.V.col(c).maxCoeff()) * 170 / shape.height;
        loss += (l1 + l2) / 6; worst_loss = std::max({worst_loss, l1, l2});
      }
      int nbad = 0;
      for (int f = 0; f < m.num_faces(); ++f) {
        Eigen::Vector3d a = m.V.row(m.F(f,0)), b = m.V.row(m.F(f,1)), c = m.V.row(m.F(f,2));
        double area2 = (b-a).cross(c-a).norm(), e2 = std::max({(b-a).squaredNorm(), (c-b).squaredNorm(), (a-c).squaredNorm()});
        double q = area2 / e2 / (std::sqrt(3.0)/2);  // 1 for equilateral
        minq = std::min(minq, q); if (q < 0.2) ++nbad;
      }
      bad += double(nbad) / m.num_faces(); ++n;
    }
    std::printf("%-10s extent loss %.2f cm mean %.1f worst | faces q<0.2 %.1f%% min q %.3f | %.2f s per character\n", body_kind_name(kind), loss / n, worst_loss, 100 * bad / n, minq, secs / n);
  }
}
