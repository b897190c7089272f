// The cell list: every pair of points closer than the cell size is found among the 27 cells
// around a point (against brute force, with points outside the box and a flat box), cells
// are at least the asked size, and the points of a cell come in ascending index.
#include <gtest/gtest.h>

#include <random>
#include <set>
#include <utility>
#include <vector>

#include "sim/core/cell_list.hpp"

using namespace cytoquake::sim;

namespace {

std::set<std::pair<std::uint32_t, std::uint32_t>> near_pairs(const CellList& cells, const std::vector<Vec3>& p,
                                                            double r) {
  std::set<std::pair<std::uint32_t, std::uint32_t>> out;
  for (std::uint32_t i = 0; i < p.size(); ++i)
    cells.for_each_near(cells.cell_of(p[i]), [&](std::uint32_t j) {
      if (j > i && norm(p[i] - p[j]) < r) out.insert({i, j});
    });
  return out;
}

std::set<std::pair<std::uint32_t, std::uint32_t>> brute_force(const std::vector<Vec3>& p, double r) {
  std::set<std::pair<std::uint32_t, std::uint32_t>> out;
  for (std::uint32_t i = 0; i < p.size(); ++i)
    for (std::uint32_t j = i + 1; j < p.size(); ++j)
      if (norm(p[i] - p[j]) < r) out.insert({i, j});
  return out;
}

}  // namespace

TEST(CellList, FindsEveryPairCloserThanTheCellSize) {
  std::mt19937_64 rng(4);
  // Points spread a little beyond the box on every side: they count in the border cells.
  std::uniform_real_distribution<double> u(-30.0, 1030.0);
  std::vector<Vec3> p;
  for (int k = 0; k < 2000; ++k) p.push_back({u(rng), u(rng), u(rng)});
  for (const double r : {37.0, 90.0, 333.0, 2000.0}) {
    const CellList cells({0.0, 0.0, 0.0}, {1000.0, 1000.0, 1000.0}, r, p);
    for (int a = 0; a < 3; ++a) {
      if (cells.dims()[a] > 1) {
        EXPECT_GE(1000.0 / static_cast<double>(cells.dims()[a]), r);
      }
    }
    const auto found = near_pairs(cells, p, r);
    EXPECT_EQ(found, brute_force(p, r)) << "cell size " << r;
  }
}

TEST(CellList, FlatBoxAndSinglePoint) {
  // All points in one plane (zero extent along z): one cell along that axis, no division.
  std::vector<Vec3> p{{0, 0, 5}, {10, 0, 5}, {100, 90, 5}, {5, 5, 5}};
  const CellList cells({0.0, 0.0, 5.0}, {100.0, 90.0, 0.0}, 20.0, p);
  EXPECT_EQ(cells.dims()[2], 1u);
  EXPECT_EQ(near_pairs(cells, p, 20.0), brute_force(p, 20.0));
  const CellList one({0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}, 1.0, std::vector<Vec3>{{0, 0, 0}});
  int seen = 0;
  one.for_each_near(one.cell_of({0, 0, 0}), [&](std::uint32_t j) { seen += j == 0 ? 1 : 100; });
  EXPECT_EQ(seen, 1);
}

TEST(CellList, PointsOfACellInAscendingIndex) {
  std::vector<Vec3> p{{1, 1, 1}, {900, 900, 900}, {2, 2, 2}, {3, 1, 2}};
  const CellList cells({0.0, 0.0, 0.0}, {1000.0, 1000.0, 1000.0}, 100.0, p);
  std::vector<std::uint32_t> order;
  cells.for_each_near(cells.cell_of(p[0]), [&](std::uint32_t j) { order.push_back(j); });
  EXPECT_EQ(order, (std::vector<std::uint32_t>{0, 2, 3}));
}
