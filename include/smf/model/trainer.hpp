#pragma once
// Trainer: the two SMF training stages over a dataset folder (paper Sec. 3.5).
//   Trainer trainer(config, options);  TrainingSummary s = trainer.run();
// With learned skinning weights (SmfConfig::skinning_weights), stage 0 trains SkinningWeightNet
// alone, full batch on every frame of the training sequences at once (skinning_weight_net.hpp), and
// applies its weights to every character before the other stages; its log rows hold the mean
// squared vertex error (cm^2) and, as val_*_cm, its root. It takes no step of the step count and
// is checkpointed at its end (a minute or two): a run stopped inside it starts afresh. With
// skin_weights_from it is not run: the net (frozen after stage 0) is taken from that trained
// model, so that runs which differ in the later stages alone (an ablation) share their prior. With
// sw_folds >= 2 the training characters' priors are cross-fitted (cross_fit_skinning_weights).
// With annotation_variants > 0 every training character is annotated that many times more and its
// sequences are trained again in those keypoints (TrainingData::add_annotation_variants).
// Stage 1 trains the Kinetic Codes alone on the training sequences' keypoints (random crops of up
// to kc_chunk frames, kc_batch per step), validated on the held-out sequences. Stage 2 freezes
// them, caches every sequence's codes, and trains PointNet + f_D + the temporal module end to end
// (motion_field_parameters()): per step one random training sequence and `window_count`
// consecutive windows (the backprop horizon) aligned to multiples of W.
//
// The ANODE state before the sampled windows is the one inference would have: the preceding
// windows are run from the sequence start without gradients (warmup_windows caps how many, for
// long sequences; the state then starts at zero that many windows earlier). Training on
// zero-started windows only would never show f_C the states it meets after the first window.
//
// Splits: training uses sequences in both by_motion.train and by_character.train; validation on
// unseen motions uses by_motion.test of training characters, on unseen characters
// by_character.test of training motions (both held out at once are left to evaluation).
// Each step draws from Rng(derive(seed, step)), so the step alone is the RNG state: resuming from
// a checkpoint (model, the running stage's Adam moments, step, log) continues the loss curve of
// an uninterrupted run exactly. Adam with gradient-norm clipping and cosine decay lr -> lr_min.
// A non-finite loss or gradient stops training with TrainingError naming the step and the first
// parameter (its module path) with a non-finite gradient; the last good checkpoint stays.
// Files in options.out: model.smfc (checkpoint, atomic), train_log.csv, wks_cache/, skinning_folds/.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <limits>
#include <map>
#include <sstream>

#include "smf/io/atomic_file.hpp"
#include "smf/io/npy.hpp"
#include "smf/io/rng.hpp"
#include "smf/model/losses.hpp"
#include "smf/model/skinning_weight_net.hpp"
#include "smf/model/model_checkpoint.hpp"
#include "smf/model/training_data.hpp"
#include "smf/nn/gradients.hpp"
#include "smf/nn/lr_schedule.hpp"

namespace smf {

struct TrainerOptions {
  std::string dataset, out;
  int sw_steps = 1000;                 // stage 0, full batch (only with learned skinning weights)
  double sw_lr = 1e-3;
  double sw_edge_weight = 0;           // stage 0's edge-vector term (skinning_edge_loss) next to the vertex term
  int sw_folds = 0;                    // >= 2: cross-fitted priors in training (Trainer::cross_fit_skinning_weights)
  std::string skin_weights_from;       // a trained model's checkpoint: stage 0 taken from it, not run
                                       // (the same skinning-weight settings; its stage-0 log rows kept;
                                       // a resumed run has its own stage 0 in its checkpoint)
  int kc_steps = 1000, kc_batch = 8;   // stage 1 (ignored without Kinetic Codes)
  int steps = 1000;                    // stage 2
  int window_count = 1;                // backprop horizon, in windows
  int warmup_windows = -1;             // preceding windows run without gradients; -1: from the start
  int val_every = 100, ckpt_every = 200, log_every = 10;
  int max_val_sequences = 8;           // per validation set, spread over it
  int rest_every = 0;                  // > 0: one motion-field step in rest_every (drawn) trains on a
                                       // character's rest pose held still (TrainingData::rest_window)
  int annotation_variants = 0;         // > 0: each training character annotated that many times more
  double annotation_jitter = 2;        // (TrainingData::add_annotation_variants; keypoints moved by this, cm per axis)
  uint64_t seed = 1;
  bool resume = false;
  bool verbose = true;                 // progress lines on stderr
  int64_t stop_after = -1;             // stop (checkpointed) after this many steps of both stages
  // Called after each backward pass, before the finiteness checks (inspection, tests).
  std::function<void(int64_t step, SmfModel<float>&)> after_backward;
};

struct TrainingError : std::runtime_error {
  TrainingError(const std::string& msg, int64_t step_, std::string parameter_)
      : std::runtime_error(msg), step(step_), parameter(std::move(parameter_)) {}
  int64_t step;
  std::string parameter;  // first parameter with a non-finite gradient ("" if none)
};

struct LogRow {
  std::string stage;
  int64_t step = 0;  // over both stages, 1-based (steps done)
  double train = NAN, val = NAN, val_motion = NAN, val_character = NAN, val_motion_cm = NAN, val_character_cm = NAN;
  double lr = NAN, seconds = 0;
};
inline void to_json(nlohmann::json& j, const LogRow& r) {
  auto num = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); };
  j = {{"stage", r.stage}, {"step", r.step}, {"train", num(r.train)}, {"val", num(r.val)}, {"val_motion", num(r.val_motion)},
       {"val_character", num(r.val_character)}, {"val_motion_cm", num(r.val_motion_cm)},
       {"val_character_cm", num(r.val_character_cm)}, {"lr", num(r.lr)}, {"seconds", r.seconds}};
}
inline void from_json(const nlohmann::json& j, LogRow& r) {
  auto num = [&](const char* k) { return j.at(k).is_null() ? NAN : j.at(k).get<double>(); };
  r.stage = j.at("stage").get<std::string>(), r.step = j.at("step").get<int64_t>();
  r.train = num("train"), r.val = num("val"), r.val_motion = num("val_motion"), r.val_character = num("val_character");
  r.val_motion_cm = num("val_motion_cm"), r.val_character_cm = num("val_character_cm"), r.lr = num("lr");
  r.seconds = j.at("seconds").get<double>();
}

