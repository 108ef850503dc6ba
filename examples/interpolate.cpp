// interpolate: blend two motions in Kinetic Code space and transfer the blend to a target.
//   interpolate --checkpoint M --motion-a A --motion-b B --mesh target.obj|.md2 --annotation A.json
//               [--alpha 0.5 | --ramp] [--frames N] [--fps F] [--wks-cache DIR] --out DIR
// Both motions (.bvh, keypoints.npy or COCO .json, as transfer takes them) are resampled linearly
// in time to the same N frames (default: the longer one's count), so frame t of each is at the
// same fraction of its duration. Each is encoded to codes z [N, K*D]; the blend is
//   z_t = (1 - alpha_t) z_a,t + alpha_t z_b,t     (alpha_t = alpha, or t / (N - 1) with --ramp)
// Reports how well the codes decode back to each input (RMS keypoint error, cm), writes the
// decoded blend as DIR/blend_keypoints.npy, and the target animated by the blended codes as
// DIR/frame_0000.obj ... and DIR/frames.npy (placed by the same blend of the input keypoints).
#include <cstdio>
#include <iostream>
#include <map>

#include "command_line.hpp"

#include "smf/data/keypoints/keypoint_annotation.hpp"
#include "smf/data/formats/md2.hpp"
#include "smf/geom/read_obj.hpp"
#include "smf/model/model_checkpoint.hpp"
#include "smf/model/motion_input.hpp"
#include "smf/data/formats/read_mesh.hpp"
#include "smf/model/streaming_inference.hpp"

