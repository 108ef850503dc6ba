// Where an animated character's limbs turn, from its own animation (the functional joint centre):
// an objective reference for the joints of an artist's character (an MD2, or a rigged asset with an
// animation, read as `evaluate --md2` reads it: 1.7 m tall), against which both its reference joints
// (JOINTS.json: hand-placed; or MAP.txt, keypoint-to-bone lines as rig_joints.cpp reads them: the
// rig's bones, a keypoint not listed taking --auto's joint) and `annotate --auto`'s are measured
// (issue 14). On a rigged character the rig's joints are where its skin turns: a check of the method.
//
// The body is cut into rigid parts: first each vertex to the nearest bone of --auto's skeleton (the
// reference's with CUT_BY_REFERENCE=1; vertices nearer a joint than 1.6 x its depth left out); then, four times, each part's rigid
// motion from the rest frame fitted in every frame (Kabsch) and every vertex given to the part whose
// motion carries it best, where that is within RIGID cm on average and the next best part's CLEAR
// times as far off (a hand hanging by the thigh goes with the forearm, whatever bone it lies near).
// Each joint is then the point both parts it links carry alike, least squares over the frames:
// sum_f |R_A c + t_A - R_B c - t_B|^2. A joint turned about one axis only (a hinge: the smallest
// eigenvalue of the normal matrix under 0.1 of the largest) fixes a line, not a point: distances
// are then across it; a joint turned less than 10 degrees is not measured. Cm at 1.7 m; "spread":
// the rms distance over the frames between the two parts' carried points (how well one point
// explains the motion); the means take the joints it explains within 1.5 cm. RIGID 4, CLEAR 1.2
// unless set in the environment.
//   g++ -std=c++17 -O2 -march=native -DNDEBUG -fopenmp -DSMF_HAVE_ASSIMP -Iinclude -I/usr/include/eigen3 \
//       eval/probes/animation_joints.cpp -o build/animation_joints -lassimp -ltinyobjloader
//   ./build/animation_joints /usr/share/assimp/models/X/BCN_Epileptic.X eval/probes/rig_joints_bcn.txt
//   ./build/animation_joints /usr/share/assimp/models/MD2/sydney.md2 data/annotations/sydney_joints.json
#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include "smf/data/formats/assimp_scene.hpp"
#include "smf/data/keypoints/auto_annotation.hpp"
#include "smf/data/keypoints/keypoint_annotation.hpp"
#include "smf/eval/evaluation_plan.hpp"
using namespace smf;

