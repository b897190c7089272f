// The generic conjugate-gradient minimiser (sim/minimize/minimizer.hpp) on quadratics and on a
// network's energy: tolerance, honest stop reasons, monotone decrease, hooks, carry, first
// trial steps, preconditioning.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include "io/network_json.hpp"
#include "sim/minimize/curvature_preconditioner.hpp"
#include "sim/mechanics/force_field.hpp"
#include "sim/minimize/energy_minimizer.hpp"
#include "sim/minimize/minimizer.hpp"
#include "support/networks.hpp"

using namespace cytoquake;
using namespace cytoquake::sim;

namespace {

EnergyObjective objective(ForceField& ff) { return EnergyObjective(ff); }

using cqtest::perturbed_network50;

// U = sum_i c_i x_i^2 / 2 with c_i from 1 to 10^decades (log-spaced); minimum at 0.
auto anisotropic_quadratic(std::size_t n, double decades) {
  return [n, decades](std::span<const double> x, std::span<double> g) {
    double u = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const double c = std::pow(10.0, decades * static_cast<double>(i) / static_cast<double>(n - 1));
      u += 0.5 * c * x[i] * x[i];
      g[i] = c * x[i];
    }
    return u;
  };
}

// Hooks that stop a run at the k-th accepted step short of the tolerance; `calls` counts the
// hook's calls and `seen` (if given) keeps the last point it was shown.
MinimizerHooks stop_at(int k, int& calls, std::vector<double>* seen = nullptr) {
  MinimizerHooks hooks;
  hooks.interrupt = [k, &calls, seen](std::span<const double> xi) {
    if (seen != nullptr) seen->assign(xi.begin(), xi.end());
    return ++calls == k;
  };
  return hooks;
}

}  // namespace

TEST(Minimizer, AnisotropicQuadraticConverges) {
  // U = sum_i c_i x_i^2 / 2 with condition number 1e4; minimum at 0.
  const std::size_t n = 30;
  const auto f = anisotropic_quadratic(n, 4.0);
  std::vector<double> x(n, 1.0);
  MinimizerParams p;
  p.force_tolerance = 1e-8;
  const auto r = minimize_cg(f, std::span<double>(x), p);
  EXPECT_EQ(r.reason, StopReason::ForceTolerance);
  EXPECT_LE(r.max_force, 1e-8);
  for (double v : x) EXPECT_NEAR(v, 0.0, 1e-7);
}

TEST(Minimizer, PerturbedNetworkReachesToleranceMonotonically) {
  const Network net = perturbed_network50(42, 2.0);
  ForceField ff(net, {});
  auto x = net.positions();
  std::vector<double> energies;
  MinimizerHooks hooks;
  hooks.on_iteration = [&](std::int64_t, double u, double) { energies.push_back(u); };
  const auto r = minimize_cg(objective(ff), std::span<double>(x), MinimizerParams{}, hooks);
  EXPECT_EQ(r.reason, StopReason::ForceTolerance);
  EXPECT_LE(r.max_force, 1.0);
  ASSERT_FALSE(energies.empty());
  EXPECT_LE(energies.front(), r.initial_value);
  for (std::size_t i = 1; i < energies.size(); ++i) ASSERT_LE(energies[i], energies[i - 1]) << "iteration " << i;
  // The reported state is the real one: recompute the largest force at the returned positions.
  std::vector<double> f(x.size());
  const double u = ff.energy_and_forces(x, f);
  EXPECT_DOUBLE_EQ(u, r.final_value);
  EXPECT_DOUBLE_EQ(max_bead_norm(f), r.max_force);
  EXPECT_LE(max_bead_norm(f), 1.0);
}

TEST(Minimizer, UnreachableToleranceStopsHonestly) {
  const Network net = perturbed_network50(9, 1.0);
  ForceField ff(net, {});
  auto x = net.positions();
  MinimizerParams p;
  p.force_tolerance = 1e-13;  // below what round-off in a 1e4 pN nm energy allows
  p.max_iterations = 3000;
  const auto r = minimize_cg(objective(ff), std::span<double>(x), p);
  EXPECT_NE(r.reason, StopReason::ForceTolerance);
  EXPECT_TRUE(r.reason == StopReason::MaxIterations || r.reason == StopReason::LineSearchFailed);
  EXPECT_GT(r.max_force, p.force_tolerance);
}

TEST(Minimizer, AlreadyConvergedDoesNothing) {
  auto f = [](std::span<const double> x, std::span<double> g) {
    for (std::size_t i = 0; i < x.size(); ++i) g[i] = 0.1 * x[i];
    return 0.0;
  };
  std::vector<double> x{0.1, 0.2, 0.3};
  const auto r = minimize_cg(f, std::span<double>(x), MinimizerParams{});
  EXPECT_EQ(r.reason, StopReason::ForceTolerance);
  EXPECT_EQ(r.iterations, 0);
}