namespace {

// Rows of S (T by n) resampled linearly to N rows over the same duration.
Eigen::MatrixXd resample_rows(const Eigen::MatrixXd& S, int64_t N) {
  Eigen::MatrixXd out(N, S.cols());
  const int64_t T = S.rows();
  for (int64_t i = 0; i < N; ++i) {
    const double x = N == 1 ? 0.0 : double(i) * double(T - 1) / double(N - 1);
    const int64_t j = std::min<int64_t>(int64_t(x), T - 1), k = std::min<int64_t>(j + 1, T - 1);
    const double w = x - double(j);
    out.row(i) = (1 - w) * S.row(j) + w * S.row(k);
  }
  return out;
}

Eigen::MatrixXd as_matrix(const smf::Tensor<float>& t) { return t.matrix(t.size(0), t.numel() / t.size(0)).cast<double>(); }

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Blends two motions in Kinetic Code space and transfers the blend to a target.", "interpolate"};
  smf_examples::TextOptions text;
  for (const char* name : {"checkpoint", "motion-a", "motion-b", "mesh", "annotation", "out"}) text.add(app, name, "")->required();
  text.add(app, "wks-cache", "folder of cached WKS descriptors");
  double alpha = 0.5, fps = 0;
  int64_t frames = 0;
  bool ramp = false;
  auto* alpha_option = app.add_option("--alpha", alpha, "blend weight of motion B");
  app.add_flag("--ramp", ramp, "blend from A to B over the frames")->excludes(alpha_option);
  app.add_option("--frames", frames, "frames of the blend (default: the longer motion's)")->check(smf_examples::positive());
  app.add_option("--fps", fps, "resample BVH motions to this rate first");
  if (const int rc = smf_examples::parse(app, argc, argv); rc >= 0) return rc;
  std::map<std::string, std::string> a = text.given(app);
  try {
    auto model = smf::load_model_checkpoint(a["checkpoint"]);
    const smf::SmfConfig& config = model->config;
    if (!config.use_kinetic_codes) throw std::invalid_argument(a["checkpoint"] + ": this model has no Kinetic Codes to interpolate");
    smf::MotionOptions mo;
    mo.fps = fps;
    mo.height = config.character_height;
    const smf::KeypointMotion ma = smf::read_keypoint_motion(a["motion-a"], mo), mb = smf::read_keypoint_motion(a["motion-b"], mo);
    for (const auto* m : {&ma, &mb})
      if (m->dim != config.keypoint_dim || m->keypoints.cols() != config.motion_dim())
        throw std::invalid_argument("a motion of " + std::to_string(m->keypoints.cols() / m->dim) + " " + std::to_string(m->dim) +
                                    "D keypoints; the model takes " + std::to_string(config.num_keypoints) + " " +
                                    std::to_string(config.keypoint_dim) + "D keypoints");
    const int64_t N = frames > 0 ? frames : std::max(ma.num_frames(), mb.num_frames());
    const smf::Mesh mesh = smf::read_mesh(a["mesh"]);
    const smf::KeypointAnnotation annotation = smf::read_keypoint_annotation(a["annotation"], int(mesh.F.rows()));
    smf::NoGradGuard guard;

    smf::KeypointMotion ra = ma, rb = mb;
    ra.keypoints = resample_rows(ma.keypoints, N), rb.keypoints = resample_rows(mb.keypoints, N);
    const smf::Tensor<float> ga = smf::motion_tensor<float>(ra), gb = smf::motion_tensor<float>(rb);
    smf::InferenceOptions io;
    io.source = a["mesh"];
    io.wks_cache_dir = a.count("wks-cache") ? a["wks-cache"] : "";
    smf::StreamingInference<float> inference(*model, smf::prepare_inference_target(*model, mesh, annotation, io));
    const smf::KeypointMatrix* rest = &inference.target().rest_keypoints;
    const smf::Tensor<float> za = model->motion_codes(ga, rest), zb = model->motion_codes(gb, rest);  // [N, K*D]
    // How well the frozen autoencoder reproduces each input: RMS per keypoint coordinate.
    auto rms_cm = [&](const smf::Tensor<float>& z, const smf::Tensor<float>& g) {
      const Eigen::MatrixXd d = as_matrix(model->codes->decode_sequence(z)) - as_matrix(model->displacements(g, rest));
      return 100.0 * std::sqrt(d.squaredNorm() / double(d.size()));
    };
    std::printf("decoded vs input, RMS keypoint displacement error: A %.3f cm, B %.3f cm (%lld frames each)\n", rms_cm(za, ga),
                rms_cm(zb, gb), (long long)N);

    smf::Tensor<float> z({N, int64_t(config.motion_dim())}), g = smf::Tensor<float>::empty(ga.shape());
    const int64_t KD = config.motion_dim();
    for (int64_t t = 0; t < N; ++t) {
      const float w = float(ramp ? (N == 1 ? 0.0 : double(t) / double(N - 1)) : alpha);
      for (int64_t j = 0; j < KD; ++j) {
        z[t * KD + j] = (1 - w) * za[t * KD + j] + w * zb[t * KD + j];
        g[t * KD + j] = (1 - w) * ga[t * KD + j] + w * gb[t * KD + j];
      }
    }
    const std::string out = a["out"];
    std::filesystem::create_directories(out);
    const Eigen::MatrixXd decoded = as_matrix(model->codes->decode_sequence(z));
    smf::write_keypoints_npy((std::filesystem::path(out) / "blend_keypoints.npy").string(), decoded, config.keypoint_dim);
    const Eigen::MatrixXd lin = as_matrix(model->displacements(g, rest));
    std::printf("decoded blend vs the linear blend of the inputs' displacements: RMS %.3f cm\n",
                100.0 * std::sqrt((decoded - lin).squaredNorm() / double(lin.size())));

    smf::NpyFrameSink npy((std::filesystem::path(out) / "frames.npy").string(), N, inference.target().num_vertices());
    smf::ObjFrameSink obj(out, inference.target().rest.F);
    inference.run_codes(z, g, [&](int64_t t, const Eigen::MatrixXd& V) {
      npy(t, V);
      obj(t, V);
    });
    npy.finish();
    std::printf("wrote %lld frames of the blend (%s) to %s\n", (long long)N,
                ramp ? "alpha ramping 0 -> 1" : ("alpha " + std::to_string(alpha)).c_str(), out.c_str());
  } catch (const std::exception& e) {
    smf_examples::print_error("interpolate", e);
    return 1;
  }
  return 0;
}