namespace {
// The rigid part each bone (named by its child keypoint) belongs to; 22 and 23: the hands, beyond
// the wrists; 24: the chest with the collars and the shoulder girdle.
constexpr int kParts = 25, kChest = 24;
constexpr int kRefinements = 4;                 // rounds of vertices joining the part that moves them
constexpr double kMaxSpread = 1.5;             // cm at 1.7 m: a joint explained worse is left out of the means
constexpr double kMinTurn = 10 * M_PI / 180;    // a joint turned less over the frames is not measured
int part_of_bone(int k) {
  switch (k) {
    case 1: case 2: case 3: return 0;  // the pelvis
    case 12: case 13: case 14: case 16: case 17: return kChest;
    default: return k;
  }
}
struct Articulation { int joint, above, below; };  // the keypoint, the parts on either side
const Articulation kArticulations[] = {
    {1, 0, 4}, {2, 0, 5}, {4, 4, 7}, {5, 5, 8}, {7, 7, 10}, {8, 8, 11}, {3, 0, 6}, {6, 6, 9}, {9, 9, kChest},
    {12, kChest, 15}, {16, kChest, 18}, {17, kChest, 19}, {18, 18, 20}, {19, 19, 21}, {20, 20, 22}, {21, 21, 23}};
struct Rigid { Eigen::Matrix3d R; Eigen::Vector3d t; };  // rest point x goes to R x + t

Rigid kabsch(const Eigen::MatrixXd& X, const Eigen::MatrixXd& Y, const std::vector<int>& I) {
  Eigen::Vector3d cx = Eigen::Vector3d::Zero(), cy = cx;
  for (int i : I) cx += X.row(i).transpose(), cy += Y.row(i).transpose();
  cx /= double(I.size()), cy /= double(I.size());
  Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
  for (int i : I) H += (X.row(i).transpose() - cx) * (Y.row(i).transpose() - cy).transpose();
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  D(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0 ? -1 : 1;
  const Eigen::Matrix3d R = svd.matrixV() * D * svd.matrixU().transpose();
  return {R, cy - R * cx};
}
double segment_distance(const Eigen::RowVector3d& x, const Eigen::RowVector3d& a, const Eigen::RowVector3d& b) {
  const Eigen::RowVector3d ab = b - a;
  const double t = ab.squaredNorm() > 0 ? std::clamp((x - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
  return (x - a - t * ab).norm();
}
double env(const char* name, double fallback) { return std::getenv(name) ? std::atof(std::getenv(name)) : fallback; }
}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) return std::fprintf(stderr, "usage: animation_joints CHARACTER JOINTS.json|MAP.txt\n"), 2;
  const Md2Model anim = read_animated_character(argv[1]);
  const Mesh rest = anim.rest();
  const double cm = 170 / mesh_height(rest.V);
  const Eigen::MatrixXd autoj = auto_annotate_humanoid(rest.V, rest.F).joints;
  const std::string reference = argv[2];
  Eigen::MatrixXd reference_joints = autoj;  // 22 by 3
  if (reference.size() > 5 && reference.substr(reference.size() - 5) == ".json") {
    reference_joints = read_keypoint_joints(reference, 0.06).positions;
  } else {
    const RiggedAsset asset(argv[1], 1.7);  // the scale read_animated_character gives the frames
    std::ifstream map(reference);
    if (!map) return std::fprintf(stderr, "animation_joints: cannot read %s\n", reference.c_str()), 2;
    for (std::string k, b; map >> k >> b;) reference_joints.row(keypoint_index(k)) = asset.rest_node_position(b).transpose();
  }
  // the first cut: the bones (and the hands, from the wrists outwards), each joint's core left out
  const Eigen::MatrixXd& J = std::getenv("CUT_BY_REFERENCE") ? reference_joints : autoj;  // the first cut's skeleton
  const auto& parent = keypoint_parents();
  std::vector<std::pair<Eigen::RowVector3d, Eigen::RowVector3d>> bone(kChest);
  for (int k = 1; k < kNumKeypoints; ++k) bone[size_t(k)] = {J.row(parent[size_t(k)]), J.row(k)};
  for (int s = 0; s < 2; ++s) bone[size_t(22 + s)] = {J.row(20 + s), J.row(20 + s) + 0.6 * (J.row(20 + s) - J.row(18 + s))};
  std::vector<double> exclusion(kNumKeypoints, 0.0);
  for (const Articulation& art : kArticulations)
    exclusion[size_t(art.joint)] = 1.6 * (rest.V.rowwise() - J.row(art.joint)).rowwise().norm().minCoeff();
  std::vector<std::vector<int>> core(kParts);
  for (Eigen::Index i = 0; i < rest.V.rows(); ++i) {
    const Eigen::RowVector3d x = rest.V.row(i);
    bool near_joint = false;
    for (const Articulation& art : kArticulations) near_joint |= (x - J.row(art.joint)).norm() < exclusion[size_t(art.joint)];
    if (near_joint) continue;
    int best = -1;
    double d_best = 1e300;
    for (int k = 1; k < kChest; ++k)
      if (const double d = segment_distance(x, bone[size_t(k)].first, bone[size_t(k)].second); d < d_best) d_best = d, best = k;
    core[size_t(part_of_bone(best))].push_back(int(i));
  }
  // each part's motion from its core; then every vertex to the part that carries it best
  const int T = anim.num_frames();
  const double rigid = env("RIGID", 4.0) / cm, clear = env("CLEAR", 1.2);  // RIGID: cm at 1.7 m, here in the mesh's units
  std::vector<std::vector<Rigid>> motion(kParts);  // [part][frame]; empty: too few vertices
  auto fit_motions = [&] {
    for (int p = 0; p < kParts; ++p) {
      motion[size_t(p)].clear();
      if (core[size_t(p)].size() < 6) continue;
      for (int f = 0; f < T; ++f) motion[size_t(p)].push_back(kabsch(rest.V, anim.frames[size_t(f)], core[size_t(p)]));
    }
  };
  for (int round = 0; round < kRefinements; ++round) {
    fit_motions();
    std::vector<std::vector<int>> next(kParts);
    for (Eigen::Index i = 0; i < rest.V.rows(); ++i) {
      double best = 1e300, second = 1e300;
      int part = -1;
      for (int p = 0; p < kParts; ++p) {
        if (motion[size_t(p)].empty()) continue;
        double e = 0;
        for (int f = 0; f < T; ++f) {
          const Rigid& m = motion[size_t(p)][size_t(f)];
          e += (m.R * rest.V.row(i).transpose() + m.t - anim.frames[size_t(f)].row(i).transpose()).norm() / T;
        }
        if (e < best) second = best, best = e, part = p;
        else second = std::min(second, e);
      }
      if (part >= 0 && best < rigid && second > clear * best) next[size_t(part)].push_back(int(i));
    }
    core = next;
  }
  fit_motions();
  // each joint: the point its two parts carry alike
  std::printf("%d frames, %ld vertices; cm at 1.7 m\n", T, long(rest.V.rows()));
  std::printf("%-15s %7s %5s %6s %5s %9s %9s   %s\n", "joint", "verts", "turn", "spread", "hinge", "reference", "--auto", "found - --auto (x y z)");
  double sum_ref = 0, sum_auto = 0, worst_ref = 0, worst_auto = 0;
  int n = 0;
  for (const Articulation& art : kArticulations) {
    const int k = art.joint;
    const std::vector<Rigid>&A = motion[size_t(art.above)], &B = motion[size_t(art.below)];
    if (A.empty() || B.empty()) {
      std::printf("%-15s too few vertices (%zu, %zu)\n", keypoint_names()[size_t(k)].c_str(), core[size_t(art.above)].size(),
                  core[size_t(art.below)].size());
      continue;
    }
    Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
    Eigen::Vector3d r = Eigen::Vector3d::Zero();
    double turn = 0;
    for (int f = 0; f < T; ++f) {
      const Eigen::Matrix3d dR = A[size_t(f)].R - B[size_t(f)].R;
      M += dR.transpose() * dR, r += dR.transpose() * (B[size_t(f)].t - A[size_t(f)].t);
      turn = std::max(turn, Eigen::AngleAxisd(A[size_t(f)].R.transpose() * B[size_t(f)].R).angle());
    }
    if (turn < kMinTurn) {
      std::printf("%-15s turned %.0f degrees at most: not measured\n", keypoint_names()[size_t(k)].c_str(), turn * 180 / M_PI);
      continue;
    }
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(M);  // ascending eigenvalues
    const bool hinge = eig.eigenvalues()(0) < 0.1 * eig.eigenvalues()(2);
    const Eigen::Vector3d axis = eig.eigenvectors().col(0);
    const Eigen::Vector3d x_auto = autoj.row(k).transpose();
    Eigen::Vector3d c = x_auto;  // along a hinge's axis the frames do not tell: --auto's joint kept there
    for (int e = hinge ? 1 : 0; e < 3; ++e) {
      const Eigen::Vector3d v = eig.eigenvectors().col(e);
      c += v * (v.dot(r - M * x_auto) / eig.eigenvalues()(e));
    }
    double spread = 0;
    for (int f = 0; f < T; ++f) spread += (A[size_t(f)].R * c + A[size_t(f)].t - B[size_t(f)].R * c - B[size_t(f)].t).squaredNorm() / T;
    auto off = [&](const Eigen::Vector3d& x) {
      Eigen::Vector3d d = c - x;
      if (hinge) d -= axis * axis.dot(d);
      return cm * d.norm();
    };
    const double d_ref = off(reference_joints.row(k).transpose()), d_auto = off(x_auto);
    const Eigen::Vector3d d = cm * (c - x_auto);
    const bool trusted = cm * std::sqrt(spread) < kMaxSpread;
    std::printf("%-15s %3zu+%-3zu %4.0f° %6.2f %5s %9.1f %9.1f   %5.1f %5.1f %5.1f%s\n", keypoint_names()[size_t(k)].c_str(),
                core[size_t(art.above)].size(), core[size_t(art.below)].size(), turn * 180 / M_PI, cm * std::sqrt(spread),
                hinge ? "hinge" : "", d_ref, d_auto, d.x(), d.y(), d.z(), trusted ? "" : "   (not one point)");
    if (!trusted) continue;
    sum_ref += d_ref, sum_auto += d_auto, worst_ref = std::max(worst_ref, d_ref), worst_auto = std::max(worst_auto, d_auto), ++n;
  }
  std::printf("mean / worst over the %d joints one point explains: reference %.1f / %.1f, --auto %.1f / %.1f\n", n, sum_ref / std::max(n, 1), worst_ref,
              sum_auto / std::max(n, 1), worst_auto);
}