// One sequence run window by window from its start, as inference does, without gradients.
struct SequenceEvaluation {
  double loss = 0;       // frame-weighted mean SMF loss
  double vertex_cm = 0;  // mean vertex distance, cm (characters at 1.7 m)
  double rest_cm = 0;    // the same for the rest pose held still (no motion)
  int frames = 0;
};

inline SequenceEvaluation evaluate_sequence(const SmfModel<float>& model, const TrainingData& data, int i) {
  NoGradGuard guard;
  const TrainingSequence& s = data.sequence(i);
  const MeshInputs<float>& m = data.inputs(i);
  const int W = model.config.window;
  const int64_t V = m.num_vertices();
  const Eigen::MatrixXd rest = m.rest.V.rowwise() - m.rest.V.colwise().mean();
  MeshFeatures<float> mf = model.mesh_features(m);
  TemporalState<float> state = model.initial_state(m);
  Var<float> z = Var<float>::constant(s.codes), delta = Var<float>::constant(s.delta);
  SequenceEvaluation e;
  for (int t0 = 0; t0 < s.frames; t0 += W) {
    const int n = std::min(W, s.frames - t0);
    const WindowTargets gt = data.targets(i, t0, n);
    auto out = model.forward_window(m, mf, slice(z, 0, t0, t0 + n), state, data.prior(i, t0, n), slice(delta, 0, t0, t0 + n));
    Var<float> Xg = Var<float>::constant(gt.X);
    e.loss += double(smf_loss(out.X, Xg, out.J, Var<float>::constant(gt.J), m.loss_bases(model.config.area_weighted_jacobian_loss),
                              model.config.jacobian_weight, model.config.velocity_weight).value()[0]) * n;
    const Tensor<float> Xc = centre_frames(Xg).value();
    for (int t = 0; t < n; ++t) {
      auto frame = [&](const Tensor<float>& X) {
        return Eigen::Map<const Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>>(X.data() + int64_t(t) * V * 3, V, 3).cast<double>().eval();
      };
      const Eigen::MatrixXd g = frame(Xc);
      e.vertex_cm += (frame(out.X.value()) - g).rowwise().norm().mean() * 100.0 * 1.7 / model.config.character_height;
      e.rest_cm += (rest - g).rowwise().norm().mean() * 100.0 * 1.7 / model.config.character_height;
    }
  }
  e.frames = s.frames;
  e.loss /= s.frames, e.vertex_cm /= s.frames, e.rest_cm /= s.frames;
  return e;
}

// Frame-weighted means over a set of sequences.
inline SequenceEvaluation evaluate_sequences(const SmfModel<float>& model, const TrainingData& data, const std::vector<int>& set) {
  SequenceEvaluation total;
  for (int i : set) {
    const SequenceEvaluation e = evaluate_sequence(model, data, i);
    total.loss += e.loss * e.frames, total.vertex_cm += e.vertex_cm * e.frames, total.rest_cm += e.rest_cm * e.frames;
    total.frames += e.frames;
  }
  if (total.frames > 0) total.loss /= total.frames, total.vertex_cm /= total.frames, total.rest_cm /= total.frames;
  else total.loss = total.vertex_cm = total.rest_cm = NAN;
  return total;
}

struct TrainingSummary {
  int64_t steps = 0;                   // done over both stages
  std::vector<double> losses;          // the training loss of every step this run took
  SequenceEvaluation val_motion, val_character;  // at the end
  std::vector<LogRow> log;
  double seconds = 0;
};

