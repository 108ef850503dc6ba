// Copies a training checkpoint without its optimizer state: the weights and config a user needs
// for `transfer`, at a third of the size. Three inference settings can be set on the way
// (config.hpp; they change no weight): --window-state, how the temporal module's state crosses
// windows (carry | reset), --corrective-smoothing A, the filter on the correction over frames, and
// --corrective-scale S, how much of the learned correction is applied.
//   export_model IN.smfc OUT.smfc [--window-state carry|reset] [--corrective-smoothing A] [--corrective-scale S]
#include <cstdio>
#include <string>

#include "command_line.hpp"
#include "smf/model/model_checkpoint.hpp"

int main(int argc, char** argv) {
  std::string in, out, window_state;
  double smoothing = -1, scale = -1;
  CLI::App app{"Copies a training checkpoint without its optimizer state, optionally with other inference settings.", "export_model"};
  app.add_option("IN", in, "training checkpoint (.smfc)")->required();
  app.add_option("OUT", out, "exported checkpoint (.smfc)")->required();
  app.add_option("--window-state", window_state, "how the temporal state crosses windows")->check(CLI::IsMember({"carry", "reset"}));
  app.add_option("--corrective-smoothing", smoothing, "the correction's filter over frames, in [0, 1)");
  app.add_option("--corrective-scale", scale, "the share of the learned correction applied (1: all of it, 0: the prior alone)");
  if (const int rc = smf_examples::parse(app, argc, argv); rc >= 0) return rc;
  try {
    nlohmann::json state;
    auto model = smf::load_model_checkpoint(in, &state);
    smf::SmfConfig c = model->config;
    if (!window_state.empty()) c.window_state = window_state;
    if (app.count("--corrective-smoothing")) c.corrective_smoothing = smoothing;
    if (app.count("--corrective-scale")) c.corrective_scale = scale;
    if (!window_state.empty() || app.count("--corrective-smoothing") || app.count("--corrective-scale")) {
      auto changed = std::make_unique<smf::SmfModel<float>>(c);  // validates c
      changed->set_parameters(model->parameters());
      model = std::move(changed);
    }
    nlohmann::json kept = {{"exported_from", in}};
    for (const char* key : {"step", "stage", "seed"})
      if (state.contains(key)) kept[key] = state[key];
    smf::save_model_checkpoint(out, *model, kept);
    std::printf("%s: %ld parameters, window_state %s, corrective_smoothing %g, corrective_scale %g\n", out.c_str(),
                long(model->num_parameters()), model->config.window_state.c_str(), model->config.corrective_smoothing,
                model->config.corrective_scale);
  } catch (const std::exception& e) {
    smf_examples::print_error("export_model", e);
    return 1;
  }
  return 0;
}
