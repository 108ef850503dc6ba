#pragma once
// The evaluation sets of a data set folder (DESIGN.md "Metrics", examples/evaluate): which of its
// sequences were trained on, which hold an unseen motion or character, and the set each untrained
// one belongs to.
//   auto info = dataset_sequence_info(loader);        sequence name -> DatasetSequenceInfo
//   evaluation_set_of(info.at(s))                     "unseen_motion", ..., "quadruped", or "" (trained / not evaluated)
//   evaluation_sets()                                 the six sets in table order, with titles
//   spread_evenly(names, n)                           at most n of them, evenly spaced
#include <map>
#include <set>
#include <string>
#include <vector>

#include "smf/data/dataset/dataset_loader.hpp"

namespace smf {

struct DatasetSequenceInfo {
  std::string character, motion, kind;  // kind: human, human_hole, quadruped, ...
  bool trained = false;                 // in both training splits (as the trainer uses)
  bool unseen_motion = false;           // by_motion.test
  bool unseen_character = false;        // by_character.test
  // The motion category of the tables: quadruped motions apart from the humans'.
  std::string category() const { return (kind == "quadruped" ? "quadruped/" : "") + motion; }
};

inline std::map<std::string, DatasetSequenceInfo> dataset_sequence_info(const DatasetLoader& loader) {
  auto names = [&](const char* split, const char* by) {
    const auto v = loader.sequences(split, by);
    return std::set<std::string>(v.begin(), v.end());
  };
  const auto mtrain = names("train", "motion"), mtest = names("test", "motion");
  const auto ctrain = names("train", "character"), ctest = names("test", "character");
  std::set<std::string> all(mtrain.begin(), mtrain.end());
  all.insert(mtest.begin(), mtest.end());
  std::map<std::string, DatasetSequenceInfo> info;
  for (const std::string& s : all) {
    const nlohmann::json m = loader.meta(s);
    DatasetSequenceInfo i;
    i.character = m["character"].get<std::string>(), i.motion = m["motion"].get<std::string>();
    if (m.contains("kind")) i.kind = m["kind"].get<std::string>();
    else if (loader.split().contains("characters")) i.kind = loader.split()["characters"].value(i.character, std::string("human"));
    else i.kind = "human";
    i.unseen_motion = mtest.count(s) > 0, i.unseen_character = ctest.count(s) > 0;
    i.trained = mtrain.count(s) && ctrain.count(s);
    info[s] = i;
  }
  return info;
}

// The set an untrained sequence is evaluated in; "" for a trained one or a kind no set holds.
inline std::string evaluation_set_of(const DatasetSequenceInfo& i) {
  if (i.trained) return "";
  if (i.kind == "quadruped") return "quadruped";
  if (i.kind != "human" && i.kind != "human_hole") return "";
  if (i.unseen_character && i.kind == "human_hole") return "unseen_genus1";
  if (i.unseen_character) return i.unseen_motion ? "unseen_both" : "unseen_character";
  return i.unseen_motion ? "unseen_motion" : "";
}

struct EvaluationSet {
  std::string id, title;
  std::string note;  // what a reader must know about this run's set
};

inline std::vector<EvaluationSet> evaluation_sets() {
  return {{"unseen_motion", "Unseen motions, seen characters", ""},
          {"unseen_character", "Unseen characters, seen motions", ""},
          {"unseen_both", "Unseen characters and motions", ""},
          {"unseen_genus1", "Unseen genus-1 character", ""},
          {"quadruped", "Quadruped (sequences not trained on)", ""},
          {"md2", "sydney.md2 on its MD2 animations", ""}};
}

// At most n of v (all when n <= 0), evenly spaced from the first.
inline std::vector<std::string> spread_evenly(const std::vector<std::string>& v, int n) {
  if (n <= 0 || int(v.size()) <= n) return v;
  std::vector<std::string> out;
  for (int j = 0; j < n; ++j) out.push_back(v[size_t(int64_t(j) * int64_t(v.size()) / n)]);
  return out;
}

}  // namespace smf
