#pragma once
// SmfConfig: every size and switch of the SMF model (DESIGN.md, "The model"), saved as JSON inside
// every checkpoint so that a checkpoint rebuilds exactly the model that wrote it.
//   SmfConfig::preset("default" | "fast" | "tiny"), config_to_json(cfg), config_from_json(j)
// Ablations are fields: use_kinetic_codes = false feeds gamma-delta to f_D directly;
// use_temporal = false predicts each frame alone (NJF-style); keypoint_dim = 2 for 2D keypoints.
// deformation_prior = "rest" is the paper's f_D (J = J0 + f_D); "skinning" predicts a correction to
// the Jacobians of the keypoint skinning (data/keypoint_skinning.hpp): J = J^S + f_D(J^S, z, C), with
// the faces' skinning weights among PointNet's inputs. Untrained, it is the keypoint skinning.
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

namespace smf {

struct SmfConfig {
  // Motion input: K keypoints of D dimensions.
  int num_keypoints = 22;
  int keypoint_dim = 3;
  bool use_kinetic_codes = true;
  bool use_temporal = true;
  std::string deformation_prior = "rest";  // "rest" (paper) or "skinning"

  // Kinetic Codes autoencoder.
  int kc_dim = 128, kc_layers = 2, kc_heads = 4, kc_ff = 256;
  int kc_chunk = 256, kc_overlap = 64;  // inference on long sequences

  // Per-face features: PointNet over [centroid 3, normal 3, WKS].
  int wks_energies = 16, wks_eigenpairs = 50;
  int pn_local = 64, pn_global = 128, pn_hidden = 128, face_feature_dim = 32;

  // Deformation module f_D.
  std::vector<int> fd_hidden{256, 256, 128};

  // Temporal module.
  int window = 32;
  int enc_dim = 32, enc_heads = 2, enc_ff = 64;  // E_P and E_C
  int augment = 256;                             // A: the ANODE state is 9 + A per face
  std::vector<int> fc_hidden{256, 256};
  int time_dim = 16;                             // PE(t) fed to f_C and the encoders
  std::string ode_method = "euler";
  // "carry": the ODE state h runs on across windows (DESIGN.md); "reset": every window starts from
  // h = 0 and the past reaches it only through E_C (the paper's Eq. 8 read per window). A model
  // trained on short sequences carries a state it never saw on long ones; "reset" keeps every
  // window in the state range of training, so it is the safe choice for long motions.
  std::string window_state = "carry";

  // Loss and optimization.
  double jacobian_weight = 0.05;
  // Weight each face's Jacobian term by its area (over the mean area): an unweighted mean is
  // carried by a few sliver faces (measured: median term 0.29, p99 199 on the generated set).
  bool area_weighted_jacobian_loss = false;
  double lr = 1e-3, lr_min = 1e-5, grad_clip = 1.0;
  double character_height = 1.7;  // meshes are scaled to this height (metres) for the network
  uint64_t seed = 1;

  int motion_dim() const { return num_keypoints * keypoint_dim; }
  int state_dim() const { return 9 + augment; }
  bool skinning_prior() const { return deformation_prior == "skinning"; }
  // [centroid 3, normal 3, WKS E] and, with the skinning prior, the face's 22 skinning weights.
  int face_input_dim() const { return 6 + wks_energies + (skinning_prior() ? 22 : 0); }

