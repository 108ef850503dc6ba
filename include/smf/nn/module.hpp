#pragma once
// Module: the base of every layer. It names its parameters and submodules, so a whole model can
// be walked as `encoder.layers.0.attn.q_proj.weight`-style names (for checkpoints, optimizers and
// NaN reports). The registry holds pointers to the subclass's own members, so modules are neither
// copyable nor movable: build them in place (C++17 returns prvalues without a move) or in a
// unique_ptr. set_parameters() rebinds every parameter handle at once, which is how gradcheck
// differentiates a module w.r.t. its parameters.
#include <cmath>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "smf/io/rng.hpp"
#include "smf/tensor.hpp"

namespace smf::nn {

// The generator every initializer draws from: smf::Rng (io/rng.hpp), whose numbers do not depend
// on the standard library, so one seed gives the same parameters everywhere.
using Rng = smf::Rng;

template <class T>
class Module {
 public:
  using NamedParameter = std::pair<std::string, Var<T>>;

  explicit Module(std::string type) : type_(std::move(type)) {}
  virtual ~Module() = default;
  Module(const Module&) = delete;
  Module& operator=(const Module&) = delete;

  // The class name ("Linear", "MultiHeadAttention"), for messages.
  const std::string& type() const { return type_; }

  // Every parameter, depth first in registration order, named by its path from this module.
  std::vector<NamedParameter> named_parameters(const std::string& prefix = "") const {
    std::vector<NamedParameter> out;
    collect(prefix, out);
    return out;
  }
  std::vector<Var<T>> parameters() const {
    std::vector<Var<T>> out;
    for (auto& np : named_parameters()) out.push_back(np.second);
    return out;
  }
  int64_t num_parameters() const {
    int64_t n = 0;
    for (auto& np : named_parameters()) n += np.second.numel();
    return n;
  }
  // Direct children with their names.
  std::vector<std::pair<std::string, Module*>> children() const { return children_; }

  // Replaces every parameter handle, in named_parameters() order (shapes must match). After
  // m.set_parameters(vars), forward passes read (and differentiate) the given Vars.
  void set_parameters(const std::vector<Var<T>>& vars) {
    std::vector<Var<T>*> slots;
    collect_slots(slots);
    if (vars.size() != slots.size())
      shape_error(type_.c_str(), "set_parameters got " + std::to_string(vars.size()) + " tensors, the module has " +
                                     std::to_string(slots.size()));
    auto names = named_parameters();
    for (std::size_t i = 0; i < slots.size(); ++i) {
      if (vars[i].shape() != slots[i]->shape())
        shape_error(type_.c_str(), slots[i]->shape(), vars[i].shape(),
                    "set_parameters: parameter '" + names[i].first + "' expects");
      *slots[i] = vars[i];
    }
  }

  // Train/eval mode (recursive). No layer here behaves differently yet; the flag is for users.
  void train(bool on = true) {
    training_ = on;
    for (auto& c : children_) c.second->train(on);
  }
  void eval() { train(false); }
  bool is_training() const { return training_; }

  void zero_grad() {
    for (auto& np : named_parameters()) np.second.zero_grad();
  }

 protected:
  // `slot` is a member of the subclass; the registry keeps its address.
  void register_parameter(const std::string& name, Var<T>& slot) { params_.push_back({name, &slot}); }
  void register_module(const std::string& name, Module& child) { children_.push_back({name, &child}); }

 private:
  void collect(const std::string& prefix, std::vector<NamedParameter>& out) const {
    for (auto& p : params_) out.push_back({prefix + p.first, *p.second});
    for (auto& c : children_) c.second->collect(prefix + c.first + ".", out);
  }
  void collect_slots(std::vector<Var<T>*>& out) {
    for (auto& p : params_) out.push_back(p.second);
    for (auto& c : children_) c.second->collect_slots(out);
  }

  std::string type_;
  bool training_ = true;
  std::vector<std::pair<std::string, Var<T>*>> params_;
  std::vector<std::pair<std::string, Module*>> children_;
};

// A fresh parameter (a leaf that collects gradients) from a tensor.
template <class T>
Var<T> make_parameter(Tensor<T> value) {
  return Var<T>::param(std::move(value));
}

}  // namespace smf::nn
