#include "smf/eval/codes_error.hpp"

#include <doctest/doctest.h>

#include "support/small_dataset.hpp"

using namespace smf;

TEST_CASE("Kinetic Codes error: seen and unseen rows per category and over all, each the mean over its sequences") {
  const DatasetLoader loader(smf::test::small_dataset());
  const int frames = smf::test::small_dataset_options().frames;
  const auto info = dataset_sequence_info(loader);
  const SmfModel<float> model(SmfConfig::preset("tiny"));
  REQUIRE(model.codes);
  const std::vector<CodesErrorRow> rows = codes_error_rows(model, loader, info);
  REQUIRE(!rows.empty());
  CHECK(rows.front().split == "seen");
  int seen = 0, unseen = 0;
  for (const auto& entry : info) seen += entry.second.trained, unseen += entry.second.unseen_motion && !entry.second.trained;
  for (const CodesErrorRow& r : rows) {
    CAPTURE(r.split);
    CAPTURE(r.category);
    CHECK(r.error.mean() > 0);
    CHECK(std::isfinite(r.error.mean()));
    int expected = 0;
    for (const auto& entry : info) {
      const DatasetSequenceInfo& i = entry.second;
      const bool in_split = r.split == "seen" ? i.trained : (i.unseen_motion && !i.trained);
      expected += in_split && (r.category == "all" || r.category == i.category());
    }
    CHECK(r.sequences == expected);
    if (r.category == "all") CHECK(r.sequences == (r.split == "seen" ? seen : unseen));
    CHECK(r.error.count == int64_t(r.sequences) * frames * kNumKeypoints);
  }
  // One sequence's row is its own reconstruction error, network units turned to cm.
  for (const CodesErrorRow& r : rows) {
    if (r.sequences != 1 || r.category == "all") continue;
    for (const auto& [s, i] : info) {
      if (i.category() != r.category || (r.split == "seen") != i.trained || (!i.trained && !i.unseen_motion)) continue;
      const SmfConfig& c = model.config;
      const Mesh rest = loader.rest(s);
      const double scale = c.character_height / mesh_height(rest.V);
      const Eigen::MatrixXd g = model_keypoints(read_keypoints_npy(loader.root() + "/" + s + "/keypoints.npy"), scale, 3);
      const KeypointMatrix rest_kp = keypoint_positions(rest.V * scale, rest.F, loader.annotation(s));
      const auto gd = model.displacements(to_tensor<float>(g, {g.rows(), kNumKeypoints, 3}), &rest_kp);
      CHECK(r.error.mean() == doctest::Approx(codes_reconstruction(*model.codes, gd, 3).mean() * 170.0 / c.character_height).epsilon(1e-6));
    }
  }
  SmfConfig without = SmfConfig::preset("tiny");
  without.use_kinetic_codes = false;
  CHECK_THROWS_AS(codes_error_rows(SmfModel<float>(without), loader, info), std::invalid_argument);
}
