// The indexed priority queue of the Next Reaction Method against a brute-force minimum.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "sim/chemistry/indexed_priority_queue.hpp"
#include "sim/chemistry/next_reaction.hpp"

using namespace cytoquake::sim;

TEST(IndexedPriorityQueue, MatchesBruteForce) {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(0.0, 100.0);
  IndexedPriorityQueue q;
  std::vector<double> ref;
  for (int step = 0; step < 20000; ++step) {
    const int op = static_cast<int>(rng() % 10);
    if (op == 0 && ref.size() < 300) {
      q.resize(ref.size() + 5);
      ref.resize(ref.size() + 5, IndexedPriorityQueue::kNever);
    } else if (op == 1 && ref.size() > 10) {
      q.resize(ref.size() - 3);
      ref.resize(ref.size() - 3);
    } else if (!ref.empty()) {
      const std::size_t id = rng() % ref.size();
      const double t = (rng() % 7 == 0) ? IndexedPriorityQueue::kNever : u(rng);
      q.set(id, t);
      ref[id] = t;
    }
    if (!ref.empty()) {
      const double m = *std::min_element(ref.begin(), ref.end());
      ASSERT_EQ(q.top_time(), m) << "step " << step;
      ASSERT_EQ(ref[q.top()], m);
    }
  }
}

namespace {

// 0 -> X at rate k1; X -> 0 at rate k2 X.
class BirthDeath : public ReactionSystem {
 public:
  BirthDeath(double k1, double k2) : k1_(k1), k2_(k2) {}
  std::size_t num_reactions() const override { return 2; }
  double propensity(std::size_t r) const override { return r == 0 ? k1_ : k2_ * static_cast<double>(x); }
  void fire(std::size_t r) override { x += r == 0 ? 1 : -1; }
  std::span<const std::uint32_t> dependents(std::size_t) const override { return deps_; }
  std::int64_t x = 0;

 private:
  double k1_, k2_;
  const std::uint32_t deps_[2] = {0, 1};
};

// A + B -> C at rate k nA nB.
class Binding : public ReactionSystem {
 public:
  Binding(std::int64_t a, std::int64_t b, double k) : a(a), b(b), k_(k) {}
  std::size_t num_reactions() const override { return 1; }
  double propensity(std::size_t) const override { return k_ * static_cast<double>(a * b); }
  void fire(std::size_t) override {
    --a;
    --b;
    ++c;
  }
  std::span<const std::uint32_t> dependents(std::size_t) const override { return {}; }
  std::int64_t a, b, c = 0;

 private:
  double k_;
};

}  // namespace
