// train: the two SMF training stages on a dataset folder (make_dataset writes one).
//   train --dataset DIR --out DIR [--preset default|fast|tiny] [--config JSON] [--kc-steps N]
//         [--kc-batch N] [--steps N] [--window-count N] [--warmup-windows N] [--val-every N]
//         [--ckpt-every N] [--log-every N] [--max-val N] [--resume] [--no-kinetic-codes]
//         [--no-temporal] [--keypoint-dim 2] [--prior rest|skinning] [--rest-every N] [--seed S]
//         [--sw-steps N] [--sw-lr LR] [--sw-edge-weight W]
//   train --plot-log OUT/train_log.csv --png OUT.png     redraws a log's loss curves
// --config is a JSON file (or inline JSON) of SmfConfig fields over the preset ({"skinning_weights":
// "learned"} adds the skinning-weights stage, --sw-steps full-batch steps at --sw-lr, its loss the mean
// squared vertex error plus --sw-edge-weight times the mean squared edge-vector error). --resume continues
// OUT/model.smfc with its own config (unless --preset/--config say otherwise, which must match).
// Writes OUT/model.smfc, OUT/train_log.csv, OUT/train_log.png and train_log_cm.png (the motion-
// field stage's loss and validation-error curves) and prints a summary; progress goes to stderr.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

#include "smf/data/png_plot.hpp"
#include "smf/model/trainer.hpp"

namespace {
void usage() {
  std::cerr << "usage: train --dataset DIR --out DIR [--preset default|fast|tiny] [--config JSON] [--kc-steps N]\n"
               "             [--kc-batch N] [--steps N] [--window-count N] [--warmup-windows N] [--val-every N]\n"
               "             [--ckpt-every N] [--log-every N] [--max-val N] [--resume] [--no-kinetic-codes]\n"
               "             [--no-temporal] [--keypoint-dim 2] [--prior rest|skinning] [--rest-every N] [--seed S]\n"
               "             [--sw-steps N] [--sw-lr LR] [--sw-edge-weight W]   (the skinning-weights stage, with --config '{\"skinning_weights\":\"learned\"}')\n"
               "       train --plot-log OUT/train_log.csv --png OUT.png\n";
}

// A train_log.csv's motion-field rows as two PNGs: PNG the training loss (mean since the previous
// row) and the validation losses on the held-out motions and characters; PNG with "_cm" before
// its extension the validation vertex errors (cm, centred) of the same sets. Against the step.
void plot_log(const std::string& csv, const std::string& png) {
  std::ifstream in(csv);
  if (!in) throw std::runtime_error(csv + ": cannot open training log");
  const std::string header = "stage,step,train_loss,val_loss,val_motion,val_character,val_motion_cm,val_character_cm";
  std::string line;
  if (!std::getline(in, line) || line.rfind(header, 0) != 0)
    throw std::runtime_error(csv + ": expected the header '" + header + ",...' (a train_log.csv written by train)");
  std::vector<smf::PlotSeries> series{{"training loss", {}, {}},          {"validation: unseen motions", {}, {}},
                                      {"validation: unseen characters", {}, {}}, {"unseen motions", {}, {}},
                                      {"unseen characters", {}, {}}};
  const size_t column[] = {2, 4, 5, 6, 7};
  for (int n = 2; std::getline(in, line); ++n) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
    f.resize(std::max<size_t>(f.size(), 8));  // trailing empty fields
    if (f[0] != "motion_field") continue;
    try {
      const double step = std::stod(f[1]);
      for (size_t k = 0; k < series.size(); ++k)
        if (!f[column[k]].empty()) series[k].x.push_back(step), series[k].y.push_back(std::stod(f[column[k]]));
    } catch (const std::exception&) {
      throw std::runtime_error(csv + ": line " + std::to_string(n) + " holds a value that is not a number");
    }
  }
  if (series[0].x.empty()) throw std::runtime_error(csv + ": no motion_field rows to plot");
  smf::PlotOptions po;
  po.title = "SMF training, motion field stage", po.x_label = "step", po.y_label = "loss";
  smf::write_line_plot_png(png, {series[0], series[1], series[2]}, po);
  if (series[3].x.empty()) return;
  po.title = "SMF validation vertex error (centred)", po.y_label = "cm";
  const std::filesystem::path p(png);
  smf::write_line_plot_png((p.parent_path() / (p.stem().string() + "_cm" + p.extension().string())).string(), {series[3], series[4]}, po);
}
nlohmann::json json_argument(const std::string& v) {
  try {
    if (!v.empty() && v[0] == '{') return nlohmann::json::parse(v);
    std::ifstream in(v);
    if (!in) throw std::invalid_argument("--config: cannot open '" + v + "'");
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument("--config '" + v + "': not valid JSON (" + e.what() + ")");
  }
}
}  // namespace

