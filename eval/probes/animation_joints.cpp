// Where an animated character's limbs turn, from its own animation (the functional joint centre):
// an objective reference for the joints of an artist's MD2 character, against which both its hand
// annotation's joints (JOINTS.json) and `annotate --auto`'s are measured (issue 14).
// For each limb joint, two segments (e.g. thigh and shin: the vertices nearest each bone of the
// hand-placed skeleton at rest, the middle 10-90% of a limb bone) are fitted rigidly to every frame
// (Kabsch); the joint is the rest point c that both carry to the same place, least squares over the
// frames: sum_f |R_A c + t_A - R_B c - t_B|^2. Along a hinge's axis (a knee, an elbow) the frames
// do not tell c: there it keeps the hand-placed joint's position, and the distances are measured
// across the axis only (marked "hinge"). cm at 1.7 m; "spread": the rms distance, over the frames,
// between the two segments' carried points (how well one point explains the motion); "rigid": each
// segment's rms distance from its rigid fit. A joint is trusted where both segments stay rigid
// within 1 cm and one point explains the motion within 1.5: on these low-poly bodies the nearest-
// bone segments often take in a neighbour (a hand hanging by the hip in the lower trunk's).
//   g++ -std=c++17 -O2 -march=native -DNDEBUG -fopenmp -Iinclude -I/usr/include/eigen3 \
//       eval/probes/animation_joints.cpp -o build/animation_joints -lassimp -ltinyobjloader
//   ./build/animation_joints /usr/share/assimp/models/MD2/sydney.md2 data/annotations/sydney_joints.json
#include <Eigen/Dense>
#include <cstdio>
#include <string>
#include <vector>
#include "smf/data/formats/md2.hpp"
#include "smf/data/keypoints/auto_annotation.hpp"
#include "smf/data/keypoints/keypoint_annotation.hpp"
using namespace smf;

