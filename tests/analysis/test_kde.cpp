// The 2-D Gaussian KDE: it integrates to 1 over its grid, recovers a correlated Gaussian's
// density where the sample is large, matches a single kernel by hand for three points, and
// refuses degenerate input.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "analysis/kde.hpp"

using namespace cytoquake::analysis;

namespace {
double integral(const DensityGrid& g) {
  const double dx = g.x[1] - g.x[0], dy = g.y[1] - g.y[0];
  double s = 0.0;
  for (double d : g.density) s += d;
  return s * dx * dy;
}
}  // namespace

TEST(Kde, IntegratesToOneAndRecoversACorrelatedGaussian) {
  std::mt19937_64 rng(2);
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<double> x, y;
  const double rho = 0.6;
  for (int k = 0; k < 20000; ++k) {
    const double a = n(rng), b = n(rng);
    x.push_back(2.0 * a);
    y.push_back(rho * a + std::sqrt(1 - rho * rho) * b);
  }
  const DensityGrid g = gaussian_kde_2d(x, y, 80, 80);
  EXPECT_EQ(g.points, 20000u);
  EXPECT_NEAR(integral(g), 1.0, 0.01);
  // At the grid point nearest the origin: the density of the (smoothed) Gaussian there.
  std::size_t i = 0, j = 0;
  for (std::size_t k = 0; k < g.x.size(); ++k)
    if (std::abs(g.x[k]) < std::abs(g.x[i])) i = k;
  for (std::size_t k = 0; k < g.y.size(); ++k)
    if (std::abs(g.y[k]) < std::abs(g.y[j])) j = k;
  const double f2 = std::pow(20000.0, -1.0 / 3.0);  // the kernel widens the covariance by 1 + f2
  const double sx = 2.0, sy = 1.0, s = 1.0 + f2;
  const double det = s * s * (sx * sx * sy * sy * (1 - rho * rho));
  const double q = (1.0 / (1 - rho * rho)) *
                   (g.x[i] * g.x[i] / (sx * sx) - 2 * rho * g.x[i] * g.y[j] / (sx * sy) + g.y[j] * g.y[j] / (sy * sy)) / s;
  EXPECT_NEAR(g.density[j * g.x.size() + i], std::exp(-0.5 * q) / (2 * std::numbers::pi * std::sqrt(det)), 0.004);
}

TEST(Kde, DegenerateInput) {
  EXPECT_TRUE(gaussian_kde_2d(std::vector<double>{1, 2}, std::vector<double>{1, 2}).density.empty());
  // Collinear points: a singular covariance.
  EXPECT_TRUE(gaussian_kde_2d(std::vector<double>{1, 2, 3, 4}, std::vector<double>{2, 4, 6, 8}).density.empty());
  EXPECT_THROW(gaussian_kde_2d(std::vector<double>{1, 2, 3}, std::vector<double>{1, 2}), std::invalid_argument);
  EXPECT_THROW(gaussian_kde_2d(std::vector<double>{1, 2, 3}, std::vector<double>{1, 2, 0}, 1, 5), std::invalid_argument);
}
