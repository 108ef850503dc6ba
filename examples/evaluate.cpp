// evaluate: the paper's quantitative evaluation (Tables 1-3, Figure 9) of SMF checkpoints.
//   evaluate --dataset DIR --model NAME=checkpoint [--model NAME=checkpoint ...] [--rest-pose]
//            [--md2 sydney.md2 --md2-annotation sydney.json]
//            [--drift-bvh 01_03.bvh [--drift-fps F] [--drift-start N] [--drift-frames N]
//             [--drift-models A,B] [--drift-faces N] [--drift-seed S]]
//            [--max-sequences N] [--face-chunk N] [--wks-cache DIR] [--no-sets | --sets ID,ID] [--no-codes] [--centred] [--no-cross-fade]
//            [--placement absolute|relative] [--genus1-seed S] [--fit-motion | --fit-relative] [--annotations DIR] [--keypoints-from-truth | --joints] [--render] --out DIR
//   --sets      only these evaluation sets (ids below), e.g. --sets md2 for an MD2 character alone
//   --centred compares frames moved to their vertex means (placement errors left out)
//   --no-cross-fade runs the temporal module's windows in one chain (StreamingInference cross-fades two)
//   --placement how predictions (and the rest pose) are placed, placement.hpp (default absolute)
//   --fit-motion drives each target as transfer does: the keypoints brought to the bone lengths of
//               the target's annotated rest keypoints first (data/keypoints/fit_motion.hpp; not turned
//               to its facing, which the ground truth does not follow); what an annotation that is not
//               the truth's (annotate --auto) costs a user; with --joints the target's joints read back
//               from its annotation take the bone lengths, each keypoint's offset turned with its joint's
//               outgoing bone (fit_keypoints_to_target_by_joints), as transfer drives a character by a BVH
//   --fit-relative drives each target by the motion's bones turned and stretched from the motion's own
//               rest keypoints (its annotation's on the rest mesh) onto the target's rest bones
//               (fit_keypoints_relative): the target's rest pose at the motion's rest pose
//   --annotations DIR  the data set's characters as targets with DIR/CHARACTER.json's annotation
//               (where there is one; annotate --auto's), the motions keeping their keypoints
//   --keypoints-from-truth drives each sequence by keypoints extracted from its truth frames through
//               the target's annotation (the data set's meta.json), not by its keypoints.npy: with
//               another annotation in meta.json (annotate --auto), the motion in that annotation's own keypoints
//   --joints    drives each sequence by its skeleton's joints (joints.npy), as mocap measures a motion, not by
//               the keypoints of the annotation it was made with; with --fit-relative turned from the rest
//               joints onto the target's joints read back from its annotation, each keypoint turned with its
//               joint's outgoing bone (fit_keypoints_by_joints), as transfer --fit-relative drives a character by a BVH
//   --render    OUT/render/SET_SEQUENCE.png for the first sequence of each set: at a third and two
//               thirds of it, the truth beside each method coloured by its vertex error (green 0 cm,
//               red 2 cm and above; data/formats/preview.hpp), front and side views
//   evaluate --plot-drift drift.csv[,other/drift.csv] --png OUT.png [--y-max CM] [--title T]
//            redraws drift curves (several runs in one plot); scripts/plot_drift wraps it
// Every sequence is driven exactly as in training: its keypoints (keypoints.npy, extracted from
// its meshes through its annotation; for MD2 extracted here the same way), scaled to the model's
// character height, projected orthographically for 2D models, run through StreamingInference from
// the sequence's first frame, and compared with its ground-truth frames (geom/metrics.hpp, cm and
// degrees, characters scaled to 1.7 m). Writes, each atomically:
//   OUT/metrics.csv, metrics.md    per evaluation set (Table 1), per motion category, per sequence
//   OUT/kinetic_codes.csv, .md     Kinetic Codes reconstruction error, seen vs unseen motions (Table 3)
//   OUT/drift.csv, drift.md, drift.png   per-frame L2-V over a whole BVH clip (Figure 9), from
//                                  --drift-start (default 1: CMU clips open with a T-pose frame
//                                  the motion leaves in one frame) at the clip's own rate unless
//                                  --drift-fps resamples it, on a new procedural human
// Sets (split.json; "trained" = in both training splits, as the trainer uses):
//   unseen_motion     by_motion.test sequences of training characters (humans)
//   unseen_character  by_character.test humans (genus 0) performing training motions
//   unseen_both       by_character.test humans (genus 0) performing held-out motions
//   unseen_genus1     by_character.test sequences of the holed (genus-1) human; when the dataset
//                     holds out none, a holed human generated here (--genus1-seed, default 20252)
//                     performing the seen human motion categories
//   quadruped         quadruped sequences not trained on
//   md2               an animated character on its own animations: an MD2 (sydney.md2), or a rigged
//                     asset assimp reads (--md2 BCN_Epileptic.X: its skeletal animations at 30 fps)
#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <sstream>

