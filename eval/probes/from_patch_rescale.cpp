// A try for `annotate --from`, not kept: each target keypoint's faces taken as the nearest to where
// its carried faces' centroid lies, as many (by area) as the source keypoint's scaled by the two
// keypoints' depths squared, against transfer_annotation's carried faces as they are; per keypoint
// mean / worst error against the target's exact annotation, cm at 1.7 m. Source seeds FIRST ..
// FIRST+N-1 (SOURCE_FACES), targets OFFSET seeds on (TARGET_FACES).
//   g++ -std=c++17 -O2 -march=native -DNDEBUG -fopenmp -Iinclude -I/usr/include/eigen3 \
//       eval/probes/from_patch_rescale.cpp -o build/from_patch_rescale -lassimp -ltinyobjloader
//   ./build/from_patch_rescale FIRST N OFFSET SOURCE_FACES TARGET_FACES     (e.g. 1 8 40 2000 3000)
#include <cstdio>
#include <numeric>
#include "smf/data/keypoints/annotation_transfer.hpp"
#include "smf/data/synth/character.hpp"
#include "smf/data/dataset/sequence.hpp"
#include "smf/geom/face_areas.hpp"
using namespace smf;
int main(int argc, char** argv) {
  if (argc != 6) return std::fprintf(stderr, "usage: from_patch_rescale FIRST N OFFSET SOURCE_FACES TARGET_FACES\n"), 2;
  int first = atoi(argv[1]), n = atoi(argv[2]), off = atoi(argv[3]), sf = atoi(argv[4]), tf = atoi(argv[5]);
  Eigen::ArrayXd e0 = Eigen::ArrayXd::Zero(22), e1 = e0, w0 = e0, w1 = e0;
  for (int i = 0; i < n; ++i) {
    int ss = first + i, ts = first + off + i;
    Character s = make_character(sample_body_shape(BodyKind::Human, ss), {sf, uint64_t(ss), false});
    Character t = make_character(sample_body_shape(BodyKind::Human, ts), {tf, uint64_t(ts), false});
    KeypointAnnotation sa = character_annotation(s), ta = character_annotation(t);
    AnnotationTransferOptions o; o.min_confidence = 0;
    AnnotationTransfer tr = transfer_annotation(s.rest.V, s.rest.F, sa, t.rest.V, t.rest.F, o);
    double sc = 1.7 / mesh_height(t.rest.V), ssc = 1.7 / mesh_height(s.rest.V);
    Eigen::MatrixXd kt = keypoint_positions(t.rest, ta), kf = keypoint_positions(t.rest, tr.annotation), ks = keypoint_positions(s.rest, sa);
    Eigen::VectorXd As = face_areas(s.rest.V, s.rest.F), At = face_areas(t.rest.V, t.rest.F);
    Eigen::MatrixXd Ct = face_centroids(t.rest.V, t.rest.F);
    KeypointAnnotation na = tr.annotation;
    for (int k = 0; k < 22; ++k) {
      auto depth = [](const Mesh& m, Eigen::RowVector3d j) { return std::sqrt((m.V.rowwise() - j).rowwise().squaredNorm().minCoeff()); };
      double ds = depth(s.rest, ks.row(k)) * ssc, dt = depth(t.rest, kf.row(k)) * sc;
      double as = 0; for (int f : sa.faces[k]) as += As[f]; as *= ssc * ssc;
      double want = as * (dt / ds) * (dt / ds) / (sc * sc);
      std::vector<int> idx(size_t(t.rest.F.rows())); std::iota(idx.begin(), idx.end(), 0);
      Eigen::VectorXd d2 = (Ct.rowwise() - kf.row(k)).rowwise().squaredNorm();
      std::sort(idx.begin(), idx.end(), [&](int a, int b) { return d2[a] < d2[b]; });
      std::vector<int> nf; double a = 0;
      for (int f : idx) { if (a >= want && !nf.empty()) break; nf.push_back(f); a += At[f]; }
      na.faces[k] = nf;
    }
    Eigen::MatrixXd kn = keypoint_positions(t.rest, na);
    Eigen::ArrayXd d0 = (kf - kt).rowwise().norm().array() * sc * 100, d1 = (kn - kt).rowwise().norm().array() * sc * 100;
    e0 += d0, e1 += d1, w0 = w0.max(d0), w1 = w1.max(d1);
  }
  for (int k = 0; k < 22; ++k) std::printf("%-15s %.1f / %.1f -> %.1f / %.1f\n", keypoint_names()[k].c_str(), e0[k] / n, w0[k], e1[k] / n, w1[k]);
  std::printf("mean / worst %.2f / %.1f -> %.2f / %.1f\n", e0.mean() / n, w0.maxCoeff(), e1.mean() / n, w1.maxCoeff());
}
