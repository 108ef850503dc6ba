#pragma once
// SmfConfig: every size and switch of the SMF model (DESIGN.md, "The model"), saved as JSON inside
// every checkpoint so that a checkpoint rebuilds exactly the model that wrote it.
//   SmfConfig::preset("default" | "fast" | "tiny"), config_to_json(cfg), config_from_json(j)
// Ablations are fields: use_kinetic_codes = false feeds gamma-delta to f_D directly;
// use_temporal = false predicts each frame alone (NJF-style); keypoint_dim = 2 for 2D keypoints.
// deformation_prior = "rest" is the paper's f_D (J = J0 + f_D); "skinning" predicts a correction to
// the Jacobians of the keypoint skinning (data/keypoints/keypoint_skinning.hpp): J = J^S + f_D(J^S, z, C), with
// the faces' skinning weights among PointNet's inputs. Untrained, it is the keypoint skinning.
// corrective_frame = "local" (skinning prior, 3D) turns f_D into a correction in each face's own
// frame: J = J^S + R f_D(S, R^T bones, z, C) with J^S = R S, so that the same bend of an elbow
// asks for the same correction whichever way the arm points (mesh_inputs.hpp skinning_jacobians).
// skinning_weights = "learned" replaces the prior's inverse-distance weights by learned ones
// (model/skinning_weight_net.hpp), trained in a stage of their own before the other two.
#include <nlohmann/json.hpp>
#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdint>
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
  // What the displacements gamma-delta are taken from: "first_frame" (paper Eq. 3) or "rest", the
  // target's rest keypoints with their root on frame 0's (kinetic_codes.hpp rest_origin): then the
  // codes also say how the first pose differs from the rest pose, and held still at the rest
  // keypoints they are zero, as in training's rest-pose steps.
  std::string displacement_origin = "first_frame";
  std::string corrective_frame = "world";  // "world" or "local" (skinning prior, 3D keypoints)
  // The skinning prior's weights: "keypoint" (inverse distance to the bones, keypoint_skinning.hpp)
  // or "learned" (SkinningWeightNet, per vertex from the geometry around the bones; its own
  // training stage), with sw_hidden the net's hidden widths and sw_smoothing its smoothing steps.
  std::string skinning_weights = "keypoint";
  // The bones the skinning prior's vertices follow (keypoint_skinning.hpp): "all" near it, or
  // "seen", only those seen through the body (the mesh's winding number as the solid). Learned
  // weights start from, and take features of, these.
  std::string skinning_bones = "all";
  std::vector<int> sw_hidden{128, 128};
  int sw_smoothing = 4;
  // sw_mirror: the weight net is left-right symmetric (its offsets averaged with those it gives the
  // features with left and right joints swapped), so a mirrored body gets mirrored weights.
  bool sw_mirror = false;
  // rest_gate > 0 (skinning prior): the correction (f_D's and the temporal module's) is scaled per
  // frame and face by g = d^2 / (d^2 + rest_gate^2), d = |J^S - J0| (Frobenius), so that it is zero
  // where the prior leaves a face as at rest: held at its rest keypoints a target is its rest mesh
  // exactly. 0: no gate.
  double rest_gate = 0;
  // corrective_smoothing a in [0, 1) (skinning prior): at inference (StreamingInference) the
  // correction c = J - J^S (after the gate) is filtered over frames, c_s(t) = a c_s(t-1) + (1-a) c(t),
  // from c_s(0) = c(0). The per-frame correction carries the motion codes' frame-to-frame noise
  // (eval/probes/README.md); the prior itself is never delayed. 0: none (training never applies it).
  double corrective_smoothing = 0;
  // corrective_scale s >= 0 (skinning prior): at inference the correction is s c (before the
  // filter): 1 is the trained model, 0 the prior alone (its learned weights), in between a
  // correction trusted only in part on meshes unlike the training data's (eval/probes/README.md).
  double corrective_scale = 1;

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
  // f_C also takes the frame's own Jacobians J(t) (temporal_module.hpp): the ODE is driven by the
  // motion frame by frame; false: the paper's f_C, which sees the window's frames only through
  // E_P's one token per face.
  bool temporal_frame_input = false;
  // f_C also takes the frame's keypoint displacements and their first and second differences:
  // what drives motion that lags the pose (soft tissue), which Jacobians cannot show.
  bool temporal_motion_input = false;

  // Loss and optimization.
  double jacobian_weight = 0.05;
  // Weight of the velocity term: mean |dX - dX^gt|^2 over consecutive frames of a window (losses.hpp),
  // what L2-dV measures; 0: the paper's loss.
  double velocity_weight = 0;
  // Weight each face's Jacobian term by its area (over the mean area): an unweighted mean is
  // carried by a few sliver faces (measured: median term 0.29, p99 199 on the generated set).
  bool area_weighted_jacobian_loss = false;
  double lr = 1e-3, lr_min = 1e-5, grad_clip = 1.0;
  // The Kinetic Codes stage's peak lr (0: lr). A corrective on the skinning prior learns a fine
  // residual and wants a smaller lr than the autoencoder, which learns from scratch.
  double kc_lr = 0;
  double stage_lr(bool kinetic_codes) const { return kinetic_codes && kc_lr > 0 ? kc_lr : lr; }
  double character_height = 1.7;  // meshes are scaled to this height (metres) for the network
  uint64_t seed = 1;

  int motion_dim() const { return num_keypoints * keypoint_dim; }
  int state_dim() const { return 9 + augment; }
  bool skinning_prior() const { return deformation_prior == "skinning"; }
  bool local_corrective() const { return corrective_frame == "local"; }
  bool learned_skinning_weights() const { return skinning_weights == "learned"; }
  bool bones_seen() const { return skinning_bones == "seen"; }
  // Per frame and face values of the prior (skinning_jacobians): 0 (rest prior), 9 or 90 (local).
  int prior_width() const { return !skinning_prior() ? 0 : local_corrective() ? 90 : 9; }
  // [centroid 3, normal 3, WKS E] and, with the skinning prior, the face's 22 skinning weights.
  int face_input_dim() const { return 6 + wks_energies + (skinning_prior() ? 22 : 0); }

  // Every field in a range that a model of this design can use, so that a damaged or crafted
  // checkpoint cannot ask for gigabytes or overflow a product before its tensors are checked: the
  // largest model these bounds allow has about 110 M parameters (0.45 GB; the default has 1.1 M).
  void validate() const {
    auto in_range = [](int64_t v, int64_t lo, int64_t hi, const char* name) {
      if (v < lo || v > hi)
        throw std::invalid_argument(std::string("SmfConfig: ") + name + " must be in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                                    "], got " + std::to_string(v));
    };
    auto widths = [&](const std::vector<int>& w, const char* name) {
      if (w.empty() || w.size() > 6) throw std::invalid_argument(std::string("SmfConfig: ") + name + " needs 1 to 6 widths, got " + std::to_string(w.size()));
      for (int v : w) in_range(v, 1, 2048, name);
    };
    auto finite = [](double v, double lo, bool open, const char* name) {
      if (!std::isfinite(v) || v < lo || (open && v == lo))
        throw std::invalid_argument(std::string("SmfConfig: ") + name + " must be finite and " + (open ? "> " : ">= ") + std::to_string(lo) +
                                    ", got " + std::to_string(v));
    };
    in_range(num_keypoints, 1, 256, "num_keypoints");
    if (keypoint_dim != 2 && keypoint_dim != 3)
      throw std::invalid_argument("SmfConfig: keypoint_dim must be 2 or 3, got " + std::to_string(keypoint_dim));
    in_range(kc_dim, 1, 1024, "kc_dim"), in_range(kc_layers, 1, 6, "kc_layers"), in_range(kc_heads, 1, 64, "kc_heads");
    in_range(kc_ff, 1, 2048, "kc_ff"), in_range(kc_chunk, 1, 1 << 16, "kc_chunk");
    if (kc_dim % kc_heads) throw std::invalid_argument("SmfConfig: kc_dim must be a multiple of kc_heads");
    in_range(window, 1, 1024, "window"), in_range(enc_dim, 1, 512, "enc_dim"), in_range(enc_heads, 1, 64, "enc_heads");
    in_range(enc_ff, 1, 2048, "enc_ff"), in_range(time_dim, 1, 1024, "time_dim"), in_range(augment, 0, 2048, "augment");
    if (enc_dim % enc_heads) throw std::invalid_argument("SmfConfig: enc_dim must be a multiple of enc_heads");
    in_range(wks_energies, 1, 256, "wks_energies"), in_range(wks_eigenpairs, 1, 2000, "wks_eigenpairs");
    in_range(pn_local, 1, 2048, "pn_local"), in_range(pn_global, 1, 2048, "pn_global"), in_range(pn_hidden, 1, 2048, "pn_hidden");
    in_range(face_feature_dim, 1, 2048, "face_feature_dim");
    if (kc_overlap < 0 || kc_overlap * 2 >= kc_chunk)
      throw std::invalid_argument("SmfConfig: kc_overlap must be in [0, kc_chunk / 2)");
    widths(fd_hidden, "fd_hidden"), widths(fc_hidden, "fc_hidden");
    finite(jacobian_weight, 0, false, "jacobian_weight"), finite(velocity_weight, 0, false, "velocity_weight"), finite(lr, 0, true, "lr"), finite(lr_min, 0, false, "lr_min");
    finite(kc_lr, 0, false, "kc_lr");
    finite(grad_clip, 0, true, "grad_clip"), finite(character_height, 0, true, "character_height");
    if (deformation_prior != "rest" && deformation_prior != "skinning")
      throw std::invalid_argument("SmfConfig: deformation_prior must be rest or skinning, got '" + deformation_prior + "'");
    if (skinning_prior() && num_keypoints != 22)
      throw std::invalid_argument("SmfConfig: the skinning prior needs the 22-keypoint tree, got num_keypoints " + std::to_string(num_keypoints));
    if (corrective_frame != "world" && corrective_frame != "local")
      throw std::invalid_argument("SmfConfig: corrective_frame must be world or local, got '" + corrective_frame + "'");
    if (local_corrective() && (!skinning_prior() || keypoint_dim != 3))
      throw std::invalid_argument("SmfConfig: corrective_frame local needs the skinning prior and 3D keypoints");
    if (skinning_weights != "keypoint" && skinning_weights != "learned")
      throw std::invalid_argument("SmfConfig: skinning_weights must be keypoint or learned, got '" + skinning_weights + "'");
    if (learned_skinning_weights() && !skinning_prior())
      throw std::invalid_argument("SmfConfig: skinning_weights learned needs the skinning prior");
    if (skinning_bones != "all" && skinning_bones != "seen")
      throw std::invalid_argument("SmfConfig: skinning_bones must be all or seen, got '" + skinning_bones + "'");
    widths(sw_hidden, "sw_hidden"), in_range(sw_smoothing, 0, 100, "sw_smoothing");
    finite(rest_gate, 0, false, "rest_gate");
    if (rest_gate > 0 && !skinning_prior()) throw std::invalid_argument("SmfConfig: rest_gate needs the skinning prior");
    if (!(corrective_smoothing >= 0 && corrective_smoothing < 1))
      throw std::invalid_argument("SmfConfig: corrective_smoothing must be in [0, 1), got " + std::to_string(corrective_smoothing));
    if (corrective_smoothing > 0 && !skinning_prior()) throw std::invalid_argument("SmfConfig: corrective_smoothing needs the skinning prior");
    finite(corrective_scale, 0, false, "corrective_scale");
    if (corrective_scale != 1 && !skinning_prior()) throw std::invalid_argument("SmfConfig: corrective_scale needs the skinning prior");
    if (displacement_origin != "first_frame" && displacement_origin != "rest")
      throw std::invalid_argument("SmfConfig: displacement_origin must be first_frame or rest, got '" + displacement_origin + "'");
    if (window_state != "carry" && window_state != "reset")
      throw std::invalid_argument("SmfConfig: window_state must be carry or reset, got '" + window_state + "'");
    if (ode_method != "euler" && ode_method != "midpoint" && ode_method != "rk4")
      throw std::invalid_argument("SmfConfig: ode_method must be euler, midpoint or rk4, got '" + ode_method + "'");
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
                                                use_temporal, deformation_prior, displacement_origin, corrective_frame, skinning_weights, skinning_bones, sw_hidden, sw_smoothing, sw_mirror, rest_gate, corrective_smoothing, corrective_scale, kc_dim, kc_layers, kc_heads, kc_ff, kc_chunk,
                                                kc_overlap, wks_energies, wks_eigenpairs, pn_local, pn_global,
                                                pn_hidden, face_feature_dim, fd_hidden, window, enc_dim, enc_heads,
                                                enc_ff, augment, fc_hidden, time_dim, ode_method, window_state, temporal_frame_input, temporal_motion_input,
                                                jacobian_weight, velocity_weight, area_weighted_jacobian_loss,
                                                lr, lr_min, kc_lr, grad_clip, character_height, seed)

