// The minimiser's model with distant excluded-volume pairs linearised (sim/minimize/far_pair_model.hpp)
// and the minimisation built on it (sim::minimize with minimizer.far_pair_distance > 0).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "io/network_json.hpp"
#include "sim/minimize/energy_minimizer.hpp"
#include "sim/minimize/far_pair_model.hpp"
#include "sim/mechanics/force_field.hpp"
#include "sim/minimize/pair_memo.hpp"
#include "sim/minimize/minimizer_params.hpp"
#include "sim/mechanics/terms/excluded_volume.hpp"
#include "test_support.hpp"

using namespace cytoquake;
using namespace cytoquake::sim;

namespace {

constexpr double kFar = 20.0, kMin = 10.0;  // nm

using cqtest::perturbed_network50;

// Exact energy and forces at x with the pair set of the last update (no cut-off re-test).
double exact_frozen(const ForceField& ff, std::span<const double> x, std::vector<double>& f) {
  f.assign(x.size(), 0.0);
  double u = 0.0;
  for (const auto& t : ff.terms()) u += t->add_forces(x, f);
  return u;
}

// A small random displacement of every bead, at most `step` nm per coordinate.
std::vector<double> displaced(std::vector<double> x, double step, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-step, step);
  for (double& v : x) v += u(rng);
  return x;
}

}  // namespace

TEST(FarPairModel, EqualsTheExactEnergyAndForcesWhereItIsBuilt) {
  const Network net = perturbed_network50(7, 1.0);
  ForceField ff(net, {});
  const auto x = net.positions();
  std::vector<double> f(x.size());
  const double u = ff.energy_and_forces(x, f);
  FarPairModel m(ff, x, kFar, kMin);
  ASSERT_GT(m.num_near_pairs(), 0u);
  ASSERT_GT(m.num_far_pairs(), 0u);
  EXPECT_NEAR(m.energy0(), u, 1e-12 * std::abs(u));
  std::vector<double> g(x.size());
  EXPECT_NEAR(m(x, g), u, 1e-12 * std::abs(u));
  const double fmax = max_bead_norm(f);
  for (std::size_t i = 0; i < x.size(); ++i) {
    EXPECT_NEAR(-g[i], f[i], 1e-12 * fmax) << i;
    EXPECT_NEAR(m.forces0()[i], f[i], 1e-12 * fmax) << i;
  }
  EXPECT_EQ(m.margin_used(x), 0.0);
}

TEST(FarPairModel, GradientIsTheDerivativeOfTheValue) {
  const Network net = perturbed_network50(8, 1.0);
  ForceField ff(net, {});
  const auto x0 = net.positions();
  FarPairModel m(ff, x0, kFar, kMin);
  auto x = displaced(x0, 0.3, 1);
  std::vector<double> g(x.size()), scratch(x.size());
  m(x, g);
  const double h = 1e-4;
  double worst = 0.0, gmax = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double xi = x[i];
    x[i] = xi + h;
    const double up = m(x, scratch);
    x[i] = xi - h;
    const double dn = m(x, scratch);
    x[i] = xi;
    worst = std::max(worst, std::abs((up - dn) / (2 * h) - g[i]));
    gmax = std::max(gmax, std::abs(g[i]));
  }
  EXPECT_LT(worst, 1e-5 * gmax);
}

