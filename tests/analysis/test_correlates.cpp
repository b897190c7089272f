// Categories and correlates: the category boundaries, the Wilcoxon rank-sum test against a
// hand-computed case with ties and a tabulated one without, its calibration under the null,
// the study's subsampling, summaries, rank-size curves.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "analysis/correlates.hpp"

using namespace cytoquake::analysis;

TEST(Correlates, CategoryBoundaries) {
  EXPECT_EQ(du_category(-100.5, 100.0), 0u);
  EXPECT_EQ(du_category(-100.0, 100.0), 1u);
  EXPECT_EQ(du_category(-1e-9, 100.0), 1u);
  EXPECT_EQ(du_category(0.0, 100.0), 2u);
  EXPECT_EQ(du_category(100.0, 100.0), 2u);
  EXPECT_EQ(du_category(100.01, 100.0), 3u);
  EXPECT_STREQ(kCategoryNames[0], "release");
  EXPECT_STREQ(kCategoryNames[3], "gain");
}

TEST(Correlates, RankSumByHandWithTies) {
  // Pooled ranks: 1 -> 1; the three 2s -> 3; 3 -> 5; 4 -> 6; the two 5s -> 7.5; 6 -> 9.
  // R_x = 1 + 3 + 3 + 6 = 13, U_x = 13 - 10 = 3, U = max(3, 17) = 17, mean 10;
  // ties: (27 - 3) + (8 - 2) = 30; sigma^2 = 20 / 12 (10 - 30 / 72).
  const std::vector<double> x{1, 2, 2, 4}, y{2, 3, 5, 5, 6};
  const RankSumTest t = wilcoxon_rank_sum(x, y);
  EXPECT_DOUBLE_EQ(t.u, 3.0);
  const double z = (17.0 - 10.0 - 0.5) / std::sqrt(20.0 / 12.0 * (10.0 - 30.0 / 72.0));
  EXPECT_NEAR(t.z, z, 1e-12);
  EXPECT_NEAR(t.p, std::erfc(z / std::sqrt(2.0)), 1e-12);
  // Symmetric in its p-value.
  EXPECT_NEAR(wilcoxon_rank_sum(y, x).p, t.p, 1e-15);
  EXPECT_DOUBLE_EQ(wilcoxon_rank_sum(y, x).u, 17.0);
}

TEST(Correlates, RankSumTabulatedAndDegenerate) {
  // scipy.stats.mannwhitneyu([1..5], [6..10], method="asymptotic"): p = 0.01219 (z = 2.5067).
  const std::vector<double> a{1, 2, 3, 4, 5}, b{6, 7, 8, 9, 10};
  const RankSumTest t = wilcoxon_rank_sum(a, b);
  EXPECT_NEAR(t.z, 2.50672, 1e-5);
  EXPECT_NEAR(t.p, 0.012186, 2e-6);
  // Identical samples: p = 1 (clipped); all values equal: no spread, NaN; empty: NaN.
  EXPECT_DOUBLE_EQ(wilcoxon_rank_sum(a, a).p, 1.0);
  EXPECT_TRUE(std::isnan(wilcoxon_rank_sum(std::vector<double>{2, 2}, std::vector<double>{2, 2, 2}).p));
  EXPECT_TRUE(std::isnan(wilcoxon_rank_sum(a, std::vector<double>{}).p));
  EXPECT_EQ(significance_stars(0.2), "-");
  EXPECT_EQ(significance_stars(0.04), "*");
  EXPECT_EQ(significance_stars(0.009), "**");
  EXPECT_EQ(significance_stars(0.0009), "***");
  EXPECT_EQ(significance_stars(std::nan("")), "n/a");
}

