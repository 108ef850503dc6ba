// Where a bent elbow lies between its ring's centre and where the arm's two axes meet (issue 14):
// on idle rest poses (elbows bent 0-145 degrees), for each elbow whose axes lie kBentElbow degrees
// apart or more, the joint's distance (cm at 1.7 m) from the ring's centre, from the axes' meeting
// point and from the point kBendShare of the way between (what `annotate --auto` places), mean /
// worst, and the share that least squares gives. The axes are rebuilt from the trace's ring centres
// as auto_annotation.hpp's elbow_at_bend takes them.
//   g++ -std=c++17 -O2 -march=native -DNDEBUG -fopenmp -Iinclude -I/usr/include/eigen3 \
//       eval/probes/bend_share.cpp -o build/bend_share -lassimp -ltinyobjloader
//   ./build/bend_share FIRST LAST          (kBendShare was set on 41 80)
#include <cstdio>
#include <string>
#include "smf/data/keypoints/auto_annotation.hpp"
#include "smf/data/synth/character.hpp"
#include "smf/data/synth/rest_pose.hpp"
using namespace smf;
using namespace smf::auto_annotation_detail;
int main(int argc, char** argv) {
  if (argc != 3) return std::fprintf(stderr, "usage: bend_share FIRST LAST\n"), 2;
  double sum[3] = {0, 0, 0}, worst[3] = {0, 0, 0}, num = 0, den = 0;
  int n = 0;
  for (int seed = atoi(argv[1]); seed <= atoi(argv[2]); ++seed) {
    Character ch = make_character(sample_body_shape(BodyKind::Human, seed), {2000, uint64_t(seed), false});
    ch = posed_at_rest(std::move(ch), sample_rest_pose(BodyKind::Human, uint64_t(seed)));
    AutoAnnotationTrace tr;
    AutoAnnotationOptions opt;
    opt.trace = &tr;
    try {
      auto_annotate_humanoid(ch.rest.V, ch.rest.F, opt);
    } catch (const AutoAnnotationRefused&) {
      continue;
    }
    auto value = [&](const std::string& name) {
      for (const auto& [k, v] : tr.values)
        if (k == name) return v;
      throw std::runtime_error("no trace value " + name);
    };
    const Eigen::MatrixXd J = ((ch.rest_joints.rowwise() - tr.origin) * tr.scale) * tr.rotation;  // working frame
    for (int side = 0; side < 2; ++side) {
      const std::vector<Eigen::RowVector3d>& ring = tr.arm_axis[size_t(side)];  // at t = 0.01, 0.02, ...
      auto at = [&](double t) {  // as annotate_standing's
        const double u = std::clamp(t / 0.01 - 1, 0.0, double(ring.size() - 1));
        const size_t i = std::min(size_t(u), ring.size() - 2);
        return Eigen::RowVector3d((1 - (u - double(i))) * ring[i] + (u - double(i)) * ring[i + 1]);
      };
      const std::string s = side == 0 ? "left" : "right";
      const double t_w = value(s + "_wrist_t"), t_sh = value(s + "_shoulder_t"), t_e = t_w + 0.47 * (t_sh - t_w);
      const Eigen::RowVector3d centre = at(t_e), a0 = at(t_w + kBendClear), a1 = at(t_e - 2 * kBendClear),
                               b0 = at(t_e + 2 * kBendClear), b1 = at(t_sh - 2 * kBendClear);
      const Eigen::RowVector3d meet = toward_bend(centre, a0, a1, b0, b1, kBentElbow, 1e9, 1.0);
      if (meet == centre) continue;  // straighter than kBentElbow
      const Eigen::RowVector3d joint = J.row(18 + side), placed = centre + kBendShare * (meet - centre);
      const double d[3] = {100 * (centre - joint).norm(), 100 * (meet - joint).norm(), 100 * (placed - joint).norm()};
      for (int i = 0; i < 3; ++i) sum[i] += d[i], worst[i] = std::max(worst[i], d[i]);
      num += (joint - centre).dot(meet - centre), den += (meet - centre).squaredNorm(), ++n;
    }
  }
  std::printf("%d bent elbows; cm off mean / worst: ring's centre %.1f / %.1f, axes' meeting point %.1f / %.1f, %.2f of the way %.1f / %.1f; "
              "least squares share %.2f\n", n, sum[0] / n, worst[0], sum[1] / n, worst[1], kBendShare, sum[2] / n, worst[2], num / den);
}
