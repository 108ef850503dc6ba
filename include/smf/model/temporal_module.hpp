#pragma once
// TemporalModule (paper Sec. 3.4): corrective Jacobians from an augmented neural ODE, window by
// window. For window n of the per-frame Jacobians J [W, F, 9]:
//   e_P = E_P(J of this window, PE(t))            per face, [F, enc]
//   e_C = E_C(J^C of the previous window, PE(t))  per face, [F, enc] (zeros before the first)
//   h' = f_C([h, vec(J0), e_P, e_C, PE(t)])       h [F, 9 + A], carried across windows from 0
//                                                 (or restarted at 0 per window: window_state)
//        with temporal_frame_input, f_C also takes J(t), the frame's own f_D Jacobians (linear
//        between frames at sub-steps); with temporal_motion_input, the frame's keypoint
//        displacements d(t) and their first and second differences in window time (d' = W dd,
//        d'' = W^2 d2d, central, clamped at the window's ends): the ODE is driven by the motion
//        frame by frame, as lagging flesh is by the body's acceleration, which no Jacobian shows
//        (the displacements, not the Kinetic Codes: the codes' second differences are noise,
//        rms 100-170 against 3-7 for the displacements on the generated motions)
//   h_k by Euler (or midpoint/RK4), one step per frame, dt = 1 / W
//   J^C_k = W_p h_k                               (Linear 9 + A -> 9, zero at init)
// and the window's final Jacobians are J + J^C. Each encoder is Linear([9, PE]) -> a 1-layer
// pre-norm transformer over the window's tokens -> the first token (computed alone: forward_first).
#include <algorithm>

#include "smf/model/config.hpp"
#include "smf/model/split_linear.hpp"
#include "smf/nn.hpp"
#include "smf/ode.hpp"

namespace smf {

// E_P or E_C: x [F, W, 9] -> [F, enc].
template <class T>
class WindowEncoder : public nn::Module<T> {
 public:
  WindowEncoder(const SmfConfig& c, nn::Rng& rng)
      : nn::Module<T>("WindowEncoder"),
        in_proj(nn::LinearOptions(9 + c.time_dim, c.enc_dim), rng),
        encoder(nn::TransformerEncoderOptions(nn::TransformerEncoderLayerOptions(c.enc_dim, c.enc_heads, c.enc_ff), 1), rng),
        time_dim_(c.time_dim) {
    this->register_module("in_proj", in_proj);
    this->register_module("encoder", encoder);
  }

  Var<T> forward(const Var<T>& x) const {
    const Shape& s = x.shape();
    if (s.rank() != 3 || s[2] != 9) shape_error("WindowEncoder", "input must be [F, W, 9], got " + s.str());
    const int64_t F = s[0], W = s[1];
    Var<T> pe = Var<T>::constant(nn::sinusoidal_encoding<T>(W, time_dim_, 0.0, 64.0).reshaped({1, W, time_dim_}));
    auto p = split_linear_parts(in_proj, {x, pe}, {9, time_dim_});
    Var<T> h = encoder.forward_first(p[0] + p[1]);  // [F, 1, enc]: the first token, all that is read
    return reshape(h, {F, h.shape()[2]});
  }
  Var<T> operator()(const Var<T>& x) const { return forward(x); }

  nn::Linear<T> in_proj;
  nn::TransformerEncoder<T> encoder;

