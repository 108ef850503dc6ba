#pragma once
// The tape. A Var is a handle to a node holding a value and (on demand) its gradient. Each op
// that takes a Var needing gradients appends one entry to the thread-local Tape: its output node
// and a backward closure. backward(loss) walks the entries in reverse creation order (a linear
// loop, no recursion), and each closure adds into its inputs' gradients, so a value used twice
// accumulates. Parameters are leaves: never on the tape, they outlive tape.clear().
// NoGradGuard switches recording off: ops then keep no references, and intermediates are freed
// as soon as the caller drops them.
#include <functional>
#include <memory>
#include <type_traits>
#include <vector>

#include "smf/tensor/tensor.hpp"

namespace smf {

namespace detail {
inline bool& grad_mode() {
  thread_local bool enabled = true;
  return enabled;
}
}  // namespace detail

inline bool grad_enabled() { return detail::grad_mode(); }

// RAII: nothing is recorded while one is alive (inference, optimizer updates, finite differences).
class NoGradGuard {
 public:
  NoGradGuard() : previous_(detail::grad_mode()) { detail::grad_mode() = false; }
  ~NoGradGuard() { detail::grad_mode() = previous_; }
  NoGradGuard(const NoGradGuard&) = delete;
  NoGradGuard& operator=(const NoGradGuard&) = delete;

 private:
  bool previous_;
};

template <class T>
struct Node {
  Tensor<T> value;
  Tensor<T> grad;  // undefined until something flows into it
  bool requires_grad = false;
  const char* op = "leaf";
};

template <class T>
class Var {
 public:
  Var() = default;
  // A leaf that collects gradients (a parameter or an input under test).
  static Var param(Tensor<T> value) { return Var(std::move(value), true, "param"); }
  // A leaf that never needs gradients (data, targets, masks).
  static Var constant(Tensor<T> value) { return Var(std::move(value), false, "constant"); }

  bool defined() const { return bool(node_); }
  const Tensor<T>& value() const { return node_->value; }
  // For in-place parameter updates (optimizers) and loading checkpoints.
  Tensor<T>& mutable_value() const { return node_->value; }
  const Shape& shape() const { return node_->value.shape(); }
  int64_t numel() const { return node_->value.numel(); }
  T item() const { return node_->value.item(); }
  bool requires_grad() const { return node_->requires_grad; }
  const char* op() const { return node_->op; }

  // The gradient, zero-filled (value's shape) on first use.
  Tensor<T>& grad() const {
    if (!node_->grad.defined()) node_->grad = Tensor<T>(node_->value.shape());
    return node_->grad;
  }
  bool has_grad() const { return node_->grad.defined(); }
  // The gradient buffer for a backward kernel that either writes or adds: on first use it is
  // allocated uninitialized and `accumulate` is false (write it whole); afterwards, add into it.
  // Saves zero-filling (and touching) every gradient once per step.
  Tensor<T>& grad_buffer(bool& accumulate) const {
    accumulate = node_->grad.defined();
    if (!accumulate) node_->grad = Tensor<T>::empty(node_->value.shape());
    return node_->grad;
  }
  void zero_grad() const { node_->grad = Tensor<T>(); }
  // Adds g (same shape as value) into the gradient; takes it over when there is none yet.
  void accumulate_grad(Tensor<T>&& g) const {
    if (!node_->grad.defined()) node_->grad = std::move(g);
    else node_->grad.array() += g.array();
  }

  // The same value as a constant: gradients stop here.
  Var detach() const { return constant(node_->value); }

  // Identity of the underlying node (two handles to one value compare equal).
  const Node<T>* node() const { return node_.get(); }
  std::shared_ptr<Node<T>> node_ptr() const { return node_; }

 private:
  Var(Tensor<T> value, bool requires_grad, const char* op) : node_(std::make_shared<Node<T>>()) {
    node_->value = std::move(value);
    node_->requires_grad = requires_grad;
    node_->op = op;
  }
  template <class U, class F>
  friend Var<U> record_op(const char*, Tensor<U>, std::initializer_list<Var<U>>, F&&);
  template <class U, class F>
  friend Var<U> record_op(const char*, Tensor<U>, const std::vector<Var<U>>&, F&&);

