// Mode measures: classification, level-spacing statistics on synthetic Poisson and GOE
// spectra, the density-of-states histogram, and motion projections.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <random>

#include "sim/mechanics/force_field.hpp"
#include "slepc_environment.hpp"
#include "stability/hessian.hpp"
#include "stability/measures.hpp"
#include "stability/modes.hpp"
#include "stability/projection.hpp"
#include "stability/slepc_session.hpp"
#include "stability/spacings.hpp"

using namespace cytoquake;
using namespace cytoquake::stability;

TEST(ClassifyModes, CountsAndMeans) {
  const std::vector<double> ev{-1.0, -1e-9, 0.0, 2e-9, 0.5, 2.0, 39.9, 40.0, 100.0};
  const std::vector<double> r{5, 6, 7, 8, 9, 10, 11, 12, 13};
  const ModeCounts c = classify_modes(ev, r, 1e-8, 40.0);
  EXPECT_EQ(c.unstable, 1u);
  EXPECT_EQ(c.soft, 6u);  // -1e-9, 0, 2e-9, 0.5, 2, 39.9
  EXPECT_EQ(c.stiff, 2u);
  EXPECT_DOUBLE_EQ(c.mean_ipr_stable, (6 + 7 + 8 + 9 + 10 + 11 + 12 + 13) / 8.0);
  EXPECT_NEAR(c.geometric_mean_stable,
              std::exp((std::log(0.5) + std::log(2.0) + std::log(39.9) + std::log(40.0) + std::log(100.0)) / 5.0),
              1e-12);
  EXPECT_THROW(classify_modes(ev, std::vector<double>(3), 0.0), std::invalid_argument);
}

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

TEST(DensityHistogram, NormalisedCounts) {
  const std::vector<double> v{0.1, 0.2, 0.3, 1.5, 2.5, 2.6, -1.0};
  const auto h = density_histogram(v, 0.0, 3.0, 3);
  EXPECT_DOUBLE_EQ(h[0], 3.0 / 7.0);
  EXPECT_DOUBLE_EQ(h[1], 1.0 / 7.0);
  EXPECT_DOUBLE_EQ(h[2], 2.0 / 7.0);
  EXPECT_THROW(density_histogram(v, 1.0, 1.0, 3), std::invalid_argument);
}

TEST(Projection, DisplacementAlongOneModeGivesItsEigenvalue) {
  sim::Network net;
  net.box = {1000, 1000, 1000};
  net.filaments.push_back({{{400, 400, 400}, {454, 405, 401}, {505, 420, 398}, {560, 418, 405}}, {20, 20, 20}, {}});
  net.filaments.push_back({{{430, 440, 400}, {470, 470, 410}, {500, 515, 420}}, {20, 19}, {}});
  net.linkers.push_back({{0, 1, 0.3}, {1, 0, 0.6}, 30.0});
  sim::ForceField ff(net, {});
  const auto x = net.positions();
  const BlockHessian h = assemble_hessian(ff, x);
  const ModeSet m = full_modes(h, true);
  const std::size_t n = h.dofs();
  for (std::size_t k : {std::size_t{3}, n / 2, n - 1}) {
    std::vector<double> d(m.vectors.begin() + k * n, m.vectors.begin() + (k + 1) * n);
    for (double& v : d) v *= -7.5;  // any length and sign
    const MotionProjection p = project_motion(d, h, m.eigenvalues, m.ipr, m.vectors, 1e-8, 40.0);
    EXPECT_NEAR(p.lambda_p, m.eigenvalues[k], 1e-9 * std::max(1.0, std::abs(m.eigenvalues[k]))) << k;
    EXPECT_NEAR(p.dHd, m.eigenvalues[k], 1e-9 * std::max(1.0, std::abs(m.eigenvalues[k]))) << k;
    EXPECT_NEAR(p.captured_weight, 1.0, 1e-12);
    EXPECT_NEAR(std::abs(p.dk[k]), 1.0, 1e-12);
  }
  // A random displacement: the full spectrum captures all of it and lambda_P = d^T H d.
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<double> d(n);
  for (double& v : d) v = g(rng);
  const MotionProjection p = project_motion(d, h, m.eigenvalues, m.ipr, m.vectors, 1e-8, 40.0);
  EXPECT_NEAR(p.captured_weight, 1.0, 1e-10);
  EXPECT_NEAR(p.lambda_p, p.dHd, 1e-9 * std::abs(p.dHd));
  EXPECT_GT(p.n_soft, 0.0);
  EXPECT_THROW(project_motion(std::vector<double>(n, 0.0), h, m.eigenvalues, m.ipr, m.vectors, 0, 40),
               std::invalid_argument);
}
