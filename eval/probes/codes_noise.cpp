// The noise of the motion codes against the keypoint displacements they encode: rms of z, of W dz and
// of W^2 d2z (central differences, W/2 = 16 and W^2 = 1024 for the 32-frame window) on three
// training sequences (the figures in temporal_module.hpp and eval/probes/README.md).
//   g++ -std=c++17 -O1 -DNDEBUG -fopenmp -Iinclude -I/usr/include/eigen3 eval/probes/codes_noise.cpp -o build/codes_noise -ltinyobjloader
//   OMP_NUM_THREADS=1 ./build/codes_noise MODEL.smfc DATASET_DIR
#include <cstdio>
#include "smf/data/dataset/dataset_loader.hpp"
#include "smf/model/model_checkpoint.hpp"
#include "smf/model/evaluation.hpp"
int main(int argc, char** argv) {
  auto model = smf::load_model_checkpoint(argv[1]);
  smf::DatasetLoader L(argv[2]);
  for (std::string seq : {"c00_human-jumping_jacks", "c00_human-walk", "c00_human-mocap_01_01"}) {
    const int T = L.num_frames(seq);
    auto w = L.window(seq, 0, T);
    auto rest = L.rest(seq);
    double h = rest.V.col(1).maxCoeff() - rest.V.col(1).minCoeff();
    Eigen::MatrixXd g = smf::model_keypoints(w.keypoints, 1.7 / h, 3);
    auto gamma = smf::to_tensor<float>(g, {g.rows(), 22, 3});
    auto ann = L.annotation(seq);
    Eigen::MatrixXd rk = smf::keypoint_positions(rest.V * (1.7 / h), rest.F, ann);
    smf::KeypointMatrix r = rk;
    for (int codes = 0; codes < 2; ++codes) {
      smf::Tensor<float> z = codes ? model->motion_codes(gamma, &r) : model->displacements(gamma, &r);
      const int64_t M = z.size(1);
      double s0 = 0, s1 = 0, s2 = 0;
      for (int t = 1; t + 1 < T; ++t)
        for (int64_t j = 0; j < M; ++j) {
          double a = z[t * M + j], p = z[(t - 1) * M + j], n = z[(t + 1) * M + j];
          s0 += a * a, s1 += std::pow((n - p) * 16, 2), s2 += std::pow((n - 2 * a + p) * 1024, 2);
        }
      double c = double(T - 2) * M;
      std::printf("%s %s rms z %.3f  rms W dz %.3f  rms W^2 d2z %.3f\n", seq.c_str(), codes ? "codes" : "displacements", std::sqrt(s0 / c), std::sqrt(s1 / c), std::sqrt(s2 / c));
    }
  }
}
