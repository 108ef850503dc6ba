#pragma once
// SMF model checkpoints: nn/checkpoint.hpp's file (atomic write, CRCs) whose config JSON is
//   {"format": "smf-model", "smf": config_to_json(model.config), "training": training_state}
// so a checkpoint rebuilds exactly the model that wrote it. `training_state` is free JSON owned by
// the trainer (stage, step, RNG state, ...); the optimizer slot holds one Adam's state (the one
// of the stage that was running).
//   save_model_checkpoint(path, model, training_state, optimizer)
//   load_model_checkpoint(path, &training_state)        -> a new model built from the file's config
//   load_model_checkpoint_into(path, model, optimizer)  -> into an existing model (same config
//                                                          required), returns the training state
//   read_model_checkpoint_config(path)                  -> the SmfConfig alone
// A file of another config, or not an SMF model, throws nn::CheckpointError naming the file and
// the differing fields; tensors of another shape name the tensor (nn::apply_checkpoint). A load
// reads the file once.
#include <memory>
#include <string>

#include "smf/model/config.hpp"
#include "smf/model/smf_model.hpp"
#include "smf/nn/checkpoint.hpp"

namespace smf {

inline constexpr const char* kModelCheckpointFormat = "smf-model";

inline void save_model_checkpoint(const std::string& path, const SmfModel<float>& model,
                                  const nlohmann::json& training_state = {}, const nn::Adam<float>* optimizer = nullptr) {
  const nlohmann::json cfg = {{"format", kModelCheckpointFormat},
                              {"smf", config_to_json(model.config)},
                              {"training", training_state}};
  nn::save_checkpoint(path, model, cfg, optimizer);
}

namespace model_checkpoint_detail {
// The SmfConfig inside a checkpoint's config JSON; the path names the file in every error.
inline SmfConfig config_of(const std::string& path, const nlohmann::json& cfg) {
  if (!cfg.is_object() || !cfg.contains("format") || cfg["format"] != kModelCheckpointFormat || !cfg.contains("smf"))
    throw nn::CheckpointError("checkpoint '" + path + "': not an SMF model checkpoint (its config has no \"format\": \"" +
                              kModelCheckpointFormat + "\" and \"smf\" fields)");
  try {
    return config_from_json(cfg["smf"]);
  } catch (const std::invalid_argument& e) {
    throw nn::CheckpointError("checkpoint '" + path + "': bad model config: " + e.what());
  }
}

// Puts c (read from path) into model, whose config must equal the file's, and (if given) the
// optimizer's state; nothing changes when anything does not match. Returns the training state.
inline nlohmann::json load_into(const nn::Checkpoint<float>& c, const std::string& path, SmfModel<float>& model,
                                nn::Adam<float>* optimizer) {
  const nlohmann::json want = config_to_json(model.config), have = config_to_json(config_of(path, c.config));
  if (want != have) {
    std::string diff;
    for (auto it = want.begin(); it != want.end(); ++it)
      if (have[it.key()] != it.value())
        diff += (diff.empty() ? "" : ", ") + it.key() + " = " + have[it.key()].dump() + " in the file, " + it.value().dump() +
                " in the model";
    throw nn::CheckpointError("checkpoint '" + path + "': written by a model of another config (" + diff + ")");
  }
  nn::apply_checkpoint(c, path, model, optimizer);
  return c.config.contains("training") ? c.config["training"] : nlohmann::json();
}
}  // namespace model_checkpoint_detail

inline SmfConfig read_model_checkpoint_config(const std::string& path) {
  return model_checkpoint_detail::config_of(path, nn::read_checkpoint_config(path));
}

// Loads into `model`, whose config must equal the file's, and (if given) the optimizer's state.
// Nothing changes when anything does not match. Returns the training state (null if none).
inline nlohmann::json load_model_checkpoint_into(const std::string& path, SmfModel<float>& model,
                                                 nn::Adam<float>* optimizer = nullptr) {
  return model_checkpoint_detail::load_into(nn::read_checkpoint<float>(path), path, model, optimizer);
}

// A model built from the file's config, with the file's parameters (the file read once).
inline std::unique_ptr<SmfModel<float>> load_model_checkpoint(const std::string& path,
                                                              nlohmann::json* training_state = nullptr) {
  const nn::Checkpoint<float> c = nn::read_checkpoint<float>(path);
  std::unique_ptr<SmfModel<float>> model;
  {
    nn::SkipInitGuard every_parameter_comes_from_the_file;
    model = std::make_unique<SmfModel<float>>(model_checkpoint_detail::config_of(path, c.config));
  }
  nlohmann::json state = model_checkpoint_detail::load_into(c, path, *model, nullptr);
  if (training_state) *training_state = std::move(state);
  return model;
}

}  // namespace smf