  std::shared_ptr<Node<T>> node_;
};

template <class T>
class Tape {
 public:
  using Backward = std::function<void(const Tensor<T>& grad_out)>;
  struct Entry {
    std::shared_ptr<Node<T>> out;
    Backward backward;
  };

  static Tape& local() {
    thread_local Tape tape;
    return tape;
  }

  void push(std::shared_ptr<Node<T>> out, Backward backward) {
    entries_.push_back({std::move(out), std::move(backward)});
  }
  // Drops every recorded node (and so every intermediate no one else holds); keeps capacity.
  void clear() { entries_.clear(); }
  std::size_t num_nodes() const { return entries_.size(); }
  // Bytes held by recorded outputs and their gradients.
  std::size_t bytes() const {
    std::size_t b = 0;
    for (const Entry& e : entries_) b += e.out->value.bytes() + e.out->grad.bytes();
    return b;
  }

  // Reverse loop over the entries; an entry whose output got no gradient is skipped.
  void run_backward() {
    for (std::size_t i = entries_.size(); i-- > 0;) {
      Entry& e = entries_[i];
      if (e.out->grad.defined()) e.backward(e.out->grad);
    }
  }

 private:
  std::vector<Entry> entries_;
};

template <class T>
Tape<T>& tape() {
  return Tape<T>::local();
}

namespace detail {
template <class T, class Range>
bool any_requires_grad(const Range& inputs) {
  for (const Var<T>& v : inputs)
    if (v.requires_grad()) return true;
  return false;
}
template <class T, class F>
void push_entry(const std::shared_ptr<Node<T>>& out, F&& backward) {
  if constexpr (std::is_invocable_v<F, const Tensor<T>&, const Tensor<T>&>) {
    // The entry owns `out`, so the raw pointer lives as long as the closure.
    Node<T>* node = out.get();
    tape<T>().push(out, [f = std::forward<F>(backward), node](const Tensor<T>& g) { f(g, node->value); });
  } else {
    tape<T>().push(out, typename Tape<T>::Backward(std::forward<F>(backward)));
  }
}
}  // namespace detail

// Makes a Var for an op's output `out` and, when grad mode is on and an input needs gradients,
// records `backward(grad_out)` on the tape. The closure adds into the inputs' grad().
// The closure is either backward(grad_out) or backward(grad_out, out_value), for ops whose
// gradient is cheapest from their own output (exp, tanh, sigmoid, softmax).
template <class T, class F>
Var<T> record_op(const char* name, Tensor<T> out, const std::vector<Var<T>>& inputs, F&& backward) {
  bool needs = grad_enabled() && detail::any_requires_grad<T>(inputs);
  Var<T> v(std::move(out), needs, name);
  if (needs) detail::push_entry(v.node_, std::forward<F>(backward));
  return v;
}
template <class T, class F>
Var<T> record_op(const char* name, Tensor<T> out, std::initializer_list<Var<T>> inputs, F&& backward) {
  bool needs = grad_enabled() && detail::any_requires_grad<T>(inputs);
  Var<T> v(std::move(out), needs, name);
  if (needs) detail::push_entry(v.node_, std::forward<F>(backward));
  return v;
}

// Backpropagates from `root` seeded with `seed` (root's shape), then clears the tape.
template <class T>
void backward(const Var<T>& root, Tensor<T> seed) {
  if (seed.shape() != root.shape()) shape_error("backward", root.shape(), seed.shape(), "seed shape differs:");
  if (!root.requires_grad()) {
    tape<T>().clear();
    return;
  }
  root.accumulate_grad(std::move(seed));
  tape<T>().run_backward();
  tape<T>().clear();
}
// Backpropagates from a scalar loss.
template <class T>
void backward(const Var<T>& loss) {
  if (loss.numel() != 1) shape_error("backward", "the loss must have one element, shape is " + loss.shape().str());
  backward(loss, Tensor<T>::full(loss.shape(), T(1)));
}

}  // namespace smf
