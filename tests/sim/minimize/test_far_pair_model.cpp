// The minimiser's model with distant excluded-volume pairs linearised: exact where it is
// built, its gradient the derivative of its value, linear far part with rooms, and
// re-linearisation. (The minimisation built on it: test_energy_minimizer.cpp.)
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

TEST(FarPairModel, RelinearizingEveryPairGivesTheExactValueThere) {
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
  EXPECT_EQ(m.relinearize(x, 2.0 * used), 0u);
  const std::size_t far_before = m.num_far_pairs();
  EXPECT_EQ(m.relinearize(x, 0.0), far_before);
  EXPECT_EQ(m.num_near_pairs() + m.num_far_pairs(), pairs);
  EXPECT_EQ(m.margin_used(x), 0.0);
  const double um = m(x, g);
  EXPECT_NEAR(um, ue, 1e-11 * std::abs(ue));
  const double fmax = max_bead_norm(f);
  for (std::size_t i = 0; i < x.size(); ++i) EXPECT_NEAR(-g[i], f[i], 1e-11 * fmax) << i;
}

TEST(FarPairModel, RelinearizationAdjustsACarriedValueAndGradient) {
  // The value and gradient of the model at x, adjusted by relinearize, equal a fresh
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
  const std::size_t redone = m.relinearize(x, 0.1, &u, g);
  ASSERT_GT(redone, 0u);
  const double uf = m(x, fresh);
  EXPECT_NEAR(u, uf, 1e-12 * std::abs(uf));
  double gmax = 0.0;
  for (double v : fresh) gmax = std::max(gmax, std::abs(v));
  for (std::size_t i = 0; i < x.size(); ++i) EXPECT_NEAR(g[i], fresh[i], 1e-12 * gmax) << i;
  EXPECT_GT(m.num_near_pairs(), near_before);  // some came closer than the far distance
  std::vector<double> wrong(x.size() + 3);
  EXPECT_THROW(m.relinearize(x, 0.0, &u, wrong), std::invalid_argument);
}

// room_exceeded(x, f) is margin_used(x) > f, for displacements that leave every pair within
// its room, that use part of it, and that exceed it, before and after a re-linearisation
// (which gives pairs offsets from x0).
TEST(FarPairModel, RoomExceededAgreesWithTheLargestUse) {
  const Network net = perturbed_network50(10, 1.0);
  ForceField ff(net, {});
  const auto x0 = net.positions();
  FarPairModel m(ff, x0, kFar, kMin);
  ASSERT_GT(m.num_far_pairs(), 100u);
  EXPECT_FALSE(m.room_exceeded(x0, 0.0));
  int above = 0, below = 0;
  for (int round = 0; round < 2; ++round) {
    for (double scale : {0.01, 0.1, 0.5, 1.0, 2.0, 4.0}) {
      for (unsigned seed = 1; seed <= 3; ++seed) {
        const auto x = displaced(x0, scale, seed);
        const double used = m.margin_used(x);
        for (double f : {0.25, 0.5, 1.0}) {
          EXPECT_EQ(m.room_exceeded(x, f), used > f) << "scale " << scale << " fraction " << f;
          (used > f ? above : below) += 1;
        }
      }
    }
    // A few beads moved far, the rest not at all: the pairs of the moved cylinders decide.
    for (double step : {1.0, 3.0, 6.0, 12.0}) {
      for (std::size_t first : {0u, 60u, 200u}) {
        auto x = x0;
        for (std::size_t i = 3 * first; i < 3 * (first + 4) && i < x.size(); i += 3) x[i] += step;
        const double used = m.margin_used(x);
        for (double f : {0.25, 0.5, 1.0}) {
          EXPECT_EQ(m.room_exceeded(x, f), used > f) << "step " << step << " first " << first << " fraction " << f;
          (used > f ? above : below) += 1;
        }
      }
    }
    m.relinearize(displaced(x0, 1.0, 7), 0.1);
  }
  EXPECT_GT(above, 5);
  EXPECT_GT(below, 5);
}
