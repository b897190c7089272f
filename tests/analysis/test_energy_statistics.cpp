// The section-1 statistics of a synthetic run whose increments are known: Weibull releases and
// gains of known shapes, the window, the threshold counts, coarse-graining, NaN with a note
// where a sample is too small.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "analysis/energy_statistics.hpp"

using namespace cytoquake::analysis;

namespace {

constexpr double kT = 4.1, kDt = 0.05;

struct SyntheticRun {
  std::vector<double> t, U, dU;
};

// Releases |dU| ~ Weibull(0.7, 20 kT), gains ~ Weibull(1.2, lambda_g) with the same mean
// (lambda_g = 20 Gamma(1 + 1/0.7) / Gamma(1 + 1/1.2)), in random order: U is a random walk
// without drift (a drift would make the semivariogram grow as tau^2).
SyntheticRun synthetic_run(std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  const double lambda_g = 20.0 * std::tgamma(1.0 + 1.0 / 0.7) / std::tgamma(1.0 + 1.0 / 1.2);
  std::weibull_distribution<double> rel(0.7, 20.0), gain(1.2, lambda_g);
  std::bernoulli_distribution down(0.5);
  SyntheticRun r;
  double u = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double d = (down(rng) ? -rel(rng) : gain(rng)) * kT;
    u += d;
    r.t.push_back(kDt * static_cast<double>(i + 1));
    r.U.push_back(u);
    r.dU.push_back(d);
  }
  return r;
}

}  // namespace

TEST(EnergyStatistics, RecoversTheShapesOfBothTails) {
  const SyntheticRun r = synthetic_run(60000, 3);  // 3000 s; the window [1000 s, end) holds 40,001 rows
  EnergyStatisticsOptions o;
  o.bootstrap_resamples = 100;
  const EnergyStatistics e = energy_statistics(r.t, r.U, r.dU, kT, kDt, o);
  EXPECT_EQ(e.cycles, 40001u);
  EXPECT_EQ(e.release.count + e.gain.count, e.cycles);
  EXPECT_NEAR(e.release.mle.k, 0.7, 0.035);
  EXPECT_NEAR(e.gain.mle.k, 1.2, 0.06);
  EXPECT_NEAR(e.release.lsq.k, 0.7, 0.07);
  EXPECT_LT(e.release.k_mle_ci.lo, e.release.mle.k);
  EXPECT_GT(e.release.k_mle_ci.hi, e.release.mle.k);
  EXPECT_LT(e.release.eta_ci.lo, e.release.eta);
  EXPECT_GT(e.release.eta_ci.hi, e.release.eta);
  std::size_t beyond = 0;
  for (std::size_t i = 0; i < r.t.size(); ++i)
    if (r.t[i] >= 1000.0 && r.dU[i] < -100.0 * kT) ++beyond;
  EXPECT_EQ(e.release.beyond_threshold, beyond);
  EXPECT_GT(beyond, 0u);
  // A random walk of these increments: beta near 2, H_a near 1/2.
  EXPECT_NEAR(e.psd.exponent, 2.0, 0.2);
  EXPECT_NEAR(e.hausdorff.exponent, 0.5, 0.07);
  EXPECT_TRUE(e.notes.empty());
}

TEST(EnergyStatistics, DriftOfALinearTrendAndOfNoise) {
  // U = 3 + 0.02 t kT over 0..1000 s in 10 parts: the slope exactly, with a zero error.
  std::vector<double> t, u;
  for (int i = 0; i < 1003; ++i) t.push_back(0.05 * i * 20), u.push_back(3.0 + 0.02 * 0.05 * i * 20);
  const Drift d = energy_drift(t, u);
  EXPECT_EQ(d.windows, 10u);
  EXPECT_NEAR(d.slope, 0.02, 1e-12);
  EXPECT_NEAR(d.slope_se, 0.0, 1e-9);
  // White noise: no drift within about two standard errors.
  std::mt19937_64 rng(9);
  std::normal_distribution<double> g(0.0, 50.0);
  for (auto& v : u) v = g(rng);
  const Drift n = energy_drift(t, u);
  EXPECT_GT(n.slope_se, 0.0);
  EXPECT_LT(std::abs(n.slope), 3.0 * n.slope_se);
  EXPECT_TRUE(std::isnan(energy_drift(std::vector<double>{1, 2}, std::vector<double>{1, 2}).slope));
}

TEST(EnergyStatistics, CoarseGrainingAndSmallSamples) {
  EXPECT_EQ(coarse_grain(std::vector<double>{1, 2, 3, 4, 5}, 2), (std::vector<double>{3, 7}));
  EXPECT_THROW(coarse_grain(std::vector<double>{1}, 0), std::invalid_argument);
  const SyntheticRun r = synthetic_run(60000, 4);
  EnergyStatisticsOptions o;
  o.bootstrap_resamples = 20;
  o.coarse = 4;
  EXPECT_EQ(energy_statistics(r.t, r.U, r.dU, kT, kDt, o).cycles, 40001u / 4);
  // 40 rows in the window: no Weibull fits, said why; eta still defined.
  o.coarse = 1;
  o.window = {1000.0, 1002.0};
  const EnergyStatistics small = energy_statistics(r.t, r.U, r.dU, kT, kDt, o);
  EXPECT_EQ(small.cycles, 40u);
  EXPECT_TRUE(std::isnan(small.release.mle.k));
  EXPECT_TRUE(std::isnan(small.gain.lsq.k));
  EXPECT_FALSE(std::isnan(small.release.eta));
  ASSERT_FALSE(small.notes.empty());
  EXPECT_NE(small.notes[0].find("fewer than 50"), std::string::npos) << small.notes[0];
}