 private:
  int64_t time_dim_;
};

// What carries from one window to the next.
template <class T>
struct TemporalState {
  Var<T> h;            // [F, 9 + A] ODE state (window_state "carry" only)
  int64_t faces = 0;   // F
  Var<T> correctives;  // [F, W_prev, 9] J^C of the previous window (undefined before the first)
  Var<T> encoded;      // [F, enc] E_C(correctives) in their place, with keep_encoded
  // Keep E_C's encoding of each window's correctives instead of them (StreamingInference): the same
  // e_C, W_prev * 9 / enc times smaller. Training leaves it off: it encodes them in the next window,
  // so that E_C's parameters get their gradient there (also after warm-up windows run without).
  bool keep_encoded = false;
  // Cuts the gradient path into earlier windows (truncated backpropagation).
  void detach() {
    if (h.defined()) h = h.detach();
    if (correctives.defined()) correctives = correctives.detach();
    if (encoded.defined()) encoded = encoded.detach();
  }
};

template <class T>
class TemporalModule : public nn::Module<T> {
 public:
  TemporalModule(const SmfConfig& c, nn::Rng& rng)
      : nn::Module<T>("TemporalModule"),
        encode_pose(c, rng),
        encode_correctives(c, rng),
        field(field_options(c), rng),
        project(nn::LinearOptions(c.state_dim(), 9).zero_init(), rng),
        config_(c),
        method_(ode::method_from_string(c.ode_method)) {
    this->register_module("encode_pose", encode_pose);
    this->register_module("encode_correctives", encode_correctives);
    this->register_module("field", field);
    this->register_module("project", project);
  }

  // window_state "reset" keeps no h: every window starts from 0 (h would be [F, 9 + A] per chain
  // of windows, 64 MB at 30k faces with the default sizes, never read).
  TemporalState<T> initial_state(int64_t num_faces) const {
    TemporalState<T> s;
    if (carries_state()) s.h = Var<T>::constant(Tensor<T>({num_faces, int64_t(config_.state_dim())}));
    s.faces = num_faces;
    return s;
  }

  // J [W, F, 9] (this window's f_D Jacobians; W may be shorter than the window for the last one),
  // J0 [F, 9] -> final Jacobians [W, F, 9]; `state` moves on to the next window. z [W, M] the
  // window's keypoint displacements, needed with temporal_motion_input.
  Var<T> forward(const Var<T>& J, const Var<T>& J0, TemporalState<T>& state, const Var<T>& z = Var<T>()) const {
    const Shape& s = J.shape();
    if (s.rank() != 3 || s[2] != 9) shape_error("TemporalModule", "Jacobians must be [W, F, 9], got " + s.str());
    const int64_t W = s[0], F = s[1];
    if (state.faces != F || (carries_state() && (!state.h.defined() || state.h.shape() != Shape{F, int64_t(config_.state_dim())})))
      shape_error("TemporalModule", "state does not match " + std::to_string(F) + " faces; use initial_state()");
    const int64_t enc = config_.enc_dim;
    Var<T> e_pose = encode_pose(permute(J, {1, 0, 2}));  // [F, enc]
    Var<T> e_corr = state.encoded.defined()       ? state.encoded
                    : state.correctives.defined() ? encode_correctives(state.correctives)
                                                  : Var<T>::constant(Tensor<T>({F, enc}));
    // f_C's first layer: the window's part once, the time part per step, the state part per face.
    std::vector<int64_t> widths{config_.state_dim(), 9, enc, enc, config_.time_dim};
    const size_t frame_slot = widths.size(), motion_slot = frame_slot + (config_.temporal_frame_input ? 1 : 0);
    if (config_.temporal_frame_input) widths.push_back(9);
    if (config_.temporal_motion_input) widths.push_back(3 * int64_t(config_.motion_dim()));
    std::vector<Var<T>> parts(widths.size());
    parts[1] = J0, parts[2] = e_pose, parts[3] = e_corr;
    auto fixed = split_linear_parts(field.layer(0), parts, widths, 1);
    Var<T> window_part = fixed[1] + fixed[2] + fixed[3];  // [F, h0]
    Var<T> motion_part;                                   // [W, 1, h0]: each frame's motion through its slice of the layer
    if (config_.temporal_motion_input) {
      if (!z.defined() || z.shape() != Shape{W, int64_t(config_.motion_dim())})
        shape_error("TemporalModule", "temporal_motion_input needs the window's keypoint displacements [" + std::to_string(W) + ", " +
                                          std::to_string(config_.motion_dim()) + "], got " + (z.defined() ? z.shape().str() : "none"));
      std::vector<Var<T>> only_motion(widths.size());
      only_motion[motion_slot] = motion_with_derivatives(z);
      Var<T> p = split_linear_parts(field.layer(0), only_motion, widths, kNoBias)[motion_slot];  // [W, h0]
      motion_part = reshape(p, {W, 1, p.shape()[1]});
    }
    auto rate = [&](const Var<T>& h, T t) {
      Var<T> pe = Var<T>::constant(nn::sinusoidal_encoding<T>(std::vector<double>{double(t) * W_full()}, config_.time_dim, 64.0));
      std::vector<Var<T>> step_parts(widths.size());
      step_parts[0] = h, step_parts[4] = pe;
      // the frame's [F, 9] slice, not its [F, h0] product: a slice's backward fills its whole input
      if (config_.temporal_frame_input) step_parts[frame_slot] = frame_at(J, double(t) * W_full());
      auto p = split_linear_parts(field.layer(0), step_parts, widths, kNoBias);
      Var<T> pre = p[0] + window_part + p[4];
      if (config_.temporal_frame_input) pre = pre + p[frame_slot];
      if (motion_part.defined()) pre = pre + frame_at(motion_part, double(t) * W_full());  // [1, h0] broadcast
      return field.forward_from(1, pre);  // [F, 9 + A]
    };
    Var<T> h0 = carries_state() ? state.h : Var<T>::constant(Tensor<T>({F, int64_t(config_.state_dim())}));
    std::vector<Var<T>> corr;  // [F, 9] each: W_p h_k, the states themselves not kept
    corr.reserve(size_t(W));
    Var<T> last = ode::integrate_each(method_, rate, h0, T(0), T(1) / T(W_full()), int(W), [&](int, const Var<T>& h) { corr.push_back(project(h)); });
    if (carries_state()) state.h = last;
    Var<T> correctives = stack(corr, 0);                         // [W, F, 9]
    state.correctives = permute(correctives, {1, 0, 2});         // [F, W, 9]
    state.encoded = Var<T>();
    if (state.keep_encoded) state.encoded = encode_correctives(state.correctives), state.correctives = Var<T>();
    return J + correctives;
  }

