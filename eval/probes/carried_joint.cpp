// An experiment on `annotate --from` (eval/annotation/README.md, "Propagated annotation"): the
// spine keypoints re-derived on the target by the generator's radius rule (faces within 1.35 x the
// joint's depth), the source joint inverted from its faces (the joint whose ball covers them best,
// area-weighted Jaccard, grid search 2 cm then 0.5 cm), carried by a least-squares affine fit of the
// deformation over the source vertices near it. Prints the keypoint error (cm at 1.7 m, mean /
// worst) of the transfer as it is and with the spine re-derived; with a sixth argument, per keypoint.
//   g++ -std=c++17 -O2 -march=native -DNDEBUG -fopenmp -Iinclude -I/usr/include/eigen3 \
//       eval/probes/carried_joint.cpp -o build/carried_joint -lassimp -ltinyobjloader
//   ./build/carried_joint SOURCE_SEED SOURCE_FACES TARGET_SEED TARGET_FACES [v]
#include <cstdio>
#include <Eigen/Dense>
#include "smf/data/synth/character.hpp"
#include "smf/data/dataset/sequence.hpp"
#include "smf/data/keypoints/annotation_transfer.hpp"
using namespace smf;
static std::vector<int> ball_faces(const Eigen::MatrixXd& V, const Eigen::MatrixXd& C, const Eigen::RowVector3d& j, double scale, double* depth = nullptr) {
  const double d = std::sqrt((V.rowwise() - j).rowwise().squaredNorm().minCoeff()), r = scale * d + 1e-6;
  if (depth) *depth = d;
  std::vector<int> out;
  const Eigen::VectorXd d2 = (C.rowwise() - j).rowwise().squaredNorm();
  for (int f = 0; f < C.rows(); ++f) if (d2[f] <= r * r) out.push_back(f);
  if (out.empty()) { Eigen::Index g; d2.minCoeff(&g); out.push_back(int(g)); }
  return out;
}
int main(int argc, char** argv) {
  if (argc < 5) return std::fprintf(stderr, "usage: carried_joint SOURCE_SEED SOURCE_FACES TARGET_SEED TARGET_FACES [v]\n"), 2;
  const int ss = atoi(argv[1]), sf = atoi(argv[2]), ts = atoi(argv[3]), tf = atoi(argv[4]);
  const Character S = make_character(sample_body_shape(BodyKind::Human, ss), {sf, uint64_t(ss), false});
  const Character T = make_character(sample_body_shape(BodyKind::Human, ts), {tf, uint64_t(ts), false});
  const KeypointAnnotation as = character_annotation(S), at = character_annotation(T);
  AnnotationTransferOptions o; o.min_confidence = 0;
  const AnnotationTransfer tr = transfer_annotation(S.rest.V, S.rest.F, as, T.rest.V, T.rest.F, o);
  const Eigen::MatrixXd Cs = face_centroids(S.rest.V, S.rest.F), Ct = face_centroids(T.rest.V, T.rest.F);
  const Eigen::VectorXd As = 0.5 * face_area_vectors(S.rest.V, S.rest.F).rowwise().norm();
  const double hs = mesh_height(S.rest.V), cm = 170 / mesh_height(T.rest.V);
  KeypointAnnotation re;
  double jac_min = 1;
  for (int k = 0; k < kNumKeypoints; ++k) {
    const auto& P = as.faces[size_t(k)];
    std::vector<char> in(size_t(S.rest.F.rows()), 0);
    double aP = 0;
    for (int f : P) in[size_t(f)] = 1, aP += As[f];
    Eigen::RowVector3d c = Eigen::RowVector3d::Zero();
    for (int f : P) c += Cs.row(f) / double(P.size());
    auto score = [&](const Eigen::RowVector3d& j) {
      double inter = 0, uni = aP;
      for (int f : ball_faces(S.rest.V, Cs, j, 1.35)) if (in[size_t(f)]) inter += As[f]; else uni += As[f];
      return inter / uni;
    };
    Eigen::RowVector3d best = c; double bs = score(c);
    for (double step : {0.02, 0.005}) {
      const Eigen::RowVector3d c0 = best; const int n = step > 0.01 ? 8 : 4;
      for (int a = -n; a <= n; ++a) for (int b = -n; b <= n; ++b) for (int e = -n; e <= n; ++e) {
        const Eigen::RowVector3d j = c0 + step * hs / 1.7 * Eigen::RowVector3d(a, b, e);
        const double sc = score(j); if (sc > bs) bs = sc, best = j;
      }
    }
    jac_min = std::min(jac_min, bs);
    double ds; ball_faces(S.rest.V, Cs, best, 1.35, &ds);
    // local affine: source vertices within max(2 x radius, 10 cm) of the joint -> deformed
    const double R = std::max(2 * 1.35 * ds, 0.10 * hs / 1.7);
    std::vector<int> vs;
    for (int v = 0; v < S.rest.V.rows(); ++v) if ((S.rest.V.row(v) - best).norm() < R) vs.push_back(v);
    Eigen::MatrixXd X(vs.size(), 4), Y(vs.size(), 3);
    for (size_t i = 0; i < vs.size(); ++i) X.row(i) << S.rest.V.row(vs[i]) - best, 1, Y.row(i) = tr.deformed_source.row(vs[i]);
    const Eigen::MatrixXd A = X.colPivHouseholderQr().solve(Y);
    const Eigen::RowVector3d jt = A.row(3);  // the joint at the local origin
    re.faces[size_t(k)] = (k == 3 || k == 6 || k == 9) ? ball_faces(T.rest.V, Ct, jt, 1.35) : tr.annotation.faces[size_t(k)];
  }
  const Eigen::MatrixXd K = keypoint_positions(T.rest, at), Kc = keypoint_positions(T.rest, tr.annotation), Kr = keypoint_positions(T.rest, re);
  const Eigen::VectorXd ec = (Kc - K).rowwise().norm() * cm, er = (Kr - K).rowwise().norm() * cm;
  std::printf("%d/%d -> %d/%d  carried %.2f / %.2f   re-derived %.2f / %.2f   (inversion Jaccard min %.2f)  spine1 %.1f -> %.1f spine2 %.1f -> %.1f\n", ss, sf, ts, tf,
              ec.mean(), ec.maxCoeff(), er.mean(), er.maxCoeff(), jac_min, ec[3], er[3], ec[6], er[6]);
  if (argc > 5) for (int k = 0; k < kNumKeypoints; ++k) std::printf("  %-15s %.1f -> %.1f\n", keypoint_names()[size_t(k)].c_str(), ec[k], er[k]);
}
