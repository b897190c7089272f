// BlockCholesky against a dense Cholesky of the same matrix.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <random>
#include <set>
#include <stdexcept>
#include <utility>
#include <vector>

#include "sim/minimize/block_cholesky.hpp"

using cytoquake::sim::BlockCholesky;

namespace {

// A random SPD matrix of n beads with a chain plus random long-range couplings (the
// structure of filaments and cross-links), written into f and returned dense.
Eigen::MatrixXd random_spd(std::size_t n, std::mt19937_64& rng, BlockCholesky& f,
                           std::vector<std::pair<std::uint32_t, std::uint32_t>>& pairs) {
  std::uniform_int_distribution<std::uint32_t> bead(0, static_cast<std::uint32_t>(n - 1));
  std::set<std::pair<std::uint32_t, std::uint32_t>> seen;
  for (std::uint32_t i = 0; i + 1 < n; ++i) seen.insert({i, i + 1});
  const std::size_t target = std::min(2 * n, n * (n - 1) / 2);
  while (seen.size() < target) {
    const std::uint32_t a = bead(rng), b = bead(rng);
    if (a != b) seen.insert({std::min(a, b), std::max(a, b)});
  }
  pairs.assign(seen.begin(), seen.end());
  if (!pairs.empty()) pairs.emplace_back(pairs[0].second, pairs[0].first);  // both orders, a duplicate
  f.analyze(n, pairs);
  // A = sum over pairs of w w^T (x) S (springs, PSD) + 0.1 I.
  std::normal_distribution<double> g(0.0, 1.0);
  const auto dim = static_cast<Eigen::Index>(3 * n);
  Eigen::MatrixXd a = 0.1 * Eigen::MatrixXd::Identity(dim, dim);
  for (const auto& [i, j] : seen) {
    Eigen::Matrix3d m;
    for (int r = 0; r < 9; ++r) m(r / 3, r % 3) = g(rng);
    const Eigen::Matrix3d s = m * m.transpose();
    a.block<3, 3>(3 * i, 3 * i) += s;
    a.block<3, 3>(3 * j, 3 * j) += s;
    a.block<3, 3>(3 * i, 3 * j) -= s;
    a.block<3, 3>(3 * j, 3 * i) -= s;
  }
  f.clear_values();
  auto v = f.values();
  auto put = [&](std::uint32_t i, std::uint32_t j) {
    const BlockCholesky::Slot s = f.slot(i, j);
    const Eigen::Matrix3d blk = s.transposed ? Eigen::Matrix3d(a.block<3, 3>(3 * j, 3 * i))
                                             : Eigen::Matrix3d(a.block<3, 3>(3 * i, 3 * j));
    for (int r = 0; r < 9; ++r) v[9 * s.index + r] = blk(r / 3, r % 3);
  };
  for (std::uint32_t i = 0; i < n; ++i) put(i, i);
  for (const auto& [i, j] : seen) put(j, i);  // the lower orientation: slot() transposes
  return a;
}

}  // namespace

TEST(BlockCholesky, SolvesLikeADenseCholesky) {
  std::mt19937_64 rng(11);
  for (std::size_t n : {1u, 2u, 7u, 60u, 300u}) {
    BlockCholesky f;
    std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
    const Eigen::MatrixXd a = random_spd(n, rng, f, pairs);
    f.factorize();
    std::normal_distribution<double> g(0.0, 1.0);
    Eigen::VectorXd b(3 * n);
    for (auto& v : b) v = g(rng);
    std::vector<double> x(3 * n);
    f.solve(std::span<const double>(b.data(), 3 * n), x);
    const Eigen::VectorXd ref = a.llt().solve(b);
    const Eigen::Map<const Eigen::VectorXd> xv(x.data(), static_cast<Eigen::Index>(3 * n));
    EXPECT_LT((xv - ref).norm(), 1e-10 * ref.norm()) << n;
    EXPECT_LT((a * xv - b).norm(), 1e-10 * b.norm()) << n;
    // In place.
    std::vector<double> y(b.data(), b.data() + 3 * n);
    f.solve(y, y);
    EXPECT_EQ(y, x);
  }
}

TEST(BlockCholesky, AnalyzeGivesTheSlotsOfItsPairsInOrder) {
  std::mt19937_64 rng(17);
  for (std::size_t n : {2u, 9u, 120u}) {
    BlockCholesky f;
    std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
    random_spd(n, rng, f, pairs);
    pairs.insert(pairs.end(), pairs.begin(), pairs.begin() + static_cast<std::ptrdiff_t>(pairs.size() / 2));  // duplicates
    for (std::size_t q = 0; q < pairs.size(); q += 3) std::swap(pairs[q].first, pairs[q].second);
    f.analyze(n, pairs);
    const auto slots = f.pair_slots();
    ASSERT_EQ(slots.size(), pairs.size());
    std::set<std::uint32_t> used;
    for (std::size_t q = 0; q < pairs.size(); ++q) {
      const BlockCholesky::Slot want = f.slot(pairs[q].first, pairs[q].second);
      EXPECT_EQ(slots[q].index, want.index) << n << " pair " << q;
      EXPECT_EQ(slots[q].transposed, want.transposed) << n << " pair " << q;
      used.insert(want.index);
    }
    for (std::uint32_t i = 0; i < n; ++i) {
      EXPECT_EQ(f.diagonal_slot(i).index, f.slot(i, i).index) << n << " bead " << i;
      EXPECT_FALSE(used.count(f.diagonal_slot(i).index));
    }
  }
}