TEST(FarPairModel, FarPartIsLinearAndRejectsPointsBeyondTheRoom) {
  const Network net = perturbed_network50(9, 1.0);
  ForceField ff(net, {});
  const auto x0 = net.positions();
  FarPairModel m(ff, x0, kFar, kMin);
  // The model minus its exact part is linear: equal steps change it equally along a line.
  const auto x1 = displaced(x0, 0.5, 2);
  std::vector<double> xa(x0.size()), xb(x0.size()), g(x0.size()), f(x0.size());
  for (std::size_t i = 0; i < x0.size(); ++i) {
    xa[i] = x0[i] + 0.5 * (x1[i] - x0[i]);
    xb[i] = x1[i];
  }
  // Only the pairs kept exact (and the other terms) differ from the exact frozen energy, so
  // exact - model is the far pairs' nonlinearity: small against their energy at this distance.
  ff.update(x0);
  const double diff_a = exact_frozen(ff, xa, f) - m(xa, g);
  const double diff_b = exact_frozen(ff, xb, f) - m(xb, g);
  EXPECT_NE(diff_b, 0.0);  // the far pairs are not linear
  // Second order: doubling the step multiplies the error by about four.
  EXPECT_NEAR(diff_b / diff_a, 4.0, 1.0);
  // Within the room the model is finite.
  EXPECT_LT(m.margin_used(xb), 1.0);
  EXPECT_TRUE(std::isfinite(m(xb, g)));
  std::vector<double> gg(x0.size());
  // Moving every bead rigidly by 30 nm uses more than the room of every pair: all rejected.
  auto shifted = x0;
  for (std::size_t i = 0; i < shifted.size(); i += 3) shifted[i] += 30.0;
  EXPECT_GT(m.margin_used(shifted), 1.0);
  EXPECT_TRUE(std::isinf(m(shifted, gg)));
}

TEST(FarPairModel, RelinearisingEveryPairGivesTheExactValueThere) {
  const Network net = perturbed_network50(10, 1.0);
  ForceField ff(net, {});
  const auto x0 = net.positions();
  FarPairModel m(ff, x0, kFar, kMin);
  const std::size_t pairs = m.num_near_pairs() + m.num_far_pairs();
  const auto x = displaced(x0, 0.8, 3);
  std::vector<double> g(x.size()), f(x.size());
  ff.update(x0);
  const double ue = exact_frozen(ff, x, f);
  EXPECT_NE(m(x, g), ue);
  const double used = m.margin_used(x);
  ASSERT_GT(used, 0.0);
  // Above a fraction larger than any use, nothing changes; at 0 every far pair is redone.
  EXPECT_EQ(m.relinearise(x, 2.0 * used), 0u);
  const std::size_t far_before = m.num_far_pairs();
  EXPECT_EQ(m.relinearise(x, 0.0), far_before);
  EXPECT_EQ(m.num_near_pairs() + m.num_far_pairs(), pairs);
  EXPECT_EQ(m.margin_used(x), 0.0);
  const double um = m(x, g);
  EXPECT_NEAR(um, ue, 1e-11 * std::abs(ue));
  const double fmax = max_bead_norm(f);
  for (std::size_t i = 0; i < x.size(); ++i) EXPECT_NEAR(-g[i], f[i], 1e-11 * fmax) << i;
}

TEST(FarPairModel, RelinearisationAdjustsACarriedValueAndGradient) {
  // The value and gradient of the model at x, adjusted by relinearise, equal a fresh
  // evaluation of the re-linearised model there (to rounding), also when pairs join the
  // exact set.
  const Network net = perturbed_network50(12, 1.0);
  ForceField ff(net, {});
  const auto x0 = net.positions();
  FarPairModel m(ff, x0, kFar, kMin);
  const auto x = displaced(x0, 2.5, 7);
  std::vector<double> g(x.size()), fresh(x.size());
  double u = m(x, g);
  ASSERT_TRUE(std::isfinite(u));
  const std::size_t near_before = m.num_near_pairs();
  const std::size_t redone = m.relinearise(x, 0.1, &u, g);
  ASSERT_GT(redone, 0u);
  const double uf = m(x, fresh);
  EXPECT_NEAR(u, uf, 1e-12 * std::abs(uf));
  double gmax = 0.0;
  for (double v : fresh) gmax = std::max(gmax, std::abs(v));
  for (std::size_t i = 0; i < x.size(); ++i) EXPECT_NEAR(g[i], fresh[i], 1e-12 * gmax) << i;
  EXPECT_GT(m.num_near_pairs(), near_before);  // some came closer than the far distance
  std::vector<double> wrong(x.size() + 3);
  EXPECT_THROW(m.relinearise(x, 0.0, &u, wrong), std::invalid_argument);
}

