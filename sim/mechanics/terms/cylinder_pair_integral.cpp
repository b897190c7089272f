#include "sim/mechanics/terms/cylinder_pair_integral.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include <gsl/gsl_integration.h>

#include "sim/core/segment_distance.hpp"
#include "sim/mechanics/terms/fast_atan2.hpp"

namespace cytoquake::sim {

namespace {

// Gauss-Kronrod 10-21 on [-1, 1] (QUADPACK qk21): Kronrod abscissae (the odd-indexed ones
// are the 10 Gauss points), Kronrod weights, Gauss weights for xgk[1], xgk[3], ..., xgk[9].
constexpr std::array<double, 11> kXgk = {0.995657163025808080735527280689003,
                                         0.973906528517171720077964012084452,
                                         0.930157491355708226001207180059508,
                                         0.865063366688984510732096688423493,
                                         0.780817726586416897063717578345042,
                                         0.679409568299024406234327365114874,
                                         0.562757134668604683339000099272694,
                                         0.433395394129247190799265943165784,
                                         0.294392862701460198131126603103866,
                                         0.148874338981631210884826001129720,
                                         0.0};
constexpr std::array<double, 11> kWgk = {
    0.011694638867371874278064396062192, 0.032558162307964727478818972459390, 0.054755896574351996031381300244580,
    0.075039674810919952767043140916190, 0.093125454583697605535065465083366, 0.109387158802297641899210590325805,
    0.123491976262065851077208367309590, 0.134709217311473325928054001771707, 0.142775938577060080797094273138717,
    0.147739104901338491374841515972068, 0.149445554002916905664936468389821};
constexpr std::array<double, 5> kWg = {0.066671344308688137593568809893332, 0.149451349150580593145776339657697,
                                       0.219086362515982043995534934228163, 0.269266719309996355091226921569469,
                                       0.295524224714752870173892994651338};

// Gauss-Legendre rules mapped to [0, 1] (nodes, weights), built from the tabulated
// positive abscissae and weights on [-1, 1].
template <int N>
struct UnitRule {
  std::array<double, N> s, w;
};
template <int N>
constexpr UnitRule<N> unit_rule(const std::array<double, N / 2>& x, const std::array<double, N / 2>& w) {
  UnitRule<N> r{};
  for (int k = 0; k < N / 2; ++k) {
    r.s[2 * k] = 0.5 * (1.0 - x[k]);
    r.s[2 * k + 1] = 0.5 * (1.0 + x[k]);
    r.w[2 * k] = r.w[2 * k + 1] = 0.5 * w[k];
  }
  return r;
}
constexpr UnitRule<16> kGl16 =
    unit_rule<16>({0.0950125098376374401853193, 0.2816035507792589132304605, 0.4580167776572273863424194,
                   0.6178762444026437484466718, 0.7554044083550030338951012, 0.8656312023878317438804679,
                   0.9445750230732325760779884, 0.9894009349916499325961542},
                  {0.1894506104550684962853967, 0.1826034150449235888667637, 0.1691565193950025381893121,
                   0.1495959888165767320815017, 0.1246289712555338720524763, 0.0951585116824927848099251,
                   0.0622535239386478928628438, 0.0271524594117540948517806});
constexpr UnitRule<8> kGl8 = unit_rule<8>({0.1834346424956498049394761, 0.5255324099163289858177390,
                                           0.7966664774136267395915539, 0.9602898564975362316835609},
                                          {0.3626837833783619829651504, 0.3137066458778872873379622,
                                           0.2223810344533744705443560, 0.1012285362903762591525314});

// From this many cylinder lengths from the point on, 16-point Gauss-Legendre integrates
// q^-3 over the cylinder to round-off: the poles of q^-3 lie outside the Bernstein ellipse
// of parameter rho = 2 + sqrt(5) ~ 4.24 of [0, 1], and the error decays like rho^-32 ~ 1e-20.
// From three lengths on (rho ~ 12.1), 8 points reach rho^-16 ~ 5e-18. Closer, the closed
// form is used.
constexpr double kGaussDistanceRatio = 1.0;
constexpr double kGauss8DistanceRatio = 3.0;
// Below this ratio h / x0 the collinear limit formulas are exact to (h/x0)^2 < 1e-24.
constexpr double kCollinearRatio = 1e-12;
// Below this |y| the Taylor series of y - sin y is used (it converges to round-off with 11 terms).
constexpr double kSeriesLimit = 1.5;
constexpr int kMaxPanels = 256;
// Geometric pre-partition of the outer interval (see adaptive()).
constexpr double kPanelDistanceRatio = 1.0;
constexpr int kMaxInitialPanels = 64;
constexpr double kMinInitialPanel = 1.0 / 4096.0;

// y - sin(y) - y^3/6 as a series in y (exact to round-off for |y| < kSeriesLimit).
double p5_series(double y) {
  const double y2 = y * y;
  // coefficients (-1)^(k+1) / (2k+5)!, k = 0..10, Horner from the highest term
  static constexpr std::array<double, 11> c = {
      -1.0 / 120.0,
      1.0 / 5040.0,
      -1.0 / 362880.0,
      1.0 / 39916800.0,
      -1.0 / 6227020800.0,
      1.0 / 1307674368000.0,
      -1.0 / 355687428096000.0,
      1.0 / 121645100408832000.0,
      -1.0 / 51090942171709440000.0,
      1.0 / 25852016738884976640000.0,
      -1.0 / 15511210043330985984000000.0,
  };
  double s = c[10];
  for (int k = 9; k >= 0; --k) s = s * y2 + c[k];
  return s * y2 * y2 * y;
}
// An angle together with sin and cos of its double, computed algebraically from the
// triangle that defines it (no trigonometric calls on the hot path).
struct Angle {
  double t;   ///< the angle
  double s2;  ///< sin 2t
  double c2;  ///< cos 2t
};
// t = atan2(y, x) with y, x the legs of a triangle of hypotenuse^2 = rho2.
Angle make_angle(double y, double x, double rho2) {
  return {fast_atan2(y, x), 2.0 * x * y / rho2, (x * x - y * y) / rho2};
}
// y - sin y at y = 2t and y = 4t.
double p3_2(const Angle& a) {
  return std::abs(2.0 * a.t) < kSeriesLimit ? 8.0 * a.t * a.t * a.t / 6.0 + p5_series(2.0 * a.t) : 2.0 * a.t - a.s2;
}
double p3_4(const Angle& a) {
  const double y = 4.0 * a.t;
  return std::abs(y) < kSeriesLimit ? y * y * y / 6.0 + p5_series(y) : y - 2.0 * a.s2 * a.c2;
}
// y - sin y - y^3/6 at y = 2t and y = 4t.
double p5_2(const Angle& a) {
  const double y = 2.0 * a.t;
  return std::abs(y) < kSeriesLimit ? p5_series(y) : y - a.s2 - y * y * y / 6.0;
}
double p5_4(const Angle& a) {
  const double y = 4.0 * a.t;
  return std::abs(y) < kSeriesLimit ? p5_series(y) : y - 2.0 * a.s2 * a.c2 - y * y * y / 6.0;
}
// Antiderivatives from 0, accurate in relative terms for small arguments (all odd in t).
double G2(const Angle& a) { return 0.25 * p3_2(a); }                          // int sin^2
double G22(const Angle& a) { return p3_4(a) / 32.0; }                         // int sin^2 cos^2
double G3(const Angle& a) { return (2.0 * p5_2(a) - 0.25 * p5_4(a)) / 8.0; }  // int sin^4

// Integrals over the cylinder (s in [0,1]) for one point at offset d from the cylinder start:
//   k2 = int q^-2, k3 = int q^-3, s3 = int s q^-3, t3 = int s^2 q^-3,  q = |d + s a|^2.
struct Inner {
  double k2 = 0.0, k3 = 0.0, s3 = 0.0, t3 = 0.0;
};

template <bool kMoments, int N>
Inner gauss_inner(const Vec3& d, const Vec3& a, const UnitRule<N>& rule) {
  std::array<double, N> iq;
  for (int k = 0; k < N; ++k) {
    const double vx = d.x + rule.s[k] * a.x, vy = d.y + rule.s[k] * a.y, vz = d.z + rule.s[k] * a.z;
    iq[k] = 1.0 / (vx * vx + vy * vy + vz * vz);
  }
  Inner r;
  for (int k = 0; k < N; ++k) {
    const double wi2 = rule.w[k] * iq[k] * iq[k];
    r.k2 += wi2;
    if constexpr (kMoments) {
      const double wi3 = wi2 * iq[k];
      r.k3 += wi3;
      r.s3 += wi3 * rule.s[k];
      r.t3 += wi3 * rule.s[k] * rule.s[k];
    }
  }
  return r;
}

template <bool kMoments>
Inner inner_integrals(const Vec3& d, const Vec3& a, double L, const Vec3& dxa) {
  Inner r;
  const double inf = std::numeric_limits<double>::infinity();
  double x0 = 0.0, h = 0.0, dist = 0.0;
  if (L > 0.0) {
    x0 = dot(d, a) / L;
    h = norm(dxa) / L;
    const double x1 = x0 + L;
    // (no std::hypot: values are nm-scale, and hypot costs more than the rest of a node)
    dist = x0 >= 0.0 ? std::sqrt(x0 * x0 + h * h) : (x1 <= 0.0 ? std::sqrt(x1 * x1 + h * h) : h);
  } else {
    dist = norm(d);
  }
  if (dist >= kGaussDistanceRatio * L) {
    if (dist == 0.0) return {inf, inf, inf, inf};
    return dist >= kGauss8DistanceRatio * L ? gauss_inner<kMoments>(d, a, kGl8) : gauss_inner<kMoments>(d, a, kGl16);
  }

  // Closed form in x = (d.a)/L + s L (nm along the cylinder's line), h the distance of the
  // point from that line:  J_nk = int_x0^x1 x^k (x^2 + h^2)^-n dx.
  double j20 = 0.0, j30 = 0.0, j31 = 0.0, j32 = 0.0;
  const double x1 = x0 + L;
  if (x0 >= 0.0 || x1 <= 0.0) {
    // The foot of the perpendicular lies outside the cylinder: angle phi = atan2(h, x)
    // measured from the line, with antiderivatives that keep their relative accuracy as
    // phi -> 0 (near-collinear). For x1 <= 0 integrate the mirror image: J_nk -> (-1)^k J_nk.
    const bool mirror = x1 <= 0.0;
    const double u0 = mirror ? -x1 : x0;
    const double u1 = mirror ? -x0 : x1;
    if (u0 == 0.0 && h == 0.0) return {inf, inf, inf, inf};
    if (h <= kCollinearRatio * u0) {
      const double i0 = 1.0 / u0, i1 = 1.0 / u1;
      const double c0 = i0 * i0 * i0, c1 = i1 * i1 * i1;
      j20 = (c0 - c1) / 3.0;
      j32 = j20;
      if constexpr (kMoments) j30 = (c0 * i0 * i0 - c1 * i1 * i1) / 5.0;
    } else {
      // phi = atan2(h, u): sin phi = h / rho, cos phi = u / rho.
      const double rho0 = u0 * u0 + h * h, rho1 = u1 * u1 + h * h;
      const Angle f0 = make_angle(h, u0, rho0), f1 = make_angle(h, u1, rho1);
      const double ih = 1.0 / h;
      const double ih3 = ih * ih * ih;
      j20 = (G2(f0) - G2(f1)) * ih3;
      if constexpr (kMoments) {
        j30 = (G3(f0) - G3(f1)) * ih3 * ih * ih;
        j32 = (G22(f0) - G22(f1)) * ih3;
      }
    }
    if constexpr (kMoments) {
      const double r0 = 1.0 / (u0 * u0 + h * h), r1 = 1.0 / (u1 * u1 + h * h);
      j31 = 0.25 * (r0 * r0 - r1 * r1);
      if (mirror) j31 = -j31;
    }
  } else {
    // The foot lies inside: theta = atan2(x, h) spans (-pi/2, pi/2) across zero, the
    // antiderivatives are odd and increasing, so the difference adds two positive parts.
    if (h == 0.0) return {inf, inf, inf, inf};
    const double ih = 1.0 / h;
    const double ih3 = ih * ih * ih;
    auto parts = [&](double x, double& f20, double& f30, double& g22, double& rr) {
      const double rho2 = x * x + h * h;
      // theta = atan2(x, h): sin 2theta = 2xh / rho^2, cos 2theta = (h^2 - x^2) / rho^2.
      const Angle th = make_angle(x, h, rho2);
      f20 = 0.5 * th.t + 0.25 * th.s2;                           // int cos^2
      f30 = 0.375 * th.t + 0.25 * th.s2 + th.s2 * th.c2 / 16.0;  // int cos^4 (sin 4theta = 2 s2 c2)
      g22 = G22(th);                                             // int sin^2 cos^2
      rr = 1.0 / rho2;
    };
    double f20a, f30a, g22a, ra, f20b, f30b, g22b, rb;
    parts(x0, f20a, f30a, g22a, ra);
    parts(x1, f20b, f30b, g22b, rb);
    j20 = (f20b - f20a) * ih3;
    if constexpr (kMoments) {
      j30 = (f30b - f30a) * ih3 * ih * ih;
      j32 = (g22b - g22a) * ih3;
      j31 = 0.25 * (ra * ra - rb * rb);
    }
  }
  // Back to s = (x - x0) / L, ds = dx / L.
  const double iL = 1.0 / L;
  r.k2 = j20 * iL;
  if constexpr (kMoments) {
    r.k3 = j30 * iL;
    r.s3 = (j31 - x0 * j30) * iL * iL;
    r.t3 = (j32 - 2.0 * x0 * j31 + x0 * x0 * j30) * iL * iL * iL;
  }
  return r;
}

template <int N>
struct Panel {
  double lo, hi;
  std::array<double, N> val, err;
};

// Integrand over t: N = 1 (energy) or 7 (energy and the six moments).
template <int N>
void integrand(double t, const Vec3& P, const Vec3& a, const Vec3& b, double L, const Vec3& Pxa, const Vec3& bxa,
               std::array<double, N>& out) {
  const Vec3 d = P - t * b;
  const Vec3 dxa = Pxa - t * bxa;
  if constexpr (N == 1) {
    out[0] = inner_integrals<false>(d, a, L, dxa).k2;
  } else {
    const Inner r = inner_integrals<true>(d, a, L, dxa);
    out = {r.k2, r.k3, r.s3, r.t3, t * r.k3, t * r.s3, t * t * r.k3};
  }
}

template <int N>
void gk21(double lo, double hi, const Vec3& P, const Vec3& a, const Vec3& b, double L, const Vec3& Pxa, const Vec3& bxa,
          Panel<N>& panel) {
  const double c = 0.5 * (lo + hi), half = 0.5 * (hi - lo);
  std::array<double, N> fc, f1, f2, rk, rg;
  integrand<N>(c, P, a, b, L, Pxa, bxa, fc);
  for (int k = 0; k < N; ++k) {
    rk[k] = kWgk[10] * fc[k];
    rg[k] = 0.0;  // the 10-point Gauss rule has no centre node
  }
  for (int j = 0; j < 10; ++j) {
    const double dx = half * kXgk[j];
    integrand<N>(c - dx, P, a, b, L, Pxa, bxa, f1);
    integrand<N>(c + dx, P, a, b, L, Pxa, bxa, f2);
    for (int k = 0; k < N; ++k) {
      const double s = f1[k] + f2[k];
      rk[k] += kWgk[j] * s;
      if (j % 2 == 1) rg[k] += kWg[j / 2] * s;
    }
  }
  panel.lo = lo;
  panel.hi = hi;
  for (int k = 0; k < N; ++k) {
    panel.val[k] = rk[k] * half;
    panel.err[k] = std::abs(rk[k] - rg[k]) * half;
  }
}

template <int N>
std::array<double, N> adaptive(const Vec3& P, const Vec3& a, const Vec3& b, int& panels_used) {
  const double L = norm(a);
  const Vec3 Pxa = cross(P, a), bxa = cross(b, a);
  std::array<Panel<N>, kMaxPanels> panels;
  // Initial partition of [0, 1] in t, from geometry alone: the integrand's complex
  // singularities in t lie at (distance of r_j(t) from cylinder i) / |b| from the real
  // axis, so on a panel whose sub-cylinder stays at least kPanelDistanceRatio panel
  // lengths from cylinder i, the 10-point Gauss error is ~ 4.24^-20 and the panel passes
  // at once. Refining up front avoids evaluating parent panels that would be bisected.
  const double Lb = norm(b);
  std::array<std::pair<double, double>, kMaxInitialPanels> stack;
  int top = 0, n = 0;
  stack[top++] = {0.0, 1.0};
  while (top > 0) {
    const auto [lo, hi] = stack[--top];
    const double w = hi - lo;
    const bool far = segment_distance(P, a, lo * b, w * b) >= kPanelDistanceRatio * Lb * w;
    if (far || n + top + 2 > kMaxInitialPanels || w < kMinInitialPanel) {
      gk21<N>(lo, hi, P, a, b, L, Pxa, bxa, panels[n++]);
    } else {
      const double mid = 0.5 * (lo + hi);
      stack[top++] = {mid, hi};
      stack[top++] = {lo, mid};
    }
  }
  std::array<double, N> total{};
  for (;;) {
    std::array<double, N> err{};
    total.fill(0.0);
    for (int i = 0; i < n; ++i)
      for (int k = 0; k < N; ++k) {
        total[k] += panels[i].val[k];
        err[k] += panels[i].err[k];
      }
    bool done = true;
    for (int k = 0; k < N; ++k) {
      if (!std::isfinite(total[k])) {
        panels_used = n;
        total.fill(std::numeric_limits<double>::infinity());
        return total;
      }
      if (err[k] > kCylinderPairRelTol * std::abs(total[k])) done = false;
    }
    if (done || n == kMaxPanels) break;
    // Bisect the panel that contributes most to the worst relative error.
    int worst = 0;
    double worst_rel = -1.0;
    for (int i = 0; i < n; ++i) {
      double rel = 0.0;
      for (int k = 0; k < N; ++k)
        if (total[k] != 0.0) rel = std::max(rel, panels[i].err[k] / std::abs(total[k]));
      if (rel > worst_rel) {
        worst_rel = rel;
        worst = i;
      }
    }
    const double lo = panels[worst].lo, hi = panels[worst].hi, mid = 0.5 * (lo + hi);
    gk21<N>(lo, mid, P, a, b, L, Pxa, bxa, panels[worst]);
    gk21<N>(mid, hi, P, a, b, L, Pxa, bxa, panels[n]);
    ++n;
  }
  panels_used = n;
  return total;
}

// ---- Closed form over the whole parameter square -------------------------------------
//
// With u = (s, t) and Q(u) = |P + s a - t b|^2 = (u - u*)^T M (u - u*) + Q0, where
// M = [[A, -C], [-C, B]] (A = a.a, B = b.b, C = a.b), u* the parameter pair of the closest
// points of the two infinite lines and Q0 = (P.n)^2 / n.n (n = a x b) their squared distance,
// v = u - u* satisfies v . grad Q = 2 (Q - Q0). The divergence theorem on [0,1]^2 then turns
// every double integral into integrals along the four edges (n_e the outward normal):
//   div(v Q^-1) = 2 Q0 Q^-2                   ->  I   = (1 / (2 Q0)) sum_e (v.n_e) int_e Q^-1
//   div(v Q^-2) = -2 Q^-2 + 4 Q0 Q^-3         ->  M00 = (sum_e (v.n_e) int_e Q^-2 + 2 I) / (4 Q0)
//   grad Q^-2 = -4 Q^-3 M v                   ->  int v Q^-3 = -(1/4) M^-1 sum_e n_e int_e Q^-2
// and each edge integral is a point-to-segment integral in closed form. The gradient of I
// is assembled from the same edge integrals (closed_form()). The formulas divide by Q0 and by
// det M = n.n, and the edge sums can cancel: they are used only when the cancellation they
// suffer, measured at run time, is small (see kMaxAmplification), and the adaptive
// quadrature is used otherwise (near-parallel with u* far outside, u* near the square, ...

// Acceptance is decided by a running error bound: next to every quantity the closed form
// computes, the same expression with every term replaced by its magnitude (the "shadow",
// sh). The rounding error of a quantity is a small multiple of the unit round-off times its
// shadow, so a result is accepted only when shadow <= kMaxAmplification * |value| for I,
// for the norms of the three gradient vectors, and for P.n, whose square over n.n is Q0.
// n = a x b is formed with fma-compensated differences of products (accurate_cross), so it
// keeps its relative accuracy however parallel the cylinders are; the parameters of the
// closest points, s* and t*, carry the cancellation of P x b and P x a into their own
// shadows, and those enter the shadows of every edge weight (1 - s*, s*, 1 - t*, t*).
// With 1e5 the closed form's relative error, about 1e5 * 1.1e-16 ~ 1e-11, is that of the
// quadrature (kCylinderPairRelTol); measured against the quadrature on random and on
// near-parallel pairs it stays below 1e-10 (tests/test_excluded_volume.cpp).
constexpr double kMaxAmplification = 1e5;
// Below this sin^2 of the angle (0.06 degrees) the quadrature is used outright.
constexpr double kMinSin2 = 1e-6;

// Integrals along a segment of the point-to-segment kind, w in [0, 1]:
//   k1 = int q^-1, k2 = int q^-2, w2 = int w q^-2,  q = |d + w e|^2,
// in the variable x = d.e / L + w L (nm along the segment's line) and the distance h of
// the point from that line, with the same angle-variable antiderivatives as the inner
// integrals above (accurate as the point approaches the line outside the segment).
// k1 and k2 are positive and accurate to a few units of round-off; w2 comes with its shadow.
struct Edge {
  double k1 = 0.0, k2 = 0.0, w2 = 0.0, w2_sh = 0.0;
};
Edge edge_integrals(const Vec3& d, const Vec3& e, double L, const Vec3& dxe) {
  const double inf = std::numeric_limits<double>::infinity();
  const double x0 = dot(d, e) / L, h = norm(dxe) / L, x1 = x0 + L;
  double j10 = 0.0, j20 = 0.0, j21 = 0.0;
  if (x0 >= 0.0 || x1 <= 0.0) {
    const bool mirror = x1 <= 0.0;
    const double u0 = mirror ? -x1 : x0, u1 = mirror ? -x0 : x1;
    if (u0 == 0.0 && h == 0.0) return {inf, inf, inf, inf};
    if (h <= kCollinearRatio * u0) {
      const double i0 = 1.0 / u0, i1 = 1.0 / u1;
      j10 = L * i0 * i1;
      j20 = (i0 * i0 * i0 - i1 * i1 * i1) / 3.0;
      j21 = 0.5 * (i0 * i0 - i1 * i1);
    } else {
      const double rho0 = u0 * u0 + h * h, rho1 = u1 * u1 + h * h;
      const Angle f0 = make_angle(h, u0, rho0), f1 = make_angle(h, u1, rho1);
      // phi0 - phi1 is the angle the segment subtends. When phi1 > phi0 / 2 the difference
      // loses more than a bit (a short segment seen from far away): then one atan2 of the
      // difference, exact however close the two angles are.
      j10 = (f1.t > 0.5 * f0.t ? fast_atan2(h * L, u0 * u1 + h * h) : f0.t - f1.t) / h;
      const double ih = 1.0 / h;
      j20 = (G2(f0) - G2(f1)) * ih * ih * ih;
      j21 = 0.5 * (1.0 / rho0 - 1.0 / rho1);
    }
    if (mirror) j21 = -j21;
  } else {
    if (h == 0.0) return {inf, inf, inf, inf};
    const double rho0 = x0 * x0 + h * h, rho1 = x1 * x1 + h * h;
    const Angle t0 = make_angle(x0, h, rho0), t1 = make_angle(x1, h, rho1);
    const double ih = 1.0 / h;
    j10 = (t1.t - t0.t) * ih;
    // int cos^2 theta = theta / 2 + sin(2 theta) / 4 (odd and increasing: no cancellation)
    j20 = (0.5 * (t1.t - t0.t) + 0.25 * (t1.s2 - t0.s2)) * ih * ih * ih;
    j21 = 0.5 * (1.0 / rho0 - 1.0 / rho1);
  }
  const double iL = 1.0 / L;
  Edge r;
  r.k1 = j10 * iL;
  r.k2 = j20 * iL;
  r.w2 = (j21 - x0 * j20) * iL * iL;
  r.w2_sh = (std::abs(j21) + std::abs(x0) * j20) * iL * iL;
  return r;
}

// value and shadow
struct Sh {
  double v, s;
};

// x y - z w within 1.5 ulp of the result (Kahan's algorithm: the fma recovers the rounding
// error of z w exactly). std::fma is correctly rounded wherever it runs, so results do not
// depend on whether the CPU has an fma instruction.
inline double diff_of_products(double x, double y, double z, double w) {
  const double zw = z * w;
  return std::fma(x, y, -zw) + std::fma(-z, w, zw);
}
// a x b with every component accurate to 1.5 ulp, also for nearly parallel a and b, where
// the plain formula loses about log2(1 / sin(angle)) bits.
inline Vec3 accurate_cross(const Vec3& a, const Vec3& b) {
  return {diff_of_products(a.y, b.z, a.z, b.y), diff_of_products(a.z, b.x, a.x, b.z),
          diff_of_products(a.x, b.y, a.y, b.x)};
}
// The three cross products of a pair, a x b, P x a and P x b, in one call compiled twice:
// with the fma instruction where the CPU has it (chosen once at load time), and for
// baseline x86-64, where each std::fma is a libm call (18 per pair). fma is correctly
// rounded either way, so both give the same bits; the function holds no other product
// that the compiler could fuse.
struct PairCrosses {
  Vec3 n, Pxa, Pxb;
};
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
__attribute__((target_clones("fma", "default")))
#endif
PairCrosses accurate_crosses(const Vec3& P, const Vec3& a, const Vec3& b) {
  return {accurate_cross(a, b), accurate_cross(P, a), accurate_cross(P, b)};
}
Vec3 abs(const Vec3& v) { return {std::abs(v.x), std::abs(v.y), std::abs(v.z)}; }
// limit: the largest tolerated shadow / |value|
inline bool accurate(const Sh& q, double limit) { return std::abs(q.v) > 0.0 && q.s <= limit * std::abs(q.v); }

// The same integrals written with the in-plane part q = Q - Q0 = v^T M v of Q, for u*
// outside the square. With f = Q^-k q^-1, v . grad q = 2 q and v . grad Q = 2 q give
// div(v f) = -2 k Q^-(k+1), so
//   I   = -(1/2) sum_e (v.n_e) int_e dw / (Q q),   M00 = -(1/4) sum_e (v.n_e) int_e dw / (Q^2 q),
// which do not divide by Q0 (the divergence theorem needs u*, where q = 0, outside the
// square). On an edge q = L2 (w - tau)^2 + H1 in its parameter w in [0, 1] (L2 the squared
// edge length, tau the foot of u* on the edge's line, H1 = s'^2 n.n / B on s = const, with
// s' = s - s*, and t'^2 n.n / A on t = const). The integrands are rational and smooth on
// the edge, so composite 16-point Gauss-Legendre on panels that keep the poles of 1/q,
// w = tau +- i sqrt(H1 / L2), at least a panel length away is exact to round-off (as for
// kGaussDistanceRatio); when u* is so close to the edge that this takes more than
// kMaxEdgePanels panels, the pair goes to the quadrature.
constexpr int kMaxEdgePanels = 16;
struct EdgeQ {
  double k1 = 0.0;   ///< int dw / (Q q)
  double k2 = 0.0;   ///< int dw / (Q^2 q)
  double rel = 0.0;  ///< relative error bound of both, in units of round-off
};
// L2: the squared length of the cylinder the edge runs along; tau: the foot, with its
// shadow; H1: the squared in-plane distance of u* from the edge's line (nm^2), with its
// relative error bound in units of round-off.
bool edge_q_integrals(double L2, const Sh& tau, double H1, double H1_rel, double Q0, EdgeQ& out) {
  if (!(H1 >= 0.0) || !(L2 > 0.0)) return false;
  const double eta2 = H1 / L2;  // squared imaginary part of the poles of 1/q, in w
  std::array<std::pair<double, double>, kMaxEdgePanels> stack;
  int top = 0, panels = 0;
  stack[top++] = {0.0, 1.0};
  double k1 = 0.0, k2 = 0.0, qmin = std::numeric_limits<double>::infinity();
  while (top > 0) {
    const auto [lo, hi] = stack[--top];
    const double w = hi - lo, dx = std::max({0.0, lo - tau.v, tau.v - hi});
    if (dx * dx + eta2 < kGaussDistanceRatio * kGaussDistanceRatio * w * w) {
      if (panels + top + 2 > kMaxEdgePanels) return false;
      const double mid = 0.5 * (lo + hi);
      stack[top++] = {mid, hi};
      stack[top++] = {lo, mid};
      continue;
    }
    ++panels;
    qmin = std::min(qmin, L2 * dx * dx + H1);
    double p1 = 0.0, p2 = 0.0;
    for (int k = 0; k < 16; ++k) {
      const double x = lo + w * kGl16.s[k] - tau.v;
      const double q = L2 * x * x + H1, iQ = 1.0 / (q + Q0), f = iQ / q;
      p1 += kGl16.w[k] * f;
      p2 += kGl16.w[k] * f * iQ;
    }
    k1 += w * p1;
    k2 += w * p2;
  }
  if (!(qmin > 0.0) || !std::isfinite(k2)) return false;
  out.k1 = k1;
  out.k2 = k2;
  // Sums of positive terms (a few units of round-off per node), plus the sensitivity to the
  // rounding of tau and H1: |d log f| <= 3 |dq| / q with |dq| <= 2 sqrt(L2 q) |dtau| + |dH1|.
  out.rel = 8.0 + 3.0 * (2.0 * std::sqrt(L2 / qmin) * tau.s + H1_rel);
  return true;
}

bool gradient_from(const Vec3& a, const Vec3& b, double A, double B, double C, const Vec3& n, double nn, double pn,
                   const Sh& sc, const Sh& tc, const Edge& e1, const Edge& e2, const Edge& e3, const Edge& e4,
                   const Sh& I, const Sh& M00, double limit, CylinderPairIntegral& out);

// I and its gradient in closed form, or false when the error bounds reject them.
bool closed_form(const Vec3& P, const Vec3& a, const Vec3& b, CylinderPairIntegral& out) {
  const double A = dot(a, a), B = dot(b, b);
  if (!(A > 0.0 && B > 0.0)) return false;
  // (named references, not a structured binding: the lambdas below capture them)
  const PairCrosses crosses = accurate_crosses(P, a, b);
  const Vec3 &n = crosses.n, &Pxa = crosses.Pxa, &Pxb = crosses.Pxb;
  const double nn = dot(n, n);
  if (!(nn >= kMinSin2 * A * B)) return false;
  const double La = std::sqrt(A), Lb = std::sqrt(B);
  const double limit = kMaxAmplification;
  const Vec3 an = abs(n);
  const double pn = dot(P, n);
  if (!accurate({pn, dot(abs(P), an)}, limit)) return false;
  const double Q0 = pn * pn / nn;
  // u* = (s*, t*), whose shadows hold the cancellation in the dot products
  const Sh sc{-dot(Pxb, n) / nn, dot(abs(Pxb), an) / nn};
  const Sh tc{-dot(Pxa, n) / nn, dot(abs(Pxa), an) / nn};
  // Edges: s = 1 and s = 0 run along -b in t; t = 1 and t = 0 run along a in s.
  const Vec3 mb = -b;
  const Edge e1 = edge_integrals(P + a, mb, Lb, -(Pxb + n));
  const Edge e2 = edge_integrals(P, mb, Lb, -Pxb);
  const Edge e3 = edge_integrals(P - b, a, La, Pxa + n);
  const Edge e4 = edge_integrals(P, a, La, Pxa);
  // v . n_e on the four edges
  const Sh c1{1.0 - sc.v, std::abs(1.0 - sc.v) + sc.s}, c2 = sc;
  const Sh c3{1.0 - tc.v, std::abs(1.0 - tc.v) + tc.s}, c4 = tc;
  const double iq = 1.0 / (2.0 * Q0);
  const Sh I_std{(c1.v * e1.k1 + c2.v * e2.k1 + c3.v * e3.k1 + c4.v * e4.k1) * iq,
                 (c1.s * e1.k1 + c2.s * e2.k1 + c3.s * e3.k1 + c4.s * e4.k1) * iq};
  const double iq4 = 0.5 * iq;  // 1 / (4 Q0)
  const Sh M00_std{(c1.v * e1.k2 + c2.v * e2.k2 + c3.v * e3.k2 + c4.v * e4.k2 + 2.0 * I_std.v) * iq4,
                   (c1.s * e1.k2 + c2.s * e2.k2 + c3.s * e3.k2 + c4.s * e4.k2 + 2.0 * I_std.s) * iq4};
  const double C = dot(a, b);
  // The gradient from I and M00 (below); false when an error bound rejects it.
  auto gradient = [&](const Sh& I, const Sh& M00) {
    return I.v > 0.0 && accurate(I, limit) &&  // also rejects inf and NaN
           gradient_from(a, b, A, B, C, n, nn, pn, sc, tc, e1, e2, e3, e4, I, M00, limit, out);
  };
  if (gradient(I_std, M00_std)) return true;
  // u* outside the square: the forms in q (edge_q_integrals), which do not divide by Q0.
  if (sc.v >= 0.0 && sc.v <= 1.0 && tc.v >= 0.0 && tc.v <= 1.0) return false;
  const Sh cs_[4] = {c1, c2, c3, c4};
  // s' = 1 - s*, -s* on s = 1, 0 and t' = 1 - t*, -t* on t = 1, 0; feet tau = t* + C s' / B
  // (resp. s* + C t' / A)
  const Sh sp[4] = {c1, {-c2.v, c2.s}, c3, {-c4.v, c4.s}};
  EdgeQ eq[4];
  for (int e = 0; e < 4; ++e) {
    const bool along_t = e < 2;  // edges s = const run in t
    const double L2 = along_t ? B : A;
    const Sh& base = along_t ? tc : sc;
    const Sh tau{base.v + C * sp[e].v / L2, base.s + std::abs(C / L2) * sp[e].s + std::abs(base.v + C * sp[e].v / L2)};
    const double H1 = sp[e].v * sp[e].v * nn / L2;
    const double H1_rel = sp[e].v != 0.0 ? 2.0 * sp[e].s / std::abs(sp[e].v) + 3.0 : 0.0;
    if (!edge_q_integrals(L2, tau, H1, H1_rel, Q0, eq[e])) return false;
  }
  Sh I_q{0.0, 0.0}, M00_q{0.0, 0.0};
  for (int e = 0; e < 4; ++e) {
    I_q.v -= 0.5 * cs_[e].v * eq[e].k1;
    I_q.s += 0.5 * (cs_[e].s + std::abs(cs_[e].v) * eq[e].rel) * eq[e].k1;
    M00_q.v -= 0.25 * cs_[e].v * eq[e].k2;
    M00_q.s += 0.25 * (cs_[e].s + std::abs(cs_[e].v) * eq[e].rel) * eq[e].k2;
  }
  auto better = [](const Sh& x, const Sh& y) { return x.s * std::abs(y.v) <= y.s * std::abs(x.v) ? x : y; };
  return gradient(better(I_q, I_std), better(M00_q, M00_std));
}

// The rest of closed_form(): the gradient of I from I, M00 and the edge integrals.
bool gradient_from(const Vec3& a, const Vec3& b, double A, double B, double C, const Vec3& n, double nn, double pn,
                   const Sh& sc, const Sh& tc, const Edge& e1, const Edge& e2, const Edge& e3, const Edge& e4,
                   const Sh& I, const Sh& M00, double limit, CylinderPairIntegral& out) {
  const double La = std::sqrt(A), Lb = std::sqrt(B);
  // M^-1 = [[B, C], [C, A]] / nn
  const double iss = B / nn, ist = C / nn, itt = A / nn, aist = std::abs(ist);
  // first moments about u*: V1 = -(1/4) M^-1 N2, N2 = (k2(s=1) - k2(s=0), k2(t=1) - k2(t=0))
  const Sh N2s{e1.k2 - e2.k2, e1.k2 + e2.k2}, N2t{e3.k2 - e4.k2, e3.k2 + e4.k2};
  const Sh V1s{-0.25 * (iss * N2s.v + ist * N2t.v), 0.25 * (iss * N2s.s + aist * N2t.s)};
  const Sh V1t{-0.25 * (ist * N2s.v + itt * N2t.v), 0.25 * (aist * N2s.s + itt * N2t.s)};
  const Sh m10{V1s.v + sc.v * M00.v, V1s.s + std::abs(sc.v) * M00.s + sc.s * M00.v};
  const Sh m01{V1t.v + tc.v * M00.v, V1t.s + std::abs(tc.v) * M00.s + tc.s * M00.v};
  // The gradient: dI/dP = -4 R0, dI/da = -4 Rs, dI/db = +4 Rt with R0 = int r Q^-3,
  // Rs = int s r Q^-3, Rt = int t r Q^-3 (r = P + s a - t b). Their components along a and
  // b follow from d_j(phi Q^-2) = (d_j phi) Q^-2 - 4 phi (M v)_j Q^-3 with (M v)_s = a.r,
  // (M v)_t = -b.r and phi = 1, s, t, i.e. from I and edge integrals alone (no M00, no
  // shift by u*):
  //   a.R0 = -(k2(s=1) - k2(s=0)) / 4          b.R0 = (k2(t=1) - k2(t=0)) / 4
  //   a.Rs = (I - k2(s=1)) / 4                 b.Rs = (w2(t=1) - w2(t=0)) / 4
  //   a.Rt = -(w2(s=1) - w2(s=0)) / 4          b.Rt = -(I - k2(t=1)) / 4
  // and along n from the moments, n.R = (P.n) m, whose error is thereby scaled by |P.n|,
  // small exactly when the moments are ill-conditioned (the lines nearly meet). Then
  // R = alpha a + beta b + gamma n with the Gram matrix [[A, C], [C, B]] (det = n.n).
  struct Comp {
    Sh ar, br, nr;
  };
  const Comp c0{{-0.25 * N2s.v, 0.25 * N2s.s}, {0.25 * N2t.v, 0.25 * N2t.s}, M00};
  const Comp cs{
      {0.25 * (I.v - e1.k2), 0.25 * (I.s + e1.k2)}, {0.25 * (e3.w2 - e4.w2), 0.25 * (e3.w2_sh + e4.w2_sh)}, m10};
  const Comp ct{
      {-0.25 * (e1.w2 - e2.w2), 0.25 * (e1.w2_sh + e2.w2_sh)}, {-0.25 * (I.v - e3.k2), 0.25 * (I.s + e3.k2)}, m01};
  const double apn = std::abs(pn), ln = std::sqrt(nn);
  auto vec = [&](const Comp& c, double& sh) {
    const double al = (B * c.ar.v - C * c.br.v) / nn, be = (A * c.br.v - C * c.ar.v) / nn;
    const double ga = pn * c.nr.v / nn;
    sh = (B * c.ar.s + std::abs(C) * c.br.s) / nn * La + (A * c.br.s + std::abs(C) * c.ar.s) / nn * Lb +
         apn * c.nr.s / nn * ln;
    return al * a + be * b + ga * n;
  };
  double sh0 = 0.0, shs = 0.0, sht = 0.0;
  const Vec3 R0 = vec(c0, sh0), Rs = vec(cs, shs), Rt = vec(ct, sht);
  if (!accurate({norm(R0), sh0}, limit) || !accurate({norm(Rs), shs}, limit) || !accurate({norm(Rt), sht}, limit))
    return false;
  out.dP = -4.0 * R0;
  out.da = -4.0 * Rs;
  out.db = 4.0 * Rt;
  out.I = I.v;
  out.panels = 0;
  out.closed_form = true;
  return true;
}

// ---- Tensor Gauss-Legendre rule for distant pairs ------------------------------------
//
// Two segments at least kTensorDistanceRatio times the longer one's length apart (segment
// distance d): for every real t the zeros of Q(s, t) in s lie at distance >= d / |a| from
// [0, 1], and those of the inner integral int Q^-k ds in t at distance >= d / |b|. A point at
// distance delta (in half-lengths of the interval) lies outside the Bernstein ellipse of
// parameter rho = delta + sqrt(delta^2 + 1), so n-point Gauss-Legendre converges like
// rho^-2n in each direction. The error of the tensor rule is at most the sum of the two
// one-dimensional ones (the s-rule at the real t nodes, the t-rule applied to the exact inner
// integral), so no joint complex (s, t) enters. n per direction is the smallest with
// rho^-2n <= kTensorRhoPower: five orders of magnitude below kCylinderPairRelTol, which
// covers the constant of the bound (the poles of Q^-3 are of third order, and the constant
// grows as they approach the interval: at 1/4 of the length apart the same rule errs by 2e-11,
// which is why the rule starts at 3/8); measured against the certified quadrature the results
// stay below 1e-12 (tests/sim/mechanics/terms/test_cylinder_pair_integral.cpp). These are the
// near-parallel pairs of bundles that the closed form refuses (their u* lies far outside the
// square): 14-27 nodes per direction against 40-60 outer nodes, each with an inner closed
// form, in the adaptive rule.
constexpr double kTensorDistanceRatio = kTensorRuleDistanceRatio;
constexpr double kTensorRhoPower = 1e-16;
constexpr int kMaxTensorNodes = 64;

struct TensorRules {
  // nodes and weights of the n-point rule on [0, 1], n = 1..kMaxTensorNodes
  std::array<std::array<double, kMaxTensorNodes>, kMaxTensorNodes + 1> s{}, w{};
};
const TensorRules& tensor_rules() {
  static const TensorRules rules = [] {
    TensorRules r;
    for (int n = 1; n <= kMaxTensorNodes; ++n) {
      gsl_integration_glfixed_table* t = gsl_integration_glfixed_table_alloc(static_cast<std::size_t>(n));
      for (int i = 0; i < n; ++i)
        gsl_integration_glfixed_point(0.0, 1.0, static_cast<std::size_t>(i), &r.s[n][i], &r.w[n][i], t);
      gsl_integration_glfixed_table_free(t);
    }
    return r;
  }();
  return rules;
}

// Nodes per direction for a segment of length L at distance d from the other one; 0 when
// the pair is too close for the rule (or the count would exceed kMaxTensorNodes).
int tensor_nodes(double d, double L) {
  if (!(d >= kTensorDistanceRatio * L) || !(L > 0.0)) return 0;
  const double delta = 2.0 * d / L, rho = delta + std::sqrt(delta * delta + 1.0);
  const int n = static_cast<int>(std::ceil(std::log(1.0 / kTensorRhoPower) / (2.0 * std::log(rho))));
  return n <= kMaxTensorNodes ? std::max(n, 2) : 0;
}

// The seven integrals of the quadrature (I, M00, M10, M20, M01, M11, M02) by the tensor rule.
std::array<double, 7> tensor_integrals(const Vec3& P, const Vec3& a, const Vec3& b, int ns, int nt) {
  const TensorRules& r = tensor_rules();
  const auto &ss = r.s[ns], &ws = r.w[ns], &st = r.s[nt], &wt = r.w[nt];
  std::array<double, 7> v{};
  for (int j = 0; j < nt; ++j) {
    const double t = st[j];
    const Vec3 base = P - t * b;
    double k2 = 0.0, k3 = 0.0, s3 = 0.0, t3 = 0.0;
    for (int i = 0; i < ns; ++i) {
      const double s = ss[i];
      const double vx = base.x + s * a.x, vy = base.y + s * a.y, vz = base.z + s * a.z;
      const double iq = 1.0 / (vx * vx + vy * vy + vz * vz);
      const double w2 = ws[i] * iq * iq, w3 = w2 * iq;
      k2 += w2;
      k3 += w3;
      s3 += w3 * s;
      t3 += w3 * s * s;
    }
    const double w = wt[j];
    v[0] += w * k2;
    v[1] += w * k3;
    v[2] += w * s3;
    v[3] += w * t3;
    v[4] += w * t * k3;
    v[5] += w * t * s3;
    v[6] += w * t * t * k3;
  }
  return v;
}

// I and the six moments (I, M00, M10, M20, M01, M11, M02) into out, and the gradient of I
// from them by the chain rule through Q = |P + s a - t b|^2 (dQ^-2 = -2 Q^-3 dQ).
void set_from_moments(const std::array<double, 7>& v, const Vec3& P, const Vec3& a, const Vec3& b,
                      CylinderPairIntegral& out) {
  out.I = v[0];
  out.m00 = v[1];
  out.m10 = v[2];
  out.m20 = v[3];
  out.m01 = v[4];
  out.m11 = v[5];
  out.m02 = v[6];
  out.dP = -4.0 * (out.m00 * P + out.m10 * a - out.m01 * b);
  out.da = -4.0 * (out.m10 * P + out.m20 * a - out.m11 * b);
  out.db = 4.0 * (out.m01 * P + out.m11 * a - out.m02 * b);
}

// I, the moments and the gradient by the tensor rule when the pair is distant enough; false
// otherwise.
bool tensor_rule(const Vec3& P, const Vec3& a, const Vec3& b, CylinderPairIntegral& out) {
  const double d = segment_distance(P, a, Vec3{0.0, 0.0, 0.0}, b);
  const int ns = tensor_nodes(d, norm(a)), nt = tensor_nodes(d, norm(b));
  if (ns == 0 || nt == 0) return false;
  set_from_moments(tensor_integrals(P, a, b, ns, nt), P, a, b, out);
  out.tensor_nodes = ns * nt;
  return true;
}

}  // namespace

CylinderPairIntegral cylinder_pair_integral(const Vec3& P, const Vec3& a, const Vec3& b, bool with_moments) {
  CylinderPairIntegral out;
  // The choice of method must not depend on whether moments are wanted (the energy alone
  // and the energy with its gradient have to be the same function), so the acceptance test
  // always covers the gradient.
  if (!closed_form(P, a, b, out)) {
    out = CylinderPairIntegral{};
    // The adaptive rule refines until I and the moments all meet the tolerance; with I alone
    // it would stop elsewhere and give a different last digit, so it always runs with the
    // moments: I is then the same number whether or not the gradient is wanted.
    if (!tensor_rule(P, a, b, out)) out = cylinder_pair_integral_quadrature(P, a, b, true);
  }
  if (!with_moments) out.dP = out.da = out.db = Vec3{};
  return out;
}

CylinderPairIntegral cylinder_pair_integral_quadrature(const Vec3& P, const Vec3& a, const Vec3& b, bool with_moments) {
  CylinderPairIntegral out;
  if (with_moments) {
    set_from_moments(adaptive<7>(P, a, b, out.panels), P, a, b, out);
  } else {
    out.I = adaptive<1>(P, a, b, out.panels)[0];
  }
  return out;
}

}  // namespace cytoquake::sim
