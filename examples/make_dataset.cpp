// make_dataset: write a procedural training set (dataset.hpp layout) from a seed.
//   make_dataset OUT_DIR [--seed N] [--characters N] [--holed N] [--quadrupeds N]
//                [--faces MIN:MAX] [--frames N] [--fps F] [--motions walk,squat,...]
//                [--bvh a.bvh,b.bvh] [--test-motions FRACTION] [--test-characters FRACTION]
// The same options give byte-identical files. Progress goes to stderr.
#include <chrono>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "smf/data/dataset.hpp"

namespace {
std::vector<std::string> split_list(const std::string& s, char sep = ',') {
  std::vector<std::string> out;
  std::stringstream ss(s);
  for (std::string item; std::getline(ss, item, sep);)
    if (!item.empty()) out.push_back(item);
  return out;
}
void usage() {
  std::cerr << "usage: make_dataset OUT_DIR [--seed N] [--characters N] [--holed N] [--quadrupeds N]\n"
               "                    [--faces MIN:MAX] [--frames N] [--fps F] [--motions a,b,...]\n"
               "                    [--bvh a.bvh,...] [--test-motions FRACTION] [--test-characters FRACTION]\n"
               "                    [--secondary-motion AMPLITUDE[:HZ[:DAMPING]]]  soft tissue lagging the skinning\n"
               "                    (default off; 1 = up to ~3 cm on a jump at the fleshiest vertex, 3 Hz, damping 0.3)\n"
               "motions: ";
  for (const auto& m : smf::motion_categories(smf::BodyKind::Human)) std::cerr << m << ' ';
  std::cerr << "\n";
}
}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h") {
    usage();
    return argc < 2 ? 2 : 0;
  }
  const std::string out = argv[1];
  smf::DatasetOptions o;
  try {
    for (int i = 2; i < argc; ++i) {
      const std::string a = argv[i];
      if (i + 1 >= argc) throw std::invalid_argument("option " + a + " needs a value");
      const std::string v = argv[++i];
      if (a == "--seed") o.seed = std::stoull(v);
      else if (a == "--characters") o.characters = std::stoi(v);
      else if (a == "--holed") o.holed = std::stoi(v);
      else if (a == "--quadrupeds") o.quadrupeds = std::stoi(v);
      else if (a == "--frames") o.frames = std::stoi(v);
      else if (a == "--fps") o.fps = std::stod(v);
      else if (a == "--motions") o.motions = split_list(v);
      else if (a == "--bvh") o.bvh = split_list(v);
      else if (a == "--test-motions") o.test_motion_fraction = std::stod(v);
      else if (a == "--test-characters") o.test_character_fraction = std::stod(v);
      else if (a == "--secondary-motion") {
        const std::vector<std::string> p = split_list(v, ':');
        if (p.empty() || p.size() > 3) throw std::invalid_argument("--secondary-motion wants AMPLITUDE[:HZ[:DAMPING]], got '" + v + "'");
        o.secondary_motion.amplitude = std::stod(p[0]);
        if (p.size() > 1) o.secondary_motion.frequency = std::stod(p[1]);
        if (p.size() > 2) o.secondary_motion.damping = std::stod(p[2]);
      } else if (a == "--faces") {
        const size_t c = v.find(':');
        if (c == std::string::npos) throw std::invalid_argument("--faces wants MIN:MAX, got '" + v + "'");
        o.min_faces = std::stoi(v.substr(0, c));
        o.max_faces = std::stoi(v.substr(c + 1));
      } else throw std::invalid_argument("unknown option " + a);
    }
  } catch (const std::exception& e) {
    std::cerr << "make_dataset: " << e.what() << "\n";
    usage();
    return 2;
  }
  const auto t0 = std::chrono::steady_clock::now();
  try {
    const nlohmann::json split = smf::make_dataset(out, o, [&](int done, int total, const std::string& what) {
      const int width = 30, fill = total > 0 ? done * width / total : width;
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      std::fprintf(stderr, "\r[%s%s] %d/%d %5.1fs %-40.40s", std::string(size_t(fill), '#').c_str(),
                   std::string(size_t(width - fill), '.').c_str(), done, total, s, what.c_str());
      if (done == total) std::fprintf(stderr, "\n");
    });
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::cout << out << ": " << split["by_motion"]["train"].size() + split["by_motion"]["test"].size() << " sequences of "
              << split["characters"].size() << " characters in " << s << " s; test motions " << split["test_motions"].dump()
              << ", test characters " << split["test_characters"].dump() << "\n";
  } catch (const std::exception& e) {
    std::cerr << "\nmake_dataset: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
