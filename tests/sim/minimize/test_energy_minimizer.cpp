// The minimisation of a force field's energy (sim/minimize/energy_minimizer.hpp): every method
// meets the tolerance on the exact forces and reports the exact state at its point, with the
// distant pairs linearised (minimizer.far_pair_distance > 0, the default) or not.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "io/network_json.hpp"
#include "sim/minimize/energy_minimizer.hpp"
#include "sim/minimize/far_pair_model.hpp"
#include "sim/mechanics/force_field.hpp"
#include "sim/mechanics/pair_memo.hpp"
#include "sim/minimize/minimizer_params.hpp"
#include "sim/mechanics/terms/excluded_volume.hpp"
#include "support/networks.hpp"

using namespace cytoquake;
using namespace cytoquake::sim;

namespace {

using cqtest::perturbed_network50;

}  // namespace

TEST(EnergyMinimizer, MeetsTheToleranceOnTheExactForces) {
  const Network net = perturbed_network50(42, 2.0);
  MinimizerParams p;
  ASSERT_GT(p.far_pair_distance, 0.0);  // the default
  for (std::int64_t refresh : {0, 3}) {
    ForceField ff(net, {});
    auto x = net.positions();
    p.preconditioner_refresh = refresh;
    const auto r = minimize(ff, std::span<double>(x), p);
    EXPECT_EQ(r.reason, StopReason::ForceTolerance) << refresh;
    ForceField fresh(net, {});
    std::vector<double> f(x.size());
    const double u = fresh.energy_and_forces(x, f);
    EXPECT_LE(max_bead_norm(f), p.force_tolerance) << refresh;
    EXPECT_DOUBLE_EQ(r.max_force, max_bead_norm(f)) << refresh;
    EXPECT_DOUBLE_EQ(r.final_value, u) << refresh;
    // The per-term energies after the minimisation are the exact ones at x, and they are
    // what the result carries.
    double sum = 0.0;
    for (const auto& te : ff.energy_by_term(x)) sum += te.energy;
    EXPECT_DOUBLE_EQ(sum, u) << refresh;
    const auto exact_terms = fresh.energy_by_term(x);
    ASSERT_EQ(r.terms.size(), exact_terms.size());
    double carried = 0.0;
    for (std::size_t i = 0; i < exact_terms.size(); ++i) {
      EXPECT_EQ(r.terms[i].name, exact_terms[i].name);
      EXPECT_DOUBLE_EQ(r.terms[i].energy, exact_terms[i].energy) << exact_terms[i].name;
      carried += r.terms[i].energy;
    }
    EXPECT_DOUBLE_EQ(carried, r.final_value) << refresh;
    // Against the minimisation with every pair exact: the same minimum. At 1 pN both stop
    // wherever the network's soft modes leave them (62 and 66 pN nm here, on a slope that
    // goes down to 31), so both are driven to 0.03 pN, where they must agree to 1%, with the
    // cross-linked preconditioner (without it the every-pair-exact minimisation's line search
    // stops at 0.06 pN here, and the collective modes relax more slowly). Both with the 1 nm
    // cap of the first trial step: with the default 4 nm the every-pair-exact minimisation's
    // first steps from this strongly perturbed start take it to another minimum (37.5 against
    // 31.0 pN nm with 1 nm, at 0.03 pN; 37.5 again at 0.02 pN), which says nothing about the model.
    if (refresh == 0) continue;
    MinimizerParams tight = p;
    tight.force_tolerance = 0.03;
    tight.max_initial_displacement = 1.0;
    tight.preconditioner_cross_links = true;
    tight.max_iterations = 20000;
    MinimizerParams exact_p = tight;
    exact_p.far_pair_distance = 0.0;
    auto y = net.positions(), z = net.positions();
    ForceField ff2(net, {}), ff3(net, {});
    const auto r2 = minimize(ff2, std::span<double>(y), exact_p);
    const auto r3 = minimize(ff3, std::span<double>(z), tight);
    ASSERT_EQ(r2.reason, StopReason::ForceTolerance);
    ASSERT_EQ(r3.reason, StopReason::ForceTolerance);
    EXPECT_NEAR(r3.final_value, r2.final_value, 0.01 * std::abs(r2.final_value)) << refresh;
  }
}

TEST(EnergyMinimizer, IterationCapReportsTheExactStateThere) {
  const Network net = perturbed_network50(43, 2.0);
  ForceField ff(net, {});
  auto x = net.positions();
  MinimizerParams p;
  p.max_iterations = 4;
  const auto r = minimize(ff, std::span<double>(x), p);
  EXPECT_EQ(r.reason, StopReason::MaxIterations);
  EXPECT_EQ(r.iterations, 4);
  ForceField fresh(net, {});
  std::vector<double> f(x.size());
  const double u = fresh.energy_and_forces(x, f);
  EXPECT_DOUBLE_EQ(r.final_value, u);
  EXPECT_DOUBLE_EQ(r.max_force, max_bead_norm(f));
  EXPECT_GT(r.max_force, p.force_tolerance);
  EXPECT_LT(r.final_value, r.initial_value);
}

