// evaluate: the paper's quantitative evaluation (Tables 1-3, Figure 9) of SMF checkpoints.
//   evaluate --dataset DIR --model NAME=checkpoint [--model NAME=checkpoint ...] [--rest-pose]
//            [--md2 sydney.md2 --md2-annotation sydney.json]
//            [--drift-bvh 01_03.bvh [--drift-fps F] [--drift-start N] [--drift-frames N]
//             [--drift-models A,B] [--drift-faces N] [--drift-seed S]]
//            [--max-sequences N] [--face-chunk N] [--wks-cache DIR] [--no-sets] [--no-codes] [--centred] [--no-cross-fade]
//            [--placement absolute|relative] [--genus1-seed S] [--render] --out DIR
//   --centred compares frames moved to their vertex means (placement errors left out)
//   --no-cross-fade runs the temporal module's windows in one chain (StreamingInference cross-fades two)
//   --placement how predictions (and the rest pose) are placed, placement.hpp (default absolute)
//   --render    OUT/render/SET_SEQUENCE.png for the first sequence of each set: at a third and two
//               thirds of it, the truth beside each method coloured by its vertex error (green 0 cm,
//               red 2 cm and above; data/preview.hpp), front and side views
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
//   md2               sydney.md2 on its own MD2 animations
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

#include "smf/io/atomic_file.hpp"
#include "smf/data/bvh.hpp"
#include "smf/data/bvh_keypoints.hpp"
#include "smf/data/character.hpp"
#include "smf/data/dataset_loader.hpp"
#include "smf/data/md2.hpp"
#include "smf/data/png_plot.hpp"
#include "smf/data/preview.hpp"
#include "smf/data/retarget.hpp"
#include "smf/data/sequence.hpp"
#include "smf/model/evaluation.hpp"
#include "smf/model/model_checkpoint.hpp"
#include "smf/model/streaming_inference.hpp"

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

[[noreturn]] void usage(const std::string& why) {
  std::cerr << "evaluate: " << why << "\n"
            << "usage: evaluate --dataset DIR --model NAME=checkpoint [--model ...] [--rest-pose] [--keypoint-skinning]\n"
            << "                [--md2 sydney.md2 --md2-annotation sydney.json]\n"
            << "                [--drift-bvh clip.bvh [--drift-fps F] [--drift-start N] [--drift-frames N] [--drift-models A,B]\n"
            << "                 [--drift-faces N] [--drift-seed S]]\n"
            << "                [--max-sequences N] [--face-chunk N] [--wks-cache DIR] [--no-sets] [--no-codes] [--centred] [--no-cross-fade] [--placement absolute|relative] [--genus1-seed S] [--render] --out DIR\n"
            << "       evaluate --plot-drift drift.csv[,other/drift.csv] --png OUT.png [--y-max CM] [--title T]\n";
  std::exit(2);
}

// A row of the tables: a model, or a baseline (model == nullptr).
struct Predictor {
  std::string name, path;
  std::unique_ptr<smf::SmfModel<float>> model;
  smf::Baseline baseline = smf::Baseline::rest_pose;
  std::string describe() const {
    if (!model && baseline == smf::Baseline::rest_pose) return "the rest mesh, placed by the keypoints, never deformed";
    if (!model) return "linear blend skinning driven by the 3D keypoints: bones along the keypoint tree, per-joint rotation from the "
                       "keypoints (Kabsch at pelvis and chest, minimal rotation along the limbs), weights by inverse distance to the "
                       "rest bones (data/keypoint_skinning.hpp)";
    const smf::SmfConfig& c = model->config;
    return path + " (" + std::to_string(c.keypoint_dim) + "D keypoints, Kinetic Codes " + (c.use_kinetic_codes ? "on" : "off") +
           ", temporal module " + (c.use_temporal ? "on" : "off") +
           ", deformation prior " + c.deformation_prior + (c.local_corrective() ? ", corrective in each face's frame" : "") +
           (c.learned_skinning_weights() ? ", learned skinning weights" : "") + ")";
  }
};

// A mesh with its annotation and the map from its vertices to the validated ones.
struct Target {
  std::string name;
  smf::Mesh rest;                       // validated
  smf::KeypointAnnotation annotation;   // of the validated faces
  std::vector<int> vertex_map;          // input vertex -> validated vertex (-1 dropped); empty: identity
  double cm = 1;                        // centimetre_scale
};

Target make_target(const std::string& name, const smf::Mesh& mesh, const smf::KeypointAnnotation& a) {
  smf::ValidateOptions quiet;
  quiet.quiet = true;
  smf::MeshReport report;
  Target t;
  t.name = name;
  t.rest = smf::validate_mesh(mesh, name, &report, quiet);
  t.annotation = smf::renumber_annotation(a, report.dropped_faces, int(mesh.F.rows()), name);
  if (report.dropped_vertices > 0) t.vertex_map = report.vertex_map;
  t.cm = smf::centimetre_scale(t.rest);
  return t;
}

// Ground-truth frames in the validated vertex order.
Eigen::MatrixXd map_frame(const Target& t, const Eigen::MatrixXd& X, const std::string& where) {
  if (t.vertex_map.empty()) {
    if (X.rows() != t.rest.V.rows())
      throw std::runtime_error(where + ": a frame has " + std::to_string(X.rows()) + " vertices, the rest mesh " + std::to_string(t.rest.V.rows()));
    return X;
  }
  if (X.rows() != Eigen::Index(t.vertex_map.size()))
    throw std::runtime_error(where + ": a frame has " + std::to_string(X.rows()) + " vertices, the rest mesh " + std::to_string(t.vertex_map.size()));
  Eigen::MatrixXd Y(t.rest.V.rows(), 3);
  for (size_t i = 0; i < t.vertex_map.size(); ++i)
    if (t.vertex_map[i] >= 0) Y.row(t.vertex_map[i]) = X.row(Eigen::Index(i));
  return Y;
}

