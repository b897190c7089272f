// The memo of excluded-volume pair results: found by exact coordinates only, in order or not.
#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>

#include "sim/mechanics/pair_memo.hpp"

using namespace cytoquake::sim;

TEST(PairMemo, FindsExactlyTheStoredCoordinates) {
  PairMemo memo;
  EXPECT_EQ(memo.find({}), nullptr);
  PairMemo::Entry e{};
  for (std::size_t i = 0; i < 12; ++i) e.y[i] = 0.1 * static_cast<double>(i);
  e.energy = 2.5;
  memo.begin(1);
  memo.add(e);
  EXPECT_EQ(memo.find(e.y), nullptr);  // not before commit
  memo.commit();
  ASSERT_NE(memo.find(e.y), nullptr);
  EXPECT_EQ(memo.find(e.y)->energy, 2.5);
  auto other = e.y;
  other[11] = std::nextafter(other[11], 2.0);  // one ulp away
  EXPECT_EQ(memo.find(other), nullptr);
  memo.begin(0);
  memo.commit();
  EXPECT_EQ(memo.find(e.y), nullptr);
}

TEST(PairMemo, CursorFindsInOrderAndOutOfOrder) {
  // Lookups in the stored order follow the cursor; any other order, and keys that are not
  // stored, still get exactly the stored entries.
  PairMemo memo;
  std::vector<PairMemo::Entry> es(5);
  memo.begin(es.size());
  for (std::size_t k = 0; k < es.size(); ++k) {
    for (std::size_t i = 0; i < 12; ++i) es[k].y[i] = static_cast<double>(k) + 0.01 * static_cast<double>(i);
    es[k].energy = static_cast<double>(k);
    memo.add(es[k]);
  }
  memo.commit();
  std::size_t cursor = 0;
  for (std::size_t k : {0u, 1u, 2u}) {
    const auto* hit = memo.find(es[k].y, cursor);
    ASSERT_NE(hit, nullptr);
    EXPECT_EQ(hit->energy, static_cast<double>(k));
    EXPECT_EQ(cursor, k + 1);
  }
  auto missing = es[3].y;
  missing[0] = -1.0;
  EXPECT_EQ(memo.find(missing, cursor), nullptr);  // tries entry 3 first, then the table
  EXPECT_EQ(cursor, 3u);
  for (std::size_t k : {4u, 0u, 3u, 3u}) {
    const auto* hit = memo.find(es[k].y, cursor);
    ASSERT_NE(hit, nullptr) << k;
    EXPECT_EQ(hit->energy, static_cast<double>(k));
  }
}
