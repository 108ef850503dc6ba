// The identity of a model: driven by a target's own rest keypoints (its annotation on the
// validated mesh, as inference reads it) for 40 frames, the mean vertex distance (cm at 1.7 m) to
// its rest mesh, on generated human 77 (1500 faces) and on sydney.md2, as
// tests/model/motion_quality.cpp measures it, with the figures printed.
//   g++ -std=c++17 -O2 -march=native -DNDEBUG -fopenmp -Iinclude -I/usr/include/eigen3 \
//       eval/probes/identity.cpp -o build/identity_probe -lassimp -ltinyobjloader
//   OMP_NUM_THREADS=1 ./build/identity_probe models/smf_3d.smfc models/smf_2d.smfc
#include <cstdio>

#include "smf/data/synth/character.hpp"
#include "smf/data/keypoints/keypoint_annotation.hpp"
#include "smf/data/formats/read_mesh.hpp"
#include "smf/data/dataset/sequence.hpp"
#include "smf/model/evaluation.hpp"
#include "smf/model/model_checkpoint.hpp"
#include "smf/model/streaming_inference.hpp"

using namespace smf;

double identity_cm(const SmfModel<float>& model, const Mesh& mesh, const KeypointAnnotation& a) {
  StreamingInference<float> inf(model, mesh, a);
  const InferenceTarget<float>& t = inf.target();
  Eigen::MatrixXd S(40, 3 * kNumKeypoints);
  for (int k = 0; k < kNumKeypoints; ++k) S.middleCols(3 * k, 3).rowwise() = t.rest_keypoints.row(k) / t.scale;
  const Eigen::MatrixXd g = model_keypoints(S, t.scale, model.config.keypoint_dim);
  const double cm = centimetre_scale(t.rest);
  double sum = 0;
  inf.run(to_tensor<float>(g, {g.rows(), kNumKeypoints, model.config.keypoint_dim}),
          [&](int64_t, const Eigen::MatrixXd& X) { sum += cm * (X - t.rest.V).rowwise().norm().mean(); });
  return sum / double(S.rows());
}

int main(int argc, char** argv) {
  const Character ch = make_character(sample_body_shape(BodyKind::Human, 77), {1500, 77, true}, "human");
  const Mesh sydney = read_mesh("/usr/share/assimp/models/MD2/sydney.md2");
  const KeypointAnnotation sydney_a = read_keypoint_annotation("data/annotations/sydney.json", int(sydney.F.rows()));
  for (int i = 1; i < argc; ++i) {
    const auto model = load_model_checkpoint(argv[i]);
    std::printf("%s: generated human 77 %.4f cm, sydney.md2 %.4f cm\n", argv[i], identity_cm(*model, ch.rest, character_annotation(ch)),
                identity_cm(*model, sydney, sydney_a));
  }
}
