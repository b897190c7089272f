#pragma once
// A uniform grid of cells over a box, each holding the indices of the points inside it: two
// points closer than the cell size lie in the same or in adjacent cells, so the pairs closer
// than that are found among the 27 cells around each point. Used for the cylinder pairs of
// the excluded-volume neighbour list and for the binding-site groups of the chemistry.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "sim/core/vec3.hpp"

namespace cytoquake::sim {

class CellList {
 public:
  using Cell = std::array<std::size_t, 3>;

  /// n = max(1, floor(extent / min_cell)) cells along each axis over [origin, origin +
  /// extent] (nm), so that the cells are at least min_cell wide (or there is one along the
  /// axis); the points are sorted into them (within a cell in ascending index). A point
  /// outside the box counts in the border cell.
  CellList(const Vec3& origin, const std::array<double, 3>& extent, double min_cell, std::span<const Vec3> points);

  /// The cell of p: floor((p - origin) / extent * n) on each axis, clamped to [0, n - 1].
  Cell cell_of(const Vec3& p) const {
    Cell c{};
    for (int a = 0; a < 3; ++a) c[a] = coordinate(p, a);
    return c;
  }

  /// fn(j) for every point j in the cells adjacent to c and c itself, cells in ascending
  /// (x, y, z) order, points in ascending index within a cell.
  template <class F>
  void for_each_near(const Cell& c, F&& fn) const {
    for (std::size_t x = c[0] > 0 ? c[0] - 1 : 0; x <= std::min(c[0] + 1, n_[0] - 1); ++x)
      for (std::size_t y = c[1] > 0 ? c[1] - 1 : 0; y <= std::min(c[1] + 1, n_[1] - 1); ++y)
        for (std::size_t z = c[2] > 0 ? c[2] - 1 : 0; z <= std::min(c[2] + 1, n_[2] - 1); ++z) {
          const std::size_t k = (x * n_[1] + y) * n_[2] + z;
          for (std::uint32_t q = start_[k]; q < start_[k + 1]; ++q) fn(members_[q]);
        }
  }

  const Cell& dims() const { return n_; }

 private:
  std::size_t coordinate(const Vec3& p, int a) const;

  Vec3 origin_;
  std::array<double, 3> extent_;
  Cell n_{};
  std::vector<std::uint32_t> start_;    ///< CSR over cells
  std::vector<std::uint32_t> members_;  ///< point indices, by cell
};

}  // namespace cytoquake::sim