TEST(Correlates, RankSumIsCalibratedUnderTheNullAndPowerfulUnderAShift) {
  std::mt19937_64 rng(3);
  std::exponential_distribution<double> e(1.0);
  int rejected = 0, detected = 0;
  const int trials = 2000;
  for (int k = 0; k < trials; ++k) {
    std::vector<double> x(60), y(80), z(80);
    for (auto& v : x) v = e(rng);
    for (auto& v : y) v = e(rng);
    for (auto& v : z) v = e(rng) + 0.5;
    rejected += wilcoxon_rank_sum(x, y).p < 0.05;
    detected += wilcoxon_rank_sum(x, z).p < 0.05;
  }
  // 5% +- 3 binomial sd (0.49%); a shift of half a scale is found nearly always.
  EXPECT_NEAR(static_cast<double>(rejected) / trials, 0.05, 0.015);
  EXPECT_GT(static_cast<double>(detected) / trials, 0.9);
}

TEST(Correlates, SubsamplesTheMiddleCategoriesOnly) {
  std::vector<double> dU, obs;
  for (int i = 0; i < 20; ++i) dU.push_back(-150.0), obs.push_back(10.0 + i);
  for (int i = 0; i < 1000; ++i) dU.push_back(-50.0), obs.push_back(i);
  for (int i = 0; i < 700; ++i) dU.push_back(30.0), obs.push_back(i);
  for (int i = 0; i < 5; ++i) dU.push_back(200.0), obs.push_back(std::nan(""));
  for (int i = 0; i < 7; ++i) dU.push_back(250.0), obs.push_back(1.0);
  const CorrelateReport r = correlate(dU, obs, {.threshold_kT = 100.0, .subsample = 300, .seed = 9});
  EXPECT_EQ(r.undefined, 5u);
  EXPECT_EQ(r.cycles, (std::array<std::size_t, 4>{20, 1000, 700, 7}));
  EXPECT_EQ(r.values[0].size(), 20u);
  EXPECT_EQ(r.values[1].size(), 300u);
  EXPECT_EQ(r.values[2].size(), 300u);
  EXPECT_EQ(r.values[3].size(), 7u);
  EXPECT_TRUE(std::is_sorted(r.values[1].begin(), r.values[1].end()));  // row order kept
  // A uniform subsample of 0..999: its mean near 499.5 (sd of the mean ~ 14).
  EXPECT_NEAR(r.summary[1].mean, 499.5, 60.0);
  EXPECT_DOUBLE_EQ(r.summary[0].median, 19.5);
  EXPECT_DOUBLE_EQ(r.summary[0].q1, 14.75);
  EXPECT_TRUE(std::isnan(r.tests[2][2].p));
  EXPECT_EQ(r.tests[0][3].p, r.tests[3][0].p);
  // The same seed draws the same subsample; --subsample 0 keeps every cycle.
  EXPECT_EQ(correlate(dU, obs, {.threshold_kT = 100.0, .subsample = 300, .seed = 9}).values[1], r.values[1]);
  EXPECT_EQ(correlate(dU, obs, {.threshold_kT = 100.0, .subsample = 0, .seed = 9}).values[1].size(), 1000u);
  EXPECT_THROW(correlate(dU, std::vector<double>{1.0}, {}), std::invalid_argument);
}

TEST(Correlates, RankSizeCurves) {
  const std::vector<std::vector<double>> rows{{1.0, 5.0, 3.0}, {2.0, std::nan(""), 4.0}, {6.0}};
  const RankSize r = rank_size(rows);
  ASSERT_EQ(r.mean.size(), 3u);
  EXPECT_DOUBLE_EQ(r.mean[0], 5.0);  // 5, 4, 6
  EXPECT_DOUBLE_EQ(r.sd[0], 1.0);
  EXPECT_DOUBLE_EQ(r.mean[1], 2.5);  // 3, 2
  EXPECT_EQ(r.rows[2], 1u);
  EXPECT_DOUBLE_EQ(r.mean[2], 1.0);
  EXPECT_TRUE(std::isnan(r.sd[2]));
}