// centred: both frames moved to their vertex mean first (placement left out of L2-V and L2-dV,
// as the trainer's validation measures; L2-J and L2-N do not see translation). depth_from_truth
// (2D keypoints, which hold no depth): pred moved along z so that its vertex mean's depth is gt's,
// else a walk towards the camera is metres off however well the body moves.
// Returns pred and gt as they are compared.
std::pair<Eigen::MatrixXd, Eigen::MatrixXd> compared(const Eigen::MatrixXd& pred, const Eigen::MatrixXd& gt, bool centred, bool depth_from_truth) {
  if (centred) return {pred.rowwise() - pred.colwise().mean(), gt.rowwise() - gt.colwise().mean()};
  if (!depth_from_truth) return {pred, gt};
  Eigen::MatrixXd p = pred;
  p.col(2).array() += gt.col(2).mean() - pred.col(2).mean();
  return {p, gt};
}

void add_frame(smf::StreamingMetrics& m, const Eigen::MatrixXd& pred, const Eigen::MatrixXd& gt, bool centred, bool depth_from_truth = false) {
  const auto c = compared(pred, gt, centred, depth_from_truth);
  m.add(c.first, c.second);
}

// The --render sheet of one sequence: per shown frame the truth, then each method coloured by its
// vertex error (cm). shown[i] frame numbers; truth[i]; pred[p][i] as compared.
void write_render(const std::string& path, const std::string& title, const Eigen::MatrixXi& F, double cm, const std::vector<int64_t>& shown,
                  const std::vector<Eigen::MatrixXd>& truth, const std::vector<std::string>& names,
                  const std::vector<std::vector<Eigen::MatrixXd>>& pred) {
  std::vector<Eigen::MatrixXd> frames;
  std::vector<int64_t> numbers;
  smf::PreviewOptions o;
  o.cell = 180, o.error_max = 2.0, o.title = title + ": vertex error, green 0 to red 2 cm";
  for (size_t i = 0; i < shown.size(); ++i) {
    frames.push_back(truth[i]), numbers.push_back(shown[i]);
    o.labels.push_back("truth, frame " + std::to_string(shown[i])), o.vertex_errors.emplace_back();
    for (size_t p = 0; p < names.size(); ++p) {
      const Eigen::VectorXd e = cm * (pred[p][i] - truth[i]).rowwise().norm();
      char label[160];
      std::snprintf(label, sizeof label, "%.2f cm %s", e.mean(), names[p].c_str());  // the figure first: a long name is cut
      frames.push_back(pred[p][i]), numbers.push_back(shown[i]), o.labels.push_back(label), o.vertex_errors.push_back(e);
    }
  }
  smf::write_preview_png(path, F, frames, numbers, {}, o);
}

// One predictor made ready for one target.
struct Runner {
  std::unique_ptr<smf::StreamingInference<float>> inference;
  std::unique_ptr<smf::BaselineMotion> rest;
  double scale = 1;  // network units per target unit
  int dim = 3;
};

Runner make_runner(const Predictor& p, const Target& t, const smf::InferenceOptions& io) {
  Runner r;
  if (p.model) {
    smf::InferenceOptions o = io;
    o.source = t.name;
    auto target = smf::prepare_inference_target(*p.model, t.rest, t.annotation, o);
    if (target.rest.V.rows() != t.rest.V.rows() || target.rest.F.rows() != t.rest.F.rows())
      throw std::logic_error(t.name + ": validating the validated mesh changed it");
    r.scale = target.scale, r.dim = p.model->config.keypoint_dim;
    r.inference = std::make_unique<smf::StreamingInference<float>>(*p.model, std::move(target));
  } else {
    r.scale = 1.7 / (t.rest.V.col(1).maxCoeff() - t.rest.V.col(1).minCoeff());
    r.rest = std::make_unique<smf::BaselineMotion>(t.rest, t.annotation, r.scale, 3, io.placement, p.baseline);
  }
  return r;
}

// Runs the predictor on keypoints S (T by 66, target units); each predicted frame goes to sink.
void run(const Runner& r, const Eigen::MatrixXd& S, const smf::FrameSink& sink) {
  const Eigen::MatrixXd g = smf::model_keypoints(S, r.scale, r.dim);
  if (r.inference) r.inference->run(smf::to_tensor<float>(g, {g.rows(), smf::kNumKeypoints, r.dim}), sink);
  else r.rest->run(g, sink);
}

// One sequence to evaluate.
struct Job {
  std::string set, sequence, category;
  int target = 0;
  int md2_first = -1, md2_count = 0;  // MD2 animation frames; -1: a dataset sequence
  int generated = -1;                 // index into the generated sequences; -1: none
};

struct SetInfo {
  std::string id, title;
  std::string note;
};

// At most n of v, evenly spaced.
std::vector<std::string> spread(const std::vector<std::string>& v, int n) {
  if (n <= 0 || int(v.size()) <= n) return v;
  std::vector<std::string> out;
  for (int j = 0; j < n; ++j) out.push_back(v[size_t(int64_t(j) * int64_t(v.size()) / n)]);
  return out;
}