class Trainer {
 public:
  Trainer(const SmfConfig& config, TrainerOptions options)
      : options_(std::move(options)), model_(std::make_unique<SmfModel<float>>(config)), loader_(options_.dataset) {
    if (options_.out.empty()) throw std::invalid_argument("Trainer: no output folder");
    if (options_.window_count < 1) throw std::invalid_argument("Trainer: window_count must be >= 1");
    if (options_.sw_folds < 0) throw std::invalid_argument("Trainer: sw_folds must be >= 0");
    if (options_.annotation_variants > 0 && options_.sw_folds >= 2)
      throw std::invalid_argument("Trainer: annotation_variants with sw_folds would cross-fit a character against its own variants");
    if (options_.sw_folds >= 2 && !model_->skin_weights)
      throw std::invalid_argument("Trainer: sw_folds cross-fits learned skinning weights; this config has none (skinning_weights \"learned\")");
    if (!options_.skin_weights_from.empty() && !model_->skin_weights)
      throw std::invalid_argument("Trainer: skin_weights_from takes stage 0 of learned skinning weights; this config has none (skinning_weights \"learned\")");
    if (!options_.skin_weights_from.empty() && !std::filesystem::is_regular_file(options_.skin_weights_from))
      throw std::invalid_argument("Trainer: skin_weights_from " + options_.skin_weights_from + ": no such file");
    if (!model_->codes) options_.kc_steps = 0;
    std::filesystem::create_directories(options_.out);
    auto names = [&](const char* split, const char* by) { return loader_.sequences(split, by); };
    auto contains = [](const std::vector<std::string>& v, const std::string& s) { return std::find(v.begin(), v.end(), s) != v.end(); };
    const auto mtrain = names("train", "motion"), mtest = names("test", "motion");
    const auto ctrain = names("train", "character"), ctest = names("test", "character");
    std::vector<std::string> all, train, vm, vc;
    for (auto& s : mtrain)
      if (contains(ctrain, s)) train.push_back(s);
    for (auto& s : mtest)
      if (contains(ctrain, s)) vm.push_back(s);
    for (auto& s : ctest)
      if (contains(mtrain, s)) vc.push_back(s);
    if (train.empty()) throw std::runtime_error(loader_.root() + "/split.json: no sequence is in both training splits");
    auto spread = [&](std::vector<std::string> v) {  // at most max_val_sequences, evenly spaced
      const int n = int(v.size()), k = std::min(n, options_.max_val_sequences);
      std::vector<std::string> out;
      for (int j = 0; j < k; ++j) out.push_back(v[size_t(int64_t(j) * n / k)]);
      return out;
    };
    vm = spread(vm), vc = spread(vc);
    for (auto* v : {&train, &vm, &vc})
      for (auto& s : *v) {
        (v == &train ? train_ : v == &vm ? val_motion_ : val_character_).push_back(int(all.size()));
        all.push_back(s);
      }
    data_ = std::make_unique<TrainingData>(loader_, all, config, options_.out + "/wks_cache");
    if (options_.annotation_variants > 0)
      for (int i : data_->add_annotation_variants(train_, options_.annotation_variants, options_.annotation_jitter, options_.seed + 7))
        train_.push_back(i);
    data_->compute_codes(*model_);
  }

  SmfModel<float>& model() { return *model_; }
  const TrainingData& data() const { return *data_; }
  const std::vector<int>& train_set() const { return train_; }
  const std::vector<int>& val_motion_set() const { return val_motion_; }
  const std::vector<int>& val_character_set() const { return val_character_; }
  std::string checkpoint_path() const { return options_.out + "/model.smfc"; }
  int64_t total_steps() const { return int64_t(options_.kc_steps) + options_.steps; }

