#pragma once
// add, sub, mul, div with NumPy broadcasting, and their operators. Forward and backward share the
// broadcast loop; a broadcast input's gradient is summed back to its shape inside that same loop.
#include "smf/tensor/broadcast.hpp"
#include "smf/tensor/var.hpp"

namespace smf {

namespace detail {

// Op provides f(a, b), da(a, b) = df/da and db(a, b) = df/db.
template <class T, class Op>
Var<T> binary_op(const char* name, const Var<T>& a, const Var<T>& b) {
  BroadcastPlan plan = make_broadcast_plan(name, a.shape(), b.shape());
  Tensor<T> out = Tensor<T>::empty(plan.out);
  {
    const T *pa = a.value().data(), *pb = b.value().data();
    T* po = out.data();
    for_each_broadcast(plan, true, [=](int64_t o, int64_t i, int64_t j) { po[o] = Op::f(pa[i], pb[j]); });
  }
  return record_op(name, std::move(out), {a, b}, [a, b, plan](const Tensor<T>& g) {
    const T *pa = a.value().data(), *pb = b.value().data(), *pg = g.data();
    // An input of the output's own shape gets a parallel loop; a broadcast one accumulates serially.
    // A broadcast input's gradient must start from zero (several outputs add into one element).
    bool acc;
    if (a.requires_grad()) {
      const bool full = a.shape() == plan.out;
      T* ga = full ? a.grad_buffer(acc).data() : (acc = true, a.grad().data());
      if (acc) for_each_broadcast(plan, full, [=](int64_t o, int64_t i, int64_t j) { ga[i] += pg[o] * Op::da(pa[i], pb[j]); });
      else for_each_broadcast(plan, full, [=](int64_t o, int64_t i, int64_t j) { ga[i] = pg[o] * Op::da(pa[i], pb[j]); });
    }
    if (b.requires_grad()) {
      const bool full = b.shape() == plan.out;
      T* gb = full ? b.grad_buffer(acc).data() : (acc = true, b.grad().data());
      if (acc) for_each_broadcast(plan, full, [=](int64_t o, int64_t i, int64_t j) { gb[j] += pg[o] * Op::db(pa[i], pb[j]); });
      else for_each_broadcast(plan, full, [=](int64_t o, int64_t i, int64_t j) { gb[j] = pg[o] * Op::db(pa[i], pb[j]); });
    }
  });
}

template <class T>
struct AddOp {
  static T f(T a, T b) { return a + b; }
  static T da(T, T) { return T(1); }
  static T db(T, T) { return T(1); }
};
template <class T>
struct SubOp {
  static T f(T a, T b) { return a - b; }
  static T da(T, T) { return T(1); }
  static T db(T, T) { return T(-1); }
};
template <class T>
struct MulOp {
  static T f(T a, T b) { return a * b; }
  static T da(T, T b) { return b; }
  static T db(T a, T) { return a; }
};
template <class T>
struct DivOp {
  static T f(T a, T b) { return a / b; }
  static T da(T, T b) { return T(1) / b; }
  static T db(T a, T b) { return -a / (b * b); }
};

}  // namespace detail

template <class T>
Var<T> add(const Var<T>& a, const Var<T>& b) {
  return detail::binary_op<T, detail::AddOp<T>>("add", a, b);
}
template <class T>
Var<T> sub(const Var<T>& a, const Var<T>& b) {
  return detail::binary_op<T, detail::SubOp<T>>("sub", a, b);
}
template <class T>
Var<T> mul(const Var<T>& a, const Var<T>& b) {
  return detail::binary_op<T, detail::MulOp<T>>("mul", a, b);
}
template <class T>
Var<T> div(const Var<T>& a, const Var<T>& b) {
  return detail::binary_op<T, detail::DivOp<T>>("div", a, b);
}

template <class T>
Var<T> operator+(const Var<T>& a, const Var<T>& b) { return add(a, b); }
template <class T>
Var<T> operator-(const Var<T>& a, const Var<T>& b) { return sub(a, b); }
template <class T>
Var<T> operator*(const Var<T>& a, const Var<T>& b) { return mul(a, b); }
template <class T>
Var<T> operator/(const Var<T>& a, const Var<T>& b) { return div(a, b); }

}  // namespace smf
