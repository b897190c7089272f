#pragma once
// Nonlinear conjugate-gradient minimisation, generic over an objective (value + gradient)
// and a preconditioner.
//
// Method: Polak-Ribiere+ conjugate gradient, beta = max(0, g1.(g1 - g0) / g0.g0), with a
// line search satisfying the strong Wolfe conditions (c1 = 1e-4, c2 = 0.4; below the 1/2
// under which N&W Lemma 5.6 guarantees descent directions for Fletcher-Reeves, the
// restarts below guard PR+, and measured in docs/performance.md): bracketing
// and zoom with safeguarded cubic interpolation, Nocedal & Wright, Numerical Optimization,
// 2nd ed., Algorithms 3.5/3.6 and eq. (5.44). Restarts along steepest descent when the new
// direction is not a descent direction, when consecutive gradients are far from orthogonal
// (Powell: |g1.g0| >= 0.1 |g1|^2), and after a failed line search. Every accepted step
// satisfies the sufficient-decrease (Armijo) condition, so the objective never increases.
//
// Preconditioned (minimize_pcg): the same with z = M^-1 g in place of g, as in N&W Sec. 5.2
// (preconditioning of nonlinear CG): d = -z1 + beta d, beta = max(0, g1.(z1 - z0) /
// g0.z0), Powell's test on g1.z0 against g1.z1, restarts along -z. M may be rebuilt at the
// current point after an accepted step (refresh); the next direction is then -z1 (beta = 0,
// the old z0 belongs to another M). With a Hessian-like M the directions are Newton-like
// and c2 = 0.9 is used, the value N&W (Sec. 3.1) give for Newton and quasi-Newton methods
// (measured against 0.4 and 0.7 in docs/performance.md).
//
// First trial step of each line search: alpha0 = alpha_prev (g_prev.d_prev) / (g.d) (N&W
// eq. 3.60, the previous first-order change), capped so that no bead moves more than
// max_initial_displacement; the cap alone on the first iteration, unless a MinimizeCarry
// brings the previous change from an earlier run.
//
// Coordinates are grouped in consecutive triples (beads). The run stops when the largest
// triple norm of the gradient (the largest bead force) is at most the force tolerance,
// when the iteration cap is reached, or when no step along steepest descent gives a
// decrease that round-off can resolve. The reported reason is checked at the returned
// point: force_tolerance is never reported for a point that does not meet it.
#include <algorithm>
#include <array>
#include <cmath>
#include <concepts>
#include <cstdint>
#include <functional>
#include <limits>
#include <span>
#include <stdexcept>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "sim/core/vec3.hpp"
#include "sim/minimize/minimizer_params.hpp"

namespace cytoquake::sim {

/// Interrupted: the caller's MinimizerHooks::interrupt asked to stop (used by sim::minimize
/// internally, which never returns it; see force_field.hpp).
enum class StopReason { ForceTolerance, MaxIterations, LineSearchFailed, Interrupted };
std::string_view to_string(StopReason r);

struct MinimizeResult {
  StopReason reason = StopReason::MaxIterations;
  std::int64_t iterations = 0;   ///< line searches performed (accepted steps)
  std::int64_t evaluations = 0;  ///< objective evaluations
  double initial_value = 0.0;
  double final_value = 0.0;
  double max_force = 0.0;  ///< largest gradient triple norm at the returned point
};

/// double f(std::span<const double> x, std::span<double> grad): returns the value, writes the gradient.
template <class F>
concept Objective = requires(F f, std::span<const double> x, std::span<double> g) {
  { f(x, g) } -> std::convertible_to<double>;
};

namespace detail {
inline double dotp(std::span<const double> a, std::span<const double> b) {
  double s = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) s += a[i] * b[i];
  return s;
}
// Minimiser of the cubic interpolating phi and phi' at a and b, or NaN.
inline double cubic_min(double a, double fa, double da, double b, double fb, double db) {
  const double d1 = da + db - 3.0 * (fa - fb) / (a - b);
  const double disc = d1 * d1 - da * db;
  if (!(disc >= 0.0)) return std::numeric_limits<double>::quiet_NaN();
  const double d2 = std::copysign(std::sqrt(disc), b - a);
  const double den = db - da + 2.0 * d2;
  if (den == 0.0) return std::numeric_limits<double>::quiet_NaN();
  return b - (b - a) * (db + d2 - d1) / den;
}
}  // namespace detail

struct MinimizerHooks {
  /// Called after every accepted step with (iteration, value, max force).
  std::function<void(std::int64_t, double, double)> on_iteration;
  /// Called with the new point after every accepted step that leaves the force tolerance
  /// unmet; returning true ends the run there with StopReason::Interrupted.
  std::function<bool(std::span<const double>)> interrupt;
};

