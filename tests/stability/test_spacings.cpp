// Level-spacing statistics on synthetic Poisson and GOE levels, and the mode selection.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <random>

#include "sim/mechanics/force_field.hpp"
#include "support/slepc_environment.hpp"
#include "stability/hessian.hpp"
#include "stability/measures.hpp"
#include "stability/modes.hpp"
#include "stability/projection.hpp"
#include "stability/slepc_session.hpp"
#include "stability/spacings.hpp"

using namespace cytoquake;
using namespace cytoquake::stability;

TEST(Spacings, PoissonLevels) {
  // Independent uniform levels: exponential spacings.
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<double> omega(20000);
  for (double& w : omega) w = u(rng);
  std::sort(omega.begin(), omega.end());
  const SpacingStats s = spacing_statistics(omega);
  EXPECT_EQ(s.levels, omega.size());
  EXPECT_LT(s.ks_poisson, 0.015);
  EXPECT_GT(s.ks_wigner, 0.1);
  EXPECT_NEAR(s.mean_ratio, kPoissonMeanRatio, 0.01);
}

TEST(Spacings, GoeLevels) {
  // Centre of GOE spectra (where the semicircle density is nearly flat), strung together.
  std::mt19937_64 rng(5);
  std::normal_distribution<double> g(0.0, 1.0);
  const int n = 200;
  std::vector<double> omega;
  double offset = 0.0;
  for (int sample = 0; sample < 60; ++sample) {
    Eigen::MatrixXd a(n, n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j <= i; ++j) a(i, j) = a(j, i) = (i == j ? std::sqrt(2.0) : 1.0) * g(rng);
    const Eigen::VectorXd ev = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(a, Eigen::EigenvaluesOnly).eigenvalues();
    const int lo = n / 2 - n / 10, hi = n / 2 + n / 10;
    const double mean_gap = (ev(hi) - ev(lo)) / (hi - lo);
    for (int k = lo; k <= hi; ++k) omega.push_back(offset + (ev(k) - ev(lo)) / mean_gap);
    offset = omega.back() + 1.0;
  }
  const SpacingStats s = spacing_statistics(omega);
  EXPECT_LT(s.ks_wigner, 0.03);
  EXPECT_GT(s.ks_poisson, 0.15);
  EXPECT_NEAR(s.mean_ratio, kGoeMeanRatio, 0.02);
  // The histogram is a density: it integrates to the fraction of spacings below its range.
  double integral = 0.0;
  for (double h : s.histogram) integral += h * s.histogram_max / s.histogram.size();
  EXPECT_NEAR(integral, 1.0, 0.01);
}

TEST(Spacings, ModeSelection) {
  const std::vector<double> ev{1e-9, 0.5, 1.0, 4.0, 9.0, 11.0, 2.0};
  const std::vector<double> r{500, 500, 50, 500, 500, 500, 500};
  const SpacingStats s = mode_spacing_statistics(ev, r, {1e-6, 10.0, 100.0});
  // Selected: 0.5, 4, 9, 2 -> omega sorted sqrt(.5), sqrt(2), 2, 3.
  EXPECT_EQ(s.levels, 4u);
  ASSERT_EQ(s.spacings.size(), 3u);
  const double g[3] = {std::sqrt(2.0) - std::sqrt(0.5), 2.0 - std::sqrt(2.0), 1.0};
  const double mean = (g[0] + g[1] + g[2]) / 3.0;
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(s.spacings[k], g[k] / mean, 1e-12);
}

TEST(Spacings, UndefinedWithoutTwoSpacingsOrWithDegenerateLevels) {
  auto undefined = [](const SpacingStats& s) {
    EXPECT_TRUE(std::isnan(s.ks_poisson));
    EXPECT_TRUE(std::isnan(s.ks_wigner));
    EXPECT_TRUE(std::isnan(s.mean_ratio));
    ASSERT_FALSE(s.histogram.empty());
    for (double h : s.histogram) EXPECT_TRUE(std::isnan(h));
  };
  for (const std::vector<double>& omega : {std::vector<double>{}, {1.0}, {1.0, 2.0}, {2.0, 2.0, 2.0}}) {
    SCOPED_TRACE(omega.size());
    const SpacingStats s = spacing_statistics(omega);
    EXPECT_EQ(s.levels, omega.size());
    EXPECT_EQ(s.spacings.size(), omega.empty() ? 0u : omega.size() - 1);
    undefined(s);
  }
  // Three levels, two spacings: every statistic is defined.
  const SpacingStats s = spacing_statistics(std::vector<double>{1.0, 2.0, 4.0});
  EXPECT_DOUBLE_EQ(s.mean_ratio, 0.5);
  EXPECT_FALSE(std::isnan(s.ks_poisson));
  EXPECT_FALSE(std::isnan(s.ks_wigner));
  for (double h : s.histogram) EXPECT_FALSE(std::isnan(h));
}
