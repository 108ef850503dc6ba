#pragma once
// Adam (Kingma & Ba) with bias correction, and AdamW (Loshchilov & Hutter): with decoupled
// weight decay the parameter shrinks by lr * wd directly; otherwise wd * p is added to the
// gradient (L2, classic Adam). Parameters are held by name, so the state (m, v per parameter,
// the step count, the options) goes into checkpoints and is matched by name on load.
//   m = b1 m + (1 - b1) g,  v = b2 v + (1 - b2) g^2
//   p -= lr * (m / (1 - b1^t)) / (sqrt(v / (1 - b2^t)) + eps)
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "smf/nn/module.hpp"

namespace smf::nn {

struct AdamOptions {
  double lr = 1e-3, beta1 = 0.9, beta2 = 0.999, eps = 1e-8, weight_decay = 0;
  bool decoupled_weight_decay = false;  // true: AdamW
  AdamOptions& with_lr(double v) { lr = v; return *this; }
  AdamOptions& with_betas(double b1, double b2) { beta1 = b1, beta2 = b2; return *this; }
  AdamOptions& with_eps(double v) { eps = v; return *this; }
  AdamOptions& with_weight_decay(double v) { weight_decay = v; return *this; }
  AdamOptions& with_decoupled_weight_decay(bool b = true) { decoupled_weight_decay = b; return *this; }
};
inline AdamOptions AdamWOptions(double lr = 1e-3, double weight_decay = 1e-2) {
  return AdamOptions().with_lr(lr).with_weight_decay(weight_decay).with_decoupled_weight_decay();
}

template <class T>
class Adam {
 public:
  using NamedParameter = std::pair<std::string, Var<T>>;
  using NamedTensor = std::pair<std::string, Tensor<T>>;

  Adam(std::vector<NamedParameter> params, const AdamOptions& o = {}) : params_(std::move(params)), options_(o) {
    for (auto& np : params_) {
      m_.push_back(Tensor<T>::zeros(np.second.shape()));
      v_.push_back(Tensor<T>::zeros(np.second.shape()));
    }
  }
  Adam(const Module<T>& m, const AdamOptions& o = {}) : Adam(m.named_parameters(), o) {}

  // One update of every parameter that has a gradient (the others keep their value and moments).
  void step() {
    NoGradGuard guard;
    ++step_;
    const double b1 = options_.beta1, b2 = options_.beta2;
    const T lr = T(options_.lr), eps = T(options_.eps), wd = T(options_.weight_decay);
    const T c1 = T(1 / (1 - std::pow(b1, double(step_)))), c2 = T(1 / (1 - std::pow(b2, double(step_))));
    const T tb1 = T(b1), tb2 = T(b2);
    const bool decoupled = options_.decoupled_weight_decay;
    for (std::size_t k = 0; k < params_.size(); ++k) {
      const Var<T>& p = params_[k].second;
      if (!p.has_grad()) continue;
      T *x = p.mutable_value().data(), *m = m_[k].data(), *v = v_[k].data();
      const T* g = p.grad().data();
      parallel_for(p.numel(), 8, [=](int64_t i) {
        T gi = g[i];
        if (!decoupled) gi += wd * x[i];
        m[i] = tb1 * m[i] + (T(1) - tb1) * gi;
        v[i] = tb2 * v[i] + (T(1) - tb2) * gi * gi;
        T upd = (m[i] * c1) / (std::sqrt(v[i] * c2) + eps);
        if (decoupled) upd += wd * x[i];
        x[i] -= lr * upd;
      });
    }
  }
  void zero_grad() {
    for (auto& np : params_) np.second.zero_grad();
  }

  double lr() const { return options_.lr; }
  void set_lr(double lr) { options_.lr = lr; }
  int64_t step_count() const { return step_; }
  const AdamOptions& options() const { return options_; }
  const std::vector<NamedParameter>& parameters() const { return params_; }

  // State for checkpoints: the options and step as JSON, the moments as "m.<name>", "v.<name>".
  nlohmann::json state_config() const {
    return {{"type", options_.decoupled_weight_decay ? "AdamW" : "Adam"},
            {"lr", options_.lr},
            {"beta1", options_.beta1},
            {"beta2", options_.beta2},
            {"eps", options_.eps},
            {"weight_decay", options_.weight_decay},
            {"decoupled_weight_decay", options_.decoupled_weight_decay},
            {"step", step_}};
  }
  std::vector<NamedTensor> state_tensors() const {
    std::vector<NamedTensor> out;
    for (std::size_t k = 0; k < params_.size(); ++k) out.push_back({"m." + params_[k].first, m_[k]});
    for (std::size_t k = 0; k < params_.size(); ++k) out.push_back({"v." + params_[k].first, v_[k]});
    return out;
  }
  // Restores what state_config / state_tensors gave; throws naming a missing or misshaped moment.
  void load_state(const nlohmann::json& cfg, const std::vector<NamedTensor>& tensors) {
    try {
      AdamOptions o;
      o.lr = cfg.at("lr").get<double>();
      o.beta1 = cfg.at("beta1").get<double>();
      o.beta2 = cfg.at("beta2").get<double>();
      o.eps = cfg.at("eps").get<double>();
      o.weight_decay = cfg.at("weight_decay").get<double>();
      o.decoupled_weight_decay = cfg.at("decoupled_weight_decay").get<bool>();
      const int64_t st = cfg.at("step").get<int64_t>();
      std::vector<Tensor<T>> m(params_.size()), v(params_.size());
      for (std::size_t k = 0; k < params_.size(); ++k) {
        m[k] = find(tensors, "m." + params_[k].first, params_[k].second.shape());
        v[k] = find(tensors, "v." + params_[k].first, params_[k].second.shape());
      }
      if (tensors.size() != 2 * params_.size())
        throw std::runtime_error("Adam::load_state: the state has " + std::to_string(tensors.size()) +
                                 " tensors, this optimizer needs " + std::to_string(2 * params_.size()));
      options_ = o, step_ = st, m_ = std::move(m), v_ = std::move(v);
    } catch (const nlohmann::json::exception& e) {
      throw std::runtime_error(std::string("Adam::load_state: bad optimizer config: ") + e.what());
    }
  }

 private:
  static Tensor<T> find(const std::vector<NamedTensor>& ts, const std::string& name, const Shape& shape) {
    for (auto& nt : ts)
      if (nt.first == name) {
        if (nt.second.shape() != shape)
          throw std::runtime_error("Adam::load_state: moment '" + name + "' has shape " + nt.second.shape().str() +
                                   ", the parameter is " + shape.str());
        return nt.second;
      }
    throw std::runtime_error("Adam::load_state: moment '" + name + "' is missing");
  }

  std::vector<NamedParameter> params_;
  AdamOptions options_;
  std::vector<Tensor<T>> m_, v_;
  int64_t step_ = 0;
};

}  // namespace smf::nn