  WindowEncoder<T> encode_pose, encode_correctives;
  nn::MLP<T> field;
  nn::Linear<T> project;

 private:
  int64_t W_full() const { return config_.window; }
  bool carries_state() const { return config_.window_state != "reset"; }
  // z [W, M] -> [W, 3M]: [z, W dz, W^2 d2z] of displacements z, central differences, ends clamped
  Var<T> motion_with_derivatives(const Var<T>& z) const {
    const int64_t W = z.shape()[0];
    if (W < 2) return concat(std::vector<Var<T>>{z, z * T(0), z * T(0)}, 1);
    const Var<T> prev = concat(std::vector<Var<T>>{slice(z, 0, 0, 1), slice(z, 0, 0, W - 1)}, 0);
    const Var<T> next = concat(std::vector<Var<T>>{slice(z, 0, 1, W), slice(z, 0, W - 1, W)}, 0);
    const T w = T(W_full());
    return concat(std::vector<Var<T>>{z, (next - prev) * (w / T(2)), (next - z * T(2) + prev) * (w * w)}, 1);
  }
  // x [W, F, h] per frame -> [F, h] at frame position s (linear between frames, held past the ends)
  static Var<T> frame_at(const Var<T>& x, double s) {
    const int64_t W = x.shape()[0], F = x.shape()[1], H = x.shape()[2];
    const double c = std::clamp(s, 0.0, double(W - 1));
    const int64_t k = std::min(int64_t(c), W - 1);
    const T a = T(c - double(k));
    Var<T> at_k = reshape(slice(x, 0, k, k + 1), {F, H});
    if (a == T(0) || k + 1 >= W) return at_k;
    return at_k * (T(1) - a) + reshape(slice(x, 0, k + 1, k + 2), {F, H}) * a;
  }
  static nn::MLPOptions field_options(const SmfConfig& c) {
    std::vector<int64_t> w{int64_t(c.state_dim()) + 9 + 2 * c.enc_dim + c.time_dim + (c.temporal_frame_input ? 9 : 0) +
                           (c.temporal_motion_input ? 3 * int64_t(c.motion_dim()) : 0)};
    for (int h : c.fc_hidden) w.push_back(h);
    w.push_back(c.state_dim());
    return nn::MLPOptions(w);
  }
  SmfConfig config_;
  ode::Method method_;
};

}  // namespace smf
