// Copies a training checkpoint without its optimizer state: the weights and config a user needs
// for `transfer`, at a third of the size. Two inference settings can be set on the way (config.hpp;
// they change no weight): --window-state, how the temporal module's state crosses windows
// (carry | reset), and --corrective-smoothing A, the filter on the correction over frames.
//   export_model IN.smfc OUT.smfc [--window-state carry|reset] [--corrective-smoothing A]
#include <cstdio>
#include <string>

#include "smf/model/model_checkpoint.hpp"

int main(int argc, char** argv) {
  auto usage = [] {
    std::fprintf(stderr, "usage: export_model IN.smfc OUT.smfc [--window-state carry|reset] [--corrective-smoothing A in [0, 1)]\n");
    return 2;
  };
  if (argc < 3 || argc % 2 == 0) return usage();
  try {
    nlohmann::json state;
    auto model = smf::load_model_checkpoint(argv[1], &state);
    smf::SmfConfig c = model->config;
    for (int i = 3; i + 1 < argc; i += 2) {
      const std::string key = argv[i], value = argv[i + 1];
      if (key == "--window-state") c.window_state = value;
      else if (key == "--corrective-smoothing") {
        size_t used = 0;
        c.corrective_smoothing = std::stod(value, &used);
        if (used != value.size()) throw std::invalid_argument("--corrective-smoothing: '" + value + "' is not a number");
      } else return usage();
    }
    if (argc > 3) {
      auto changed = std::make_unique<smf::SmfModel<float>>(c);  // validates c
      changed->set_parameters(model->parameters());
      model = std::move(changed);
    }
    nlohmann::json kept = {{"exported_from", argv[1]}};
    for (const char* key : {"step", "stage", "seed"})
      if (state.contains(key)) kept[key] = state[key];
    smf::save_model_checkpoint(argv[2], *model, kept);
    std::printf("%s: %ld parameters, window_state %s, corrective_smoothing %g\n", argv[2], long(model->num_parameters()),
                model->config.window_state.c_str(), model->config.corrective_smoothing);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "export_model: %s\n", e.what());
    return 1;
  }
  return 0;
}