  TrainingSummary run() {
    const auto t0 = std::chrono::steady_clock::now();
    TrainingSummary summary;
    int64_t step = 0;
    double loss_sum = 0;  // training losses since the last log row
    int loss_count = 0;
    double seconds_before = 0;
    std::unique_ptr<nn::Adam<float>> kc_adam, mf_adam;
    auto seconds = [&] { return seconds_before + std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
    if (options_.resume) {
      const nlohmann::json st = nn::read_checkpoint_config(checkpoint_path()).value("training", nlohmann::json());
      if (!st.is_object() || !st.contains("step"))
        throw std::runtime_error(checkpoint_path() + ": holds no training state to resume from");
      const bool kc = st.at("stage") == "kinetic_codes", skin = st.at("stage") == "skinning_weights";
      if (!skin) (kc ? kc_adam : mf_adam) = make_optimizer(kc);
      load_model_checkpoint_into(checkpoint_path(), *model_, skin ? nullptr : (kc ? kc_adam : mf_adam).get());
      step = st.at("step").get<int64_t>();
      seconds_before = st.at("seconds").get<double>();
      summary.log = st.at("log").get<std::vector<LogRow>>();
      loss_sum = st.at("loss_sum").get<double>(), loss_count = st.at("loss_count").get<int>();
      if (st.value("sw_folds", 0) != options_.sw_folds)
        throw std::runtime_error(checkpoint_path() + ": the run began with sw_folds " + std::to_string(st.value("sw_folds", 0)) +
                                 ", resumed with " + std::to_string(options_.sw_folds));
      const int variants = st.value("annotation_variants", 0);
      const double jitter = st.value("annotation_jitter", options_.annotation_jitter);
      if (variants != options_.annotation_variants || (variants > 0 && jitter != options_.annotation_jitter))
        throw std::runtime_error(checkpoint_path() + ": the run began with annotation_variants " + std::to_string(variants) + " (jitter " +
                                 std::to_string(jitter) + " cm), resumed with " + std::to_string(options_.annotation_variants) + " (" +
                                 std::to_string(options_.annotation_jitter) + " cm)");
      data_->apply_skinning_weights(*model_);
      if (model_->skin_weights) cross_fit_skinning_weights(true);
    } else if (model_->skin_weights) {
      if (options_.skin_weights_from.empty()) train_skinning_net(*model_->skin_weights, train_, &summary.log);
      else summary.log = take_skinning_net(options_.skin_weights_from);
      data_->apply_skinning_weights(*model_);
      cross_fit_skinning_weights(false);
      save(0, "skinning_weights", nullptr, seconds(), summary.log, 0, 0);
    }
    const int64_t total = total_steps();
    const int64_t end = options_.stop_after >= 0 ? std::min(total, options_.stop_after) : total;
    const int64_t first = step;
    if (step >= options_.kc_steps) data_->compute_codes(*model_);
    for (; step < end; ++step) {
      const bool kc = step < options_.kc_steps;
      auto& adam = kc ? kc_adam : mf_adam;
      if (!adam) adam = make_optimizer(kc);
      const int64_t local = kc ? step : step - options_.kc_steps;
      nn::CosineSchedule sched{model_->config.stage_lr(kc), model_->config.lr_min, 0, kc ? options_.kc_steps : options_.steps};
      adam->set_lr(sched(local));
      const double loss = kc ? kinetic_codes_step(step, *adam) : motion_field_step(step, *adam);
      summary.losses.push_back(loss);
      loss_sum += loss, ++loss_count;
      const int64_t done = step + 1;
      const bool stage_end = done == options_.kc_steps || done == total;
      if (kc && done == options_.kc_steps) data_->compute_codes(*model_);
      const bool validate = (local + 1) % options_.val_every == 0 || stage_end;
      if (validate || done % options_.log_every == 0) {
        LogRow r;
        r.stage = kc ? "kinetic_codes" : "motion_field";
        r.step = done, r.train = loss_sum / loss_count, r.lr = adam->lr(), r.seconds = seconds();
        loss_sum = 0, loss_count = 0;
        if (validate) validate_into(r, kc);
        summary.log.push_back(r);
        write_log(summary.log);
        if (options_.verbose) progress(r, done - first, end - first, seconds() - seconds_before);
      }
      if (done % options_.ckpt_every == 0 || stage_end || done == end)
        save(done, kc ? "kinetic_codes" : "motion_field", adam.get(), seconds(), summary.log, loss_sum, loss_count);
    }
    summary.steps = step;
    if (step >= options_.kc_steps) {
      summary.val_motion = evaluate_sequences(*model_, *data_, val_motion_);
      summary.val_character = evaluate_sequences(*model_, *data_, val_character_);
    }
    summary.seconds = seconds();
    return summary;
  }

 private:
  std::unique_ptr<nn::Adam<float>> make_optimizer(bool kc) const {
    std::vector<std::pair<std::string, Var<float>>> p;
    for (auto& np : model_->named_parameters())
      if (kc ? np.first.rfind("codes.", 0) == 0 : SmfModel<float>::is_motion_field_parameter(np.first)) p.push_back(np);
    return std::make_unique<nn::Adam<float>>(p, nn::AdamOptions().with_lr(model_->config.stage_lr(kc)));
  }

  // Stage 0: the skinning weight net on the Gram matrices of every frame of `set`'s sequences (3D), one
  // term per character (mean squared vertex error, cm^2, plus edge_weight times the mean squared
  // edge-vector error where the edges were built), averaged over characters.
  struct SkinningTerms {
    std::vector<Var<float>> features, base, gram;
    std::vector<VertexSmoothing<float>> graph;
    std::vector<SkinningEdgeGram<float>> edges;  // empty, or one per character
    Var<float> loss(const SkinningWeightNet<float>& net, float edge_weight = 0) const {
      Var<float> total;
      for (size_t c = 0; c < gram.size(); ++c) {
        const Var<float> w = net.forward(features[c], base[c], graph[c]);
        Var<float> l = skinning_weight_loss(w, gram[c]);
        if (edge_weight > 0 && !edges.empty()) l = add(l, skinning_edge_loss(w, edges[c]) * edge_weight);
        total = c ? add(total, l) : l;
      }
      return total * (1.0f / float(gram.size()));
    }
  };
  SkinningTerms skinning_terms(const std::vector<int>& set, bool with_edges = false) const {
    std::map<int, std::unique_ptr<SkinningResidualGram>> grams;
    std::map<int, KeypointSkinning> skinning;
    const double cm = 100.0;  // character_height is in metres
    for (int i : set) {
      const TrainingSequence& s = data_->sequence(i);
      const MeshInputs<float>& m = data_->inputs(i);
      auto it = skinning.find(s.character);
      if (it == skinning.end()) {
        it = skinning.emplace(s.character, m.skinning->with_own_weights()).first;
        grams[s.character] = std::make_unique<SkinningResidualGram>(it->second, with_edges ? m.rest.F : Eigen::MatrixXi());
      }
      // 3D keypoints also for a 2D model: the weights belong to the mesh, and a lifted pose's
      // depth errors are no business of theirs.
      const std::vector<Eigen::MatrixXd> frames = data_->frames(i, 0, s.frames);
      for (int t = 0; t < s.frames; ++t) {
        const Eigen::RowVectorXd g = s.keypoints3d.row(t);
        grams[s.character]->add_frame(g.data(), 3, frames[size_t(t)]);
      }
    }
    SkinningTerms terms;
    for (auto& [c, ks] : skinning) {
      const Mesh& rest = data_->character(c).inputs.rest;
      const int64_t V = rest.num_vertices();
      const Eigen::MatrixXd f = skinning_weight_features(rest, ks), b = skinning_base_logits(ks.weights());
      terms.features.push_back(Var<float>::constant(to_tensor<float>(f, {V, f.cols()})));
      terms.base.push_back(Var<float>::constant(to_tensor<float>(b, {V, kNumKeypoints})));
      terms.gram.push_back(Var<float>::constant(grams[c]->tensor<float>(cm * cm)));
      terms.graph.emplace_back(rest.F, V);
      if (with_edges) terms.edges.push_back(grams[c]->edges<float>(cm * cm));
    }
    return terms;
  }
  // Stage 0 on `set`'s sequences; validated and logged into *log where given.
  void train_skinning_net(const SkinningWeightNet<float>& net, const std::vector<int>& set, std::vector<LogRow>* log) {
    const auto t0 = std::chrono::steady_clock::now();
    const float edge_weight = float(options_.sw_edge_weight);
    const SkinningTerms train = skinning_terms(set, edge_weight > 0);
    const SkinningTerms vm = log ? skinning_terms(val_motion_) : SkinningTerms(), vc = log ? skinning_terms(val_character_) : SkinningTerms();
    nn::Adam<float> adam(net.named_parameters("skin_weights."), nn::AdamOptions().with_lr(options_.sw_lr));
    nn::CosineSchedule sched{options_.sw_lr, model_->config.lr_min, 0, options_.sw_steps};
    for (int step = 0; step <= options_.sw_steps; ++step) {
      tape<float>().clear();
      Var<float> loss = train.loss(net, edge_weight);
      if (log && (step % options_.val_every == 0 || step == options_.sw_steps)) {
        std::vector<LogRow>& rows = *log;
        NoGradGuard guard;
        LogRow r;
        // the vertex term alone, so that the log's rms is a vertex error whatever the edge weight
        r.stage = "skinning_weights", r.step = step, r.train = edge_weight > 0 ? train.loss(net).item() : loss.item(), r.lr = adam.lr();
        const double a = vm.gram.empty() ? NAN : vm.loss(net).item(), b = vc.gram.empty() ? NAN : vc.loss(net).item();
        r.val_motion = a, r.val_character = b, r.val_motion_cm = std::sqrt(a), r.val_character_cm = std::sqrt(b);
        r.val = std::isfinite(a) && std::isfinite(b) ? 0.5 * (a + b) : std::isfinite(a) ? a : b;
        r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        rows.push_back(r);
        write_log(rows);
        if (options_.verbose)
          std::fprintf(stderr, "[skin] step %d/%d rms %.3f cm val rms (motions %.3f, characters %.3f cm) %.0f s\n", step, options_.sw_steps,
                       std::sqrt(r.train), r.val_motion_cm, r.val_character_cm, r.seconds);
      }
      if (step == options_.sw_steps) break;
      adam.set_lr(sched(step));
      backward(loss);
      finish_step(step, loss, adam, "skinning weights");
    }
  }

  // Stage 0 taken from the checkpoint at `path`: its skinning-weight net's parameters copied into
  // the model's, and its log's stage-0 rows returned. Throws naming the file where it holds no such
  // net or one trained with other settings (whose weights would mean something else here).
  std::vector<LogRow> take_skinning_net(const std::string& path) {
    nlohmann::json st;
    const std::unique_ptr<SmfModel<float>> from = load_model_checkpoint(path, &st);
    if (!from->skin_weights) throw std::invalid_argument(path + ": holds no learned skinning weights to take stage 0 from");
    const nlohmann::json there = config_to_json(from->config), here = config_to_json(model_->config);
    std::string differ;
    for (const char* k : {"sw_hidden", "sw_smoothing", "sw_mirror", "skinning_bones"})
      if (there.at(k) != here.at(k)) differ += (differ.empty() ? "" : ", ") + std::string(k) + " " + there.at(k).dump() + " there, " + here.at(k).dump() + " here";
    if (!differ.empty()) throw std::invalid_argument(path + ": its skinning weights were learned with other settings than this run's: " + differ);
    const auto src = from->skin_weights->named_parameters();
    auto dst = model_->skin_weights->named_parameters();
    for (size_t i = 0; i < dst.size(); ++i) dst[i].second.mutable_value() = src.at(i).second.value();
    std::vector<LogRow> rows;
    for (const LogRow& r : st.value("log", std::vector<LogRow>()))
      if (r.stage == "skinning_weights") rows.push_back(r);
    write_log(rows);
    return rows;
  }

  // Cross-fitting (options_.sw_folds >= 2): in use the corrective meets the prior of a character the
  // skinning net never saw, but in training the net has fitted every training character, so their
  // priors are closer to the truth than any in use. The training characters are dealt into sw_folds
  // folds; each fold's priors take the weights of a net trained as stage 0 on the other folds. The
  // model's own net (trained on all) stays the one used at inference and for the held-out
  // characters (val_character); val_motion's sequences are training characters', so they see the
  // cross-fitted priors. The weights are cached in OUT/skinning_folds/ for a resumed run.
  void cross_fit_skinning_weights(bool resuming) {
    if (options_.sw_folds < 2) return;
    std::vector<int> chars;  // training characters, in order of first appearance
    for (int i : train_)
      if (std::find(chars.begin(), chars.end(), data_->sequence(i).character) == chars.end()) chars.push_back(data_->sequence(i).character);
    const int K = std::min(options_.sw_folds, int(chars.size()));
    const std::string dir = options_.out + "/skinning_folds";
    std::filesystem::create_directories(dir);
    auto file = [&](int c) { return dir + "/" + data_->character(c).name + ".npy"; };
    for (int k = 0; k < K; ++k) {
      std::vector<int> fold, others;
      for (size_t j = 0; j < chars.size(); ++j) (int(j) % K == k ? fold : others).push_back(chars[j]);
      std::map<int, Eigen::MatrixXd> W;
      for (int c : fold)
        if (resuming && std::filesystem::exists(file(c))) {
          const NpyArray a = read_npy(file(c));
          const int64_t V = data_->character(c).inputs.rest.num_vertices();
          if (a.shape != std::vector<int64_t>{V, kNumKeypoints})
            throw std::runtime_error(file(c) + ": not the " + std::to_string(V) + " by 22 weights of " + data_->character(c).name);
          W[c] = npy_to_matrix(a);
        }
      if (W.size() < fold.size()) {
        std::vector<int> set;  // the other folds' training sequences
        for (int i : train_)
          if (std::find(others.begin(), others.end(), data_->sequence(i).character) != others.end()) set.push_back(i);
        Rng rng(Rng::derive(options_.seed, uint64_t(1000 + k)));
        const SmfConfig& cfg = model_->config;
        const SkinningWeightNet<float> net(cfg.sw_hidden, cfg.sw_smoothing, rng, cfg.sw_mirror);
        if (options_.verbose) std::fprintf(stderr, "[skin] fold %d/%d: a net on %zu sequences of the other folds\n", k + 1, K, set.size());
        train_skinning_net(net, set, nullptr);
        for (int c : fold) {
          const Mesh& rest = data_->character(c).inputs.rest;
          W[c] = net.weights(rest, data_->character(c).inputs.skinning->with_own_weights());
          write_npy(file(c), W[c]);
        }
      }
      for (int c : fold) {
        try {
          data_->set_skinning_weights(c, W[c]);
        } catch (const std::invalid_argument& e) {  // a damaged cache: weights that are not weights
          throw std::runtime_error(file(c) + ": " + e.what());
        }
      }
    }
  }

  // Backward is done; checks, clips and steps. Throws TrainingError on a non-finite value.
  void finish_step(int64_t step, const Var<float>& loss, nn::Adam<float>& adam, const char* stage) {
    if (options_.after_backward) options_.after_backward(step, *model_);
    const double value = loss.value()[0];
    const std::vector<std::string> bad = nn::nonfinite_gradients(*model_);
    const std::vector<std::string> badp = nn::nonfinite_parameters(*model_);
    if (!std::isfinite(value) || !bad.empty() || !badp.empty()) {
      std::ostringstream msg;
      msg << "training stopped at step " << step + 1 << " (" << stage << "): ";
      if (!std::isfinite(value)) msg << "the loss is " << value << "; ";
      if (!bad.empty()) msg << "first non-finite gradient in '" << bad.front() << "' (module " << bad.front().substr(0, bad.front().rfind('.')) << ")";
      else msg << "no gradient is non-finite";
      if (!badp.empty()) msg << "; non-finite parameter values in '" << badp.front() << "'";
      msg << "; the last good checkpoint is " << checkpoint_path();
      model_->zero_grad();
      throw TrainingError(msg.str(), step + 1, bad.empty() ? "" : bad.front());
    }
    std::vector<Var<float>> params;
    for (auto& np : adam.parameters()) params.push_back(np.second);
    nn::clip_grad_norm(params, model_->config.grad_clip);
    adam.step();
    model_->zero_grad();
  }

  Rng step_rng(int64_t step) const { return Rng(Rng::derive(options_.seed, uint64_t(step))); }

  double kinetic_codes_step(int64_t step, nn::Adam<float>& adam) {
    tape<float>().clear();
    Rng rng = step_rng(step);
    const int B = options_.kc_batch, KD = model_->config.motion_dim();
    std::vector<int> pick(static_cast<size_t>(B));
    int L = model_->config.kc_chunk;
    for (int& i : pick) {
      i = train_[size_t(rng.below(int(train_.size())))];
      L = std::min(L, data_->sequence(i).frames);
    }
    Tensor<float> batch({B, L, KD});  // [B, L, K*D] crops of gamma-delta
    for (int b = 0; b < B; ++b) {
      const Tensor<float> delta = data_->displacements(*model_, pick[size_t(b)]);
      const int start = rng.below(int(delta.size(0)) - L + 1);
      std::copy(delta.data() + int64_t(start) * KD, delta.data() + int64_t(start + L) * KD, batch.data() + int64_t(b) * L * KD);
    }
    Var<float> loss = model_->codes->loss(Var<float>::constant(batch));
    backward(loss);
    finish_step(step, loss, adam, "kinetic codes");
    return loss.value()[0];
  }

  // One window of a training character's rest pose, held still: the target is the rest mesh.
  double rest_pose_step(int64_t step, int i, nn::Adam<float>& adam) {
    const MeshInputs<float>& m = data_->inputs(i);
    const int W = model_->config.window;
    auto [gamma, gt] = data_->rest_window(data_->sequence(i).character, W);
    Var<float> z, delta;
    {
      NoGradGuard guard;  // the codes are frozen in this stage
      const Tensor<float> d = model_->displacements(gamma, &data_->character(data_->sequence(i).character).rest_keypoints);
      z = Var<float>::constant(model_->codes ? model_->codes->encode_sequence(d) : d), delta = Var<float>::constant(d);
    }
    TemporalState<float> state = model_->initial_state(m);
    MeshFeatures<float> mf = model_->mesh_features(m);
    auto out = model_->forward_window(m, mf, z, state, skinning_jacobians(m, gamma.data(), W, model_->config.keypoint_dim, model_->config.local_corrective()),
                                      delta);
    Var<float> loss = smf_loss(out.X, Var<float>::constant(gt.X), out.J, Var<float>::constant(gt.J),
                               m.loss_bases(model_->config.area_weighted_jacobian_loss), model_->config.jacobian_weight, model_->config.velocity_weight);
    backward(loss);
    finish_step(step, loss, adam, "motion field (rest pose)");
    return loss.value()[0];
  }

  double motion_field_step(int64_t step, nn::Adam<float>& adam) {
    tape<float>().clear();
    Rng rng = step_rng(step);
    const int i = train_[size_t(rng.below(int(train_.size())))];
    if (options_.rest_every > 0 && rng.below(options_.rest_every) == 0) return rest_pose_step(step, i, adam);
    const TrainingSequence& s = data_->sequence(i);
    const MeshInputs<float>& m = data_->inputs(i);
    const int W = model_->config.window, full = s.frames / W;
    // Windows [first, first + h) of length len; a sequence shorter than W is one short window.
    const int h = full == 0 ? 1 : std::min(options_.window_count, full), len = full == 0 ? s.frames : W;
    const int first = full == 0 ? 0 : rng.below(full - h + 1);
    const int warm = options_.warmup_windows < 0 ? first : std::min(first, options_.warmup_windows);
    Var<float> z = Var<float>::constant(s.codes), delta = Var<float>::constant(s.delta);
    TemporalState<float> state = model_->initial_state(m);
    if (model_->temporal && warm > 0) {
      NoGradGuard guard;
      MeshFeatures<float> mf0 = model_->mesh_features(m);
      for (int w = first - warm; w < first; ++w)
        model_->forward_window(m, mf0, slice(z, 0, w * W, (w + 1) * W), state, data_->prior(i, w * W, W), slice(delta, 0, w * W, (w + 1) * W));
      state.detach();
    }
    MeshFeatures<float> mf = model_->mesh_features(m);
    const WindowTargets gt = data_->targets(i, first * len, h * len);
    Var<float> Xg = Var<float>::constant(gt.X), Jg = Var<float>::constant(gt.J);
    Var<float> total;
    for (int w = 0; w < h; ++w) {
      const int a = (first + w) * len;
      auto out = model_->forward_window(m, mf, slice(z, 0, a, a + len), state, data_->prior(i, a, len), slice(delta, 0, a, a + len));
      Var<float> l = smf_loss(out.X, slice(Xg, 0, w * len, (w + 1) * len), out.J, slice(Jg, 0, w * len, (w + 1) * len),
                              m.loss_bases(model_->config.area_weighted_jacobian_loss), model_->config.jacobian_weight, model_->config.velocity_weight);
      total = total.defined() ? total + l : l;
    }
    total = total * (1.0f / float(h));
    backward(total);
    finish_step(step, total, adam, "motion field");
    return total.value()[0];
  }

  void validate_into(LogRow& r, bool kc) const {
    if (kc) {  // Kinetic Codes reconstruction of the whole held-out motions, as inference encodes them
      double sum = 0;
      int64_t frames = 0;
      for (const auto* set : {&val_motion_, &val_character_})
        for (int i : *set) {
          const Tensor<float> delta = data_->displacements(*model_, i);
          const Tensor<float> rec = model_->codes->decode_sequence(model_->codes->encode_sequence(delta));
          sum += double((rec.array() - delta.array()).square().sum());
          frames += delta.size(0);
        }
      r.val = frames ? sum / double(frames) : NAN;
      return;
    }
    const SequenceEvaluation a = evaluate_sequences(*model_, *data_, val_motion_);
    const SequenceEvaluation b = evaluate_sequences(*model_, *data_, val_character_);
    r.val_motion = a.loss, r.val_character = b.loss, r.val_motion_cm = a.vertex_cm, r.val_character_cm = b.vertex_cm;
    const int n = a.frames + b.frames;
    r.val = n ? ((a.frames ? a.loss * a.frames : 0) + (b.frames ? b.loss * b.frames : 0)) / n : NAN;
  }

  void save(int64_t done, const char* stage, const nn::Adam<float>* adam, double secs, const std::vector<LogRow>& log,
            double loss_sum, int loss_count) const {
    const nlohmann::json st = {{"stage", stage}, {"step", done}, {"seconds", secs}, {"seed", options_.seed},
                               {"loss_sum", loss_sum}, {"loss_count", loss_count},
                               {"kc_steps", options_.kc_steps}, {"steps", options_.steps},
                               {"window_count", options_.window_count}, {"rest_every", options_.rest_every},
                               {"sw_folds", options_.sw_folds}, {"annotation_variants", options_.annotation_variants},
                               {"annotation_jitter", options_.annotation_jitter}, {"log", log}};
    save_model_checkpoint(checkpoint_path(), *model_, st, adam);
  }

  void write_log(const std::vector<LogRow>& log) const {
    write_file_atomic(options_.out + "/train_log.csv", [&](std::ostream& out) {
      out << "stage,step,train_loss,val_loss,val_motion,val_character,val_motion_cm,val_character_cm,lr,seconds\n";
      auto num = [&](double v) {
        if (std::isfinite(v)) out << v;
      };
      for (const LogRow& r : log) {
        out << r.stage << ',' << r.step << ',';
        for (double v : {r.train, r.val, r.val_motion, r.val_character, r.val_motion_cm, r.val_character_cm, r.lr}) num(v), out << ',';
        out << r.seconds << '\n';
      }
    });
  }

  void progress(const LogRow& r, int64_t done, int64_t todo, double secs) const {
    const double rate = secs > 0 ? done / secs : 0, eta = rate > 0 ? (todo - done) / rate : 0;
    std::fprintf(stderr, "[%s] step %lld/%lld loss %.4g", r.stage == "kinetic_codes" ? "codes" : "field", (long long)r.step,
                 (long long)total_steps(), r.train);
    if (std::isfinite(r.val)) std::fprintf(stderr, " val %.4g", r.val);
    if (std::isfinite(r.val_motion_cm)) std::fprintf(stderr, " (motions %.2f cm", r.val_motion_cm);
    if (std::isfinite(r.val_character_cm)) std::fprintf(stderr, "%s characters %.2f cm", std::isfinite(r.val_motion_cm) ? "," : " (", r.val_character_cm);
    if (std::isfinite(r.val_motion_cm) || std::isfinite(r.val_character_cm)) std::fprintf(stderr, ")");
    std::fprintf(stderr, " lr %.3g %.2f steps/s ETA %dm%02ds\n", r.lr, rate, int(eta) / 60, int(eta) % 60);
  }

  TrainerOptions options_;
  std::unique_ptr<SmfModel<float>> model_;
  DatasetLoader loader_;
  std::unique_ptr<TrainingData> data_;
  std::vector<int> train_, val_motion_, val_character_;
};

}  // namespace smf