// Non-finite values are written as nan / inf (a diverged model must show, not vanish).
std::string fmt(double v, const char* f = "%.2f") {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  std::snprintf(buf, sizeof buf, std::abs(v) >= 1e6 ? "%.3g" : f, v);
  return buf;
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

// First-quarter median of a curve's finite values (NaN when none).
double first_quarter_median(const std::vector<double>& y) {
  std::vector<double> head;
  for (size_t t = 0; t < std::max<size_t>(1, y.size() / 4) && t < y.size(); ++t)
    if (std::isfinite(y[t])) head.push_back(y[t]);
  if (head.empty()) return NAN;
  std::nth_element(head.begin(), head.begin() + ptrdiff_t(head.size() / 2), head.end());
  return head[head.size() / 2];
}

// The drift plot. Without y_max the axis stops at 4x the smallest first-quarter median when a
// curve goes above it, so that a diverging model does not flatten the others (its line leaves
// through the top; non-finite values are drawn there too). Returns the cap used, NaN if none.
double draw_drift(std::vector<smf::PlotSeries> series, const std::string& png, const std::string& title, double y_max = NAN) {
  double cap = INFINITY, highest = 0;
  for (smf::PlotSeries& s : series) {
    const double m = first_quarter_median(s.y);
    if (std::isfinite(m)) cap = std::min(cap, 4 * m);
    for (double& y : s.y) {
      highest = std::max(highest, std::isfinite(y) ? y : INFINITY);
      if (!std::isfinite(y)) y = 1e300;
    }
  }
  if (std::isfinite(y_max)) cap = y_max;
  else if (!(std::isfinite(cap) && cap > 0 && highest > cap)) cap = NAN;
  smf::PlotOptions po;
  po.title = title, po.x_label = "frame", po.y_label = "L2-V (cm)", po.y_max = cap;
  smf::write_line_plot_png(png, series, po);
  return cap;
}

// drift.csv (frame,model,l2_v_cm; model quoted) back into one series per model, in file order.
std::vector<smf::PlotSeries> read_drift_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open drift CSV");
  std::string line;
  if (!std::getline(in, line) || line.rfind("frame,model,l2_v_cm", 0) != 0)
    throw std::runtime_error(path + ": expected the header 'frame,model,l2_v_cm' (a drift.csv written by evaluate)");
  std::vector<smf::PlotSeries> out;
  for (int n = 2; std::getline(in, line); ++n) {
    const size_t c1 = line.find(','), q0 = c1 + 1, q1 = line.find('"', q0 + 1);
    if (c1 == std::string::npos || q0 >= line.size() || line[q0] != '"' || q1 == std::string::npos || q1 + 1 >= line.size() || line[q1 + 1] != ',')
      throw std::runtime_error(path + ": line " + std::to_string(n) + " is not 'frame,\"model\",value'");
    const std::string model = line.substr(q0 + 1, q1 - q0 - 1);
    double frame, value;
    try {
      frame = std::stod(line.substr(0, c1)), value = std::stod(line.substr(q1 + 2));
    } catch (const std::exception&) {
      throw std::runtime_error(path + ": line " + std::to_string(n) + " holds a value that is not a number");
    }
    if (out.empty() || out.back().name != model) out.push_back(smf::PlotSeries{model, {}, {}});
    out.back().x.push_back(frame), out.back().y.push_back(value);
  }
  if (out.empty()) throw std::runtime_error(path + ": no rows");
  return out;
}

