#pragma once
// Explicit integrators for h' = f(h, t) over tape states (the ANODE of the temporal module).
// Every step is ordinary tape ops, so gradients flow back through the steps; `horizon` detaches
// the state every that many steps (truncated backpropagation for long sequences).
//   step(method, f, h, t, dt)                      -> h(t + dt)
//   integrate(method, f, h0, t0, dt, steps, ...)   -> the states h_1 .. h_steps
//   integrate_each(method, f, h0, t0, dt, steps, visit, ...) -> h_steps, visit(k, h_k) on the way
//                                                   (the states are not kept: without gradients each
//                                                   is freed once the next is taken)
// f: (const Var<T>& h, T t) -> Var<T> of h's shape; anything it conditions on is captured.
#include <stdexcept>
#include <string>
#include <vector>

#include "smf/tensor.hpp"

namespace smf::ode {

enum class Method { euler, midpoint, rk4 };

inline Method method_from_string(const std::string& s) {
  if (s == "euler") return Method::euler;
  if (s == "midpoint") return Method::midpoint;
  if (s == "rk4") return Method::rk4;
  throw std::invalid_argument("ode: unknown method '" + s + "' (euler, midpoint, rk4)");
}
inline const char* to_string(Method m) {
  return m == Method::euler ? "euler" : m == Method::midpoint ? "midpoint" : "rk4";
}

template <class T, class F>
Var<T> step(Method method, F&& f, const Var<T>& h, T t, T dt) {
  auto checked = [&](const Var<T>& x, T time) {
    Var<T> d = f(x, time);
    if (d.shape() != x.shape()) shape_error("ode::step", x.shape(), d.shape(), "the field changed the state's shape:");
    return d;
  };
  switch (method) {
    case Method::euler:
      return h + checked(h, t) * dt;
    case Method::midpoint: {
      Var<T> mid = h + checked(h, t) * (dt / 2);
      return h + checked(mid, t + dt / 2) * dt;
    }
    case Method::rk4: {
      Var<T> k1 = checked(h, t);
      Var<T> k2 = checked(h + k1 * (dt / 2), t + dt / 2);
      Var<T> k3 = checked(h + k2 * (dt / 2), t + dt / 2);
      Var<T> k4 = checked(h + k3 * dt, t + dt);
      return h + (k1 + (k2 + k3) * T(2) + k4) * (dt / 6);
    }
  }
  throw std::logic_error("ode::step: unknown method");
}

// horizon > 0: the state is detached after every `horizon` steps, so no gradient flows further back.
// visit(int k, const Var<T>& h_k) for k = 1 .. steps; returns h_steps.
template <class T, class F, class Visit>
Var<T> integrate_each(Method method, F&& f, Var<T> h, T t0, T dt, int steps, Visit&& visit, int horizon = 0) {
  for (int k = 0; k < steps; ++k) {
    if (horizon > 0 && k > 0 && k % horizon == 0) h = h.detach();
    h = step(method, f, h, t0 + T(k) * dt, dt);
    visit(k + 1, h);
  }
  return h;
}

template <class T, class F>
std::vector<Var<T>> integrate(Method method, F&& f, Var<T> h, T t0, T dt, int steps, int horizon = 0) {
  std::vector<Var<T>> states;
  states.reserve(steps);
  integrate_each(method, f, std::move(h), t0, dt, steps, [&](int, const Var<T>& s) { states.push_back(s); }, horizon);
  return states;
}

}  // namespace smf::ode
