// Build and run (from the repository root, Debian's tinyobjloader):
//   g++ -O2 -fopenmp -std=c++17 -Iinclude -I/usr/include/eigen3 eval/skinning_weights/headroom.cpp -o /tmp/headroom -ltinyobjloader
//   /tmp/headroom /work/data/smf_v2 c00_human; /tmp/headroom /work/data/smf_v2 c06_human
// Headroom: how far below keypoint skinning can per-vertex weights (fitted to training frames of
// the same character, KS's rotations) go on held-out motions of that character?
#include <smf/data/dataset/sequence.hpp>
#include <smf/data/keypoints/keypoint_skinning.hpp>
#include <Eigen/Dense>
#include <iostream>
using namespace smf;
int main(int argc, char** argv) {
  std::string root = argv[1], ch = argv[2];
  std::vector<std::string> train = {"chicken_wings","jumping_jacks","kicks","one_leg_jump","shake_hips","squat","walk","wave","mocap_01_01"};
  std::vector<std::string> test = {"arm_raises","punches"};
  double lambda = argc > 3 ? atof(argv[3]) : 1e-3;
  auto load = [&](const std::string& m) { return read_sequence(root + "/" + ch + "-" + m); };
  Sequence s0 = load("walk");
  KeypointSkinning ks(s0.rest, s0.annotation);
  const KeypointMatrix r = ks.rest_keypoints();
  const int V = s0.rest.num_vertices();
  const double height = s0.rest.V.col(1).maxCoeff() - s0.rest.V.col(1).minCoeff();
  const double cm = 170.0 / height;
  // per-vertex normal equations
  std::vector<Eigen::Matrix<double,22,22>> AtA(V, Eigen::Matrix<double,22,22>::Zero());
  std::vector<Eigen::Matrix<double,22,1>> Aty(V, Eigen::Matrix<double,22,1>::Zero());
  auto bone_pos = [&](const Eigen::MatrixXd& kp, int t, int v, Eigen::Matrix<double,3,22>& A, const std::array<Eigen::Matrix3d,22>& R, const KeypointMatrix& g) {
    for (int b = 0; b < 22; ++b) A.col(b) = R[b] * (s0.rest.V.row(v) - r.row(b)).transpose() + g.row(b).transpose();
  };
  long nframes = 0;
  for (auto& m : train) {
    Sequence s = load(m);
    for (int t = 0; t < s.num_frames(); t += 2) {
      KeypointMatrix g; for (int k = 0; k < 22; ++k) for (int c = 0; c < 3; ++c) g(k,c) = s.keypoints(t, 3*k+c);
      auto R = keypoint_rotations(r, g);
#pragma omp parallel for
      for (int v = 0; v < V; ++v) {
        Eigen::Matrix<double,3,22> A; bone_pos(s.keypoints, t, v, A, R, g);
        AtA[v] += A.transpose() * A; Aty[v] += A.transpose() * s.frames[t].row(v).transpose();
      }
      ++nframes;
    }
  }
  Eigen::MatrixXd W(V, 22);
  const Eigen::MatrixXd& Wks = ks.weights();
  for (int v = 0; v < V; ++v) {
    Eigen::Matrix<double,23,23> K = Eigen::Matrix<double,23,23>::Zero(); Eigen::Matrix<double,23,1> rhs;
    double lam = lambda * AtA[v].trace() / 22;
    K.topLeftCorner<22,22>() = AtA[v] + lam * Eigen::Matrix<double,22,22>::Identity();
    K.block<22,1>(0,22).setOnes(); K.block<1,22>(22,0).setOnes();
    rhs.head<22>() = Aty[v] + lam * Wks.row(v).transpose(); rhs(22) = 1;
    W.row(v) = K.fullPivLu().solve(rhs).head<22>().transpose();
  }
  for (auto& m : test) {
    Sequence s = load(m);
    double eks = 0, efit = 0; long n = 0;
    for (int t = 0; t < s.num_frames(); ++t) {
      KeypointMatrix g; for (int k = 0; k < 22; ++k) for (int c = 0; c < 3; ++c) g(k,c) = s.keypoints(t, 3*k+c);
      auto R = keypoint_rotations(r, g);
      Eigen::MatrixXd X = ks.deform(g);
      for (int v = 0; v < V; ++v) {
        Eigen::Matrix<double,3,22> A; bone_pos(s.keypoints, t, v, A, R, g);
        Eigen::Vector3d y = s.frames[t].row(v).transpose();
        efit += (A * W.row(v).transpose() - y).norm(); eks += (X.row(v).transpose() - y).norm(); ++n;
      }
    }
    std::cout << ch << " " << m << " KS " << eks / n * cm << " cm  fitted-weights " << efit / n * cm << " cm  (train frames " << nframes << ")\n";
  }
}
