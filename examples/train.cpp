// train: the two SMF training stages on a dataset folder (make_dataset writes one).
//   train --dataset DIR --out DIR [--preset default|fast|tiny] [--config JSON] [--kc-steps N]
//         [--kc-batch N] [--steps N] [--window-count N] [--warmup-windows N] [--val-every N]
//         [--ckpt-every N] [--log-every N] [--max-val N] [--resume] [--no-kinetic-codes]
//         [--no-temporal] [--keypoint-dim 2] [--prior rest|skinning] [--rest-every N] [--seed S]
//         [--sw-steps N] [--sw-lr LR] [--sw-edge-weight W] [--skin-weights-from CKPT] [--sw-folds K]
//         [--annotation-variants N [--annotation-jitter CM]]
//   train --plot-log OUT/train_log.csv --png OUT.png     redraws a log's loss curves
// --config is a JSON file (or inline JSON) of SmfConfig fields over the preset ({"skinning_weights":
// "learned"} adds the skinning-weights stage, --sw-steps full-batch steps at --sw-lr, its loss the mean
// squared vertex error plus --sw-edge-weight times the mean squared edge-vector error; --skin-weights-from
// takes that stage's net from a trained model instead, as ablations that share their prior do). --resume continues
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

#include "command_line.hpp"
#include "smf/data/formats/png_plot.hpp"
#include "smf/model/trainer.hpp"

namespace {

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
  std::string preset, prior, plot_csv, plot_png;
  std::vector<std::string> configs;
  int keypoint_dim = 3;
  bool no_codes = false, no_temporal = false;
  CLI::App app{"Trains SMF on a dataset folder (make_dataset writes one): the skinning weights (with --config "
               "'{\"skinning_weights\":\"learned\"}'), the Kinetic Codes, then the motion field. Writes OUT/model.smfc, "
               "OUT/train_log.csv and its plots; --resume continues OUT/model.smfc exactly.", "train"};
  app.add_option("--dataset", o.dataset, "dataset folder");
  app.add_option("--out", o.out, "output folder");
  app.add_option("--preset", preset, "model sizes")->check(CLI::IsMember({"default", "fast", "tiny"}));
  app.add_option("--config", configs, "SmfConfig fields over the preset: a JSON file or inline JSON (repeatable)")->allow_extra_args(false)->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  app.add_option("--kc-steps", o.kc_steps, "Kinetic Codes steps");
  app.add_option("--kc-batch", o.kc_batch, "Kinetic Codes batch");
  app.add_option("--steps", o.steps, "motion-field steps");
  app.add_option("--sw-steps", o.sw_steps, "skinning-weights full-batch steps");
  app.add_option("--sw-lr", o.sw_lr, "skinning-weights learning rate");
  app.add_option("--sw-edge-weight", o.sw_edge_weight, "weight of the mean squared edge-vector error in the skinning-weights loss");
  app.add_option("--annotation-variants", o.annotation_variants,
                 "N: each training character annotated N times more (its keypoints moved by --annotation-jitter, faces chosen again), "
                 "its sequences again with each: a model that does not depend on where one annotator put the keypoints")
      ->check(smf_examples::non_negative());
  app.add_option("--annotation-jitter", o.annotation_jitter, "CM: how far --annotation-variants move each keypoint, per axis at 1.7 m (default 2)")
      ->check(smf_examples::non_negative());
  app.add_option("--skin-weights-from", o.skin_weights_from,
                 "CKPT: the skinning weights (stage 0) taken from a trained model with the same skinning-weight settings, not trained "
                 "again (ablations that share their prior)");
  app.add_option("--sw-folds", o.sw_folds, "K >= 2: the training characters' skinning priors cross-fitted over K folds (each from a net that did not see it)")
      ->check(smf_examples::non_negative());
  app.add_option("--window-count", o.window_count, "windows per sequence and step");
  app.add_option("--warmup-windows", o.warmup_windows, "windows run without gradient before the trained ones");
  app.add_option("--val-every", o.val_every, "steps between validations");
  app.add_option("--ckpt-every", o.ckpt_every, "steps between checkpoints");
  app.add_option("--log-every", o.log_every, "steps between log rows");
  app.add_option("--max-val", o.max_val_sequences, "validation sequences per set");
  app.add_flag("--resume", o.resume, "continue OUT/model.smfc (its config unless --preset/--config say otherwise, which must match)");
  app.add_flag("--no-kinetic-codes", no_codes, "the ablation without Kinetic Codes");
  app.add_flag("--no-temporal", no_temporal, "the per-frame ablation");
  app.add_option("--keypoint-dim", keypoint_dim, "3, or 2 for 2D keypoints")->check(CLI::IsMember({2, 3}));
  app.add_option("--prior", prior, "deformation prior")->check(CLI::IsMember({"rest", "skinning"}));
  app.add_option("--rest-every", o.rest_every, "one motion-field step in N on a character's rest pose held still (0: none)");
  app.add_option("--seed", o.seed, "seed (default: the config's)");
  app.add_option("--plot-log", plot_csv, "redraw a train_log.csv's loss curves (with --png, nothing else)");
  app.add_option("--png", plot_png, "the plot of --plot-log");
  if (const int rc = smf_examples::parse(app, argc, argv); rc >= 0) return rc;
  if (!plot_csv.empty()) {
    for (const CLI::Option* opt : app.get_options())
      if (opt->count() > 0 && opt->get_name() != "--plot-log" && opt->get_name() != "--png")
        return std::cerr << "train: --plot-log takes only --png, not " << opt->get_name() << "\n", 2;
    if (plot_png.empty()) return std::cerr << "train: --plot-log needs --png OUT.png\n", 2;
    try {
      plot_log(plot_csv, plot_png);
    } catch (const std::runtime_error& e) {
      smf_examples::print_error("train", e);
      return 1;
    }
    std::cerr << "train: wrote " << plot_png << "\n";
    return 0;
  }
  nlohmann::json overrides = nlohmann::json::object();
  const bool seed_given = app.count("--seed") > 0;
  try {
    for (const std::string& c : configs) overrides.update(json_argument(c));
    if (no_codes) overrides["use_kinetic_codes"] = false;
    if (no_temporal) overrides["use_temporal"] = false;
    if (app.count("--keypoint-dim")) overrides["keypoint_dim"] = keypoint_dim;
    if (!prior.empty()) overrides["deformation_prior"] = prior;
    if (o.dataset.empty() || o.out.empty()) throw std::invalid_argument("--dataset and --out are required");
    if (o.kc_steps < 0 || o.steps < 0 || o.sw_steps < 0) throw std::invalid_argument("--sw-steps, --kc-steps and --steps must be >= 0");
    if (!(o.sw_lr > 0) || !std::isfinite(o.sw_lr)) throw std::invalid_argument("--sw-lr must be a positive number");
    if (!(o.sw_edge_weight >= 0) || !std::isfinite(o.sw_edge_weight)) throw std::invalid_argument("--sw-edge-weight must be a number >= 0");
    if (o.val_every < 1 || o.ckpt_every < 1 || o.log_every < 1 || o.kc_batch < 1 || o.window_count < 1)
      throw std::invalid_argument("--val-every, --ckpt-every, --log-every, --kc-batch and --window-count must be >= 1");
  } catch (const std::exception& e) {
    smf_examples::print_error("train", e);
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
    smf_examples::print_error("train", e);
    return 3;
  } catch (const std::exception& e) {
    smf_examples::print_error("train", e);
    return 1;
  }
  return 0;
}
