#include "smf/eval/evaluation_sets.hpp"

#include <doctest/doctest.h>

#include <algorithm>

#include "support/small_dataset.hpp"

using namespace smf;

TEST_CASE("evaluation sets: a sequence's set follows from what was held out") {
  auto set = [](const char* kind, bool trained, bool unseen_motion, bool unseen_character) {
    DatasetSequenceInfo i;
    i.kind = kind, i.trained = trained, i.unseen_motion = unseen_motion, i.unseen_character = unseen_character;
    return evaluation_set_of(i);
  };
  CHECK(set("human", true, false, false) == "");
  CHECK(set("human", false, true, false) == "unseen_motion");
  CHECK(set("human", false, false, true) == "unseen_character");
  CHECK(set("human", false, true, true) == "unseen_both");
  CHECK(set("human_hole", false, true, true) == "unseen_genus1");
  CHECK(set("human_hole", false, true, false) == "unseen_motion");
  CHECK(set("quadruped", false, true, false) == "quadruped");
  CHECK(set("quadruped", true, false, false) == "");
  CHECK(set("octopus", false, true, true) == "");
  DatasetSequenceInfo q;
  q.kind = "quadruped", q.motion = "jump";
  CHECK(q.category() == "quadruped/jump");
  std::vector<std::string> ids;
  for (const EvaluationSet& s : evaluation_sets()) ids.push_back(s.id);
  CHECK(ids == std::vector<std::string>{"unseen_motion", "unseen_character", "unseen_both", "unseen_genus1", "quadruped", "md2"});
}

TEST_CASE("evaluation sets: at most n names, evenly spread from the first") {
  const std::vector<std::string> v = {"a", "b", "c", "d", "e", "f"};
  CHECK(spread_evenly(v, 3) == std::vector<std::string>{"a", "c", "e"});
  CHECK(spread_evenly(v, 0) == v);
  CHECK(spread_evenly(v, 10) == v);
}

TEST_CASE("evaluation sets: a generated data set's sequences, each in the split it was written to") {
  const DatasetLoader loader(smf::test::small_dataset());
  const auto info = dataset_sequence_info(loader);
  REQUIRE(!info.empty());
  const auto test_motions = loader.split().value("test_motions", std::vector<std::string>());
  int trained = 0, evaluated = 0;
  for (const auto& entry : info) {
    const std::string& name = entry.first;  // not a structured binding: CAPTURE's lambda takes it (C++20 in clang)
    const auto& i = entry.second;
    CAPTURE(name);
    CHECK(name.rfind(i.character + "-", 0) == 0);
    CHECK(i.unseen_motion == (std::count(test_motions.begin(), test_motions.end(), i.motion) > 0));
    CHECK(!(i.trained && (i.unseen_motion || i.unseen_character)));
    trained += i.trained;
    evaluated += !evaluation_set_of(i).empty();
  }
  CHECK(trained > 0);
  CHECK(evaluated > 0);
}
