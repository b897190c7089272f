// The curvature preconditioner: PSD element curvatures make a definite M; without cross-links
// it is block-diagonal by filament; rebuilds follow the schedule; PCG on a network converges
// monotonically.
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

using cqtest::perturbed_network50;

TEST(Minimizer, CurvaturePreconditionedNetworkReachesToleranceMonotonically) {
  const Network net = perturbed_network50(42, 2.0);
  ForceField ff(net, {});
  auto x = net.positions();
  auto y = x;
  MinimizerParams p;
  p.preconditioner_refresh = 3;
  p.far_pair_distance = 0.0;  // one objective throughout (the model's value jumps when re-linearised)
  std::vector<double> energies;
  MinimizerHooks hooks;
  hooks.on_iteration = [&](std::int64_t, double u, double) { energies.push_back(u); };
  const auto r = minimize(ff, std::span<double>(x), p, hooks);
  EXPECT_EQ(r.reason, StopReason::ForceTolerance);
  for (std::size_t i = 1; i < energies.size(); ++i) ASSERT_LE(energies[i], energies[i - 1]) << "iteration " << i;
  std::vector<double> f(x.size());
  const double u = ff.energy_and_forces(x, f);
  EXPECT_DOUBLE_EQ(u, r.final_value);
  EXPECT_LE(max_bead_norm(f), p.force_tolerance);
  // The point of the preconditioner: far fewer evaluations than plain CG from the same start.
  p.preconditioner_refresh = 0;
  const auto plain = minimize(ff, std::span<double>(y), p);
  EXPECT_EQ(plain.reason, StopReason::ForceTolerance);
  EXPECT_LT(2 * r.evaluations, plain.evaluations);
  // And it relaxes the soft modes that plain CG leaves strained under the same force
  // tolerance (here 66 against 754 pN nm; docs/performance.md).
  EXPECT_LT(r.final_value, plain.final_value);
}

TEST(Minimizer, PreconditionerWithoutCrossLinksKeepsFilamentsApart) {
  // Without cross-links M is block-diagonal by filament: M^-1 of a vector on one filament's
  // beads is zero on every other bead; with them, the filament's linkers and motors spread
  // it. Both make the minimisation converge.
  const Network net = perturbed_network50(5, 1.0);
  ASSERT_FALSE(net.linkers.empty());
  const ForceField ff(net, {});
  const auto x = net.positions();
  const std::size_t f = net.linkers.front().a.filament;
  const auto beads = ff.bead_filaments();
  std::vector<double> g(x.size(), 0.0), z(x.size());
  for (std::size_t b = 0; b < beads.size(); ++b)
    if (beads[b] == f) g[3 * b] = g[3 * b + 1] = 1.0;
  for (const bool cross : {false, true}) {
    CurvaturePreconditioner m(ff, x, 4, cross);
    m.apply(g, z);
    double inside = 0.0, outside = 0.0;
    for (std::size_t b = 0; b < beads.size(); ++b)
      for (int c = 0; c < 3; ++c) (beads[b] == f ? inside : outside) += std::abs(z[3 * b + c]);
    EXPECT_GT(inside, 0.0) << cross;
    if (cross) EXPECT_GT(outside, 1e-6 * inside);
    else EXPECT_EQ(outside, 0.0);
    ForceField ff2(net, {});
    auto y = net.positions();
    MinimizerParams p;
    p.preconditioner_cross_links = cross;
    const auto r = minimize(ff2, std::span<double>(y), p);
    EXPECT_EQ(r.reason, StopReason::ForceTolerance) << cross;
  }
}

TEST(Minimizer, CurvaturePreconditionerRebuildsOnSchedule) {
  const Network net = perturbed_network50(3, 1.0);
  const ForceField ff(net, {});
  const auto x = net.positions();
  EXPECT_THROW(CurvaturePreconditioner(ff, x, 0), std::invalid_argument);
  CurvaturePreconditioner m(ff, x, 4);
  EXPECT_EQ(m.builds(), 1);
  for (std::int64_t it = 1; it <= 12; ++it) EXPECT_EQ(m.refresh(x, it), it % 4 == 0) << it;
  EXPECT_EQ(m.builds(), 4);
  // M is symmetric positive definite: g.M^-1 g > 0 for a random g.
  std::mt19937_64 rng(5);
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<double> g(x.size()), z(x.size());
  for (double& v : g) v = n(rng);
  m.apply(g, z);
  double gz = 0.0;
  for (std::size_t i = 0; i < g.size(); ++i) gz += g[i] * z[i];
  EXPECT_GT(gz, 0.0);
}
