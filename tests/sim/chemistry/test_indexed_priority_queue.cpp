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