TEST(Minimizer, NonFiniteTrialPointsAreBackedOffFrom) {
  // A barrier at x = 1: the first trial steps land beyond it (infinite value); the line
  // search must shrink the step and still converge to the minimum at x = 0.9.
  auto f = [](std::span<const double> x, std::span<double> g) {
    if (x[0] >= 1.0) return std::numeric_limits<double>::infinity();
    const double d = x[0] - 0.9;
    g[0] = 2e3 * d;
    g[1] = g[2] = 0.0;
    return 1e3 * d * d;
  };
  std::vector<double> x{0.0, 0.0, 0.0};
  MinimizerParams p;
  p.max_initial_displacement = 50.0;
  p.force_tolerance = 1e-6;
  const auto r = minimize_cg(f, std::span<double>(x), p);
  EXPECT_EQ(r.reason, StopReason::ForceTolerance);
  EXPECT_NEAR(x[0], 0.9, 1e-9);
}

TEST(Minimizer, NonFiniteStartIsAnError) {
  auto f = [](std::span<const double>, std::span<double> g) {
    g[0] = 0.0;
    return std::numeric_limits<double>::quiet_NaN();
  };
  std::vector<double> x{0.0, 0.0, 0.0};
  EXPECT_THROW(minimize_cg(f, std::span<double>(x), MinimizerParams{}), std::invalid_argument);
}

TEST(Minimizer, StopReasonNames) {
  EXPECT_EQ(to_string(StopReason::ForceTolerance), "force_tolerance");
  EXPECT_EQ(to_string(StopReason::MaxIterations), "max_iterations");
  EXPECT_EQ(to_string(StopReason::LineSearchFailed), "line_search_failed");
  EXPECT_EQ(to_string(StopReason::Interrupted), "interrupted");
}

TEST(Minimizer, InterruptHookStopsAfterTheStepItIsShown) {
  // Ill-conditioned so that it takes many steps; the hook sees each accepted point and stops
  // the run at the third.
  const std::size_t n = 20;
  const auto f = anisotropic_quadratic(n, 3.0);
  std::vector<double> x(n, 1.0);
  MinimizerParams p;
  p.force_tolerance = 1e-10;
  int calls = 0;
  std::vector<double> seen;
  const auto r = minimize_cg(f, std::span<double>(x), p, stop_at(3, calls, &seen));
  EXPECT_EQ(r.reason, StopReason::Interrupted);
  EXPECT_EQ(r.iterations, 3);
  EXPECT_EQ(calls, 3);
  EXPECT_EQ(seen, x);  // the run stops at the point the hook was shown
  EXPECT_GT(r.max_force, p.force_tolerance);
  std::vector<double> g(n);
  EXPECT_DOUBLE_EQ(r.final_value, f(x, g));
}

TEST(Minimizer, CarryContinuesARunWithoutItsFirstEvaluation) {
  // A run stopped by the interrupt hook leaves the value and gradient of its last point and
  // its last step's first-order change in the carry; a run continued with it skips the first
  // evaluation and otherwise takes exactly the steps of one given only the step change.
  const std::size_t n = 30;
  const auto f = anisotropic_quadratic(n, 3.0);
  std::vector<double> x(n, 1.0);
  MinimizerParams p;
  p.force_tolerance = 1e-9;
  int calls = 0;
  MinimizeCarry carry;
  const auto r1 = minimize_cg(f, std::span<double>(x), p, stop_at(3, calls), &carry);
  ASSERT_EQ(r1.reason, StopReason::Interrupted);
  std::vector<double> g(n);
  EXPECT_EQ(carry.value, f(x, g));
  EXPECT_EQ(carry.gradient, g);
  EXPECT_LT(carry.previous_decrease, 0.0);
  auto y = x;
  MinimizeCarry step_only;
  step_only.previous_decrease = carry.previous_decrease;
  const auto with = minimize_cg(f, std::span<double>(x), p, {}, &carry);
  const auto without = minimize_cg(f, std::span<double>(y), p, {}, &step_only);
  EXPECT_EQ(with.reason, StopReason::ForceTolerance);
  EXPECT_EQ(with.iterations, without.iterations);
  EXPECT_EQ(with.evaluations + 1, without.evaluations);
  EXPECT_EQ(x, y);
  EXPECT_EQ(carry.gradient, step_only.gradient);
  // A carried gradient of the wrong size is an error, not a silent restart.
  MinimizeCarry bad;
  bad.gradient.assign(n + 1, 0.0);
  EXPECT_THROW(minimize_cg(f, std::span<double>(y), p, {}, &bad), std::invalid_argument);
}

