#pragma once
// An implicit body: the smooth union of tapered capsules and ellipsoids, minus smooth cylindrical
// holes. The field is an approximate signed distance (negative inside), smooth enough to mesh with
// marching tetrahedra and to project vertices back onto.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <vector>

namespace smf {

struct ImplicitBody {
  struct Capsule {  // segment a-b with radius ra at a and rb at b
    Eigen::Vector3d a, b;
    double ra, rb;
    // A sphere holding the capsule: the field is never below |p - centre| - reach (made by the
    // constructor; set a, b, ra, rb through it).
    Eigen::Vector3d centre;
    double reach;
    Capsule(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double ra, double rb)
        : a(a), b(b), ra(ra), rb(rb), centre(0.5 * (a + b)), reach(0.5 * (b - a).norm() + std::max(ra, rb)) {}
  };
  struct Ellipsoid {  // axis-aligned
    Eigen::Vector3d centre, radii;
  };
  struct Hole {  // infinite cylinder through `centre` along unit `axis`, subtracted
    Eigen::Vector3d centre, axis;
    double radius;
  };
  std::vector<Capsule> capsules;
  std::vector<Ellipsoid> ellipsoids;
  std::vector<Hole> holes;
  double blend = 0.02;  // metres: smooth-union radius

  // Field value at p (metres; < 0 inside).
  double operator()(const Eigen::Vector3d& p) const {
    double d = 1e30;
    for (const auto& e : ellipsoids) d = smooth_min(d, ellipsoid(p, e), blend);
    for (const auto& c : capsules)
      if (!beyond_blend(p, c, d)) d = smooth_min(d, capsule(p, c), blend);
    for (const auto& h : holes) {
      const Eigen::Vector3d q = p - h.centre;
      const double dc = (q - q.dot(h.axis) * h.axis).norm() - h.radius;
      d = -smooth_min(-d, dc, blend);  // smooth subtraction
    }
    return d;
  }

  // Central-difference gradient.
  Eigen::Vector3d gradient(const Eigen::Vector3d& p, double h = 1e-4) const {
    Eigen::Vector3d g;
    for (int i = 0; i < 3; ++i) {
      Eigen::Vector3d e = Eigen::Vector3d::Zero();
      e[i] = h;
      g[i] = ((*this)(p + e) - (*this)(p - e)) / (2 * h);
    }
    return g;
  }

  // Moves p onto the zero level set along the gradient (a few Newton steps).
  Eigen::Vector3d project(Eigen::Vector3d p, int steps = 3) const {
    for (int s = 0; s < steps; ++s) {
      const Eigen::Vector3d g = gradient(p);
      const double g2 = g.squaredNorm();
      if (g2 < 1e-12) break;
      p -= (*this)(p) / g2 * g;
    }
    return p;
  }

  // A box holding the whole solid, padded by `pad` metres.
  Eigen::AlignedBox3d bounds(double pad) const {
    Eigen::AlignedBox3d box;
    for (const auto& e : ellipsoids) {
      box.extend(e.centre - e.radii);
      box.extend(e.centre + e.radii);
    }
    for (const auto& c : capsules) {
      box.extend(c.a - Eigen::Vector3d::Constant(c.ra));
      box.extend(c.a + Eigen::Vector3d::Constant(c.ra));
      box.extend(c.b - Eigen::Vector3d::Constant(c.rb));
      box.extend(c.b + Eigen::Vector3d::Constant(c.rb));
    }
    box.min().array() -= pad + blend;
    box.max().array() += pad + blend;
    return box;
  }

  // True when capsule c lies a blend radius beyond the field d at p, so that smooth_min(d, it)
  // is d exactly (its polynomial term is zero): skipping it changes no bit of the field.
  bool beyond_blend(const Eigen::Vector3d& p, const Capsule& c, double d) const {
    const double bound = d + blend * (1 + 1e-6) + c.reach;  // the margin covers rounding
    return bound <= 0 || (p - c.centre).squaredNorm() >= bound * bound;
  }

  static double smooth_min(double a, double b, double k) {
    const double h = std::max(k - std::abs(a - b), 0.0) / k;
    return std::min(a, b) - h * h * k * 0.25;
  }
  static double capsule(const Eigen::Vector3d& p, const Capsule& c) {
    const Eigen::Vector3d ab = c.b - c.a;
    const double t = std::clamp((p - c.a).dot(ab) / std::max(ab.squaredNorm(), 1e-20), 0.0, 1.0);
    return (p - (c.a + t * ab)).norm() - (c.ra + t * (c.rb - c.ra));
  }
  static double ellipsoid(const Eigen::Vector3d& p, const Ellipsoid& e) {
    // Bound of Quilez: k0 (k0 - 1) / k1, exact on the surface, Lipschitz-friendly nearby.
    const Eigen::Vector3d q = p - e.centre;
    const double k0 = (q.array() / e.radii.array()).matrix().norm();
    const double k1 = (q.array() / e.radii.array().square()).matrix().norm();
    if (k1 < 1e-12) return -e.radii.minCoeff();
    return k0 * (k0 - 1.0) / k1;
  }
};

}  // namespace smf
