// make_dataset: write a procedural training set (dataset.hpp layout) from a seed.
//   make_dataset OUT_DIR [--seed N] [--characters N] [--holed N] [--quadrupeds N]
//                [--faces MIN:MAX] [--frames N] [--fps F] [--motions walk,squat,...]
//                [--bvh a.bvh,b.bvh] [--test-motions FRACTION] [--test-characters FRACTION]
//                [--secondary-motion AMPLITUDE[:HZ[:DAMPING]]] [--rest-poses FRACTION] [--md2 FILE.md2:ANNOTATION.json,...]
//                                                                   (--help says more)
// The same options give byte-identical files. Progress goes to stderr.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "command_line.hpp"
#include "smf/data/dataset/dataset.hpp"

namespace {
std::vector<std::string> split_list(const std::string& s, char sep = ',') {
  std::vector<std::string> out;
  std::stringstream ss(s);
  for (std::string item; std::getline(ss, item, sep);)
    if (!item.empty()) out.push_back(item);
  return out;
}
// "A:B:C" -> numbers; what names the option in the error.
std::vector<double> numbers(const std::string& v, size_t min_count, size_t max_count, const std::string& what) {
  std::vector<double> out;
  try {
    for (const std::string& p : split_list(v, ':')) {
      size_t used = 0;
      out.push_back(std::stod(p, &used));
      if (used != p.size()) throw std::invalid_argument("");
    }
  } catch (const std::exception&) {
    out.clear();
  }
  if (out.size() < min_count || out.size() > max_count) throw CLI::ValidationError(what + ": '" + v + "' is not " + (max_count == 2 ? "MIN:MAX" : "AMPLITUDE[:HZ[:DAMPING]]"));
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  std::string out, faces, secondary;
  std::vector<std::string> md2;
  smf::DatasetOptions o;
  std::string categories;
  for (const auto& m : smf::motion_categories(smf::BodyKind::Human)) categories += (categories.empty() ? "" : ",") + m;
  CLI::App app{"Writes a procedural training set (dataset.hpp layout); the same options give byte-identical files.", "make_dataset"};
  app.add_option("OUT_DIR", out, "output folder")->required();
  app.add_option("--seed", o.seed, "seed of everything");
  app.add_option("--characters", o.characters, "humans");
  app.add_option("--holed", o.holed, "humans with a hole (genus 1)");
  app.add_option("--quadrupeds", o.quadrupeds, "quadrupeds");
  app.add_option("--faces", faces, "face budget range MIN:MAX");
  app.add_option("--frames", o.frames, "frames per sequence");
  app.add_option("--fps", o.fps, "frame rate");
  app.add_option("--motions", o.motions, "procedural motion categories, of " + categories)->delimiter(',');
  app.add_option("--bvh", o.bvh, "BVH clips retargeted onto every character")->delimiter(',');
  app.add_option("--test-motions", o.test_motion_fraction, "fraction of motions held out");
  app.add_option("--test-characters", o.test_character_fraction, "fraction of characters held out");
  app.add_option("--secondary-motion", secondary,
                 "soft tissue lagging the skinning, AMPLITUDE[:HZ[:DAMPING]] (default off; 1 = up to ~3 cm on a jump at the "
                 "fleshiest vertex, 3 Hz, damping 0.3)");
  app.add_option("--rest-poses", o.rest_poses,
                 "fraction of the characters whose rest mesh stands in an idle pose (arms down, elbows and knees bent) "
                 "rather than the T-pose, as artist meshes do (default 0)");
  app.add_option("--md2", md2,
                 "artist-animated characters for training, FILE.md2:ANNOTATION.json each (every animation one sequence, "
                 "in the training side of both splits)")
      ->delimiter(',');
  if (const int rc = smf_examples::parse(app, argc, argv); rc >= 0) return rc;
  try {
    if (!faces.empty()) {
      const auto f = numbers(faces, 2, 2, "--faces");
      o.min_faces = int(f[0]), o.max_faces = int(f[1]);
    }
    if (!secondary.empty()) {
      const auto p = numbers(secondary, 1, 3, "--secondary-motion");
      o.secondary_motion.amplitude = p[0];
      if (p.size() > 1) o.secondary_motion.frequency = p[1];
      if (p.size() > 2) o.secondary_motion.damping = p[2];
    }
    for (const std::string& m : md2) {
      const size_t colon = m.rfind(':');
      if (colon == std::string::npos || colon == 0 || colon + 1 == m.size())
        throw CLI::ValidationError("--md2: '" + m + "' is not FILE.md2:ANNOTATION.json");
      o.md2.emplace_back(m.substr(0, colon), m.substr(colon + 1));
    }
  } catch (const CLI::ValidationError& e) {
    smf_examples::print_error("make_dataset", e);
    return 2;
  }
  const auto t0 = std::chrono::steady_clock::now();
  bool progress_shown = false;  // an error then starts on a line of its own
  const bool terminal = isatty(STDERR_FILENO);  // a bar redrawn in place; into a log, a line per tenth
  int tenths = -1;
  try {
    const nlohmann::json split = smf::make_dataset(out, o, [&](int done, int total, const std::string& what) {
      const int width = 30, fill = total > 0 ? done * width / total : width;
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (!terminal) {
        const int t = total > 0 ? done * 10 / total : 10;
        if (t != tenths) std::fprintf(stderr, "make_dataset: %d/%d sequences, %.1f s\n", done, total, s);
        tenths = t;
        return;
      }
      progress_shown = done < total;
      std::fprintf(stderr, "\r[%s%s] %d/%d %5.1fs %-40.40s", std::string(size_t(fill), '#').c_str(),
                   std::string(size_t(width - fill), '.').c_str(), done, total, s, what.c_str());
      if (done == total) std::fprintf(stderr, "\n");
    });
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::cout << out << ": " << split["by_motion"]["train"].size() + split["by_motion"]["test"].size() << " sequences of "
              << split["characters"].size() << " characters in " << s << " s; test motions " << split["test_motions"].dump()
              << ", test characters " << split["test_characters"].dump() << "\n";
  } catch (const std::exception& e) {
    if (progress_shown) std::cerr << "\n";
    smf_examples::print_error("make_dataset", e);
    return 1;
  }
  return 0;
}
