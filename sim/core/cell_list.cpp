#include "sim/core/cell_list.hpp"

#include <algorithm>

namespace cytoquake::sim {

CellList::CellList(const Vec3& origin, const std::array<double, 3>& extent, double min_cell,
                   std::span<const Vec3> points)
    : origin_(origin), extent_(extent) {
  for (int a = 0; a < 3; ++a) n_[a] = std::max<std::size_t>(1, static_cast<std::size_t>(extent[a] / min_cell));
  // Counting sort of the points into cells (stable: ascending index within a cell).
  const std::size_t ncells = n_[0] * n_[1] * n_[2];
  start_.assign(ncells + 1, 0);
  std::vector<std::uint32_t> cell(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Cell c = cell_of(points[i]);
    cell[i] = static_cast<std::uint32_t>((c[0] * n_[1] + c[1]) * n_[2] + c[2]);
    ++start_[cell[i] + 1];
  }
  for (std::size_t k = 0; k < ncells; ++k) start_[k + 1] += start_[k];
  members_.resize(points.size());
  std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
  for (std::size_t i = 0; i < points.size(); ++i) members_[fill[cell[i]]++] = static_cast<std::uint32_t>(i);
}

std::size_t CellList::coordinate(const Vec3& p, int a) const {
  // One cell: no division (a box of zero extent along the axis is valid).
  if (n_[a] == 1) return 0;
  const double v = (p[a] - origin_[a]) / extent_[a] * static_cast<double>(n_[a]);
  if (!(v > 0.0)) return 0;  // below the box (or NaN)
  return static_cast<std::size_t>(std::min(v, static_cast<double>(n_[a] - 1)));
}

}  // namespace cytoquake::sim