  void validate() const {
    auto positive = [](int v, const char* name) {
      if (v <= 0) throw std::invalid_argument(std::string("SmfConfig: ") + name + " must be positive, got " + std::to_string(v));
    };
    positive(num_keypoints, "num_keypoints");
    if (keypoint_dim != 2 && keypoint_dim != 3)
      throw std::invalid_argument("SmfConfig: keypoint_dim must be 2 or 3, got " + std::to_string(keypoint_dim));
    positive(kc_dim, "kc_dim"), positive(kc_layers, "kc_layers"), positive(kc_heads, "kc_heads"), positive(kc_ff, "kc_ff");
    if (kc_dim % kc_heads) throw std::invalid_argument("SmfConfig: kc_dim must be a multiple of kc_heads");
    if (enc_dim % enc_heads) throw std::invalid_argument("SmfConfig: enc_dim must be a multiple of enc_heads");
    positive(window, "window"), positive(enc_dim, "enc_dim"), positive(time_dim, "time_dim");
    positive(wks_energies, "wks_energies"), positive(face_feature_dim, "face_feature_dim");
    if (augment < 0) throw std::invalid_argument("SmfConfig: augment must be >= 0");
    if (kc_overlap < 0 || kc_overlap * 2 >= kc_chunk)
      throw std::invalid_argument("SmfConfig: kc_overlap must be in [0, kc_chunk / 2)");
    if (deformation_prior != "rest" && deformation_prior != "skinning")
      throw std::invalid_argument("SmfConfig: deformation_prior must be rest or skinning, got '" + deformation_prior + "'");
    if (skinning_prior() && num_keypoints != 22)
      throw std::invalid_argument("SmfConfig: the skinning prior needs the 22-keypoint tree, got num_keypoints " + std::to_string(num_keypoints));
    if (window_state != "carry" && window_state != "reset")
      throw std::invalid_argument("SmfConfig: window_state must be carry or reset, got '" + window_state + "'");
    if (fd_hidden.empty() || fc_hidden.empty()) throw std::invalid_argument("SmfConfig: fd_hidden and fc_hidden need at least one width");
  }

  // "default": DESIGN.md's sizes. "fast": f_D 128,128,128, f_C 128,128, A = 64.
  // "tiny": a few thousand parameters, for tests and gradient checks.
  static SmfConfig preset(const std::string& name) {
    SmfConfig c;
    if (name == "default") return c;
    if (name == "fast") {
      c.fd_hidden = {128, 128, 128};
      c.fc_hidden = {128, 128};
      c.augment = 64;
      return c;
    }
    if (name == "tiny") {
      c.kc_dim = 8, c.kc_layers = 1, c.kc_heads = 2, c.kc_ff = 8;
      c.wks_energies = 4, c.wks_eigenpairs = 8;
      c.pn_local = 6, c.pn_global = 6, c.pn_hidden = 6, c.face_feature_dim = 4;
      c.fd_hidden = {8, 6};
      c.window = 4, c.enc_dim = 4, c.enc_heads = 2, c.enc_ff = 4;
      c.augment = 3, c.fc_hidden = {6}, c.time_dim = 4;
      return c;
    }
    throw std::invalid_argument("SmfConfig: unknown preset '" + name + "' (default, fast, tiny)");
  }
};

NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(SmfConfig, num_keypoints, keypoint_dim, use_kinetic_codes,
                                                use_temporal, deformation_prior, kc_dim, kc_layers, kc_heads, kc_ff, kc_chunk,
                                                kc_overlap, wks_energies, wks_eigenpairs, pn_local, pn_global,
                                                pn_hidden, face_feature_dim, fd_hidden, window, enc_dim, enc_heads,
                                                enc_ff, augment, fc_hidden, time_dim, ode_method, window_state,
                                                jacobian_weight, area_weighted_jacobian_loss,
                                                lr, lr_min, grad_clip, character_height, seed)

inline nlohmann::json config_to_json(const SmfConfig& c) { return nlohmann::json(c); }

// Fields absent from j keep their defaults; unknown fields are an error (a typo must not pass).
inline SmfConfig config_from_json(const nlohmann::json& j) {
  if (!j.is_object()) throw std::invalid_argument("SmfConfig: expected a JSON object, got " + std::string(j.type_name()));
  const nlohmann::json known = config_to_json(SmfConfig{});
  for (auto it = j.begin(); it != j.end(); ++it)
    if (!known.contains(it.key())) throw std::invalid_argument("SmfConfig: unknown field '" + it.key() + "'");
  SmfConfig c;
  try {
    c = j.get<SmfConfig>();
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(std::string("SmfConfig: ") + e.what());
  }
  c.validate();
  return c;
}

}  // namespace smf
