#pragma once
// PointNet (Qi et al. 2017), segmentation form, over the faces (points) of a mesh:
//   local  = MLP_local(x)                     [..., N, local]   per point, shared weights
//   global = max over points of MLP_global(local)   [..., 1, global]
//   out    = MLP_head(concat[local, global broadcast to every point])   [..., N, out]
// The head's first layer is applied as W_local * local + W_global * global: the same product as
// on the concatenation, without materializing N copies of the global feature (the global part is
// computed once per mesh). x is [N, in] (one point set) or [B, N, in].
#include "smf/nn/mlp.hpp"

namespace smf::nn {

struct PointNetOptions {
  int64_t in = 0, out = 32;
  std::vector<int64_t> local_widths{64};    // per-point MLP after the input
  std::vector<int64_t> global_widths{128};  // per-point MLP before the max-pool
  std::vector<int64_t> head_hidden{128};    // hidden widths of the output MLP
  Activation activation = Activation::relu;
  PointNetOptions(int64_t in_features, int64_t out_features) : in(in_features), out(out_features) {}
  PointNetOptions& with_local(std::vector<int64_t> w) { local_widths = std::move(w); return *this; }
  PointNetOptions& with_global(std::vector<int64_t> w) { global_widths = std::move(w); return *this; }
  PointNetOptions& with_head_hidden(std::vector<int64_t> w) { head_hidden = std::move(w); return *this; }
  PointNetOptions& with_activation(Activation a) { activation = a; return *this; }
};

template <class T>
class PointNet : public Module<T> {
 public:
  PointNet(const PointNetOptions& o, Rng& rng)
      : Module<T>("PointNet"),
        local(local_options(o), rng),
        global(global_options(o), rng),
        head(head_options(o), rng),
        options_(o) {
    this->register_module("local", local);
    this->register_module("global", global);
    this->register_module("head", head);
  }

  Var<T> forward(const Var<T>& x) const {
    const Shape& s = x.shape();
    if ((s.rank() != 2 && s.rank() != 3) || s[-1] != options_.in || s[-2] < 1)
      shape_error("PointNet", "input must be [N, " + std::to_string(options_.in) + "] or [B, N, " +
                                  std::to_string(options_.in) + "] with N >= 1, got " + s.str());
    Var<T> loc = local(x);                // [..., N, nl]
    return head_from(loc, pooled(loc));
  }
  // loc [..., N, nl] = local(x) -> the global feature [..., 1, ng]: the max over the points of
  // global(loc). Over a point set in parts, the elementwise max of the parts' pooled features.
  Var<T> pooled(const Var<T>& loc) const { return max(global(loc), -2, true); }
  // loc [..., N, nl], glob [..., 1, ng] -> the head's output [..., N, out] for loc's points (glob
  // may pool more points than loc holds: a chunk of a mesh's faces).
  Var<T> head_from(const Var<T>& loc, const Var<T>& glob) const {
    const int64_t nl = options_.local_widths.back();
    const Linear<T>& first = head.layer(0);
    const int64_t nin = first.weight.shape()[1];
    Var<T> w_local = slice(first.weight, 1, 0, nl), w_global = slice(first.weight, 1, nl, nin);
    Var<T> h = add(linear(loc, w_local, first.bias), linear(glob, w_global));  // [..., N, h0]
    return head.forward_from(1, h);
  }
  Var<T> operator()(const Var<T>& x) const { return forward(x); }
  const PointNetOptions& options() const { return options_; }

  MLP<T> local, global, head;

 private:
  static MLPOptions local_options(const PointNetOptions& o) {
    if (o.local_widths.empty() || o.global_widths.empty())
      throw std::invalid_argument("PointNet: local_widths and global_widths must not be empty");
    std::vector<int64_t> w{o.in};
    w.insert(w.end(), o.local_widths.begin(), o.local_widths.end());
    return MLPOptions(w).with_activation(o.activation).with_activate_last();
  }
  static MLPOptions global_options(const PointNetOptions& o) {
    std::vector<int64_t> w{o.local_widths.back()};
    w.insert(w.end(), o.global_widths.begin(), o.global_widths.end());
    return MLPOptions(w).with_activation(o.activation).with_activate_last();
  }
  static MLPOptions head_options(const PointNetOptions& o) {
    std::vector<int64_t> w{o.local_widths.back() + o.global_widths.back()};
    w.insert(w.end(), o.head_hidden.begin(), o.head_hidden.end());
    w.push_back(o.out);
    return MLPOptions(w).with_activation(o.activation);
  }
  PointNetOptions options_;
};

}  // namespace smf::nn
