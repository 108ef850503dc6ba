// A copy of a model with the temporal module's output layer W_p zeroed (J^C = 0, the per-frame
// path of the same f_D), to measure what the temporal module contributes (README here).
//   g++ -std=c++17 -O2 -march=native -DNDEBUG -fopenmp -Iinclude -I/usr/include/eigen3 \
//       eval/probes/zero_temporal.cpp -o build/zero_temporal
//   ./build/zero_temporal IN.smfc OUT.smfc
#include <cstdio>

#include "smf/model/model_checkpoint.hpp"

int main(int argc, char** argv) {
  if (argc != 3) return std::fprintf(stderr, "usage: zero_temporal IN.smfc OUT.smfc\n"), 2;
  auto model = smf::load_model_checkpoint(argv[1]);
  if (!model->temporal) return std::fprintf(stderr, "zero_temporal: %s has no temporal module\n", argv[1]), 1;
  for (auto& np : model->temporal->project.named_parameters()) np.second.mutable_value().array() = 0;
  smf::save_model_checkpoint(argv[2], *model);
}
