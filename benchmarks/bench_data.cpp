// Data-layer readers: NPY I/O against a raw read of the same bytes, BVH parsing against reading
// its lines, forward kinematics to keypoints, MD2 decoding, keypoint extraction, smoothing.
// Each is checked before it is timed. Needs Debian's assimp-testmodels for the real files.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "bench_timer.hpp"
#include "smf/data/keypoints/bvh_keypoints.hpp"
#include "smf/data/keypoints/keypoint_annotation.hpp"
#include "smf/data/formats/md2.hpp"
#include "smf/io/npy.hpp"
#include "smf/data/keypoints/smoothing.hpp"

namespace {

void check(bool ok, const char* what) {
  if (!ok) {
    std::fprintf(stderr, "check failed: %s\n", what);
    std::exit(1);
  }
}

}  // namespace

int main() {
  using smf::bench::median_seconds;
  const std::string models = "/usr/share/assimp/models/";
  if (!std::filesystem::exists(models + "BVH/01_03.bvh")) {
    std::fprintf(stderr, "needs Debian's assimp-testmodels (apt-get install assimp-testmodels)\n");
    return 1;
  }
  smf::WarningCapture quiet([](const std::string&) {});

  // NPY: a 100-frame sequence of a 30k-vertex mesh, float32 (36 MB).
  const int64_t T = 100, V = 30000;
  std::vector<float> data(size_t(T * V * 3));
  for (size_t i = 0; i < data.size(); ++i) data[i] = float(i % 1000) * 0.001f;
  const std::string npy = (std::filesystem::temp_directory_path() / "smf_bench_frames.npy").string();
  smf::write_npy(npy, data.data(), {T, V, 3});
  const smf::NpyArray back = smf::read_npy(npy);
  check(back.shape == std::vector<int64_t>{T, V, 3} && std::equal(data.begin(), data.end(), back.data<float>()),
        "npy round trip");
  const double mb = double(data.size() * 4) / 1e6;
  const double t_write = median_seconds([&] { smf::write_npy(npy, data.data(), {T, V, 3}); }, 5, 1);
  const double t_read = median_seconds([&] { smf::read_npy(npy); }, 5, 1);
  const double t_raw = median_seconds([&] {
    std::ifstream in(npy, std::ios::binary);
    std::vector<char> b(size_t(std::filesystem::file_size(npy)));
    in.read(b.data(), std::streamsize(b.size()));
  }, 5, 1);
  std::printf("npy write %.0f MB: %.1f ms (%.0f MB/s)\n", mb, 1e3 * t_write, mb / t_write);
  std::printf("npy read  %.0f MB: %.1f ms (%.0f MB/s), raw read of the file %.1f ms: ratio %.2f\n", mb, 1e3 * t_read,
              mb / t_read, 1e3 * t_raw, t_read / t_raw);
  std::filesystem::remove(npy);

  // BVH: CMU 01_03 (4511 frames at 120 fps, 31 joints).
  const std::string bvh = models + "BVH/01_03.bvh";
  const smf::BvhClip clip = smf::read_bvh(bvh);
  check(clip.num_frames() == 4511, "01_03 frame count");
  const double t_bvh = median_seconds([&] { smf::read_bvh(bvh); }, 5, 1);
  const double t_lines = median_seconds([&] {
    std::ifstream in(bvh);
    std::vector<std::string> lines;
    for (std::string l; std::getline(in, l);) lines.push_back(l);
  }, 5, 1);
  std::printf("bvh read 01_03 (%d frames): %.1f ms, reading its lines alone %.1f ms: ratio %.1f\n", clip.num_frames(),
              1e3 * t_bvh, 1e3 * t_lines, t_bvh / t_lines);
  const double scale = 1.7 / smf::bvh_rest_height(clip);
  const Eigen::MatrixXd K = smf::bvh_keypoints(clip, smf::cmu_joint_map(), scale);
  check(K.rows() == 4511 && K.allFinite(), "bvh keypoints");
  const double t_kp = median_seconds([&] { smf::bvh_keypoints(clip, smf::cmu_joint_map(), scale); }, 5, 1);
  std::printf("bvh keypoints (FK, 22 keypoints): %.1f ms, %.2f us/frame\n", 1e3 * t_kp, 1e6 * t_kp / clip.num_frames());
  const double t_res = median_seconds([&] { smf::resample(clip, 30.0); }, 5, 1);
  std::printf("bvh resample 120 -> 30 fps: %.1f ms\n", 1e3 * t_res);
  const double t_sg = median_seconds([&] { smf::savitzky_golay(K, 9, 3); }, 5, 1);
  std::printf("savitzky_golay 4511 x 66, window 9: %.2f ms\n", 1e3 * t_sg);

  // MD2: sydney, 198 frames; keypoints through the shipped annotation.
  const std::string md2 = models + "MD2/sydney.md2";
  const smf::Md2Model m = smf::read_md2(md2);
  check(m.num_frames() == 198, "sydney frame count");
  const double t_md2 = median_seconds([&] { smf::read_md2(md2); }, 9, 2);
  std::printf("md2 read sydney (198 frames, 342 vertices): %.2f ms\n", 1e3 * t_md2);
  const smf::KeypointAnnotation ann =
      smf::read_keypoint_annotation((std::filesystem::path(__FILE__).parent_path().parent_path() / "data/annotations/sydney.json").string(), int(m.F.rows()));
  const double t_seq = median_seconds([&] { smf::keypoint_sequence(m.frames, m.F, ann); }, 9, 2);
  std::printf("keypoint_sequence sydney (198 frames): %.2f ms\n", 1e3 * t_seq);
  return 0;
}