TEST(Minimizer, FirstTrialOfEveryLineSearchRespectsTheDisplacementCap) {
  // max_initial_displacement is the largest bead move of a line search's first trial step.
  // Record every evaluated point; after each accepted step (hook), the next evaluation is the
  // next line search's first trial, and it may move no bead further than the cap from the
  // accepted point (the last evaluated point with the accepted value).
  const Network net = perturbed_network50(7, 2.0);
  ForceField ff(net, {});
  auto x = net.positions();
  MinimizerParams p;
  p.max_initial_displacement = 0.05;  // nm: well below the steps the network would take
  std::vector<std::vector<double>> points;
  std::vector<double> values;
  const EnergyObjective energy(ff);
  auto f = [&](std::span<const double> y, std::span<double> g) {
    const double u = energy(y, g);
    points.emplace_back(y.begin(), y.end());
    values.push_back(u);
    return u;
  };
  std::vector<std::size_t> accepted_at;  // index of the first evaluation after each acceptance
  MinimizerHooks hooks;
  hooks.on_iteration = [&](std::int64_t, double u, double) {
    for (std::size_t k = values.size(); k-- > 0;)
      if (values[k] == u) {
        accepted_at.push_back(k);
        break;
      }
  };
  const auto r = minimize_cg(f, std::span<double>(x), p, hooks);
  ASSERT_EQ(r.reason, StopReason::ForceTolerance);
  ASSERT_GT(accepted_at.size(), 5u);
  std::size_t checked = 0;
  for (std::size_t k : accepted_at) {
    if (k + 1 >= points.size()) continue;
    const auto& a = points[k];
    const auto& t = points[k + 1];
    double dmax = 0.0;
    for (std::size_t i = 0; i < a.size(); i += 3)
      dmax = std::max(dmax, std::hypot(t[i] - a[i], t[i + 1] - a[i + 1], t[i + 2] - a[i + 2]));
    EXPECT_LE(dmax, p.max_initial_displacement * (1.0 + 1e-9)) << "line search after evaluation " << k;
    ++checked;
  }
  EXPECT_GT(checked, 5u);
}

namespace {

// U = sum_i c_i x_i^2 / 2 with condition number 1e4, and M = diag(c) (the exact Hessian).
struct DiagonalQuadratic {
  std::size_t n = 30;
  double c(std::size_t i) const { return std::pow(10.0, 4.0 * static_cast<double>(i) / static_cast<double>(n - 1)); }
  double operator()(std::span<const double> x, std::span<double> g) const {
    double u = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      u += 0.5 * c(i) * x[i] * x[i];
      g[i] = c(i) * x[i];
    }
    return u;
  }
};

struct DiagonalPreconditioner {
  const DiagonalQuadratic* q;
  std::int64_t refresh_calls = 0, rebuild_every = 0;
  void apply(std::span<const double> g, std::span<double> z) const {
    for (std::size_t i = 0; i < g.size(); ++i) z[i] = g[i] / q->c(i);
  }
  bool refresh(std::span<const double>, std::int64_t iteration) {
    ++refresh_calls;
    return rebuild_every > 0 && iteration % rebuild_every == 0;
  }
};

}  // namespace

TEST(Minimizer, ExactPreconditionerSolvesAQuadraticInOneStep) {
  const DiagonalQuadratic q;
  std::vector<double> x(q.n, 1.0), y(q.n, 1.0);
  MinimizerParams p;
  p.force_tolerance = 1e-8;
  p.max_initial_displacement = 10.0;  // the Newton step moves no coordinate more than 1
  DiagonalPreconditioner m{&q};
  const auto r = minimize_pcg(q, std::span<double>(x), p, m);
  EXPECT_EQ(r.reason, StopReason::ForceTolerance);
  EXPECT_EQ(r.iterations, 1);
  EXPECT_EQ(m.refresh_calls, 0);  // the one step converged: no next direction is needed
  for (double v : x) EXPECT_NEAR(v, 0.0, 1e-9);
  // Plain CG needs many more on the same problem.
  const auto plain = minimize_cg(q, std::span<double>(y), p);
  EXPECT_EQ(plain.reason, StopReason::ForceTolerance);
  EXPECT_GT(plain.iterations, 5);
}

TEST(Minimizer, PreconditionerRebuildsAreCalledAfterEveryStep) {
  // An M that reports a rebuild every second step: the restarts must not stop convergence,
  // and refresh is offered after every accepted step short of the tolerance.
  const DiagonalQuadratic q;
  std::vector<double> x(q.n, 1.0);
  MinimizerParams p;
  p.force_tolerance = 1e-6;
  DiagonalPreconditioner m{&q, 0, 2};
  const auto r = minimize_pcg(q, std::span<double>(x), p, m);
  EXPECT_EQ(r.reason, StopReason::ForceTolerance);
  EXPECT_EQ(m.refresh_calls, r.iterations - 1);  // every step but the converged last one
  EXPECT_LE(r.max_force, 1e-6);
}