/// What a caller knows when it continues a minimisation with a nearby objective (the same
/// function re-linearised in places, sim::minimize): passed in, it saves the first
/// evaluation and seeds the first trial step; on return it holds the same about the returned
/// point. An empty `gradient` on entry means nothing is known.
struct MinimizeCarry {
  double value = 0.0;             ///< f at x
  std::vector<double> gradient;   ///< grad f at x (x.size() entries), or empty
  double previous_decrease = 0.0; ///< alpha (grad f . d) of the last accepted step (< 0), or 0
  /// The iteration's vectors, kept between calls so that a caller running many short
  /// minimisations does not allocate and zero them each time (every entry is written before
  /// it is read, so their contents on entry do not matter).
  std::array<std::vector<double>, 9> workspace;
};

/// M = I: plain conjugate gradients.
struct IdentityPreconditioner {
  void apply(std::span<const double> g, std::span<double> z) const { std::copy(g.begin(), g.end(), z.begin()); }
  bool refresh(std::span<const double>, std::int64_t) { return false; }
};

/// apply: z = M^-1 g (M symmetric positive definite). refresh(x, iteration): called after
/// every accepted step that leaves the force tolerance unmet (a converged point needs no
/// next direction); may rebuild M at x and then returns true.
template <class P>
concept Preconditioner = requires(P p, const P cp, std::span<const double> x, std::span<double> z, std::int64_t it) {
  cp.apply(x, z);
  { p.refresh(x, it) } -> std::convertible_to<bool>;
};