#include "command_line.hpp"
#include "smf/data/keypoints/fit_motion.hpp"
#include "smf/data/keypoints/joints_from_annotation.hpp"
#include "smf/eval.hpp"
#include "smf/io/atomic_file.hpp"

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

[[noreturn]] void usage(const std::string& why) {
  std::cerr << "evaluate: " << why << "\n(evaluate --help lists the options)\n";
  std::exit(2);
}

std::vector<std::string> split_list(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  for (std::string item; std::getline(in, item, ',');)
    if (!item.empty()) out.push_back(item);
  return out;
}

// option: how the command line named it ("--md2 ", "--model NAME=")
void require_file(const std::string& path, const std::string& option) {
  if (!std::filesystem::is_regular_file(path)) throw std::invalid_argument(option + path + ": no such file");
}

// Option `key` (without "--") as a number, def where it was not given; throws naming it otherwise.
double number_option(std::map<std::string, std::string>& a, const char* key, double def) {
  if (!a.count(key)) return def;
  try {
    size_t used = 0;
    const double v = std::stod(a[key], &used);
    if (used != a[key].size()) throw std::invalid_argument("");
    return v;
  } catch (const std::exception&) {
    throw std::invalid_argument(std::string("--") + key + " '" + a[key] + "' is not a number");
  }
}

