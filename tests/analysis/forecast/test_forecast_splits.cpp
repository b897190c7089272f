// The forecast's train/test protocol: random and time-blocked splits (disjoint, covering,
// seeded), the balanced test set, and the PR AUC* (0 for uninformative scores, 1 - base rate
// for a perfect ranking).
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>

#include "analysis/forecast/splits.hpp"

using namespace cytoquake::analysis;

TEST(ForecastSplits, RandomSplitsAreDisjointCoveringAndSeeded) {
  std::mt19937_64 rng(3);
  const Split s = random_split(300, 2.0 / 3.0, rng);
  EXPECT_EQ(s.train.size(), 200u);
  EXPECT_EQ(s.test.size(), 100u);
  std::set<std::size_t> all(s.train.begin(), s.train.end());
  all.insert(s.test.begin(), s.test.end());
  EXPECT_EQ(all.size(), 300u);
  EXPECT_TRUE(std::is_sorted(s.train.begin(), s.train.end()));
  std::mt19937_64 again(3);
  EXPECT_EQ(random_split(300, 2.0 / 3.0, again).test, s.test);
  // Every sample is tested about a third of the time over many splits.
  std::vector<int> tested(30, 0);
  std::mt19937_64 many(5);
  for (int k = 0; k < 3000; ++k)
    for (std::size_t i : random_split(30, 2.0 / 3.0, many).test) ++tested[i];
  for (int c : tested) EXPECT_NEAR(c / 3000.0, 1.0 / 3.0, 0.04);
  EXPECT_THROW(random_split(10, 1.0, rng), std::invalid_argument);
}

TEST(ForecastSplits, BlockedSplitsTestOneStretchOfTime) {
  const Split s = blocked_split(10, 1, 3);  // parts of 4, 3, 3
  EXPECT_EQ(s.test, (std::vector<std::size_t>{4, 5, 6}));
  EXPECT_EQ(s.train, (std::vector<std::size_t>{0, 1, 2, 3, 7, 8, 9}));
  EXPECT_EQ(blocked_split(10, 0, 3).test.size(), 4u);
  EXPECT_EQ(blocked_split(10, 2, 3).test, (std::vector<std::size_t>{7, 8, 9}));
  EXPECT_THROW(blocked_split(10, 3, 3), std::invalid_argument);
  EXPECT_THROW(blocked_split(10, 0, 1), std::invalid_argument);
}

TEST(ForecastSplits, TheBalancedSetHoldsEveryEventAndAsManyOthers) {
  std::vector<std::uint8_t> labels(100, 0);
  for (std::size_t i = 0; i < 100; i += 9) labels[i] = 1;  // 12 events
  std::vector<std::size_t> subset(100);
  for (std::size_t i = 0; i < 100; ++i) subset[i] = i;
  std::mt19937_64 rng(1);
  const auto b = balanced_subset(subset, labels, rng);
  std::size_t events = 0;
  for (std::size_t i : b) events += labels[i];
  EXPECT_EQ(events, 12u);
  EXPECT_EQ(b.size(), 24u);
  EXPECT_TRUE(std::is_sorted(b.begin(), b.end()));
  // More events than others: every sample.
  std::vector<std::uint8_t> mostly(10, 1);
  mostly[3] = 0;
  EXPECT_EQ(balanced_subset(std::span<const std::size_t>(subset.data(), 10), mostly, rng).size(), 10u);
}

TEST(ForecastSplits, PrAucStarIsZeroForNoiseAndOneMinusTheBaseRateWhenPerfect) {
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<double> scores;
  std::vector<std::uint8_t> labels;
  for (int i = 0; i < 20000; ++i) {
    labels.push_back(i % 10 == 0);
    scores.push_back(u(rng));
  }
  EXPECT_NEAR(pr_auc_star(scores, labels), 0.0, 0.01);
  std::vector<double> perfect;
  for (auto l : labels) perfect.push_back(l ? 1.0 + u(rng) : u(rng));
  EXPECT_NEAR(pr_auc_star(perfect, labels), 0.9, 1e-12);
  EXPECT_TRUE(std::isnan(pr_auc_star(std::vector<double>{1, 2}, std::vector<std::uint8_t>{0, 0})));
}
