// libFuzzer harness for the file readers (clang, -fsanitize=fuzzer,address,undefined; built and run
// by scripts/fuzz.sh). One binary, the reader chosen by SMF_FUZZ_TARGET:
//   npy npy_rows bvh joint_map md2 obj annotation coco openpose checkpoint dataset_split
//   sequence_meta, and with assimp (-DSMF_HAVE_ASSIMP) assimp_gltf assimp_dae
// Each input is written to a file and read the way the programs read it. A reader may reject the
// input with a std::exception (that is a clear error); anything else a sanitizer or libFuzzer
// reports (a crash, a leak, undefined behaviour, a hang, > 2 GB) is a finding.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <stdexcept>
#include <string>

#include "smf/data/formats/bvh.hpp"
#include "smf/data/keypoints/bvh_keypoints.hpp"
#include "smf/data/keypoints/coco.hpp"
#include "smf/data/dataset/dataset_loader.hpp"
#include "smf/data/keypoints/keypoint_annotation.hpp"
#include "smf/data/formats/md2.hpp"
#include "smf/io/npy.hpp"
#include "smf/geom/read_obj.hpp"
#include "smf/model/model_checkpoint.hpp"
#ifdef SMF_HAVE_ASSIMP
#include "smf/data/formats/assimp_scene.hpp"
// an asset as transfer reads one: the rest mesh, then each animation at its start and end
void read_asset(const std::string& p) {
  const smf::RiggedAsset a(p);
  for (int i = 0; i < std::min(a.num_animations(), 4); ++i) {
    a.pose(i, 0.0);
    a.pose(i, a.animation_duration(i));
  }
}
#endif

namespace {

struct Reader {
  std::string file;  // the input's file name (its extension picks the format for some readers)
  std::function<void(const std::string& dir, const std::string& path)> read;
};

const std::map<std::string, Reader>& readers() {
  static const std::map<std::string, Reader> r = {
      {"npy", {"in.npy", [](const std::string&, const std::string& p) { smf::read_npy(p); }}},
      {"npy_rows",
       {"in.npy",
        [](const std::string&, const std::string& p) {
          std::vector<int64_t> shape;
          smf::read_npy_rows_f32(p, 1, 2, &shape);
        }}},
      {"bvh", {"in.bvh", [](const std::string&, const std::string& p) { smf::read_bvh(p); }}},
      {"joint_map", {"in.json", [](const std::string&, const std::string& p) { smf::read_bvh_joint_map(p); }}},
      {"md2", {"in.md2", [](const std::string&, const std::string& p) { smf::read_md2(p); }}},
      {"obj",
       {"in.obj",
        [](const std::string&, const std::string& p) {
          smf::ValidateOptions quiet;
          quiet.quiet = true;
          smf::read_obj(p, nullptr, quiet);
        }}},
      {"annotation", {"in.json", [](const std::string&, const std::string& p) { smf::read_keypoint_annotation(p, 1000); }}},
      {"coco", {"in.json", [](const std::string&, const std::string& p) { smf::read_coco_as_keypoints22(p); }}},
      {"openpose", {"in_keypoints.json", [](const std::string&, const std::string& p) { smf::read_openpose_keypoints({p, p}); }}},
      {"checkpoint", {"in.smfc", [](const std::string&, const std::string& p) { smf::load_model_checkpoint(p); }}},
      // a data set's split.json (its sequence folders absent: each is refused by name)
      {"dataset_split",
       {"split.json",
        [](const std::string& dir, const std::string&) {
          const smf::DatasetLoader d(dir);
          d.secondary_motion();
          for (const char* part : {"train", "test"})
            for (const std::string& seq : d.sequences(part)) try {
                d.num_frames(seq);
              } catch (const std::exception&) {
              }
        }}},
      // a sequence folder's meta.json, as the loader reads it
      {"sequence_meta",
       {"seq/meta.json",
        [](const std::string& dir, const std::string&) {
          const nlohmann::json m = smf::read_sequence_meta(dir + "/seq");
          smf::keypoint_annotation_from_json(m["annotation"], m["faces"].get<int>(), "meta.json annotation");
        }}},
#ifdef SMF_HAVE_ASSIMP
      {"assimp_gltf", {"in.gltf", [](const std::string&, const std::string& p) { read_asset(p); }}},
      {"assimp_dae", {"in.dae", [](const std::string&, const std::string& p) { read_asset(p); }}},
#endif
  };
  return r;
}

Reader reader;
std::string dir, path;

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  const char* t = std::getenv("SMF_FUZZ_TARGET");
  auto it = t ? readers().find(t) : readers().end();
  if (it == readers().end()) {
    std::fprintf(stderr, "fuzz_readers: set SMF_FUZZ_TARGET to one of:");
    for (const auto& kv : readers()) std::fprintf(stderr, " %s", kv.first.c_str());
    std::fprintf(stderr, "\n");
    std::exit(2);
  }
  reader = it->second;
  dir = "/tmp/smf_fuzz_" + std::to_string(::getpid());
  path = dir + "/" + reader.file;
  std::filesystem::create_directories(std::filesystem::path(path).parent_path());
  std::atexit([] {  // libFuzzer ends a timed run with exit(); a crash leaves the folder to look at
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);
  });
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), std::streamsize(size));
  }
  try {
    reader.read(dir, path);
  } catch (const std::exception&) {
    // rejected with a message: fine
  }
  return 0;
}