// evaluate --plot-drift a.csv[,b.csv] --png OUT.png [--y-max CM] [--title T]: several runs in one plot.
int plot_drift_only(std::map<std::string, std::string>& a) {
  if (!a.count("png")) usage("--plot-drift needs --png OUT.png");
  std::vector<smf::PlotSeries> all;
  const auto files = split_list(a["plot-drift"]);
  for (const std::string& f : files)
    for (smf::PlotSeries& s : smf::read_drift_csv(f)) {
      if (files.size() > 1) s.name = std::filesystem::path(f).parent_path().filename().string() + ": " + s.name;
      all.push_back(std::move(s));
    }
  const double y_max = number_option(a, "y-max", NAN);
  if (!std::isnan(y_max) && !(y_max > 0)) throw std::invalid_argument("--y-max must be > 0 (cm), got " + a["y-max"]);
  const double cap = smf::write_drift_plot_png(all, a["png"], a.count("title") ? a["title"] : "Per-frame L2-V", y_max);
  for (const smf::PlotSeries& s : all) {
    const size_t q = std::max<size_t>(1, s.y.size() / 4);
    double first = 0, last = 0;
    for (size_t t = 0; t < q; ++t) first += s.y[t], last += s.y[s.y.size() - q + t];
    std::fprintf(stderr, "plot_drift: %s: %zu frames, first quarter %s cm, last quarter %s cm\n", s.name.c_str(), s.y.size(),
                 smf::metric_text(first / double(q)).c_str(), smf::metric_text(last / double(q)).c_str());
  }
  std::fprintf(stderr, "plot_drift: wrote %s%s\n", a["png"].c_str(), std::isfinite(cap) ? (" (y axis up to " + smf::metric_text(cap) + " cm)").c_str() : "");
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Evaluates models and baselines on a data set's evaluation sets (metrics.md/.csv), the Kinetic Codes' reconstruction "
               "(kinetic_codes.md/.csv) and the drift over a long clip (drift.md/.csv/.png); or, with --plot-drift, redraws drift.csv "
               "files together.", "evaluate"};
  smf_examples::TextOptions text;
  for (const auto& [name, help] : std::vector<std::pair<const char*, const char*>>{
           {"dataset", "data set folder (make_dataset)"},
           {"out", "output folder"},
           {"md2", "an animated character evaluated on its own animations: an MD2 (sydney.md2) or a rigged asset assimp reads (its skeletal animations at 30 fps)"},
           {"md2-annotation", "its keypoint annotation"},
           {"drift-bvh", "a long BVH clip for the drift over time"},
           {"drift-fps", "resample it to this rate"},
           {"drift-start", "its first frame (default 1: CMU clips open with a T-pose frame)"},
           {"drift-frames", "at most this many frames"},
           {"drift-models", "only these methods, NAME,NAME"},
           {"drift-faces", "the drift character's faces (default: a held-out human's)"},
           {"drift-seed", "the drift character's seed (default 20251)"},
           {"max-sequences", "at most this many sequences per set, evenly spread"},
           {"sets", "only these evaluation sets, ID,ID (unseen_motion, unseen_character, unseen_both, unseen_genus1, quadruped, md2)"},
           {"face-chunk", "faces per chunk of inference"},
           {"wks-cache", "folder of cached WKS descriptors (default OUT/wks_cache)"},
           {"placement", "absolute or relative"},
           {"annotations", "a folder of CHARACTER.json: the data set's characters annotated otherwise as targets (the motions keep their keypoints)"},
           {"genus1-seed", "the generated genus-1 character's seed, when the data set holds none out (default 20252)"},
           {"plot-drift", "drift.csv[,other/drift.csv]: draw them in one plot (with --png; --y-max, --title)"},
           {"png", "the --plot-drift picture"},
           {"y-max", "the --plot-drift y axis' top, cm"},
           {"title", "the --plot-drift title"}})
    text.add(app, name, help);
  std::vector<std::string> model_args;
  bool rest_pose = false, skinning = false, skinning_seen = false, no_sets = false, no_codes = false, centred = false, no_cross_fade = false, render = false,
       fit_motion = false, fit_relative = false, keypoints_from_truth = false, joints = false;
  app.add_option("--model", model_args, "NAME=checkpoint (repeatable)")->allow_extra_args(false)->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  app.add_flag("--rest-pose", rest_pose, "the rest-pose baseline");
  app.add_flag("--keypoint-skinning", skinning, "the keypoint-skinning baseline");
  app.add_flag("--keypoint-skinning-seen", skinning_seen, "the keypoint-skinning baseline with bones seen through the body");
  app.add_flag("--no-sets", no_sets, "no evaluation sets (drift only)");
  app.add_flag("--no-codes", no_codes, "no Kinetic Codes table");
  app.add_flag("--centred", centred, "frames centred before comparing (placement left out)");
  app.add_flag("--no-cross-fade", no_cross_fade, "temporal windows in one chain");
  CLI::Option* fit_motion_option =
      app.add_flag("--fit-motion", fit_motion, "keypoints fitted to the bone lengths of the target's annotated rest keypoints first, as transfer does");
  app.add_flag("--fit-relative", fit_relative,
               "keypoints turned and stretched bone by bone from the motion's rest keypoints onto the target's (fit_keypoints_relative)")
      ->excludes(fit_motion_option);
  CLI::Option* from_truth_option = app.add_flag("--keypoints-from-truth", keypoints_from_truth,
               "keypoints extracted from each sequence's truth frames through the target's annotation, not its keypoints.npy");
  app.add_flag("--joints", joints, "each sequence driven by its skeleton's joints (joints.npy), as mocap measures it, not its keypoints.npy")
      ->excludes(from_truth_option);
  app.add_flag("--render", render, "error heat maps of the first sequence of each set (OUT/render/)");
  if (const int rc = smf_examples::parse(app, argc, argv); rc >= 0) return rc;
  std::map<std::string, std::string> a = text.given(app);
  const bool cross_fade = !no_cross_fade;
  if (a.count("plot-drift")) {
    for (const CLI::Option* opt : app.get_options())
      if (opt->count() > 0 && opt->get_name() != "--plot-drift" && opt->get_name() != "--png" && opt->get_name() != "--y-max" && opt->get_name() != "--title")
        usage("--plot-drift takes only --png, --y-max and --title, not " + opt->get_name());
    try {
      return plot_drift_only(a);
    } catch (const std::exception& e) {
      smf_examples::print_error("evaluate", e);
      return 1;
    }
  }
  for (const char* req : {"dataset", "out"})
    if (!a.count(req)) usage(std::string("--") + req + " is required");
  if (model_args.empty() && !rest_pose && !skinning && !skinning_seen)
    usage("give at least one --model NAME=checkpoint (or --rest-pose, --keypoint-skinning, --keypoint-skinning-seen)");
  if (a.count("md2") != a.count("md2-annotation")) usage("--md2 and --md2-annotation go together");
  try {
    const auto t_start = Clock::now();
    const std::string out = a["out"];
    auto num = [&](const char* key, double def) { return number_option(a, key, def); };
    const int max_seq = int(num("max-sequences", 0));
    smf::InferenceOptions io;
    io.face_chunk = int64_t(num("face-chunk", double(io.face_chunk)));
    if (a.count("placement")) io.placement = smf::parse_placement(a["placement"]);
    io.wks_cache_dir = a.count("wks-cache") ? a["wks-cache"] : out + "/wks_cache";
    io.cross_fade_windows = cross_fade;

    // 1. Every input checked before any network work: checkpoints' configs, files, the dataset.
    std::vector<smf::Predictor> preds;
    for (const std::string& m : model_args) {
      const size_t eq = m.find('=');
      if (eq == std::string::npos || eq == 0 || eq + 1 == m.size()) usage("--model takes NAME=checkpoint, got '" + m + "'");
      smf::Predictor p;
      p.name = m.substr(0, eq), p.path = m.substr(eq + 1);
      if (p.name.find('"') != std::string::npos) usage("model names cannot hold '\"': " + p.name);
      for (const smf::Predictor& q : preds)
        if (q.name == p.name) usage("two models are called '" + p.name + "'");
      require_file(p.path, "--model " + p.name + "=");
      (void)smf::read_model_checkpoint_config(p.path);  // throws naming the file
      preds.push_back(std::move(p));
    }
    if (a.count("md2")) require_file(a["md2"], "--md2 "), require_file(a["md2-annotation"], "--md2-annotation ");
    if (a.count("drift-bvh")) require_file(a["drift-bvh"], "--drift-bvh ");
    for (const char* key : {"drift-fps", "drift-start", "drift-frames", "drift-faces", "drift-seed"}) (void)num(key, 0);  // fail now
    if (a.count("drift-models"))
      for (const std::string& n : split_list(a["drift-models"])) {
        bool found = (n == smf::baseline_name(smf::Baseline::rest_pose) && rest_pose) ||
                     (n == smf::baseline_name(smf::Baseline::keypoint_skinning) && skinning) ||
                     (n == smf::baseline_name(smf::Baseline::keypoint_skinning_seen) && skinning_seen);
        for (const smf::Predictor& p : preds) found |= p.name == n;
        if (!found) throw std::invalid_argument("--drift-models: no model called '" + n + "'");
      }
    smf::EvaluationPlanOptions plan_options;
    plan_options.max_sequences = max_seq;
    plan_options.genus1_seed = uint64_t(num("genus1-seed", 20252));
    plan_options.joints = joints;
    if (a.count("md2")) plan_options.md2 = a["md2"], plan_options.md2_annotation = a["md2-annotation"];
    if (a.count("annotations")) {
      if (!std::filesystem::is_directory(a["annotations"])) throw std::invalid_argument("--annotations " + a["annotations"] + ": no such folder");
      plan_options.annotations = a["annotations"];
    }
    if (a.count("sets")) {
      if (no_sets) usage("--sets and --no-sets exclude each other");
      const auto ids = split_list(a["sets"]);
      plan_options.sets = std::set<std::string>(ids.begin(), ids.end());
    }
    if (no_sets) plan_options.sets.clear();
    const smf::DatasetLoader loader(a["dataset"]);
    std::filesystem::create_directories(out);

    // 2. What is evaluated: the data set's sequences, a generated genus-1 human, the MD2's animations.
    const smf::EvaluationPlan plan = smf::plan_evaluation(loader, plan_options);
    const std::vector<smf::EvaluationJob>& jobs = plan.jobs;
    if (a.count("annotations"))  // a character missing there keeps its own: say how many were found
      std::fprintf(stderr, "evaluate: %d characters annotated from %s (the others keep the data set's)\n", plan.annotations_replaced,
                   a["annotations"].c_str());
    for (smf::Predictor& p : preds) p.model = smf::load_model_checkpoint(p.path);
    for (auto [wanted, b] : {std::pair{skinning, smf::Baseline::keypoint_skinning}, std::pair{skinning_seen, smf::Baseline::keypoint_skinning_seen},
                             std::pair{rest_pose, smf::Baseline::rest_pose}})
      if (wanted) preds.push_back(smf::Predictor::of_baseline(b));
    const size_t P = preds.size();

    // 3. Per target: each predictor prepared once, then its sequences.
    std::vector<std::vector<smf::MetricsTotal>> result(jobs.size(), std::vector<smf::MetricsTotal>(P));
    std::set<std::string> rendered_sets;
    std::fprintf(stderr, "evaluate: %zu sequences on %zu targets, %zu predictors\n", jobs.size(), plan.targets.size(), P);
    size_t done = 0;
    for (size_t ti = 0; ti < plan.targets.size(); ++ti) {
      const smf::EvaluationTarget& target = plan.targets[ti];
      const auto t0 = Clock::now();
      std::vector<smf::PreparedPredictor> runners;
      for (const smf::Predictor& p : preds) runners.push_back(smf::prepare_predictor(p, target, io));
      std::fprintf(stderr, "evaluate: %s (%lld faces) prepared in %.1f s\n", target.name.c_str(), (long long)target.rest.F.rows(), since(t0));
      const smf::KeypointMatrix target_rest = smf::keypoint_positions(target.rest.V, target.rest.F, target.annotation);  // --fit-*
      const smf::KeypointMatrix target_joints =  // --joints with --fit-relative or --fit-motion
          joints && (fit_relative || fit_motion) ? smf::joints_from_annotation(target.rest.V, target.rest.F, target.annotation).joints : target_rest;
      for (size_t j = 0; j < jobs.size(); ++j) {
        const smf::EvaluationJob& job = jobs[j];
        if (job.target != int(ti)) continue;
        const auto t1 = Clock::now();
        smf::EvaluationFrames frames = smf::evaluation_frames(plan, loader, job, keypoints_from_truth);
        const std::vector<Eigen::MatrixXd>& gt = frames.truth;
        Eigen::MatrixXd& S = frames.keypoints;
        if (fit_motion)  // not turned: the truth keeps the motion's heading
          S = joints ? smf::fit_keypoints_to_target_by_joints(S, target_joints, target_rest, false) : smf::fit_keypoints_to_target(S, target_rest, false);
        if (fit_relative)
          S = joints ? smf::fit_keypoints_by_joints(S, plan.motion_rest[ti], target_joints, target_rest)
                     : smf::fit_keypoints_relative(S, plan.motion_rest[ti], target_rest);
        std::vector<int64_t> shown;  // --render: the first sequence of each set, at 1/3 and 2/3
        if (render && rendered_sets.insert(job.set).second)
          shown = gt.size() < 3 ? std::vector<int64_t>{0} : std::vector<int64_t>{int64_t(gt.size()) / 3, 2 * int64_t(gt.size()) / 3};
        std::vector<std::vector<Eigen::MatrixXd>> shown_pred(P);
        std::vector<Eigen::MatrixXd> shown_truth;
        std::string line;
        for (size_t p = 0; p < P; ++p) {
          smf::StreamingMetrics m(target.rest, target.cm);
          smf::run_predictor(runners[p], S, [&](int64_t t, const Eigen::MatrixXd& V) {
            const auto c = smf::aligned_frames(V, gt.at(size_t(t)), centred, runners[p].dim == 2);
            m.add(c.first, c.second);
            if (std::find(shown.begin(), shown.end(), t) == shown.end()) return;
            shown_pred[p].push_back(c.first);
            if (p == 0) shown_truth.push_back(c.second);
          });
          result[j][p].add(m.result());
          line += "  " + preds[p].name + " " + smf::metric_text(result[j][p].v()) + " cm";
        }
        if (!shown.empty()) {
          std::vector<std::string> names;
          for (const smf::Predictor& p : preds) names.push_back(p.name);
          std::string file = job.set + "_" + job.sequence;
          for (char& ch : file)
            if (!std::isalnum(static_cast<unsigned char>(ch)) && ch != '_' && ch != '-') ch = '_';
          std::filesystem::create_directories(out + "/render");
          smf::write_error_sheet_png(out + "/render/" + file + ".png", job.set + " / " + job.sequence, target.rest.F, target.cm, shown, shown_truth, names, shown_pred);
        }
        ++done;
        std::fprintf(stderr, "evaluate: [%zu/%zu] %s %s (%zu frames, %.1f s):%s\n", done, jobs.size(), job.set.c_str(), job.sequence.c_str(),
                     gt.size(), since(t1), line.c_str());
      }
    }

    // 4. metrics.csv / metrics.md.
    if (!no_sets) {
      std::vector<smf::EvaluationSet> used;
      for (const smf::EvaluationSet& si : plan.sets)
        for (const smf::EvaluationJob& j : jobs)
          if (j.set == si.id) {
            used.push_back(si);
            break;
          }
      std::map<std::string, std::vector<smf::MetricsTotal>> by_set, by_cat;
      std::map<std::string, std::set<std::string>> set_chars, set_motions;
      std::vector<std::string> cats;
      for (size_t j = 0; j < jobs.size(); ++j) {
        const smf::EvaluationJob& job = jobs[j];
        auto& s = by_set[job.set];
        auto& c = by_cat[job.category];
        if (s.empty()) s.resize(P);
        if (c.empty()) c.resize(P), cats.push_back(job.category);
        for (size_t p = 0; p < P; ++p) s[p].add(result[j][p]), c[p].add(result[j][p]);
        set_chars[job.set].insert(job.character);
        set_motions[job.set].insert(job.motion);
      }
      const auto test_motions = loader.split().value("test_motions", std::vector<std::string>());
      auto unseen_cat = [&](const std::string& c) {
        const std::string m = c.rfind("quadruped/", 0) == 0 ? c.substr(10) : c;
        return c.rfind("md2/", 0) != 0 && std::count(test_motions.begin(), test_motions.end(), m) > 0;
      };
      std::stable_sort(cats.begin(), cats.end(), [&](const std::string& x, const std::string& y) {
        auto rank = [&](const std::string& c) { return c.rfind("md2/", 0) == 0 ? 3 : c.rfind("quadruped/", 0) == 0 ? 2 : unseen_cat(c) ? 0 : 1; };
        return rank(x) != rank(y) ? rank(x) < rank(y) : x < y;
      });
      smf::write_file_atomic(out + "/metrics.csv", [&](std::ostream& o) {
        o << "scope,set,category,sequence,model,sequences,frames,l2_v_cm,l2_dv_cm,l2_j,l2_n_deg\n";
        auto row = [&](const char* scope, const std::string& set, const std::string& cat, const std::string& seq, size_t p,
                       const smf::MetricsTotal& m) {
          o << scope << ',' << set << ',' << cat << ',' << seq << ",\"" << preds[p].name << "\"," << m.sequences << ',' << m.frames << ','
            << smf::metric_text(m.v(), "%.6g") << ',' << smf::metric_text(m.dv(), "%.6g") << ',' << smf::metric_text(m.j(), "%.6g") << ',' << smf::metric_text(m.n(), "%.6g") << '\n';
        };
        for (const smf::EvaluationSet& si : used)
          for (size_t p = 0; p < P; ++p) row("set", si.id, "", "", p, by_set[si.id][p]);
        for (const std::string& c : cats)
          for (size_t p = 0; p < P; ++p) row("category", "", c, "", p, by_cat[c][p]);
        for (size_t j = 0; j < jobs.size(); ++j)
          for (size_t p = 0; p < P; ++p) row("sequence", jobs[j].set, jobs[j].category, jobs[j].sequence, p, result[j][p]);
      });
      smf::write_file_atomic(out + "/metrics.md", [&](std::ostream& o) {
        o << "# SMF evaluation\n\nDataset `" << loader.root() << "`. Errors are frame-weighted means over each set's frames: L2-V and "
          << "L2-δV in cm, L2-J (restricted Jacobians, no unit), L2-N in degrees; every character scaled to 1.7 m. Each sequence is "
          << (joints ? "driven by its skeleton's joints (joints.npy, --joints) from its first frame" : "driven by its own keypoints from its first frame")
          << (a.count("annotations") ? " (targets annotated by " + a["annotations"] + " where it holds the character)" : std::string())
          << (fit_relative ? std::string(", turned and stretched bone by bone from the motion's rest ") +
                                 (joints ? "joints onto the target's joints read back from its annotation, each keypoint turned with its joint's outgoing bone (--fit-relative),"
                                         : "keypoints onto the target's rest keypoints (--fit-relative),")
                           : std::string())
          << (keypoints_from_truth ? " (extracted from its ground-truth meshes through the target's annotation, --keypoints-from-truth)" : "")
          << (fit_motion ? (joints ? std::string(", fitted first to the bone lengths of the target's joints read back from its annotation, each keypoint's offset turned with its joint's outgoing bone (--fit-motion, as transfer does, but not turned),")
                                   : std::string(", fitted first to the bone lengths of the target's annotated rest keypoints (--fit-motion, as transfer does, but not turned),"))
                         : "")
          << " and compared with its ground-truth meshes"
          << (centred ? ", both centred per frame (placement errors left out, as the trainer's validation measures)" : std::string(" as placed (") + smf::placement_name(io.placement) + " placement, placement.hpp)")
          << (max_seq > 0 ? " (at most " + std::to_string(max_seq) + " sequences per set, evenly spread)" : "") << ". "
          << (centred ? "" : "A 2D model's frames take their depth (the vertex mean's z) from the ground truth: 2D keypoints hold none. ")
          << (cross_fade ? "Temporal windows cross-faded (two chains shifted by half a window, the default)"
                         : "Temporal windows in one chain (--no-cross-fade)") << ".\n\n";
        o << "Methods:\n\n";
        for (const smf::Predictor& p : preds) o << "- **" << p.name << "**: " << p.describe() << "\n";
        o << "\n## Evaluation sets\n\n| | Set | Sequences | Frames | Characters | Motions | Note |\n|---|---|---|---|---|---|---|\n";
        for (size_t s = 0; s < used.size(); ++s) {
          const auto& m = by_set[used[s].id][0];
          std::string chars, motions;
          for (const auto& c : set_chars[used[s].id]) chars += (chars.empty() ? "" : ", ") + c;
          for (const auto& c : set_motions[used[s].id]) motions += (motions.empty() ? "" : ", ") + c;
          o << "| S" << s + 1 << " | " << used[s].title << " | " << m.sequences << " | " << m.frames << " | " << chars << " | " << motions
            << " | " << used[s].note << " |\n";
        }
        o << "\n## Table 1: per set\n\n| Method |";
        for (size_t s = 0; s < used.size(); ++s)
          for (const char* c : {"L2-V", "L2-δV", "L2-J", "L2-N"}) o << " S" << s + 1 << " " << c << " |";
        o << "\n|---|";
        for (size_t s = 0; s < used.size() * 4; ++s) o << "---|";
        o << "\n";
        for (size_t p = 0; p < P; ++p) {
          o << "| " << preds[p].name << " |";
          for (const smf::EvaluationSet& si : used) {
            const auto& m = by_set[si.id][p];
            o << ' ' << smf::metric_text(m.v()) << " | " << smf::metric_text(m.dv()) << " | " << smf::metric_text(m.j(), "%.3f") << " | " << smf::metric_text(m.n()) << " |";
          }
          o << "\n";
        }
        o << "\n## Table 2: per motion category\n\n(unseen) marks a held-out motion category (split.json test_motions).\n\n"
          << "| Category | Method | Sequences | L2-V | L2-δV | L2-J | L2-N |\n|---|---|---|---|---|---|---|\n";
        for (const std::string& c : cats)
          for (size_t p = 0; p < P; ++p) {
            const auto& m = by_cat[c][p];
            o << "| " << c << (unseen_cat(c) ? " (unseen)" : "") << " | " << preds[p].name << " | " << m.sequences << " | " << smf::metric_text(m.v()) << " | "
              << smf::metric_text(m.dv()) << " | " << smf::metric_text(m.j(), "%.3f") << " | " << smf::metric_text(m.n()) << " |\n";
          }
      });
      std::fprintf(stderr, "evaluate: wrote %s/metrics.csv and metrics.md (%.0f s so far)\n", out.c_str(), since(t_start));
    }

    // 5. Kinetic Codes reconstruction (Table 3): seen = trained sequences, unseen = held-out motions.
    if (!no_codes) {
      struct Row {
        std::string model;
        smf::CodesErrorRow r;
      };
      std::vector<Row> rows;
      for (const smf::Predictor& p : preds) {
        if (!p.model || !p.model->codes) continue;
        const auto t0 = Clock::now();
        for (const smf::CodesErrorRow& r : smf::codes_error_rows(*p.model, loader, plan.info)) rows.push_back(Row{p.name, r});
        std::fprintf(stderr, "evaluate: Kinetic Codes of %s in %.1f s\n", p.name.c_str(), since(t0));
      }
      smf::write_file_atomic(out + "/kinetic_codes.csv", [&](std::ostream& o) {
        o << "model,split,category,sequences,keypoint_frames,error_cm\n";
        for (const Row& r : rows)
          o << '"' << r.model << "\"," << r.r.split << ',' << r.r.category << ',' << r.r.sequences << ',' << r.r.error.count << ',' << smf::metric_text(r.r.error.mean(), "%.6g") << '\n';
      });
      smf::write_file_atomic(out + "/kinetic_codes.md", [&](std::ostream& o) {
        o << "# Kinetic Codes reconstruction error (Table 3)\n\nMean keypoint distance |decode(encode(γδ)) − γδ| over frames and "
          << "keypoints, each whole motion encoded as inference encodes it (character scaled to 1.7 m). Seen: sequences in both "
          << "training splits; unseen: held-out motion categories (by_motion.test, any character).\n";
        if (rows.empty()) o << "\nNo model with Kinetic Codes was given.\n";
        std::string model;
        for (const Row& r : rows) {
          if (r.model != model) {
            model = r.model;
            o << "\n## " << model << "\n\n| Motion | Split | Sequences | Error (10⁻³ cm) | Error (cm) |\n|---|---|---|---|---|\n";
          }
          o << "| " << (r.r.category == "all" ? "**all**" : r.r.category) << " | " << r.r.split << " | " << r.r.sequences << " | "
            << smf::metric_text(r.r.error.mean() * 1000, "%.2f") << " | " << smf::metric_text(r.r.error.mean(), "%.4f") << " |\n";
        }
      });
      std::fprintf(stderr, "evaluate: wrote %s/kinetic_codes.csv and kinetic_codes.md\n", out.c_str());
    }

    // 6. Drift over a whole BVH clip on a new procedural character (Figure 9).
    if (a.count("drift-bvh")) {
      const auto t0 = Clock::now();
      std::vector<size_t> which;
      if (a.count("drift-models")) {
        for (const std::string& n : split_list(a["drift-models"])) {
          size_t p = 0;
          while (p < P && preds[p].name != n) ++p;
          if (p == P) throw std::invalid_argument("--drift-models: no model called '" + n + "'");
          which.push_back(p);
        }
      } else {
        for (size_t p = 0; p < P; ++p) which.push_back(p);
      }
      smf::DriftOptions drift;
      drift.bvh = a["drift-bvh"];
      drift.fps = num("drift-fps", 0);
      drift.start = int(num("drift-start", 1));
      drift.frames = int(num("drift-frames", 0));
      drift.faces = int(num("drift-faces", 0));
      if (drift.faces <= 0) drift.faces = smf::held_out_human_faces(loader, plan.info);
      drift.seed = uint64_t(num("drift-seed", 20251));
      const smf::DriftTruth truth = smf::make_drift_truth(drift, loader.secondary_motion());
      const smf::BvhClip& clip = truth.clip;
      const int start = truth.start, frames = truth.frames;
      const uint64_t seed = drift.seed;
      const Eigen::MatrixXd& S = truth.truth.keypoints;
      const smf::EvaluationTarget& target = truth.target;
      auto gt_frame = [&](int64_t t) -> const Eigen::MatrixXd& { return truth.truth.frames.at(size_t(t)); };
      std::fprintf(stderr, "evaluate: drift: frames %d-%d of %s at %.0f fps on a new %lld-face human\n", start, start + frames - 1,
                   a["drift-bvh"].c_str(), clip.fps(), (long long)target.rest.F.rows());
      std::vector<smf::SequenceMetrics> dm;
      for (size_t p : which) {
        const auto t1 = Clock::now();
        const smf::PreparedPredictor r = smf::prepare_predictor(preds[p], target, io);
        smf::StreamingMetrics m(target.rest, target.cm);
        smf::run_predictor(r, S, [&](int64_t t, const Eigen::MatrixXd& V) {
          const auto c = smf::aligned_frames(V, smf::target_frame(target, gt_frame(t), "drift"), centred, r.dim == 2);
          m.add(c.first, c.second);
          if ((t + 1) % 500 == 0) std::fprintf(stderr, "\revaluate: drift %s frame %lld/%d", preds[p].name.c_str(), (long long)t + 1, frames);
        });
        dm.push_back(m.result());
        std::fprintf(stderr, "\revaluate: drift %s: mean L2-V %s cm (%.1f s)          \n", preds[p].name.c_str(), smf::metric_text(dm.back().mean_v).c_str(), since(t1));
      }
      smf::write_file_atomic(out + "/drift.csv", [&](std::ostream& o) {
        o << "frame,model,l2_v_cm\n";
        for (size_t i = 0; i < which.size(); ++i)
          for (int t = 0; t < frames; ++t) o << start + t << ",\"" << preds[which[i]].name << "\"," << smf::metric_text(dm[i].v[t], "%.6g") << '\n';
      });
      std::vector<smf::PlotSeries> series;
      std::vector<int> finite(dm.size(), 0);
      for (size_t i = 0; i < which.size(); ++i) {
        smf::PlotSeries s{preds[which[i]].name, {}, {}};
        for (int t = 0; t < frames; ++t) s.x.push_back(start + t), s.y.push_back(dm[i].v[t]), finite[i] += std::isfinite(dm[i].v[t]);
        series.push_back(std::move(s));
      }
      const double cap = smf::write_drift_plot_png(series, out + "/drift.png", "Per-frame L2-V on " + std::filesystem::path(a["drift-bvh"]).stem().string());
      const int q = std::max(1, frames / 4);
      smf::write_file_atomic(out + "/drift.md", [&](std::ostream& o) {
        o << "# Drift over a long motion (Figure 9)\n\n`" << a["drift-bvh"] << "` frames " << start << "-" << start + frames - 1 << " ("
          << frames << ") at " << smf::metric_text(clip.fps(), "%.0f") << " fps, retargeted onto a procedural human not in the dataset (seed " << seed
          << ", " << target.rest.F.rows() << " faces); its keypoints drive each model in one stream from the first frame. "
          << "L2-V in cm (1.7 m figure)" << (centred ? ", frames centred" : "") << "; quarters of " << q << " frames.\n\n"
          << "| Method | mean L2-V | first quarter | last quarter | last / first | max L2-V | finite frames | L2-δV | L2-J | L2-N |\n"
          << "|---|---|---|---|---|---|---|---|---|---|\n";
        for (size_t i = 0; i < which.size(); ++i) {
          const double first = dm[i].v.head(q).mean(), last = dm[i].v.tail(q).mean();
          o << "| " << preds[which[i]].name << " | " << smf::metric_text(dm[i].mean_v) << " | " << smf::metric_text(first) << " | " << smf::metric_text(last) << " | "
            << smf::metric_text(last / first) << " | " << smf::metric_text(dm[i].v.allFinite() ? dm[i].v.maxCoeff() : NAN) << " | " << finite[i] << " | " << smf::metric_text(dm[i].mean_dv) << " | " << smf::metric_text(dm[i].mean_j, "%.3f")
            << " | " << smf::metric_text(dm[i].mean_n) << " |\n";
        }
        if (std::isfinite(cap)) o << "\ndrift.png's y axis stops at " << smf::metric_text(cap) << " cm (4x the smallest first-quarter median); larger and non-finite values are drawn at the top.\n";
      });
      for (size_t i = 0; i < which.size(); ++i)
        std::fprintf(stderr, "evaluate: drift %s: first quarter %s cm, last quarter %s cm, %d of %d frames finite\n", preds[which[i]].name.c_str(),
                     smf::metric_text(dm[i].v.head(q).mean()).c_str(), smf::metric_text(dm[i].v.tail(q).mean()).c_str(), finite[i], frames);
      std::fprintf(stderr, "evaluate: wrote %s/drift.csv, drift.md and drift.png (%.0f s)\n", out.c_str(), since(t0));
    }
    std::fprintf(stderr, "evaluate: done in %.0f s\n", since(t_start));
  } catch (const std::exception& e) {
    smf_examples::print_error("evaluate", e);
    return 1;
  }
  return 0;
}
