// The Next Reaction Method against analytic results: birth-death at steady state, the master
// equation of binding, switched rates, checkpoint identity; unit exponentials.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "sim/chemistry/indexed_priority_queue.hpp"
#include "sim/chemistry/next_reaction.hpp"

using namespace cytoquake::sim;

namespace {

// 0 -> X at rate k1; X -> 0 at rate k2 X.
class BirthDeath : public ReactionSystem {
 public:
  BirthDeath(double k1, double k2) : k1_(k1), k2_(k2) {}
  std::size_t num_reactions() const override { return 2; }
  double propensity(std::size_t r) const override { return r == 0 ? k1_ : k2_ * static_cast<double>(x); }
  void fire(std::size_t r) override { x += r == 0 ? 1 : -1; }
  std::span<const std::uint32_t> dependents(std::size_t) const override { return deps_; }
  std::int64_t x = 0;

 private:
  double k1_, k2_;
  const std::uint32_t deps_[2] = {0, 1};
};

// A + B -> C at rate k nA nB.
class Binding : public ReactionSystem {
 public:
  Binding(std::int64_t a, std::int64_t b, double k) : a(a), b(b), k_(k) {}
  std::size_t num_reactions() const override { return 1; }
  double propensity(std::size_t) const override { return k_ * static_cast<double>(a * b); }
  void fire(std::size_t) override {
    --a;
    --b;
    ++c;
  }
  std::span<const std::uint32_t> dependents(std::size_t) const override { return {}; }
  std::int64_t a, b, c = 0;

 private:
  double k_;
};

}  // namespace

TEST(NextReaction, BirthDeathIsPoissonAtSteadyState) {
  // Stationary distribution Poisson(k1/k2): mean = variance = 20.
  const double k1 = 10.0, k2 = 0.5;
  BirthDeath sys(k1, k2);
  std::mt19937_64 rng(2026);
  NextReactionMethod nrm(sys, rng);
  nrm.run_until(50.0);  // burn-in: 25 relaxation times
  double sum = 0.0, sum2 = 0.0;
  const int samples = 20000;
  const double dt = 2.0;  // one relaxation time between samples: nearly independent
  for (int i = 0; i < samples; ++i) {
    nrm.run_until(nrm.time() + dt);
    const double x = static_cast<double>(sys.x);
    sum += x;
    sum2 += x * x;
  }
  const double mean = sum / samples, var = sum2 / samples - mean * mean;
  // Standard errors (correlation between samples e^-1 inflates them by ~1.5): mean 0.05, var 0.3.
  EXPECT_NEAR(mean, k1 / k2, 0.2);
  EXPECT_NEAR(var, k1 / k2, 1.2);
}

TEST(NextReaction, BindingMatchesTheMasterEquation) {
  // A + B -> C, nA = 12, nB = 8, k = 0.02 /s: a pure death chain in c with rate
  // k (12 - c)(8 - c). The master equation is integrated with RK4; the empirical
  // distribution of c at t = 1 s from 40,000 runs must match it.
  const std::int64_t na = 12, nb = 8;
  const double k = 0.02, t_end = 1.0;
  std::vector<double> p(nb + 1, 0.0);
  p[0] = 1.0;
  auto rate = [&](int c) { return k * static_cast<double>((na - c) * (nb - c)); };
  auto deriv = [&](const std::vector<double>& q) {
    std::vector<double> d(q.size(), 0.0);
    for (int c = 0; c <= nb; ++c) {
      d[c] -= rate(c) * q[c];
      if (c > 0) d[c] += rate(c - 1) * q[c - 1];
    }
    return d;
  };
  const int steps = 20000;
  const double h = t_end / steps;
  for (int s = 0; s < steps; ++s) {
    auto k1 = deriv(p);
    std::vector<double> t1(p.size()), t2(p.size()), t3(p.size());
    for (std::size_t i = 0; i < p.size(); ++i) t1[i] = p[i] + 0.5 * h * k1[i];
    auto k2 = deriv(t1);
    for (std::size_t i = 0; i < p.size(); ++i) t2[i] = p[i] + 0.5 * h * k2[i];
    auto k3 = deriv(t2);
    for (std::size_t i = 0; i < p.size(); ++i) t3[i] = p[i] + h * k3[i];
    auto k4 = deriv(t3);
    for (std::size_t i = 0; i < p.size(); ++i) p[i] += h / 6.0 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
  }
  std::mt19937_64 rng(7);
  const int runs = 40000;
  std::vector<double> counts(nb + 1, 0.0);
  for (int r = 0; r < runs; ++r) {
    Binding sys(na, nb, k);
    NextReactionMethod nrm(sys, rng);
    nrm.run_until(t_end);
    counts[sys.c] += 1.0;
  }
  double chi2 = 0.0;
  int dof = -1;
  for (int c = 0; c <= nb; ++c) {
    const double expected = p[c] * runs;
    if (expected < 5.0) continue;
    chi2 += (counts[c] - expected) * (counts[c] - expected) / expected;
    ++dof;
  }
  ASSERT_GE(dof, 3);
  // 99.9th percentile of chi-square with <= 8 degrees of freedom is below 27.
  EXPECT_LT(chi2, 27.0) << "dof " << dof;
}