template <Objective F, Preconditioner P>
MinimizeResult minimize_pcg(F&& f, std::span<double> x, const MinimizerParams& params, P& precond,
                            const MinimizerHooks& hooks = {}, MinimizeCarry* carry = nullptr) {
  params.validate();
  using detail::dotp;
  constexpr double c1 = 1e-4;
  constexpr double c2 = std::is_same_v<P, IdentityPreconditioner> ? 0.4 : 0.9;
  constexpr double kPowell = 0.1;
  constexpr double kExpand = 2.0;  // bracketing growth factor
  constexpr int kMaxBracket = 60;
  constexpr int kMaxZoom = 60;
  constexpr double kEps = std::numeric_limits<double>::epsilon();
  constexpr double kUndefined = std::numeric_limits<double>::max();  // value of a non-finite trial

  const std::size_t n = x.size();
  // best_x, best_g: the best trial of the current line search, swapped with xt, gt (no copies).
  std::array<std::vector<double>, 9> local;
  auto& ws = carry != nullptr ? carry->workspace : local;
  for (auto& v : ws) v.resize(n);
  auto &g = ws[0], &gnew = ws[1], &d = ws[2], &xt = ws[3], &gt = ws[4], &z = ws[5], &znew = ws[6], &best_x = ws[7],
       &best_g = ws[8];
  MinimizeResult res;
  double fx = 0.0;
  if (carry != nullptr && !carry->gradient.empty()) {
    if (carry->gradient.size() != n) throw std::invalid_argument("minimize_cg: the carried gradient has the wrong size");
    fx = carry->value;
    std::copy(carry->gradient.begin(), carry->gradient.end(), g.begin());
  } else {
    fx = f(std::span<const double>(x), std::span<double>(g));
    ++res.evaluations;
  }
  if (!std::isfinite(fx)) throw std::invalid_argument("minimize_cg: the objective is not finite at the start");
  res.initial_value = fx;
  double fmax = max_bead_norm(g);
  precond.apply(g, z);
  for (std::size_t i = 0; i < n; ++i) d[i] = -z[i];
  bool steepest = true;
  double prev_decrease = carry != nullptr ? std::min(carry->previous_decrease, 0.0) : 0.0;  // alpha (g . d)
  // Every return: the reason and the point's value and largest force (and the carry).
  auto done = [&](StopReason reason, const std::vector<double>& gx) {
    res.reason = reason;
    res.final_value = fx;
    res.max_force = fmax;
    if (carry != nullptr) {
      carry->value = fx;
      carry->gradient.assign(gx.begin(), gx.end());
      carry->previous_decrease = prev_decrease;
    }
    return res;
  };

  // phi(alpha) = f(x + alpha d): evaluates into xt/gt, returns value, sets slope.
  auto phi = [&](double alpha, double& slope) {
    for (std::size_t i = 0; i < n; ++i) xt[i] = x[i] + alpha * d[i];
    const double v = f(std::span<const double>(xt), std::span<double>(gt));
    ++res.evaluations;
    slope = dotp(gt, d);
    return v;
  };

  while (fmax > params.force_tolerance) {
    if (res.iterations >= params.max_iterations) return done(StopReason::MaxIterations, g);
    const double slope0 = dotp(g, d);
    const double dmax = max_bead_norm(d);
    double alpha = params.max_initial_displacement / dmax;
    if (prev_decrease < 0.0) alpha = std::min(alpha, prev_decrease / slope0);
    // The smallest step that still changes x in floating point.
    double xmax = 0.0;
    for (double v : x) xmax = std::max(xmax, std::abs(v));
    const double alpha_min = kEps * std::max(xmax, 1.0) / dmax;

    // Strong Wolfe line search. `lo` always satisfies sufficient decrease (or is alpha = 0).
    struct Trial {
      double alpha, value, slope;
    };
    Trial lo{0.0, fx, slope0}, hi{0.0, 0.0, 0.0};
    bool found = false, bracketed = false;
    double best_alpha = 0.0, best_f = fx;  // best sufficient-decrease point seen
    // Evaluates phi at a; a non-finite value (e.g. overlapping cylinders) counts as too high.
    auto trial = [&](double a) {
      double slope = 0.0;
      const double v = phi(a, slope);
      if (!std::isfinite(v) || !std::isfinite(slope)) return Trial{a, kUndefined, 0.0};
      return Trial{a, v, slope};
    };
    auto sufficient = [&](const Trial& t) { return t.value <= fx + c1 * t.alpha * slope0 && t.value < lo.value; };
    auto remember = [&](const Trial& t) {
      if (t.value < best_f) {
        best_f = t.value;
        best_alpha = t.alpha;
        std::swap(best_x, xt);  // phi writes every entry of xt and gt at the next trial
        std::swap(best_g, gt);
      }
    };
    auto curvature_ok = [&](const Trial& t) { return std::abs(t.slope) <= -c2 * slope0; };
    // Bracketing phase (N&W Algorithm 3.5).
    for (int it = 0; it < kMaxBracket; ++it) {
      const Trial t = trial(alpha);
      if (!sufficient(t)) {
        hi = t;
        bracketed = true;
        break;
      }
      remember(t);
      if (curvature_ok(t)) {
        found = true;
        break;
      }
      if (t.slope >= 0.0) {
        hi = lo;
        lo = t;
        bracketed = true;
        break;
      }
      lo = t;
      alpha *= kExpand;
    }
    // Zoom phase (N&W Algorithm 3.6) with safeguarded cubic interpolation.
    if (!found && bracketed) {
      for (int it = 0; it < kMaxZoom; ++it) {
        const double width = std::abs(hi.alpha - lo.alpha);
        if (width < alpha_min) break;
        // Beyond hi the objective is undefined (overlapping cylinders, or outside the domain
        // of a model): zooming would only creep towards that boundary, so a step that
        // already gives sufficient decrease is taken.
        if (hi.value == kUndefined && lo.alpha > 0.0) break;
        double a = detail::cubic_min(lo.alpha, lo.value, lo.slope, hi.alpha, hi.value, hi.slope);
        const double a_lo = std::min(lo.alpha, hi.alpha) + 0.1 * width;
        const double a_hi = std::max(lo.alpha, hi.alpha) - 0.1 * width;
        if (!std::isfinite(a) || a < a_lo || a > a_hi) a = 0.5 * (lo.alpha + hi.alpha);
        const Trial t = trial(a);
        if (!sufficient(t)) {
          hi = t;
          continue;
        }
        remember(t);
        if (curvature_ok(t)) {
          found = true;
          break;
        }
        if (t.slope * (hi.alpha - lo.alpha) >= 0.0) hi = lo;
        lo = t;
      }
    }
    if (!found && best_alpha > 0.0) found = true;  // curvature condition unmet, decrease achieved
    if (!found) {
      if (steepest) return done(StopReason::LineSearchFailed, g);
      // Retry along (preconditioned) steepest descent before giving up.
      for (std::size_t i = 0; i < n; ++i) d[i] = -z[i];
      steepest = true;
      continue;
    }
    // Accept the best sufficient-decrease point found.
    std::copy(best_x.begin(), best_x.end(), x.begin());
    std::swap(gnew, best_g);
    fx = best_f;
    fmax = max_bead_norm(gnew);
    ++res.iterations;
    if (hooks.on_iteration) hooks.on_iteration(res.iterations, fx, fmax);
    prev_decrease = best_alpha * slope0;
    if (fmax <= params.force_tolerance) return done(StopReason::ForceTolerance, gnew);  // no next direction needed
    if (hooks.interrupt && hooks.interrupt(std::span<const double>(x))) return done(StopReason::Interrupted, gnew);

    // Polak-Ribiere+ update with restarts.
    const bool rebuilt = precond.refresh(std::span<const double>(x), res.iterations);
    precond.apply(gnew, znew);
    const double gg = dotp(g, z);
    const double g1g1 = dotp(gnew, znew);
    const double g1g0 = dotp(gnew, z);
    double beta = gg > 0.0 ? std::max(0.0, (g1g1 - g1g0) / gg) : 0.0;
    if (std::abs(g1g0) >= kPowell * g1g1 || rebuilt) beta = 0.0;
    for (std::size_t i = 0; i < n; ++i) d[i] = -znew[i] + beta * d[i];
    if (dotp(gnew, d) >= 0.0) {
      for (std::size_t i = 0; i < n; ++i) d[i] = -znew[i];
      beta = 0.0;
    }
    steepest = beta == 0.0;
    std::swap(g, gnew);
    std::swap(z, znew);
  }
  return done(StopReason::ForceTolerance, g);
}

template <Objective F>
MinimizeResult minimize_cg(F&& f, std::span<double> x, const MinimizerParams& params,
                           const MinimizerHooks& hooks = {}, MinimizeCarry* carry = nullptr) {
  IdentityPreconditioner identity;
  return minimize_pcg(std::forward<F>(f), x, params, identity, hooks, carry);
}

}  // namespace cytoquake::sim