// evaluate --plot-drift a.csv[,b.csv] --png OUT.png [--y-max CM] [--title T]: several runs in one plot.
int plot_drift_only(std::map<std::string, std::string>& a) {
  if (!a.count("png")) usage("--plot-drift needs --png OUT.png");
  std::vector<smf::PlotSeries> all;
  const auto files = split_list(a["plot-drift"]);
  for (const std::string& f : files)
    for (smf::PlotSeries& s : read_drift_csv(f)) {
      if (files.size() > 1) s.name = std::filesystem::path(f).parent_path().filename().string() + ": " + s.name;
      all.push_back(std::move(s));
    }
  const double y_max = a.count("y-max") ? std::stod(a["y-max"]) : NAN;
  const double cap = draw_drift(all, a["png"], a.count("title") ? a["title"] : "Per-frame L2-V", y_max);
  for (const smf::PlotSeries& s : all) {
    const size_t q = std::max<size_t>(1, s.y.size() / 4);
    double first = 0, last = 0;
    for (size_t t = 0; t < q; ++t) first += s.y[t], last += s.y[s.y.size() - q + t];
    std::fprintf(stderr, "plot_drift: %s: %zu frames, first quarter %s cm, last quarter %s cm\n", s.name.c_str(), s.y.size(),
                 fmt(first / double(q)).c_str(), fmt(last / double(q)).c_str());
  }
  std::fprintf(stderr, "plot_drift: wrote %s%s\n", a["png"].c_str(), std::isfinite(cap) ? (" (y axis up to " + fmt(cap) + " cm)").c_str() : "");
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::map<std::string, std::string> a;
  std::vector<std::string> model_args;
  bool rest_pose = false, skinning = false, no_sets = false, no_codes = false, centred = false, cross_fade = true, render = false;
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    if (k == "--rest-pose") { rest_pose = true; continue; }
    if (k == "--keypoint-skinning") { skinning = true; continue; }
    if (k == "--no-sets") { no_sets = true; continue; }
    if (k == "--no-codes") { no_codes = true; continue; }
    if (k == "--centred") { centred = true; continue; }
    if (k == "--no-cross-fade") { cross_fade = false; continue; }
    if (k == "--render") { render = true; continue; }
    if (k == "--help" || k == "-h") usage("help");
    if (k.rfind("--", 0) != 0 || i + 1 >= argc) usage("bad argument '" + k + "'");
    if (k == "--model") { model_args.push_back(argv[++i]); continue; }
    a[k.substr(2)] = argv[++i];
  }
  if (a.count("plot-drift")) {
    for (const auto& kv : a)
      if (kv.first != "plot-drift" && kv.first != "png" && kv.first != "y-max" && kv.first != "title") usage("--plot-drift takes only --png, --y-max and --title, not --" + kv.first);
    try {
      return plot_drift_only(a);
    } catch (const std::exception& e) {
      std::cerr << "evaluate: " << e.what() << "\n";
      return 1;
    }
  }
  static const std::set<std::string> known = {"dataset", "out", "md2", "md2-annotation", "drift-bvh", "drift-fps", "drift-start", "drift-frames",
                                              "drift-models", "drift-faces", "drift-seed", "max-sequences", "face-chunk", "wks-cache", "placement", "genus1-seed"};
  for (const auto& kv : a)
    if (!known.count(kv.first)) usage("unknown option --" + kv.first);
  for (const char* req : {"dataset", "out"})
    if (!a.count(req)) usage(std::string("--") + req + " is required");
  if (model_args.empty() && !rest_pose && !skinning) usage("give at least one --model NAME=checkpoint (or --rest-pose, --keypoint-skinning)");
  if (a.count("md2") != a.count("md2-annotation")) usage("--md2 and --md2-annotation go together");
  try {
    const auto t_start = Clock::now();
    const std::string out = a["out"];
    auto num = [&](const char* key, double def) {
      if (!a.count(key)) return def;
      try {
        size_t used = 0;
        const double v = std::stod(a[key], &used);
        if (used != a[key].size()) throw std::invalid_argument("");
        return v;
      } catch (const std::exception&) {
        throw std::invalid_argument(std::string("--") + key + " '" + a[key] + "' is not a number");
      }
    };
    const int max_seq = int(num("max-sequences", 0));
    smf::InferenceOptions io;
    io.face_chunk = int64_t(num("face-chunk", double(io.face_chunk)));
    if (a.count("placement")) io.placement = smf::parse_placement(a["placement"]);
    io.wks_cache_dir = a.count("wks-cache") ? a["wks-cache"] : out + "/wks_cache";
    io.cross_fade_windows = cross_fade;

    // 1. Every input checked before any network work: checkpoints' configs, files, the dataset.
    std::vector<Predictor> preds;
    for (const std::string& m : model_args) {
      const size_t eq = m.find('=');
      if (eq == std::string::npos || eq == 0 || eq + 1 == m.size()) usage("--model takes NAME=checkpoint, got '" + m + "'");
      Predictor p;
      p.name = m.substr(0, eq), p.path = m.substr(eq + 1);
      if (p.name.find('"') != std::string::npos) usage("model names cannot hold '\"': " + p.name);
      for (const Predictor& q : preds)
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
                     (n == smf::baseline_name(smf::Baseline::keypoint_skinning) && skinning);
        for (const Predictor& p : preds) found |= p.name == n;
        if (!found) throw std::invalid_argument("--drift-models: no model called '" + n + "'");
      }
    const smf::DatasetLoader loader(a["dataset"]);
    std::filesystem::create_directories(out);
    for (Predictor& p : preds) p.model = smf::load_model_checkpoint(p.path);
    for (auto [wanted, b] : {std::pair{skinning, smf::Baseline::keypoint_skinning}, std::pair{rest_pose, smf::Baseline::rest_pose}})
      if (wanted) preds.push_back(Predictor{smf::baseline_name(b), "", nullptr, b});
    const size_t P = preds.size();

    // 2. The dataset's sequences: membership, kind, motion, character.
    auto names = [&](const char* split, const char* by) {
      const auto v = loader.sequences(split, by);
      return std::set<std::string>(v.begin(), v.end());
    };
    const auto mtrain = names("train", "motion"), mtest = names("test", "motion");
    const auto ctrain = names("train", "character"), ctest = names("test", "character");
    std::set<std::string> all_seqs(mtrain.begin(), mtrain.end());
    all_seqs.insert(mtest.begin(), mtest.end());
    struct SeqInfo {
      std::string character, motion, kind;
      bool trained = false, unseen_motion = false, unseen_character = false;
    };
    std::map<std::string, SeqInfo> info;
    for (const std::string& s : all_seqs) {
      const nlohmann::json m = loader.meta(s);
      SeqInfo i;
      i.character = m["character"].get<std::string>(), i.motion = m["motion"].get<std::string>();
      if (m.contains("kind")) i.kind = m["kind"].get<std::string>();
      else if (loader.split().contains("characters")) i.kind = loader.split()["characters"].value(i.character, std::string("human"));
      else i.kind = "human";
      i.unseen_motion = mtest.count(s) > 0, i.unseen_character = ctest.count(s) > 0;
      i.trained = mtrain.count(s) && ctrain.count(s);
      info[s] = i;
    }
    auto category_of = [&](const std::string& s) {
      const SeqInfo& i = info.at(s);
      return (i.kind == "quadruped" ? "quadruped/" : "") + i.motion;
    };

    std::vector<SetInfo> sets = {{"unseen_motion", "Unseen motions, seen characters", ""},
                                 {"unseen_character", "Unseen characters, seen motions", ""},
                                 {"unseen_both", "Unseen characters and motions", ""},
                                 {"unseen_genus1", "Unseen genus-1 character", ""},
                                 {"quadruped", "Quadruped (sequences not trained on)", ""},
                                 {"md2", "sydney.md2 on its MD2 animations", ""}};
    std::vector<Target> targets;
    std::map<std::string, int> target_of_character;
    std::vector<Job> jobs;
    if (!no_sets) {
      std::map<std::string, std::vector<std::string>> members;
      for (const auto& [s, i] : info) {
        if (i.trained) continue;
        const bool human = i.kind == "human" || i.kind == "human_hole";
        std::string set;
        if (i.kind == "quadruped") set = "quadruped";
        else if (!human) continue;
        else if (i.unseen_character && i.kind == "human_hole") set = "unseen_genus1";
        else if (i.unseen_character) set = i.unseen_motion ? "unseen_both" : "unseen_character";
        else if (i.unseen_motion) set = "unseen_motion";
        else continue;
        members[set].push_back(s);
      }
      bool quad_trained = false;
      for (const auto& [s, i] : info) quad_trained |= i.kind == "quadruped" && i.trained;
      for (SetInfo& si : sets)
        if (si.id == "quadruped" && !members["quadruped"].empty())
          si.note = quad_trained ? "the quadruped's other motions were in training: not a pure human-to-quadruped transfer"
                                 : "no quadruped sequence was in training: human-to-quadruped transfer";
      for (const SetInfo& si : sets) {
        if (si.id == "md2") continue;
        for (const std::string& s : spread(members[si.id], max_seq)) {
          const SeqInfo& i = info.at(s);
          auto it = target_of_character.find(i.character);
          if (it == target_of_character.end()) {
            it = target_of_character.emplace(i.character, int(targets.size())).first;
            targets.push_back(make_target(loader.root() + "/" + s + "/rest.obj", loader.rest(s), loader.annotation(s)));
          }
          jobs.push_back(Job{si.id, s, category_of(s), it->second});
        }
      }
    }
    // A genus-1 human the model never saw, when the dataset holds out none: generated here with the
    // seen human motion categories, at the dataset's frame count and rate.
    auto test_human_faces = [&] {  // the size of a held-out human of the dataset (1500 if none)
      for (const std::string& c : ctest)
        if (info.at(c).kind == "human") return loader.meta(c)["faces"].get<int>();
      return 1500;
    };
    std::vector<smf::Sequence> generated;
    bool holed_held_out = false;
    for (const std::string& c : ctest) holed_held_out |= info.at(c).kind == "human_hole";
    if (!no_sets && !holed_held_out && !info.empty()) {
      const uint64_t seed = uint64_t(num("genus1-seed", 20252));
      const nlohmann::json m0 = loader.meta(*all_seqs.begin());
      const int frames = loader.num_frames(*all_seqs.begin());
      const double fps = m0.value("fps", 30.0);
      const smf::Character ch =
          smf::make_character(smf::sample_body_shape(smf::BodyKind::HumanWithHole, seed), {test_human_faces(), seed + 1, true}, "genus1_human");
      const smf::KeypointAnnotation ann = smf::character_annotation(ch);
      const int t = int(targets.size());
      targets.push_back(make_target("genus1_human (generated, seed " + std::to_string(seed) + ")", ch.rest, ann));
      const auto held_out = loader.split().value("test_motions", std::vector<std::string>());
      std::vector<std::string> cats;
      for (const std::string& c : smf::motion_categories(smf::BodyKind::HumanWithHole))
        if (std::count(held_out.begin(), held_out.end(), c) == 0) cats.push_back(c);
      for (const std::string& c : spread(cats, max_seq)) {
        generated.push_back(smf::animate(ch, smf::procedural_motion(c, ch.skeleton, frames, fps, seed + 2 + generated.size()), ann, loader.secondary_motion()));
        jobs.push_back(Job{"unseen_genus1", "genus1_human-" + c, c, t, -1, 0, int(generated.size()) - 1});
      }
      for (SetInfo& si : sets)
        if (si.id == "unseen_genus1")
          si.note = "the dataset holds out no genus-1 character: one generated by evaluate (seed " + std::to_string(seed) + ", " +
                    std::to_string(ch.rest.F.rows()) + " faces), seen motion categories";
    }
    smf::Md2Model md2;
    smf::KeypointAnnotation md2_ann;
    if (a.count("md2") && !no_sets) {
      md2 = smf::read_md2(a["md2"]);
      md2_ann = smf::read_keypoint_annotation(a["md2-annotation"], int(md2.F.rows()));
      const int t = int(targets.size());
      targets.push_back(make_target(a["md2"], md2.rest(), md2_ann));
      std::vector<std::string> anims;
      for (const auto& an : md2.animations) anims.push_back(an.name);
      for (const std::string& name : spread(anims, max_seq)) {
        const smf::Md2Animation& an = md2.animations[size_t(md2.find_animation(name))];
        jobs.push_back(Job{"md2", "sydney-" + an.name, "md2/" + an.name, t, an.first, an.count});
      }
      sets.back().note = "keypoints from " + a["md2-annotation"] + "; each animation starts at its own first frame";
    }

    // 3. Per target: each predictor prepared once, then its sequences.
    std::vector<std::vector<smf::MetricsTotal>> result(jobs.size(), std::vector<smf::MetricsTotal>(P));
    std::set<std::string> rendered_sets;
    std::fprintf(stderr, "evaluate: %zu sequences on %zu targets, %zu predictors\n", jobs.size(), targets.size(), P);
    size_t done = 0;
    for (size_t ti = 0; ti < targets.size(); ++ti) {
      const Target& target = targets[ti];
      const auto t0 = Clock::now();
      std::vector<Runner> runners;
      for (const Predictor& p : preds) runners.push_back(make_runner(p, target, io));
      std::fprintf(stderr, "evaluate: %s (%lld faces) prepared in %.1f s\n", target.name.c_str(), (long long)target.rest.F.rows(), since(t0));
      for (size_t j = 0; j < jobs.size(); ++j) {
        const Job& job = jobs[j];
        if (job.target != int(ti)) continue;
        const auto t1 = Clock::now();
        std::vector<Eigen::MatrixXd> gt;
        Eigen::MatrixXd S;
        if (job.generated >= 0) {
          const smf::Sequence& g = generated[size_t(job.generated)];
          for (const auto& X : g.frames) gt.push_back(map_frame(target, X, job.sequence));
          S = g.keypoints;
        } else if (job.md2_first < 0) {
          const int T = loader.num_frames(job.sequence);
          smf::SequenceWindow w = loader.window(job.sequence, 0, T);
          for (auto& X : w.frames) gt.push_back(map_frame(target, X, loader.root() + "/" + job.sequence + "/frames.npy"));
          S = w.keypoints;
        } else {
          std::vector<Eigen::MatrixXd> raw(md2.frames.begin() + job.md2_first, md2.frames.begin() + job.md2_first + job.md2_count);
          S = smf::keypoint_sequence(raw, md2.F, md2_ann);
          for (auto& X : raw) gt.push_back(map_frame(target, X, a["md2"]));
        }
        if (!S.allFinite()) throw std::runtime_error(job.sequence + ": keypoints hold NaN or Inf");
        std::vector<int64_t> shown;  // --render: the first sequence of each set, at 1/3 and 2/3
        if (render && rendered_sets.insert(job.set).second)
          shown = gt.size() < 3 ? std::vector<int64_t>{0} : std::vector<int64_t>{int64_t(gt.size()) / 3, 2 * int64_t(gt.size()) / 3};
        std::vector<std::vector<Eigen::MatrixXd>> shown_pred(P);
        std::vector<Eigen::MatrixXd> shown_truth;
        std::string line;
        for (size_t p = 0; p < P; ++p) {
          smf::StreamingMetrics m(target.rest, target.cm);
          run(runners[p], S, [&](int64_t t, const Eigen::MatrixXd& V) {
            const auto c = compared(V, gt.at(size_t(t)), centred, runners[p].dim == 2);
            m.add(c.first, c.second);
            if (std::find(shown.begin(), shown.end(), t) == shown.end()) return;
            shown_pred[p].push_back(c.first);
            if (p == 0) shown_truth.push_back(c.second);
          });
          result[j][p].add(m.result());
          line += "  " + preds[p].name + " " + fmt(result[j][p].v()) + " cm";
        }
        if (!shown.empty()) {
          std::vector<std::string> names;
          for (const Predictor& p : preds) names.push_back(p.name);
          std::string file = job.set + "_" + job.sequence;
          for (char& ch : file)
            if (!std::isalnum(static_cast<unsigned char>(ch)) && ch != '_' && ch != '-') ch = '_';
          std::filesystem::create_directories(out + "/render");
          write_render(out + "/render/" + file + ".png", job.set + " / " + job.sequence, target.rest.F, target.cm, shown, shown_truth, names, shown_pred);
        }
        ++done;
        std::fprintf(stderr, "evaluate: [%zu/%zu] %s %s (%zu frames, %.1f s):%s\n", done, jobs.size(), job.set.c_str(), job.sequence.c_str(),
                     gt.size(), since(t1), line.c_str());
      }
    }

    // 4. metrics.csv / metrics.md.
    if (!no_sets) {
      std::vector<SetInfo> used;
      for (const SetInfo& si : sets)
        for (const Job& j : jobs)
          if (j.set == si.id) {
            used.push_back(si);
            break;
          }
      std::map<std::string, std::vector<smf::MetricsTotal>> by_set, by_cat;
      std::map<std::string, std::set<std::string>> set_chars, set_motions;
      std::vector<std::string> cats;
      for (size_t j = 0; j < jobs.size(); ++j) {
        const Job& job = jobs[j];
        auto& s = by_set[job.set];
        auto& c = by_cat[job.category];
        if (s.empty()) s.resize(P);
        if (c.empty()) c.resize(P), cats.push_back(job.category);
        for (size_t p = 0; p < P; ++p) s[p].add(result[j][p]), c[p].add(result[j][p]);
        const bool from_dataset = job.md2_first < 0 && job.generated < 0;
        set_chars[job.set].insert(from_dataset ? info.at(job.sequence).character
                                  : job.generated >= 0 ? generated[size_t(job.generated)].character : "sydney");
        set_motions[job.set].insert(from_dataset ? info.at(job.sequence).motion : job.generated >= 0 ? job.category : job.category.substr(4));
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
            << fmt(m.v(), "%.6g") << ',' << fmt(m.dv(), "%.6g") << ',' << fmt(m.j(), "%.6g") << ',' << fmt(m.n(), "%.6g") << '\n';
        };
        for (const SetInfo& si : used)
          for (size_t p = 0; p < P; ++p) row("set", si.id, "", "", p, by_set[si.id][p]);
        for (const std::string& c : cats)
          for (size_t p = 0; p < P; ++p) row("category", "", c, "", p, by_cat[c][p]);
        for (size_t j = 0; j < jobs.size(); ++j)
          for (size_t p = 0; p < P; ++p) row("sequence", jobs[j].set, jobs[j].category, jobs[j].sequence, p, result[j][p]);
      });
      smf::write_file_atomic(out + "/metrics.md", [&](std::ostream& o) {
        o << "# SMF evaluation\n\nDataset `" << loader.root() << "`. Errors are frame-weighted means over each set's frames: L2-V and "
          << "L2-δV in cm, L2-J (restricted Jacobians, no unit), L2-N in degrees; every character scaled to 1.7 m. Each sequence is "
          << "driven by its own keypoints from its first frame and compared with its ground-truth meshes"
          << (centred ? ", both centred per frame (placement errors left out, as the trainer's validation measures)" : std::string(" as placed (") + smf::placement_name(io.placement) + " placement, placement.hpp)")
          << (max_seq > 0 ? " (at most " + std::to_string(max_seq) + " sequences per set, evenly spread)" : "") << ". "
          << (centred ? "" : "A 2D model's frames take their depth (the vertex mean's z) from the ground truth: 2D keypoints hold none. ")
          << (cross_fade ? "Temporal windows cross-faded (two chains shifted by half a window, the default)"
                         : "Temporal windows in one chain (--no-cross-fade)") << ".\n\n";
        o << "Methods:\n\n";
        for (const Predictor& p : preds) o << "- **" << p.name << "**: " << p.describe() << "\n";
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
          for (const SetInfo& si : used) {
            const auto& m = by_set[si.id][p];
            o << ' ' << fmt(m.v()) << " | " << fmt(m.dv()) << " | " << fmt(m.j(), "%.3f") << " | " << fmt(m.n()) << " |";
          }
          o << "\n";
        }
        o << "\n## Table 2: per motion category\n\n(unseen) marks a held-out motion category (split.json test_motions).\n\n"
          << "| Category | Method | Sequences | L2-V | L2-δV | L2-J | L2-N |\n|---|---|---|---|---|---|---|\n";
        for (const std::string& c : cats)
          for (size_t p = 0; p < P; ++p) {
            const auto& m = by_cat[c][p];
            o << "| " << c << (unseen_cat(c) ? " (unseen)" : "") << " | " << preds[p].name << " | " << m.sequences << " | " << fmt(m.v()) << " | "
              << fmt(m.dv()) << " | " << fmt(m.j(), "%.3f") << " | " << fmt(m.n()) << " |\n";
          }
      });
      std::fprintf(stderr, "evaluate: wrote %s/metrics.csv and metrics.md (%.0f s so far)\n", out.c_str(), since(t_start));
    }

    // 5. Kinetic Codes reconstruction (Table 3): seen = trained sequences, unseen = held-out motions.
    if (!no_codes) {
      std::map<std::string, double> scale_of;  // character -> network scale factor (height 1)
      struct Row {
        std::string model, split, category;
        smf::CodesReconstruction r;
        int sequences = 0;
      };
      std::vector<Row> rows;
      for (const Predictor& p : preds) {
        if (!p.model || !p.model->codes) continue;
        const smf::SmfConfig& c = p.model->config;
        const double cm = 100.0 * 1.7 / c.character_height;
        std::map<std::pair<int, std::string>, Row> acc;
        const auto t0 = Clock::now();
        for (const auto& [s, i] : info) {
          if (!i.trained && !i.unseen_motion) continue;
          auto it = scale_of.find(i.character);
          const smf::Mesh rest = loader.rest(s);
          if (it == scale_of.end()) it = scale_of.emplace(i.character, 1.0 / (rest.V.col(1).maxCoeff() - rest.V.col(1).minCoeff())).first;
          const Eigen::MatrixXd S = smf::read_keypoints_npy(loader.root() + "/" + s + "/keypoints.npy");
          const Eigen::MatrixXd g = smf::model_keypoints(S, it->second * c.character_height, c.keypoint_dim);
          const smf::KeypointMatrix rest_kp =
              smf::keypoint_positions(rest.V * (it->second * c.character_height), rest.F, loader.annotation(s));
          const smf::Tensor<float> gd =
              p.model->displacements(smf::to_tensor<float>(g, {g.rows(), smf::kNumKeypoints, c.keypoint_dim}), &rest_kp);
          const auto r = smf::codes_reconstruction(*p.model->codes, gd, c.keypoint_dim);
          for (const std::string& cat : {category_of(s), std::string("all")}) {
            Row& row = acc[{i.trained ? 0 : 1, cat}];
            row.model = p.name, row.split = i.trained ? "seen" : "unseen", row.category = cat;
            row.r.add(r), ++row.sequences;
          }
        }
        for (auto& [key, row] : acc) {
          row.r.sum_distance *= cm;  // network units -> cm
          rows.push_back(row);
        }
        std::fprintf(stderr, "evaluate: Kinetic Codes of %s in %.1f s\n", p.name.c_str(), since(t0));
      }
      smf::write_file_atomic(out + "/kinetic_codes.csv", [&](std::ostream& o) {
        o << "model,split,category,sequences,keypoint_frames,error_cm\n";
        for (const Row& r : rows)
          o << '"' << r.model << "\"," << r.split << ',' << r.category << ',' << r.sequences << ',' << r.r.count << ',' << fmt(r.r.mean(), "%.6g") << '\n';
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
          o << "| " << (r.category == "all" ? "**all**" : r.category) << " | " << r.split << " | " << r.sequences << " | "
            << fmt(r.r.mean() * 1000, "%.2f") << " | " << fmt(r.r.mean(), "%.4f") << " |\n";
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
      int faces = int(num("drift-faces", 0));
      if (faces <= 0) faces = test_human_faces();
      const uint64_t seed = uint64_t(num("drift-seed", 20251));
      smf::BvhClip clip = smf::read_bvh(a["drift-bvh"]);
      if (num("drift-fps", 0) > 0) clip = smf::resample(clip, num("drift-fps", 0));
      const smf::Character ch = smf::make_character(smf::sample_body_shape(smf::BodyKind::Human, seed), {faces, seed + 1, true}, "drift_human");
      const smf::KeypointAnnotation ann = smf::character_annotation(ch);
      const int start = int(num("drift-start", 1));
      if (start < 0 || start >= clip.num_frames())
        throw std::invalid_argument("--drift-start " + std::to_string(start) + " outside " + a["drift-bvh"] + "'s " + std::to_string(clip.num_frames()) + " frames");
      int frames = int(num("drift-frames", 0));
      if (frames <= 0 || frames > clip.num_frames() - start) frames = clip.num_frames() - start;
      const smf::Motion motion = smf::retarget_bvh(clip, smf::cmu_joint_map(), ch.skeleton, start, frames);
      // the ground truth and its keypoints as the data set makes them (animate, with its
      // secondary motion): frames of a few thousand vertices, kept
      const smf::Sequence gt = smf::animate(ch, motion, ann, loader.secondary_motion());
      auto gt_frame = [&](int64_t t) -> const Eigen::MatrixXd& { return gt.frames.at(size_t(t)); };
      const Eigen::MatrixXd& S = gt.keypoints;
      const Target target = make_target("drift_human (seed " + std::to_string(seed) + ")", ch.rest, ann);
      std::fprintf(stderr, "evaluate: drift: frames %d-%d of %s at %.0f fps on a new %lld-face human\n", start, start + frames - 1,
                   a["drift-bvh"].c_str(), clip.fps(), (long long)target.rest.F.rows());
      std::vector<smf::SequenceMetrics> dm;
      for (size_t p : which) {
        const auto t1 = Clock::now();
        const Runner r = make_runner(preds[p], target, io);
        smf::StreamingMetrics m(target.rest, target.cm);
        run(r, S, [&](int64_t t, const Eigen::MatrixXd& V) {
          add_frame(m, V, map_frame(target, gt_frame(t), "drift"), centred, r.dim == 2);
          if ((t + 1) % 500 == 0) std::fprintf(stderr, "\revaluate: drift %s frame %lld/%d", preds[p].name.c_str(), (long long)t + 1, frames);
        });
        dm.push_back(m.result());
        std::fprintf(stderr, "\revaluate: drift %s: mean L2-V %s cm (%.1f s)          \n", preds[p].name.c_str(), fmt(dm.back().mean_v).c_str(), since(t1));
      }
      smf::write_file_atomic(out + "/drift.csv", [&](std::ostream& o) {
        o << "frame,model,l2_v_cm\n";
        for (size_t i = 0; i < which.size(); ++i)
          for (int t = 0; t < frames; ++t) o << start + t << ",\"" << preds[which[i]].name << "\"," << fmt(dm[i].v[t], "%.6g") << '\n';
      });
      std::vector<smf::PlotSeries> series;
      std::vector<int> finite(dm.size(), 0);
      for (size_t i = 0; i < which.size(); ++i) {
        smf::PlotSeries s{preds[which[i]].name, {}, {}};
        for (int t = 0; t < frames; ++t) s.x.push_back(start + t), s.y.push_back(dm[i].v[t]), finite[i] += std::isfinite(dm[i].v[t]);
        series.push_back(std::move(s));
      }
      const double cap = draw_drift(series, out + "/drift.png", "Per-frame L2-V on " + std::filesystem::path(a["drift-bvh"]).stem().string());
      const int q = std::max(1, frames / 4);
      smf::write_file_atomic(out + "/drift.md", [&](std::ostream& o) {
        o << "# Drift over a long motion (Figure 9)\n\n`" << a["drift-bvh"] << "` frames " << start << "-" << start + frames - 1 << " ("
          << frames << ") at " << fmt(clip.fps(), "%.0f") << " fps, retargeted onto a procedural human not in the dataset (seed " << seed
          << ", " << target.rest.F.rows() << " faces); its keypoints drive each model in one stream from the first frame. "
          << "L2-V in cm (1.7 m figure)" << (centred ? ", frames centred" : "") << "; quarters of " << q << " frames.\n\n"
          << "| Method | mean L2-V | first quarter | last quarter | last / first | max L2-V | finite frames | L2-δV | L2-J | L2-N |\n"
          << "|---|---|---|---|---|---|---|---|---|---|\n";
        for (size_t i = 0; i < which.size(); ++i) {
          const double first = dm[i].v.head(q).mean(), last = dm[i].v.tail(q).mean();
          o << "| " << preds[which[i]].name << " | " << fmt(dm[i].mean_v) << " | " << fmt(first) << " | " << fmt(last) << " | "
            << fmt(last / first) << " | " << fmt(dm[i].v.allFinite() ? dm[i].v.maxCoeff() : NAN) << " | " << finite[i] << " | " << fmt(dm[i].mean_dv) << " | " << fmt(dm[i].mean_j, "%.3f")
            << " | " << fmt(dm[i].mean_n) << " |\n";
        }
        if (std::isfinite(cap)) o << "\ndrift.png's y axis stops at " << fmt(cap) << " cm (4x the smallest first-quarter median); larger and non-finite values are drawn at the top.\n";
      });
      for (size_t i = 0; i < which.size(); ++i)
        std::fprintf(stderr, "evaluate: drift %s: first quarter %s cm, last quarter %s cm, %d of %d frames finite\n", preds[which[i]].name.c_str(),
                     fmt(dm[i].v.head(q).mean()).c_str(), fmt(dm[i].v.tail(q).mean()).c_str(), finite[i], frames);
      std::fprintf(stderr, "evaluate: wrote %s/drift.csv, drift.md and drift.png (%.0f s)\n", out.c_str(), since(t0));
    }
    std::fprintf(stderr, "evaluate: done in %.0f s\n", since(t_start));
  } catch (const std::exception& e) {
    std::cerr << "evaluate: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
