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

namespace {

// Eigenvalues of an n x n GOE matrix (the whole spectrum: a semicircle density).
std::vector<double> goe_levels(int n, std::mt19937_64& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::MatrixXd a(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j <= i; ++j) a(i, j) = a(j, i) = (i == j ? std::sqrt(2.0) : 1.0) * g(rng);
  const Eigen::VectorXd ev = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(a, Eigen::EigenvaluesOnly).eigenvalues();
  return {ev.data(), ev.data() + ev.size()};
}

// Modes of several components whose omega = sqrt(lambda) are the given levels (shifted to be
// positive), every one delocalised and inside the selection.
struct Modes {
  std::vector<double> eigenvalues, ipr;
  std::vector<std::uint32_t> component;
  std::vector<std::size_t> component_dofs;
  void add_component(const std::vector<double>& omega, std::size_t dofs) {
    const auto c = static_cast<std::uint32_t>(component_dofs.size());
    component_dofs.push_back(dofs);
    for (double w : omega) {
      eigenvalues.push_back(w * w);
      ipr.push_back(1000.0);
      component.push_back(c);
    }
  }
};

const SpacingSelection kAll{0.0, 1e12, 100.0};

}  // namespace

TEST(Spacings, UnfoldingByTheLocalMeanRemovesASmoothDensity) {
  // Spacings growing linearly: in the interior the centred local mean is the spacing itself.
  std::vector<double> d;
  for (int k = 1; k <= 40; ++k) d.push_back(0.5 * k);
  const auto u = unfold_by_local_mean(d, 11);
  ASSERT_EQ(u.size(), d.size());
  for (std::size_t k = 5; k + 5 < d.size(); ++k) EXPECT_NEAR(u[k], 1.0, 1e-12) << k;
  // At the ends the window stays inside: the first spacing is divided by the mean of the first 11.
  EXPECT_NEAR(u[0], 0.5 / (0.5 * 6.0), 1e-12);
  // Fewer spacings than the window: the mean of all of them.
  const auto short_u = unfold_by_local_mean(std::vector<double>{1.0, 3.0}, 11);
  EXPECT_EQ(short_u, (std::vector<double>{0.5, 1.5}));
  // A window of zeros has no scale: that spacing is left out. (Window 2 around k: spacings
  // k - 1 and k, moved inside; only the last window holds the 6.)
  EXPECT_EQ(unfold_by_local_mean(std::vector<double>{0.0, 0.0, 0.0, 6.0}, 2), (std::vector<double>{2.0}));
  EXPECT_THROW(unfold_by_local_mean(d, 0), std::invalid_argument);
}

TEST(Spacings, PerComponentRecipeSeesTheRepulsionThatMergingComponentsHides) {
  // Four independent GOE blocks: within each, Wigner-Dyson spacings on a semicircle density.
  // Merged into one sequence (the study's recipe) their levels interleave without repulsion.
  std::mt19937_64 rng(17);
  Modes m;
  for (int c = 0; c < 4; ++c) {
    auto e = goe_levels(300, rng);
    for (double& x : e) x += 100.0;
    m.add_component(e, 900);
  }
  const ComponentSpacingStats s =
      component_spacing_statistics(m.eigenvalues, m.ipr, m.component, m.component_dofs, kAll, 40.0);
  EXPECT_EQ(s.pooled_components, 4u);
  EXPECT_EQ(s.pooled.levels, 1200u);
  EXPECT_EQ(s.pooled.spacings.size(), 1196u);
  EXPECT_LT(s.pooled.ks_wigner, 0.05);
  EXPECT_GT(s.pooled.ks_poisson, 0.2);
  EXPECT_NEAR(s.pooled.mean_ratio, kGoeMeanRatio, 0.03);
  EXPECT_EQ(s.largest.levels, 300u);  // the first of the equally large components
  EXPECT_NEAR(s.largest.mean_ratio, kGoeMeanRatio, 0.06);
  const SpacingStats study = mode_spacing_statistics(m.eigenvalues, m.ipr, kAll);
  EXPECT_GT(study.ks_wigner, 0.15);
  EXPECT_LT(study.mean_ratio, 0.47);
}