TEST(EnergyMinimizer, NonFiniteStartNamesTheElement) {
  Network net = perturbed_network50(44, 0.0);
  // Two cylinders of different filaments made identical: an infinite excluded volume.
  net.filaments[1].beads[0] = net.filaments[0].beads[0];
  net.filaments[1].beads[1] = net.filaments[0].beads[1];
  ForceField ff(net, {});
  auto x = net.positions();
  try {
    minimize(ff, std::span<double>(x), MinimizerParams{});
    FAIL() << "expected NonFiniteEnergy";
  } catch (const NonFiniteEnergy& e) {
    EXPECT_NE(std::string(e.what()).find("excluded_volume"), std::string::npos) << e.what();
  }
}

TEST(EnergyMinimizer, MinDistanceMustBeBelowTheFarDistance) {
  MinimizerParams p;
  p.far_pair_distance = 10.0;
  p.far_pair_min_distance = 10.0;
  try {
    p.validate();
    FAIL() << "expected ParamError";
  } catch (const ParamError& e) {
    EXPECT_EQ(e.key(), "minimizer.far_pair_min_distance");
    EXPECT_NE(std::string(e.what()).find("far_pair_distance"), std::string::npos);
  }
  p.far_pair_distance = 0.0;  // off: the minimum distance is not used
  EXPECT_NO_THROW(p.validate());
  p.far_pair_distance = 20.0;
  p.far_pair_min_distance = -1.0;
  EXPECT_THROW(p.validate(), ParamError);
}

TEST(EnergyMinimizer, MemoChangesNoNumber) {
  // A minimisation, one bead moved (as a polymerisation moves an end), and a second
  // minimisation from there: with the first one's pair results carried over, and without.
  const Network net = perturbed_network50(45, 1.0);
  const MinimizerParams p;
  PairMemo memo;
  ForceField ff(net, {});
  auto x = net.positions();
  minimize(ff, std::span<double>(x), p, {}, &memo);
  ASSERT_GT(memo.size(), 0u);
  x[0] += 1.5;
  auto y = x;
  ForceField ff_memo(net, {}), ff_plain(net, {});
  const auto a = minimize(ff_memo, std::span<double>(x), p, {}, &memo);
  const auto b = minimize(ff_plain, std::span<double>(y), p);
  EXPECT_EQ(a.reason, b.reason);
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_EQ(a.evaluations, b.evaluations);
  EXPECT_EQ(a.final_value, b.final_value);
  EXPECT_EQ(a.max_force, b.max_force);
  for (std::size_t i = 0; i < x.size(); ++i) ASSERT_EQ(x[i], y[i]) << i;
  const auto ta = ff_memo.energy_by_term(x), tb = ff_plain.energy_by_term(y);
  for (std::size_t i = 0; i < ta.size(); ++i) EXPECT_EQ(ta[i].energy, tb[i].energy) << ta[i].name;
}

TEST(EnergyMinimizer, IterationCapNeverReportsTolerance) {
  const Network net = perturbed_network50(7, 2.0);
  ForceField ff(net, {});
  for (const std::int64_t refresh : {0, 3}) {  // plain and preconditioned CG
    auto x = net.positions();
    MinimizerParams p;
    p.max_iterations = 5;
    p.preconditioner_refresh = refresh;
    const auto r = minimize(ff, std::span<double>(x), p);
    EXPECT_EQ(r.reason, StopReason::MaxIterations) << refresh;
    EXPECT_EQ(r.iterations, 5) << refresh;
    EXPECT_GT(r.max_force, p.force_tolerance) << refresh;
    EXPECT_LT(r.final_value, r.initial_value) << refresh;
  }
}

TEST(EnergyMinimizer, NonFiniteStartNamesTheElementWithEveryMethod) {
  // The simulator relies on the minimiser's first evaluation for this error (no separate
  // energy check); both methods must throw it rather than start from +inf.
  Network net;
  net.box = {1000, 1000, 1000};
  net.filaments.push_back({{{473, 500, 500}, {527, 500, 500}}, {20}, {}});
  net.filaments.push_back({{{500, 473, 500}, {500, 527, 500}}, {20}, {}});
  for (std::int64_t refresh : {0, 3}) {
    ForceField ff(net, {});
    auto x = net.positions();
    MinimizerParams mp;
    mp.preconditioner_refresh = refresh;
    try {
      minimize(ff, std::span<double>(x), mp);
      FAIL() << "expected NonFiniteEnergy, preconditioner_refresh = " << refresh;
    } catch (const NonFiniteEnergy& e) {
      EXPECT_NE(std::string(e.what()).find("filament 0 cylinder 0 with filament 1 cylinder 0"), std::string::npos)
          << e.what();
    }
  }
}