TEST(BlockCholesky, FactorHasNoMoreFillThanTheDenseTriangle) {
  std::mt19937_64 rng(3);
  BlockCholesky f;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
  const std::size_t n = 200;
  random_spd(n, rng, f, pairs);
  f.factorize();
  EXPECT_GE(f.factor_blocks(), n + pairs.size() - 1);  // at least the pattern of A
  EXPECT_LT(f.factor_blocks(), n * (n + 1) / 2);
}

TEST(BlockCholesky, RejectsIndefiniteMatricesAndBadPatterns) {
  BlockCholesky f;
  const std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs{{0, 1}};
  f.analyze(2, pairs);
  auto v = f.values();
  // [[I, 2I], [2I, I]] is indefinite.
  const auto d0 = f.slot(0, 0), d1 = f.slot(1, 1), o = f.slot(0, 1);
  for (int k : {0, 4, 8}) {
    v[9 * d0.index + k] = 1.0;
    v[9 * d1.index + k] = 1.0;
    v[9 * o.index + k] = 2.0;
  }
  EXPECT_THROW(f.factorize(), std::runtime_error);
  EXPECT_THROW(f.slot(0, 2), std::out_of_range);
  const std::vector<std::pair<std::uint32_t, std::uint32_t>> bad{{0, 0}};
  EXPECT_THROW(f.analyze(2, bad), std::invalid_argument);
  BlockCholesky g;
  g.analyze(3, pairs);
  EXPECT_THROW(g.slot(0, 2), std::invalid_argument);  // (0, 2) not in the pattern
}

namespace {

// Writes into f (analyzed with a pattern holding `blocks`) the same deterministic SPD matrix
// for the same blocks: a spring per block plus 0.1 I.
void fill_springs(BlockCholesky& f, std::size_t n, const std::set<std::pair<std::uint32_t, std::uint32_t>>& blocks) {
  f.clear_values();
  auto v = f.values();
  auto add = [&](std::uint32_t i, std::uint32_t j, double w) {
    const BlockCholesky::Slot s = f.slot(i, j);
    for (int k : {0, 4, 8}) v[9 * s.index + k] += w;
    v[9 * s.index + 1] += 0.01 * w;  // a little off-diagonal, the same in both orientations
    v[9 * s.index + 3] += 0.01 * w;
  };
  for (std::uint32_t i = 0; i < n; ++i) add(i, i, 0.1);
  for (const auto& [i, j] : blocks) {
    const double w = 1.0 + 0.001 * (i + 7 * j % 13);
    add(i, i, w);
    add(j, j, w);
    add(i, j, -w);
  }
}

std::vector<double> solve_with(BlockCholesky& f, std::size_t n,
                               const std::set<std::pair<std::uint32_t, std::uint32_t>>& blocks) {
  fill_springs(f, n, blocks);
  f.factorize();
  std::vector<double> b(3 * n), x(3 * n);
  for (std::size_t k = 0; k < b.size(); ++k) b[k] = std::sin(0.37 * static_cast<double>(k));
  f.solve(b, x);
  return x;
}

}  // namespace

TEST(BlockCholesky, AnalyzingAgainGivesTheFactorOfAFreshAnalysisBitForBit) {
  // analyze() keeps its ordering and symbolic factorisation when the block set is the same
  // (in any order, with duplicates); any other set (one block fewer, one more, another bead
  // count) is analysed afresh. Either way every number equals a fresh object's.
  const std::size_t n = 80;
  std::mt19937_64 rng(29);
  std::uniform_int_distribution<std::uint32_t> bead(0, n - 1);
  std::set<std::pair<std::uint32_t, std::uint32_t>> a;
  for (std::uint32_t i = 0; i + 1 < n; ++i) a.insert({i, i + 1});
  while (a.size() < 160) {
    const std::uint32_t i = bead(rng), j = bead(rng);
    if (i != j) a.insert({std::min(i, j), std::max(i, j)});
  }
  std::set<std::pair<std::uint32_t, std::uint32_t>> fewer = a, more = a;
  fewer.erase(std::next(fewer.begin(), 40));
  more.insert({0, n - 1});
  auto listed = [&](const std::set<std::pair<std::uint32_t, std::uint32_t>>& s, bool shuffled) {
    std::vector<std::pair<std::uint32_t, std::uint32_t>> v(s.begin(), s.end());
    if (shuffled) {
      std::shuffle(v.begin(), v.end(), rng);
      v.insert(v.end(), v.begin(), v.begin() + 10);
      for (std::size_t q = 0; q < v.size(); q += 4) std::swap(v[q].first, v[q].second);
    }
    return v;
  };
  BlockCholesky kept;
  for (const auto* s : {&a, &a, &fewer, &a, &more, &more}) {
    const auto pairs = listed(*s, true);
    kept.analyze(n, pairs);
    const std::vector<double> got = solve_with(kept, n, *s);
    BlockCholesky fresh;
    fresh.analyze(n, listed(*s, false));
    EXPECT_EQ(got, solve_with(fresh, n, *s));
    for (std::size_t q = 0; q < pairs.size(); ++q) {
      EXPECT_EQ(kept.pair_slots()[q].index, kept.slot(pairs[q].first, pairs[q].second).index);
      EXPECT_EQ(kept.pair_slots()[q].transposed, kept.slot(pairs[q].first, pairs[q].second).transposed);
    }
  }
  // Another bead count: analysed afresh (the pattern's indices would not fit).
  kept.analyze(n + 1, listed(a, true));
  BlockCholesky fresh;
  fresh.analyze(n + 1, listed(a, false));
  EXPECT_EQ(solve_with(kept, n + 1, a), solve_with(fresh, n + 1, a));
}
