// Copies a training checkpoint without its optimizer state: the weights and config a user needs
// for `transfer`, at a third of the size. --window-state sets how the temporal module's state
// crosses windows at inference (carry | reset, see config.hpp); it changes no weight.
//   export_model IN.smfc OUT.smfc [--window-state carry|reset]
#include <cstdio>
#include <cstring>

#include "smf/model/model_checkpoint.hpp"

int main(int argc, char** argv) {
  if (argc != 3 && !(argc == 5 && std::strcmp(argv[3], "--window-state") == 0)) {
    std::fprintf(stderr, "usage: export_model IN.smfc OUT.smfc [--window-state carry|reset]\n");
    return 2;
  }
  try {
    nlohmann::json state;
    auto model = smf::load_model_checkpoint(argv[1], &state);
    if (argc == 5) {
      smf::SmfConfig c = model->config;
      c.window_state = argv[4];
      auto changed = std::make_unique<smf::SmfModel<float>>(c);
      changed->set_parameters(model->parameters());
      model = std::move(changed);
    }
    nlohmann::json kept = {{"exported_from", argv[1]}};
    for (const char* key : {"step", "stage", "seed"})
      if (state.contains(key)) kept[key] = state[key];
    smf::save_model_checkpoint(argv[2], *model, kept);
    std::printf("%s: %ld parameters, window_state %s\n", argv[2], long(model->num_parameters()),
                model->config.window_state.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "export_model: %s\n", e.what());
    return 1;
  }
  return 0;
}