TEST(Spacings, PerComponentRecipeOnPoissonLevelsWithAVaryingDensity) {
  // Uniform levels in x, omega = x^2 + 1: exponential spacings under a density that varies by
  // a factor of 5 across the band, which the global mean does not remove and unfolding does.
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> u(0.0, 2.0);
  Modes m;
  std::vector<double> omega(3000);
  for (double& w : omega) {
    const double x = u(rng);
    w = 1.0 + x * x;
  }
  m.add_component(omega, 9000);
  const ComponentSpacingStats s =
      component_spacing_statistics(m.eigenvalues, m.ipr, m.component, m.component_dofs, kAll, 40.0);
  EXPECT_LT(s.pooled.ks_poisson, 0.04);
  EXPECT_NEAR(s.pooled.mean_ratio, kPoissonMeanRatio, 0.02);
  const SpacingStats study = mode_spacing_statistics(m.eigenvalues, m.ipr, kAll);
  EXPECT_GT(study.ks_poisson, 2.0 * s.pooled.ks_poisson);
}

TEST(Spacings, IdenticalComponentsAreNotDegenerateLevels) {
  // Two copies of one component (as identical free filaments are): the study's recipe sees
  // exactly degenerate pairs, the per-component recipe the spacings of one copy.
  std::mt19937_64 rng(29);
  auto e = goe_levels(120, rng);
  for (double& x : e) x += 60.0;
  Modes one, two;
  one.add_component(e, 360);
  two.add_component(e, 360);
  two.add_component(e, 360);
  const auto s1 = component_spacing_statistics(one.eigenvalues, one.ipr, one.component, one.component_dofs, kAll, 40.0);
  const auto s2 = component_spacing_statistics(two.eigenvalues, two.ipr, two.component, two.component_dofs, kAll, 40.0);
  EXPECT_EQ(s2.pooled_components, 2u);
  EXPECT_EQ(s2.pooled.ks_wigner, s1.pooled.ks_wigner);
  EXPECT_EQ(s2.pooled.ks_poisson, s1.pooled.ks_poisson);
  EXPECT_EQ(s2.pooled.mean_ratio, s1.pooled.mean_ratio);
  const SpacingStats study = mode_spacing_statistics(two.eigenvalues, two.ipr, kAll);
  const auto zeros = std::count(study.spacings.begin(), study.spacings.end(), 0.0);
  EXPECT_EQ(zeros, 120);
}

TEST(Spacings, PerComponentRecipeLeavesOutFloppyModesAndSmallComponents) {
  std::mt19937_64 rng(31);
  auto e = goe_levels(60, rng);
  for (double& x : e) x += 30.0;
  Modes m;
  m.add_component(e, 600);
  // Floppy modes of the same component: far below the soft band.
  for (double l : {1e-8, 3e-6, 2e-4, 0.039}) {
    m.eigenvalues.push_back(l);
    m.ipr.push_back(1000.0);
    m.component.push_back(0);
  }
  // A small component with five levels: below min_levels (8), so not pooled.
  m.add_component({2.0, 2.5, 3.1, 3.3, 4.0}, 15);
  SpacingSelection sel = kAll;
  sel.lambda_min = 1e-6;  // the noise floor
  const auto s = component_spacing_statistics(m.eigenvalues, m.ipr, m.component, m.component_dofs, sel, 40.0);
  EXPECT_DOUBLE_EQ(s.lambda_floor, 0.04);  // 1e-3 lambda_T above the noise floor
  EXPECT_EQ(s.pooled_components, 1u);
  EXPECT_EQ(s.pooled.levels, 60u);
  EXPECT_EQ(s.largest.levels, 60u);
  // Undefined with too few levels: a single small component.
  Modes small;
  small.add_component({2.0, 2.5}, 6);
  const auto u = component_spacing_statistics(small.eigenvalues, small.ipr, small.component, small.component_dofs, sel, 40.0);
  EXPECT_EQ(u.pooled_components, 0u);
  EXPECT_TRUE(std::isnan(u.pooled.ks_poisson));
  EXPECT_TRUE(std::isnan(u.pooled.mean_ratio));
  EXPECT_TRUE(std::isnan(u.largest.ks_wigner));
  for (double h : u.pooled.histogram) EXPECT_TRUE(std::isnan(h));
  EXPECT_THROW(component_spacing_statistics(small.eigenvalues, small.ipr, small.component, {}, sel, 40.0),
               std::invalid_argument);
}
