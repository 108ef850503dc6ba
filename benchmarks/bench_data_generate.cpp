// Time to generate a 30k-face character (implicit body, marching tetrahedra, decimation,
// skinning weights, annotation) and to animate 1000 frames of motion on it (forward kinematics,
// skinning, keypoint extraction). Median of runs.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>

#include "command_line.hpp"
#include "smf/data/dataset/sequence.hpp"

namespace {
double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}
}  // namespace

int main(int argc, char** argv) {
  int runs = 3, faces = 30000;
  CLI::App app{"Time to generate a character and to animate 1000 frames on it (median of runs).", "bench_data_generate"};
  app.add_option("RUNS", runs, "runs")->check(smf_examples::positive())->capture_default_str();
  app.add_option("FACES", faces, "face budget")->check(smf_examples::positive())->capture_default_str();
  if (const int rc = smf_examples::parse(app, argc, argv); rc >= 0) return rc;
  std::vector<double> t_char, t_anim, t_motion;
  int got_faces = 0;
  for (int r = 0; r < runs; ++r) {
    auto t0 = std::chrono::steady_clock::now();
    const smf::Character ch = smf::make_character(smf::sample_body_shape(smf::BodyKind::Human, uint64_t(r)), {faces, uint64_t(r), true});
    const smf::KeypointAnnotation ann = smf::character_annotation(ch);
    t_char.push_back(seconds_since(t0));
    got_faces = ch.rest.num_faces();
    t0 = std::chrono::steady_clock::now();
    const smf::Motion m = smf::procedural_motion("walk", ch.skeleton, 1000, 30, uint64_t(r));
    t_motion.push_back(seconds_since(t0));
    t0 = std::chrono::steady_clock::now();
    const smf::Sequence s = smf::animate(ch, m, ann);
    t_anim.push_back(seconds_since(t0));
    if (s.num_frames() != 1000) return 1;
  }
  std::printf("character (%d faces, target %d): median %.3f s over %d runs\n", got_faces, faces, median(t_char), runs);
  std::printf("motion, 1000 frames:              median %.4f s\n", median(t_motion));
  std::printf("animate 1000 frames (LBS + keypoints): median %.3f s (%.2f ms/frame)\n", median(t_anim), 1e3 * median(t_anim) / 1000);
  return 0;
}