TEST(FarPairMinimization, MeetsTheToleranceOnTheExactForces) {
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
    // The per-term energies after the minimisation are the exact ones at x.
    double sum = 0.0;
    for (const auto& te : ff.energy_by_term(x)) sum += te.energy;
    EXPECT_DOUBLE_EQ(sum, u) << refresh;
    // Against the minimisation with every pair exact: the same minimum. At 1 pN both stop
    // wherever the network's soft modes leave them (62 and 66 pN nm here, on a slope that
    // goes down to 31), so both are driven to 0.03 pN, where they must agree to 1%, with the
    // cross-linked preconditioner (without it the every-pair-exact minimisation's line search
    // stops at 0.06 pN here, and the collective modes relax more slowly).
    if (refresh == 0) continue;
    MinimizerParams tight = p;
    tight.force_tolerance = 0.03;
    tight.preconditioner_cross_links = 1;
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

TEST(FarPairMinimization, IterationCapReportsTheExactStateThere) {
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

TEST(FarPairMinimization, NonFiniteStartNamesTheElement) {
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

TEST(FarPairMinimization, MinDistanceMustBeBelowTheFarDistance) {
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

TEST(FarPairMinimization, MemoChangesNoNumber) {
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

TEST(PairMemo, FindsExactlyTheStoredCoordinates) {
  PairMemo memo;
  EXPECT_EQ(memo.find({}), nullptr);
  PairMemo::Entry e{};
  for (std::size_t i = 0; i < 12; ++i) e.y[i] = 0.1 * static_cast<double>(i);
  e.energy = 2.5;
  memo.begin(1);
  memo.add(e);
  EXPECT_EQ(memo.find(e.y), nullptr);  // not before commit
  memo.commit();
  ASSERT_NE(memo.find(e.y), nullptr);
  EXPECT_EQ(memo.find(e.y)->energy, 2.5);
  auto other = e.y;
  other[11] = std::nextafter(other[11], 2.0);  // one ulp away
  EXPECT_EQ(memo.find(other), nullptr);
  memo.begin(0);
  memo.commit();
  EXPECT_EQ(memo.find(e.y), nullptr);
}

TEST(PairMemo, CursorFindsInOrderAndOutOfOrder) {
  // Lookups in the stored order follow the cursor; any other order, and keys that are not
  // stored, still get exactly the stored entries.
  PairMemo memo;
  std::vector<PairMemo::Entry> es(5);
  memo.begin(es.size());
  for (std::size_t k = 0; k < es.size(); ++k) {
    for (std::size_t i = 0; i < 12; ++i) es[k].y[i] = static_cast<double>(k) + 0.01 * static_cast<double>(i);
    es[k].energy = static_cast<double>(k);
    memo.add(es[k]);
  }
  memo.commit();
  std::size_t cursor = 0;
  for (std::size_t k : {0u, 1u, 2u}) {
    const auto* hit = memo.find(es[k].y, cursor);
    ASSERT_NE(hit, nullptr);
    EXPECT_EQ(hit->energy, static_cast<double>(k));
    EXPECT_EQ(cursor, k + 1);
  }
  auto missing = es[3].y;
  missing[0] = -1.0;
  EXPECT_EQ(memo.find(missing, cursor), nullptr);  // tries entry 3 first, then the table
  EXPECT_EQ(cursor, 3u);
  for (std::size_t k : {4u, 0u, 3u, 3u}) {
    const auto* hit = memo.find(es[k].y, cursor);
    ASSERT_NE(hit, nullptr) << k;
    EXPECT_EQ(hit->energy, static_cast<double>(k));
  }
}
