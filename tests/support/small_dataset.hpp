#pragma once
// One small generated data set shared by the test cases of a binary (made on first use, removed at
// exit): 3 characters (a human, a holed human, a quadruped) of 400-500 faces, 3 procedural motions
// of 4 frames, a third of the motions and characters held out (seed 7: the human, and the motions
// jump and squat, so that every set but the genus-1 one has sequences). Read it, never write into it.
#include <string>

#include "smf/data/dataset/dataset.hpp"
#include "support/temp_dir.hpp"

namespace smf::test {

inline DatasetOptions small_dataset_options() {
  DatasetOptions o;
  o.seed = 7, o.characters = 3, o.holed = 1, o.quadrupeds = 1, o.min_faces = 400, o.max_faces = 500, o.frames = 4;
  o.motions = {"walk", "squat", "kicks"};
  o.test_motion_fraction = 0.34, o.test_character_fraction = 0.34;
  return o;
}

inline const std::string& small_dataset() {
  static const TempDir dir("small_dataset");
  static const std::string path = [] {
    make_dataset(dir.path.string(), small_dataset_options());
    return dir.path.string();
  }();
  return path;
}

}  // namespace smf::test