inline nlohmann::json config_to_json(const SmfConfig& c) { return nlohmann::json(c); }

// Fields absent from j keep their defaults; unknown fields are an error (a typo must not pass).
inline SmfConfig config_from_json(const nlohmann::json& j) {
  if (!j.is_object()) throw std::invalid_argument("SmfConfig: expected a JSON object, got " + std::string(j.type_name()));
  const nlohmann::json known = config_to_json(SmfConfig{});
  // Each value of the type of its field before conversion (a float 2e9 read as int is undefined).
  auto fits_int = [](const nlohmann::json& v) {
    if (v.is_number_unsigned()) return v.get<uint64_t>() <= uint64_t(INT32_MAX);
    return v.is_number_integer() && v.get<int64_t>() >= INT32_MIN && v.get<int64_t>() <= INT32_MAX;
  };
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (!known.contains(it.key())) throw std::invalid_argument("SmfConfig: unknown field '" + it.key() + "'");
    const nlohmann::json& want = known[it.key()];
    const nlohmann::json& v = it.value();
    bool ok = true;
    if (want.is_number_unsigned()) ok = v.is_number_unsigned() || (v.is_number_integer() && v.get<int64_t>() >= 0);
    else if (want.is_number_integer()) ok = fits_int(v);
    else if (want.is_number_float()) ok = v.is_number();
    else if (want.is_boolean()) ok = v.is_boolean();
    else if (want.is_string()) ok = v.is_string();
    else if (want.is_array()) ok = v.is_array() && v.size() <= 64 && std::all_of(v.begin(), v.end(), fits_int);
    if (!ok)
      throw std::invalid_argument("SmfConfig: field '" + it.key() + "' must be " +
                                  (want.is_array() ? std::string("a list of integers") : std::string(want.type_name())) +
                                  (want.is_number_unsigned() ? " (non-negative integer)" : want.is_number_integer() ? " (32-bit integer)" : "") +
                                  ", got " + v.dump());
  }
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
