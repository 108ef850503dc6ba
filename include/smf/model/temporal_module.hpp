#pragma once
// TemporalModule (paper Sec. 3.4): corrective Jacobians from an augmented neural ODE, window by
// window. For window n of the per-frame Jacobians J [W, F, 9]:
//   e_P = E_P(J of this window, PE(t))            per face, [F, enc]
//   e_C = E_C(J^C of the previous window, PE(t))  per face, [F, enc] (zeros before the first)
//   h' = f_C([h, vec(J0), e_P, e_C, PE(t)])       h [F, 9 + A], carried across windows from 0
//                                                 (or restarted at 0 per window: window_state)
//   h_k by Euler (or midpoint/RK4), one step per frame, dt = 1 / W
//   J^C_k = W_p h_k                               (Linear 9 + A -> 9, zero at init)
// and the window's final Jacobians are J + J^C. Each encoder is Linear([9, PE]) -> a 1-layer
// pre-norm transformer over the window's tokens -> the first token.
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
    Var<T> h = encoder(p[0] + p[1]);                          // [F, W, enc]
    return reshape(slice(h, 1, 0, 1), {F, h.shape()[2]});    // first token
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
  Var<T> h;            // [F, 9 + A] ODE state
  Var<T> correctives;  // [F, W_prev, 9] J^C of the previous window (undefined before the first)
  // Cuts the gradient path into earlier windows (truncated backpropagation).
  void detach() {
    if (h.defined()) h = h.detach();
    if (correctives.defined()) correctives = correctives.detach();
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

  TemporalState<T> initial_state(int64_t num_faces) const {
    return {Var<T>::constant(Tensor<T>({num_faces, int64_t(config_.state_dim())})), Var<T>()};
  }

  // J [W, F, 9] (this window's f_D Jacobians; W may be shorter than the window for the last one),
  // J0 [F, 9] -> final Jacobians [W, F, 9]; `state` moves on to the next window.
  Var<T> forward(const Var<T>& J, const Var<T>& J0, TemporalState<T>& state) const {
    const Shape& s = J.shape();
    if (s.rank() != 3 || s[2] != 9) shape_error("TemporalModule", "Jacobians must be [W, F, 9], got " + s.str());
    const int64_t W = s[0], F = s[1];
    if (!state.h.defined() || state.h.shape() != Shape{F, int64_t(config_.state_dim())})
      shape_error("TemporalModule", "state does not match " + std::to_string(F) + " faces; use initial_state()");
    const int64_t enc = config_.enc_dim;
    Var<T> e_pose = encode_pose(permute(J, {1, 0, 2}));  // [F, enc]
    Var<T> e_corr = state.correctives.defined() ? encode_correctives(state.correctives)
                                                : Var<T>::constant(Tensor<T>({F, enc}));
    // f_C's first layer: the window's part once, the time part per step, the state part per face.
    const std::vector<int64_t> widths{config_.state_dim(), 9, enc, enc, config_.time_dim};
    auto fixed = split_linear_parts(field.layer(0), {Var<T>(), J0, e_pose, e_corr, Var<T>()}, widths, 1);
    Var<T> window_part = fixed[1] + fixed[2] + fixed[3];  // [F, h0]
    auto rate = [&](const Var<T>& h, T t) {
      Var<T> pe = Var<T>::constant(nn::sinusoidal_encoding<T>(std::vector<double>{double(t) * W_full()}, config_.time_dim, 64.0));
      auto p = split_linear_parts(field.layer(0), {h, Var<T>(), Var<T>(), Var<T>(), pe}, widths, kNoBias);
      return field.forward_from(1, p[0] + window_part + p[4]);  // [F, 9 + A]
    };
    Var<T> h0 = config_.window_state == "reset" ? Var<T>::constant(Tensor<T>(state.h.shape())) : state.h;
    std::vector<Var<T>> states = ode::integrate(method_, rate, h0, T(0), T(1) / T(W_full()), int(W));
    std::vector<Var<T>> corr;
    for (const Var<T>& h : states) corr.push_back(project(h));  // [F, 9] each
    Var<T> correctives = stack(corr, 0);                         // [W, F, 9]
    state.h = states.back();
    state.correctives = permute(correctives, {1, 0, 2});         // [F, W, 9]
    return J + correctives;
  }

  WindowEncoder<T> encode_pose, encode_correctives;
  nn::MLP<T> field;
  nn::Linear<T> project;

 private:
  int64_t W_full() const { return config_.window; }
  static nn::MLPOptions field_options(const SmfConfig& c) {
    std::vector<int64_t> w{int64_t(c.state_dim()) + 9 + 2 * c.enc_dim + c.time_dim};
    for (int h : c.fc_hidden) w.push_back(h);
    w.push_back(c.state_dim());
    return nn::MLPOptions(w);
  }
  SmfConfig config_;
  ode::Method method_;
};

}  // namespace smf
