#pragma once
// gradcheck: compares the tape's gradients of f with central finite differences, in double.
// f may return any shape; it is reduced to a scalar with fixed random weights R, so every output
// element is checked at once: phi(x) = sum(f(x) * R). The difference is the 4-point stencil
// (error O(h^4)) at h, and again at 2h: their gap is the measured error of the difference
// (rounding and truncation together; at least one ulp of phi over h), so the check allows for what
// the numbers show rather than for an assumed growth of rounding with |phi|. A point within 2h of
// a kink (relu, abs, max), or where the measured error is a tenth of the gradient or more, is
// skipped and counted; a check that skips more than max_skipped_fraction of its points fails.
// So a wrong gradient is never passed: at worst skipped.
#include <cmath>
#include <functional>
#include <limits>
#include <numeric>
#include <random>
#include <sstream>

#include "smf/tensor/var.hpp"

namespace smf {

struct GradcheckOptions {
  double step = 1e-4;                 // finite-difference step h
  double rtol = 1e-6;                 // relative tolerance
  double atol = 1e-9;                 // absolute tolerance (for gradients near zero)
  int max_points_per_input = 64;      // larger inputs are subsampled at random
  double kink_tol = 1e-6;             // change of slope inside the stencil, relative to the slope, that marks a kink
  double max_skipped_fraction = 0.5;  // more points skipped as kinks than this fraction fails the check
  uint64_t seed = 7;
};

struct GradcheckResult {
  bool ok = true;
  // max over checked points of (|analytic - numeric| - 4 measured error) / max(|analytic|,
  // |numeric|, atol / rtol)
  double max_error = 0;
  int checked = 0, skipped_kinks = 0, skipped_noisy = 0;
  std::string report;
  explicit operator bool() const { return ok; }
};

using GradcheckFunction = std::function<Var<double>(const std::vector<Var<double>>&)>;

// Relative rounding error assumed for one evaluation of phi (double epsilon times a growth factor):
// only to tell a kink from rounding noise; the gradient itself is judged by the measured error.
constexpr double kRounding = 1e3 * std::numeric_limits<double>::epsilon();

inline GradcheckResult gradcheck(const GradcheckFunction& f, std::vector<Tensor<double>> inputs,
                                 const GradcheckOptions& opt = {}) {
  GradcheckResult res;
  std::mt19937_64 rng(opt.seed);
  tape<double>().clear();

  // Analytic gradients of phi = sum(f * R).
  std::vector<Var<double>> vars;
  for (const auto& t : inputs) vars.push_back(Var<double>::param(t));
  Var<double> out = f(vars);
  Tensor<double> R = Tensor<double>::randn(out.shape(), rng);
  if (!out.requires_grad()) {
    res.ok = false;
    res.report = "gradcheck: the output does not depend on any input through the tape";
    return res;
  }
  backward(out, R);

  auto phi = [&](const std::vector<Tensor<double>>& xs) {
    NoGradGuard guard;
    std::vector<Var<double>> vs;
    for (const auto& t : xs) vs.push_back(Var<double>::constant(t));
    Var<double> y = f(vs);
    return (y.value().array() * R.array()).sum();
  };

  std::ostringstream rep;
  const double h = opt.step, floor = opt.atol / opt.rtol;
  for (std::size_t k = 0; k < inputs.size(); ++k) {
    const int64_t n = inputs[k].numel();
    std::vector<int64_t> points(n);
    std::iota(points.begin(), points.end(), 0);
    if (n > opt.max_points_per_input) {
      std::shuffle(points.begin(), points.end(), rng);
      points.resize(opt.max_points_per_input);
    }
    const Tensor<double> analytic = vars[k].has_grad() ? vars[k].grad() : Tensor<double>(inputs[k].shape());
    for (int64_t p : points) {
      const double x0 = inputs[k][p];
      auto at = [&](double dx) {
        inputs[k][p] = x0 + dx;
        double v = phi(inputs);
        inputs[k][p] = x0;
        return v;
      };
      const double f0 = at(0), fp1 = at(h), fm1 = at(-h), fp2 = at(2 * h), fm2 = at(-2 * h);
      const double fmax = std::max({std::abs(f0), std::abs(fp1), std::abs(fm1), std::abs(fp2), std::abs(fm2)});
      const double noise = kRounding * fmax;
      // Smooth f has nearly equal second differences across the stencil; a kink inside it
      // makes them jump by h times the change of slope.
      const double d2c = fp1 - 2 * f0 + fm1, d2r = fp2 - 2 * fp1 + f0, d2l = f0 - 2 * fm1 + fm2;
      const double spread = std::max({d2c, d2r, d2l}) - std::min({d2c, d2r, d2l});
      const double slope = std::max(std::abs(fp1 - f0), std::abs(f0 - fm1)) / h;
      if (spread > opt.kink_tol * h * slope + 8 * noise) {
        ++res.skipped_kinks;
        continue;
      }
      const double numeric = (-fp2 + 8 * fp1 - 8 * fm1 + fm2) / (12 * h);
      const double numeric_2h = (-at(4 * h) + 8 * fp2 - 8 * fm2 + at(-4 * h)) / (24 * h);
      // The difference's error: as measured, and never below what one rounding of phi (an ulp of
      // the largest value, not an assumed growth) does to the stencil.
      const double measured = std::max(std::abs(numeric - numeric_2h), 1.5 * std::numeric_limits<double>::epsilon() * fmax / h);
      const double a = analytic[p], scale = std::max({std::abs(a), std::abs(numeric), floor});
      if (measured > 0.1 * scale) {
        ++res.skipped_noisy;
        continue;
      }
      const double err = std::max(0.0, std::abs(a - numeric) - 4 * measured) / scale;
      ++res.checked;
      if (err > res.max_error) res.max_error = err;
      if (err > opt.rtol) {
        res.ok = false;
        rep << "input " << k << " " << inputs[k].shape().str() << " element " << p << ": analytic " << a
            << ", numeric " << numeric << ", relative error " << err << "\n";
      }
    }
  }
  if (res.checked == 0) {
    res.ok = false;
    rep << "no point was checked (all near kinks?)\n";
  } else if (const int skipped = res.skipped_kinks + res.skipped_noisy;
             skipped > opt.max_skipped_fraction * double(res.checked + skipped)) {
    res.ok = false;  // a check that skips most of its points says little
    rep << skipped << " of " << res.checked + skipped << " points skipped near kinks or as noisy (more than " << opt.max_skipped_fraction
        << "): move the inputs off the kinks, or scale them so the differences are not rounding\n";
  }
  rep << "gradcheck: " << res.checked << " points, max relative error " << res.max_error << ", "
      << res.skipped_kinks << " skipped near kinks, " << res.skipped_noisy << " as noisy";
  res.report = rep.str();
  return res;
}

}  // namespace smf
