// Tail statistics of increment samples against known answers: exponential and half-normal
// moments, a hand-checked CCDF, Weibull samples of known shape and scale (LSQ and MLE, and
// the bootstrap interval covering the truth), undefined cases as NaN.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "analysis/tail_statistics.hpp"

using namespace cytoquake::analysis;

namespace {

std::vector<double> weibull_sample(double k, double lambda, std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::weibull_distribution<double> w(k, lambda);
  std::vector<double> x(n);
  for (auto& v : x) v = w(rng);
  return x;
}

std::vector<double> half_normal_sample(std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, 3.0);
  std::vector<double> x(n);
  for (auto& v : x) v = std::abs(g(rng));
  return x;
}

}  // namespace

TEST(TailStatistics, NonGaussianParameterOfKnownDistributions) {
  // Half-normal: <x^4> = 3 s^4, <x^2> = s^2, so eta = 0; exponential: 24 b^4 / (3 (2 b^2)^2) - 1 = 1.
  const auto hn = half_normal_sample(400000, 1);
  EXPECT_NEAR(non_gaussian_parameter(hn), 0.0, 0.03);
  EXPECT_NEAR(half_normal_sigma(hn), 3.0, 0.01);
  const auto ex = weibull_sample(1.0, 2.0, 400000, 2);
  EXPECT_NEAR(non_gaussian_parameter(ex), 1.0, 0.05);
  EXPECT_TRUE(std::isnan(non_gaussian_parameter(std::vector<double>{})));
  EXPECT_TRUE(std::isnan(non_gaussian_parameter(std::vector<double>{0.0, 0.0})));
  EXPECT_TRUE(std::isnan(half_normal_sigma(std::vector<double>{})));
}

TEST(TailStatistics, EmpiricalCcdfIsTheStudysDefinition) {
  const auto c = empirical_ccdf(std::vector<double>{3.0, 1.0, 2.0, 2.0});
  ASSERT_EQ(c.size(), 4u);
  const double want_x[] = {1.0, 2.0, 2.0, 3.0}, want_p[] = {1.0, 0.75, 0.5, 0.25};
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(c[i].x, want_x[i]);
    EXPECT_DOUBLE_EQ(c[i].p, want_p[i]);
  }
}

TEST(TailStatistics, WeibullFitsRecoverKnownShapeAndScale) {
  for (const double k : {0.6, 1.0, 1.7}) {
    SCOPED_TRACE(k);
    const auto x = weibull_sample(k, 40.0, 20000, 7);
    const WeibullFit mle = fit_weibull_mle(x);
    ASSERT_TRUE(mle.converged);
    EXPECT_NEAR(mle.k, k, 0.03 * k);
    EXPECT_NEAR(mle.lambda, 40.0, 0.03 * 40.0);
    const WeibullFit lsq = fit_weibull_lsq(x);
    ASSERT_TRUE(lsq.converged);
    EXPECT_NEAR(lsq.k, k, 0.08 * k);  // correlated CCDF points: the study's estimator is the looser one
    EXPECT_NEAR(lsq.lambda, 40.0, 0.08 * 40.0);
    const Line line = weibull_plot_line(x);
    EXPECT_NEAR(line.slope, k, 0.1 * k);
  }
}

TEST(TailStatistics, HalfNormalSamplesFitAsTheirExactCcdfDoes) {
  // A half-normal is no Weibull: ln(-ln P) bends from slope ~1.3 in the bulk to 2 only far in
  // the tail (-ln P ~ x^2 / 2 s^2 + ln(x sqrt(2 pi) / s)), so its fitted k lies between. The
  // sample's fit must match the fit of the exact CCDF at the same points.
  const auto hn = half_normal_sample(20000, 3);
  auto pts = empirical_ccdf(hn);
  std::vector<CcdfPoint> exact;
  for (const auto& c : pts)
    if (c.p > 1.0 / 20000.0) exact.push_back({c.x, std::erfc(c.x / (3.0 * std::sqrt(2.0)))});
  const WeibullFit want = fit_weibull_lsq_points(exact);
  ASSERT_TRUE(want.converged);
  EXPECT_GT(want.k, 1.2);
  EXPECT_LT(want.k, 2.0);
  EXPECT_NEAR(fit_weibull_lsq(hn).k, want.k, 0.05 * want.k);
  EXPECT_NEAR(fit_weibull_lsq(hn).lambda, want.lambda, 0.05 * want.lambda);
}

TEST(TailStatistics, BootstrapIntervalCoversTheTruthAndIsSeeded) {
  const auto x = weibull_sample(0.8, 10.0, 2000, 11);
  auto k_of = [](std::span<const double> s) { return fit_weibull_mle(s).k; };
  std::mt19937_64 rng(5), again(5);
  const Interval ci = bootstrap_interval(x, k_of, 300, rng);
  EXPECT_LT(ci.lo, 0.8);
  EXPECT_GT(ci.hi, 0.8);
  EXPECT_LT(ci.hi - ci.lo, 0.15);
  const Interval same = bootstrap_interval(x, k_of, 300, again);
  EXPECT_EQ(ci.lo, same.lo);
  EXPECT_EQ(ci.hi, same.hi);
  std::mt19937_64 r3(1);
  const Interval none = bootstrap_interval(std::vector<double>{}, k_of, 300, r3);
  EXPECT_TRUE(std::isnan(none.lo) && std::isnan(none.hi));
}

TEST(TailStatistics, TooFewPointsAreUndefinedNotZero) {
  const WeibullFit a = fit_weibull_lsq(std::vector<double>{1.0, 2.0});
  EXPECT_FALSE(a.converged);
  EXPECT_TRUE(std::isnan(a.k) && std::isnan(a.lambda));
  const WeibullFit b = fit_weibull_mle(std::vector<double>{3.0, 3.0, 3.0});
  EXPECT_FALSE(b.converged);
  EXPECT_TRUE(std::isnan(b.k));
  EXPECT_TRUE(std::isnan(weibull_plot_line(std::vector<double>{5.0}).slope));
}