namespace {

struct Bone { int from, to; double t0, t1; };  // the part of the bone from->to kept: t in [t0, t1]

// The rigid motion (R, t) that best carries P0 onto P (rows are points): P ~ P0 R^T + t.
void kabsch(const Eigen::MatrixXd& P0, const Eigen::MatrixXd& P, Eigen::Matrix3d& R, Eigen::Vector3d& t) {
  const Eigen::RowVector3d m0 = P0.colwise().mean(), m = P.colwise().mean();
  const Eigen::Matrix3d H = (P0.rowwise() - m0).transpose() * (P.rowwise() - m);
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  D(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0 ? -1 : 1;
  R = svd.matrixV() * D * svd.matrixU().transpose();
  t = m.transpose() - R * m0.transpose();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) return std::fprintf(stderr, "usage: animation_joints MESH.md2 JOINTS.json\n"), 2;
  const Md2Model md2 = read_md2(argv[1]);
  const Mesh rest = md2.rest();
  const Eigen::MatrixXd hand = read_keypoint_joints(argv[2], 0.06).positions;
  const Eigen::MatrixXd autoj = auto_annotate_humanoid(rest.V, rest.F).joints;
  const double cm = 170 / mesh_height(rest.V);
  const auto& parent = keypoint_parents();
  // every bone of the hand-placed skeleton, each vertex assigned to the nearest
  std::vector<std::pair<int, int>> bones;
  for (int k = 1; k < kNumKeypoints; ++k) bones.push_back({parent[size_t(k)], k});
  const int nv = int(rest.V.rows());
  std::vector<int> owner(static_cast<size_t>(nv));
  std::vector<double> along(static_cast<size_t>(nv));  // unclamped position along the owner bone, 0 at `from`
  for (int v = 0; v < nv; ++v) {
    double best = 1e300;
    for (size_t b = 0; b < bones.size(); ++b) {
      const Eigen::RowVector3d a = hand.row(bones[b].first), d = hand.row(bones[b].second) - a;
      const double t = (rest.V.row(v) - a).dot(d) / d.squaredNorm();
      const double dist = (rest.V.row(v) - (a + std::clamp(t, 0.0, 1.0) * d)).squaredNorm();
      if (dist < best) best = dist, owner[size_t(v)] = int(b), along[size_t(v)] = t;
    }
  }
  auto segment = [&](const std::vector<Bone>& parts) {
    std::vector<int> out;
    for (int v = 0; v < nv; ++v)
      for (const Bone& p : parts)
        if (bones[size_t(owner[size_t(v)])] == std::make_pair(p.from, p.to) && along[size_t(v)] >= p.t0 && along[size_t(v)] <= p.t1)
          out.push_back(v);
    return out;
  };
  const double kMid0 = 0.1, kMid1 = 0.9, kAll0 = -1e9, kAll1 = 1e9;
  const std::vector<Bone> lower_trunk = {{0, 3, kAll0, kAll1}, {3, 6, kAll0, kAll1}};
  const std::vector<Bone> upper_trunk = {{6, 9, kAll0, kAll1}, {9, 12, kAll0, 0.5}, {9, 13, kAll0, 0.5}, {9, 14, kAll0, 0.5}};
  struct Joint { int k; std::vector<Bone> a, b; };
  std::vector<Joint> joints;
  for (int side = 0; side < 2; ++side) {
    const int hip = 1 + side, knee = 4 + side, ankle = 7 + side, foot = 10 + side, shoulder = 16 + side, elbow = 18 + side,
              wrist = 20 + side;
    joints.push_back({hip, lower_trunk, {{hip, knee, kMid0, kMid1}}});
    joints.push_back({knee, {{hip, knee, kMid0, kMid1}}, {{knee, ankle, kMid0, kMid1}}});
    joints.push_back({ankle, {{knee, ankle, kMid0, kMid1}}, {{ankle, foot, kAll0, kAll1}}});
    joints.push_back({shoulder, upper_trunk, {{shoulder, elbow, kMid0, kMid1}}});
    joints.push_back({elbow, {{shoulder, elbow, kMid0, kMid1}}, {{elbow, wrist, kMid0, kMid1}}});
    joints.push_back({wrist, {{elbow, wrist, kMid0, kMid1}}, {{elbow, wrist, 1.05, kAll1}}});
  }
  joints.push_back({12, upper_trunk, {{12, 15, 0.3, kAll1}}});
  std::printf("%d frames; cm at 1.7 m\n%-15s %7s %9s %6s %5s %22s %6s %9s\n", md2.num_frames(), "joint", "verts", "rigid", "spread",
              "hinge", "joint", "hand off", "auto off");
  double sum_h = 0, sum_a = 0;
  int n_trusted = 0;
  for (const Joint& j : joints) {
    const std::vector<int> A = segment(j.a), B = segment(j.b);
    if (A.size() < 3 || B.size() < 3) {
      std::printf("%-15s too few vertices (%zu, %zu)\n", keypoint_names()[size_t(j.k)].c_str(), A.size(), B.size());
      continue;
    }
    auto rows = [&](const Eigen::MatrixXd& X, const std::vector<int>& idx) {
      Eigen::MatrixXd out(idx.size(), 3);
      for (size_t i = 0; i < idx.size(); ++i) out.row(Eigen::Index(i)) = X.row(idx[i]);
      return out;
    };
    const Eigen::MatrixXd A0 = rows(rest.V, A), B0 = rows(rest.V, B);
    Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
    Eigen::Vector3d r = Eigen::Vector3d::Zero();
    std::vector<Eigen::Matrix3d> dR;
    std::vector<Eigen::Vector3d> dt;
    double rigid_a = 0, rigid_b = 0;  // each segment's rms distance from its rigid fit
    for (const Eigen::MatrixXd& X : md2.frames) {
      Eigen::Matrix3d Ra, Rb;
      Eigen::Vector3d ta, tb;
      const Eigen::MatrixXd Af = rows(X, A), Bf = rows(X, B);
      kabsch(A0, Af, Ra, ta), kabsch(B0, Bf, Rb, tb);
      rigid_a += ((A0 * Ra.transpose()).rowwise() + ta.transpose() - Af).squaredNorm() / double(A.size());
      rigid_b += ((B0 * Rb.transpose()).rowwise() + tb.transpose() - Bf).squaredNorm() / double(B.size());
      dR.push_back(Ra - Rb), dt.push_back(tb - ta);
      M += dR.back().transpose() * dR.back(), r += dR.back().transpose() * dt.back();
    }
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(M);
    const Eigen::Vector3d c0 = hand.row(j.k).transpose();
    Eigen::Vector3d c = c0;
    const bool hinge = eig.eigenvalues()(0) < 0.02 * eig.eigenvalues()(2);
    for (int i = hinge ? 1 : 0; i < 3; ++i) {
      const Eigen::Vector3d e = eig.eigenvectors().col(i);
      c += e * (e.dot(r - M * c0) / eig.eigenvalues()(i));
    }
    double spread = 0;
    for (size_t f = 0; f < dR.size(); ++f) spread += (dR[f] * c - dt[f]).squaredNorm();
    spread = cm * std::sqrt(spread / double(dR.size()));
    auto off = [&](const Eigen::RowVector3d& p) {
      Eigen::Vector3d d = c - p.transpose();
      if (hinge) d -= eig.eigenvectors().col(0) * eig.eigenvectors().col(0).dot(d);
      return cm * d.norm();
    };
    const double h = off(hand.row(j.k)), a = off(autoj.row(j.k));
    const double nf = double(md2.frames.size());
    const bool trusted = cm * std::sqrt(rigid_a / nf) < 1 && cm * std::sqrt(rigid_b / nf) < 1 && spread < 1.5;
    if (trusted) sum_h += h, sum_a += a, ++n_trusted;
    std::printf("%-15s %3zu+%-3zu %4.1f %4.1f %6.1f %5s  (%6.3f %6.3f %6.3f) %6.1f %9.1f %s\n", keypoint_names()[size_t(j.k)].c_str(), A.size(), B.size(),
                cm * std::sqrt(rigid_a / nf), cm * std::sqrt(rigid_b / nf), spread,
                hinge ? "hinge" : "", c.x(), c.y(), c.z(), h, a, trusted ? "trusted" : "");
  }
  std::printf("mean over the %d trusted joints: hand %.1f, auto %.1f\n", n_trusted, sum_h / std::max(n_trusted, 1), sum_a / std::max(n_trusted, 1));
}