TEST(NextReaction, ZeroPropensityNeverFiresAndBudgetsSurvive) {
  BirthDeath sys(0.0, 1.0);  // no births, nothing to die: nothing can happen
  std::mt19937_64 rng(3);
  NextReactionMethod nrm(sys, rng);
  EXPECT_EQ(nrm.run_until(1000.0), 0u);
  EXPECT_EQ(nrm.step(), 2u);
  EXPECT_EQ(nrm.next_event_time(), IndexedPriorityQueue::kNever);
}

TEST(NextReaction, SwitchedRatesKeepExponentialWaitingTimes) {
  // A reaction at rate 1 that is switched off for half of every unit interval: its events
  // form a Poisson process in the "on" time, i.e. 0.5 events per unit of wall time.
  class Toggle : public ReactionSystem {
   public:
    std::size_t num_reactions() const override { return 1; }
    double propensity(std::size_t) const override { return on ? 1.0 : 0.0; }
    void fire(std::size_t) override { ++fired; }
    std::span<const std::uint32_t> dependents(std::size_t) const override { return {}; }
    bool on = true;
    std::int64_t fired = 0;
  } sys;
  std::mt19937_64 rng(4);
  NextReactionMethod nrm(sys, rng);
  const int periods = 40000;
  for (int i = 0; i < periods; ++i) {
    sys.on = true;
    nrm.refresh(0);
    nrm.run_until(i + 0.5);
    sys.on = false;
    nrm.refresh(0);
    nrm.run_until(i + 1.0);
  }
  // Poisson with mean 20,000: sd 141.
  EXPECT_NEAR(static_cast<double>(sys.fired), 0.5 * periods, 5 * 141.0);
}

TEST(NextReaction, SameSeedSameTrajectoryAndCheckpointIdentity) {
  auto trajectory = [](std::uint64_t seed, bool checkpoint) {
    BirthDeath sys(5.0, 0.3);
    std::mt19937_64 rng(seed);
    NextReactionMethod nrm(sys, rng);
    std::vector<double> times;
    nrm.run_until(20.0, [&](std::size_t, double t) { times.push_back(t); });
    if (checkpoint) {
      // Save everything, rebuild from scratch, restore, continue.
      const auto st = nrm.state();
      const double t = nrm.time();
      const auto x = sys.x;
      std::mt19937_64 rng2 = rng;
      BirthDeath sys2(5.0, 0.3);
      sys2.x = x;
      NextReactionMethod nrm2(sys2, rng2, st, t);
      nrm2.run_until(40.0, [&](std::size_t, double tt) { times.push_back(tt); });
    } else {
      nrm.run_until(40.0, [&](std::size_t, double t) { times.push_back(t); });
    }
    return times;
  };
  const auto a = trajectory(99, false);
  const auto b = trajectory(99, false);
  const auto c = trajectory(99, true);
  const auto d = trajectory(100, false);
  EXPECT_EQ(a, b);
  EXPECT_EQ(a, c);
  EXPECT_NE(a, d);
}

TEST(NextReaction, BadPropensityIsAnError) {
  class Bad : public ReactionSystem {
   public:
    std::size_t num_reactions() const override { return 1; }
    double propensity(std::size_t) const override { return -1.0; }
    void fire(std::size_t) override {}
    std::span<const std::uint32_t> dependents(std::size_t) const override { return {}; }
  } sys;
  std::mt19937_64 rng(1);
  EXPECT_THROW(NextReactionMethod(sys, rng), std::runtime_error);
}

TEST(UnitExponential, MeanAndVariance) {
  std::mt19937_64 rng(8);
  double s = 0.0, s2 = 0.0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double e = unit_exponential(rng);
    ASSERT_GE(e, 0.0);
    s += e;
    s2 += e * e;
  }
  EXPECT_NEAR(s / n, 1.0, 0.01);
  EXPECT_NEAR(s2 / n - (s / n) * (s / n), 1.0, 0.02);
}
