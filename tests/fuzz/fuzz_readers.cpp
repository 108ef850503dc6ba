// libFuzzer harness for the file readers (clang, -fsanitize=fuzzer,address,undefined; built and run
// by scripts/fuzz.sh). One binary, the reader chosen by SMF_FUZZ_TARGET:
//   npy npy_rows bvh joint_map md2 obj annotation coco checkpoint
// Each input is written to a file and read the way the programs read it. A reader may reject the
// input with a std::exception (that is a clear error); anything else a sanitizer or libFuzzer
// reports (a crash, a leak, undefined behaviour, a hang, > 2 GB) is a finding.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <map>
#include <stdexcept>
#include <string>

#include "smf/data/bvh.hpp"
#include "smf/data/bvh_keypoints.hpp"
#include "smf/data/coco.hpp"
#include "smf/data/keypoint_annotation.hpp"
#include "smf/data/md2.hpp"
#include "smf/data/npy.hpp"
#include "smf/geom/read_obj.hpp"
#include "smf/model/model_checkpoint.hpp"

namespace {

const std::map<std::string, std::function<void(const std::string&)>>& readers() {
  static const std::map<std::string, std::function<void(const std::string&)>> r = {
      {"npy", [](const std::string& p) { smf::read_npy(p); }},
      {"npy_rows",
       [](const std::string& p) {
         std::vector<int64_t> shape;
         smf::read_npy_rows_f32(p, 1, 2, &shape);
       }},
      {"bvh", [](const std::string& p) { smf::read_bvh(p); }},
      {"joint_map", [](const std::string& p) { smf::read_bvh_joint_map(p); }},
      {"md2", [](const std::string& p) { smf::read_md2(p); }},
      {"obj",
       [](const std::string& p) {
         smf::ValidateOptions quiet;
         quiet.quiet = true;
         smf::read_obj(p, nullptr, quiet);
       }},
      {"annotation", [](const std::string& p) { smf::read_keypoint_annotation(p, 1000); }},
      {"coco", [](const std::string& p) { smf::read_coco_as_keypoints22(p); }},
      {"checkpoint", [](const std::string& p) { smf::load_model_checkpoint(p); }},
  };
  return r;
}

std::function<void(const std::string&)> reader;
std::string path;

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
  const std::string ext = it->first == "npy_rows" ? "npy" : it->first == "annotation" || it->first == "coco" || it->first == "joint_map" ? "json"
                          : it->first == "checkpoint" ? "smfc" : it->first;
  path = "/tmp/smf_fuzz_" + std::to_string(::getpid()) + "." + ext;
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), std::streamsize(size));
  }
  try {
    reader(path);
  } catch (const std::exception&) {
    // rejected with a message: fine
  }
  return 0;
}