int main(int argc, char** argv) {
  smf::TrainerOptions o;
  std::string preset;
  nlohmann::json overrides = nlohmann::json::object();
  bool seed_given = false;
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      if (a == "--help" || a == "-h") return usage(), 0;
      if (a == "--resume") { o.resume = true; continue; }
      if (a == "--no-kinetic-codes") { overrides["use_kinetic_codes"] = false; continue; }
      if (a == "--no-temporal") { overrides["use_temporal"] = false; continue; }
      if (i + 1 >= argc) throw std::invalid_argument("option " + a + " needs a value");
      if (a == "--plot-log") {
        if (i != 1 || argc != 5 || std::string(argv[3]) != "--png") throw std::invalid_argument("--plot-log takes only --png OUT.png");
        try {
          plot_log(argv[2], argv[4]);
        } catch (const std::runtime_error& e) {  // a bad log file, not a bad command line: no usage
          std::cerr << "train: " << e.what() << "\n";
          return 1;
        }
        std::cerr << "train: wrote " << argv[4] << "\n";
        return 0;
      }
      const std::string v = argv[++i];
      if (a == "--dataset") o.dataset = v;
      else if (a == "--out") o.out = v;
      else if (a == "--preset") preset = v;
      else if (a == "--config") overrides.update(json_argument(v));
      else if (a == "--kc-steps") o.kc_steps = std::stoi(v);
      else if (a == "--kc-batch") o.kc_batch = std::stoi(v);
      else if (a == "--steps") o.steps = std::stoi(v);
      else if (a == "--sw-steps") o.sw_steps = std::stoi(v);
      else if (a == "--sw-lr") o.sw_lr = std::stod(v);
      else if (a == "--sw-edge-weight") o.sw_edge_weight = std::stod(v);
      else if (a == "--window-count") o.window_count = std::stoi(v);
      else if (a == "--warmup-windows") o.warmup_windows = std::stoi(v);
      else if (a == "--val-every") o.val_every = std::stoi(v);
      else if (a == "--ckpt-every") o.ckpt_every = std::stoi(v);
      else if (a == "--log-every") o.log_every = std::stoi(v);
      else if (a == "--max-val") o.max_val_sequences = std::stoi(v);
      else if (a == "--keypoint-dim") overrides["keypoint_dim"] = std::stoi(v);
      else if (a == "--prior") overrides["deformation_prior"] = v;
      else if (a == "--rest-every") o.rest_every = std::stoi(v);
      else if (a == "--seed") o.seed = std::stoull(v), seed_given = true;
      else throw std::invalid_argument("unknown option " + a);
    }
    if (o.dataset.empty() || o.out.empty()) throw std::invalid_argument("--dataset and --out are required");
    if (o.kc_steps < 0 || o.steps < 0 || o.sw_steps < 0) throw std::invalid_argument("--sw-steps, --kc-steps and --steps must be >= 0");
    if (!(o.sw_lr > 0) || !std::isfinite(o.sw_lr)) throw std::invalid_argument("--sw-lr must be a positive number");
    if (!(o.sw_edge_weight >= 0) || !std::isfinite(o.sw_edge_weight)) throw std::invalid_argument("--sw-edge-weight must be a number >= 0");
    if (o.val_every < 1 || o.ckpt_every < 1 || o.log_every < 1 || o.kc_batch < 1 || o.window_count < 1)
      throw std::invalid_argument("--val-every, --ckpt-every, --log-every, --kc-batch and --window-count must be >= 1");
  } catch (const std::exception& e) {
    std::cerr << "train: " << e.what() << "\n";
    usage();
    return 2;
  }
  try {
    smf::SmfConfig config;
    const std::string ckpt = o.out + "/model.smfc";
    if (o.resume && preset.empty() && overrides.empty()) {
      config = smf::read_model_checkpoint_config(ckpt);
    } else {
      nlohmann::json j = smf::config_to_json(smf::SmfConfig::preset(preset.empty() ? "default" : preset));
      j.update(overrides);
      if (seed_given) j["seed"] = o.seed;
      config = smf::config_from_json(j);
    }
    if (!seed_given) o.seed = config.seed;
    smf::Trainer trainer(config, o);
    std::cerr << "train: " << trainer.train_set().size() << " training sequences, " << trainer.val_motion_set().size()
              << " held-out motions, " << trainer.val_character_set().size() << " held-out characters; "
              << trainer.model().num_parameters() << " parameters\n";
    const smf::TrainingSummary s = trainer.run();
    double last = 0;
    const size_t n = std::min<size_t>(s.losses.size(), 50);
    for (size_t i = s.losses.size() - n; i < s.losses.size(); ++i) last += s.losses[i] / double(n);
    std::cout << "trained " << s.steps << " steps in " << s.seconds << " s; mean training loss of the last " << n
              << " steps " << last << "\n";
    auto report = [](const char* what, const smf::SequenceEvaluation& e) {
      if (e.frames == 0) return;
      std::cout << "  " << what << ": loss " << e.loss << ", vertex error " << e.vertex_cm << " cm (rest pose " << e.rest_cm
                << " cm), " << e.frames << " frames\n";
    };
    report("unseen motions", s.val_motion);
    report("unseen characters", s.val_character);
    const bool field_rows = std::any_of(s.log.begin(), s.log.end(), [](const smf::LogRow& r) { return r.stage == "motion_field"; });
    if (field_rows) plot_log(o.out + "/train_log.csv", o.out + "/train_log.png");
    std::cout << "checkpoint " << trainer.checkpoint_path() << ", log " << o.out << "/train_log.csv and .png\n";
  } catch (const smf::TrainingError& e) {
    std::cerr << "train: " << e.what() << "\n";
    return 3;
  } catch (const std::exception& e) {
    std::cerr << "train: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
