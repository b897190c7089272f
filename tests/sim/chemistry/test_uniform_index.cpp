// Uniform indices from the engine: unbiased (within 5 sigma per bin), reproducible, and an
// error for an empty range.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include "sim/chemistry/uniform_index.hpp"

using namespace cytoquake::sim;

TEST(UniformIndex, IsUnbiased) {
  std::mt19937_64 rng(1);
  std::vector<int> hist(7, 0);
  const int n = 70000;
  for (int k = 0; k < n; ++k) ++hist[uniform_index(rng, 7)];
  for (int h : hist) EXPECT_NEAR(h, n / 7.0, 5.0 * std::sqrt(n / 7.0));
  EXPECT_THROW(uniform_index(rng, 0), std::invalid_argument);
}

TEST(UniformIndex, SameSeedSameSequence) {
  std::mt19937_64 a(9), b(9);
  for (int k = 0; k < 100; ++k) EXPECT_EQ(uniform_index(a, 1000003), uniform_index(b, 1000003));
}
