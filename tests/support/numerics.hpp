#pragma once
// Numerical helpers of the tests: finite differences, norms of differences, random
// directions, and an independent reference quadrature (Gauss-Legendre nodes derived here by
// Newton's method) for the excluded-volume integral.
#include <cmath>
#include <random>
#include <span>
#include <vector>

#include "sim/core/vec3.hpp"
#include "sim/mechanics/force_term.hpp"

namespace cqtest {

using cytoquake::sim::ForceTerm;
using cytoquake::sim::Vec3;

/// Central finite-difference forces of one term with its element set frozen at x.
inline std::vector<double> fd_forces(ForceTerm& t, std::vector<double> x, double h) {
  t.update(x);
  std::vector<double> f(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double x0 = x[i];
    x[i] = x0 + h;
    const double up = t.energy(x);
    x[i] = x0 - h;
    const double dn = t.energy(x);
    x[i] = x0;
    f[i] = -(up - dn) / (2.0 * h);
  }
  return f;
}

inline double max_abs(std::span<const double> v) {
  double m = 0.0;
  for (double a : v) m = std::max(m, std::abs(a));
  return m;
}

inline double max_abs_diff(std::span<const double> a, std::span<const double> b) {
  double m = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) m = std::max(m, std::abs(a[i] - b[i]));
  return m;
}

/// n-point Gauss-Legendre nodes and weights on [-1, 1], by Newton iteration on P_n in long double.
struct Rule {
  std::vector<long double> x, w;
};
// P_n(z) and P_n'(z) by the three-term recurrence.
inline void legendre(int n, long double z, long double& p, long double& dp) {
  long double p0 = 1, p1 = z;
  for (int k = 2; k <= n; ++k) {
    const long double p2 = ((2 * k - 1) * z * p1 - (k - 1) * p0) / k;
    p0 = p1;
    p1 = p2;
  }
  p = p1;
  dp = n * (z * p1 - p0) / (z * z - 1);
}
inline Rule gauss_legendre(int n) {
  Rule r;
  r.x.resize(n);
  r.w.resize(n);
  const long double pi = 3.141592653589793238462643383279502884L;
  for (int i = 0; i < n; ++i) {
    long double z = std::cos(pi * (i + 0.75L) / (n + 0.5L)), p = 0, dp = 0;
    for (int it = 0; it < 100; ++it) {
      legendre(n, z, p, dp);
      const long double dz = p / dp;
      z -= dz;
      if (std::abs(dz) < 1e-19L) break;
    }
    legendre(n, z, p, dp);
    r.x[i] = z;
    r.w[i] = 2 / ((1 - z * z) * dp * dp);
  }
  return r;
}

/// Adaptive 1D quadrature by recursive bisection, comparing a 12-point rule on [a, b] with
/// its two halves; long double throughout.
template <class F>
long double adaptive_gl(const F& f, long double a, long double b, long double rel_tol, int depth = 0) {
  static const Rule rule = gauss_legendre(12);
  auto panel = [&](long double lo, long double hi) {
    const long double c = (lo + hi) / 2, h = (hi - lo) / 2;
    long double s = 0;
    for (std::size_t k = 0; k < rule.x.size(); ++k) s += rule.w[k] * f(c + h * rule.x[k]);
    return s * h;
  };
  const long double whole = panel(a, b);
  const long double m = (a + b) / 2;
  const long double left = panel(a, m), right = panel(m, b);
  if (depth > 40 || std::abs(left + right - whole) <= rel_tol * std::abs(left + right)) return left + right;
  return adaptive_gl(f, a, m, rel_tol, depth + 1) + adaptive_gl(f, m, b, rel_tol, depth + 1);
}

/// Reference value of int_0^1 int_0^1 ds dt / |P + s a - t b|^4 by nested adaptive quadrature.
inline long double reference_pair_integral(const Vec3& P, const Vec3& a, const Vec3& b, long double tol = 1e-13L) {
  auto inner = [&](long double t) {
    auto g = [&](long double s) {
      const long double x = P.x + s * a.x - t * b.x, y = P.y + s * a.y - t * b.y, z = P.z + s * a.z - t * b.z;
      const long double q = x * x + y * y + z * z;
      return 1 / (q * q);
    };
    return adaptive_gl(g, 0.0L, 1.0L, tol / 100);
  };
  return adaptive_gl(inner, 0.0L, 1.0L, tol);
}

inline Vec3 random_unit(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Vec3 v{n(rng), n(rng), n(rng)};
  return (1.0 / cytoquake::sim::norm(v)) * v;
}

}  // namespace cqtest
