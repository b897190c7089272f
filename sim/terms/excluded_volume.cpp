#include "sim/terms/excluded_volume.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace cytoquake::sim {

ExcludedVolume::ExcludedVolume(const Network& net, const MechanicsParams& p)
    : k_(p.excluded_volume_k), cutoff_(p.excluded_volume_cutoff) {
  const auto off = net.bead_offsets();
  for (std::size_t fi = 0; fi < net.filaments.size(); ++fi)
    for (std::size_t c = 0; c < net.filaments[fi].num_cylinders(); ++c)
      cyl_.push_back(
          {static_cast<std::uint32_t>(off[fi] + c), static_cast<std::uint32_t>(fi), static_cast<std::uint32_t>(c)});
}

std::string ExcludedVolume::describe_element(std::size_t e) const {
  const auto [i, j] = active_[e];
  return "filament " + std::to_string(cyl_[i].filament) + " cylinder " + std::to_string(cyl_[i].cylinder) +
         " with filament " + std::to_string(cyl_[j].filament) + " cylinder " + std::to_string(cyl_[j].cylinder);
}

bool ExcludedVolume::adopt_candidates(const ExcludedVolume& other) {
  if (other.k_ != k_ || other.cutoff_ != cutoff_ || other.cyl_ != cyl_ || other.x_at_build_.empty()) return false;
  candidates_ = other.candidates_;
  build_distance_ = other.build_distance_;
  x_at_build_ = other.x_at_build_;
  return true;
}

void ExcludedVolume::update(std::span<const double> x) {
  active_.clear();
  if (k_ == 0.0 || cyl_.size() < 2) return;
  for (double v : x)
    if (!std::isfinite(v)) return;  // the other terms report the non-finite position
  bool stale = x_at_build_.size() != x.size();
  double max_move2 = 0.0;
  if (!stale) {
    const double limit2 = 0.25 * kSkin * kSkin;
    for (std::size_t i = 0; i < x.size() / 3 && !stale; ++i) {
      const double m2 = norm2(bead(x, i) - bead(x_at_build_, i));
      max_move2 = std::max(max_move2, m2);
      stale = m2 > limit2;
    }
  }
  if (stale) {
    rebuild(x);
    max_move2 = 0.0;
  }
  // Every point of a segment moves at most as far as its farther bead, so a pair's segment
  // distance has changed by at most twice the largest bead move since the build. Pairs that
  // that bound keeps clear of the cut-off need no new distance test; the margin covers the
  // rounding of the distances, so the set is exactly the one the tests would give.
  const double change = 2.0 * std::sqrt(max_move2) + kDistanceMargin * cutoff_;
  for (std::size_t k = 0; k < candidates_.size(); ++k) {
    const auto [i, j] = candidates_[k];
    const double d0 = build_distance_[k];
    if (d0 + change < cutoff_) {
      active_.push_back({i, j});
      continue;
    }
    if (d0 - change >= cutoff_) continue;
    const std::uint32_t bi = cyl_[i].b0, bj = cyl_[j].b0;
    const Vec3 ri = bead(x, bi), rj = bead(x, bj);
    if (segment_distance(ri, bead(x, bi + 1) - ri, rj, bead(x, bj + 1) - rj) < cutoff_) active_.push_back({i, j});
  }
}

void ExcludedVolume::rebuild(std::span<const double> x) {
  ++rebuilds_;
  x_at_build_.assign(x.begin(), x.end());
  candidates_.clear();
  std::vector<std::pair<std::pair<std::uint32_t, std::uint32_t>, double>> found;
  const std::size_t n = cyl_.size();
  std::vector<Vec3> mid(n);
  double lmax = 0.0;
  Vec3 lo{std::numeric_limits<double>::max(), std::numeric_limits<double>::max(), std::numeric_limits<double>::max()};
  Vec3 hi = -lo;
  for (std::size_t c = 0; c < n; ++c) {
    const Vec3 r0 = bead(x, cyl_[c].b0), r1 = bead(x, cyl_[c].b0 + 1);
    mid[c] = 0.5 * (r0 + r1);
    lmax = std::max(lmax, norm(r1 - r0));
    for (int d = 0; d < 3; ++d) {
      lo[d] = std::min(lo[d], mid[c][d]);
      hi[d] = std::max(hi[d], mid[c][d]);
    }
  }
  // Two segments within `range` of each other have midpoints within range + lmax.
  const double range = cutoff_ + kSkin;
  const double cell = range + lmax;
  std::array<std::size_t, 3> nc{};
  for (int d = 0; d < 3; ++d) nc[d] = std::max<std::size_t>(1, static_cast<std::size_t>((hi[d] - lo[d]) / cell));
  auto cell_of = [&](const Vec3& m, int d) {
    const auto k = static_cast<std::size_t>((m[d] - lo[d]) / cell);
    return std::min(k, nc[d] - 1);
  };
  // Counting sort of cylinders into cells.
  const std::size_t ncell = nc[0] * nc[1] * nc[2];
  std::vector<std::size_t> start(ncell + 1, 0), order(n), cidx(n);
  for (std::size_t c = 0; c < n; ++c) {
    cidx[c] = (cell_of(mid[c], 0) * nc[1] + cell_of(mid[c], 1)) * nc[2] + cell_of(mid[c], 2);
    ++start[cidx[c] + 1];
  }
  for (std::size_t k = 0; k < ncell; ++k) start[k + 1] += start[k];
  {
    std::vector<std::size_t> fill(start.begin(), start.end() - 1);
    for (std::size_t c = 0; c < n; ++c) order[fill[cidx[c]]++] = c;
  }
  const double cell2 = cell * cell;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t ci[3] = {cell_of(mid[i], 0), cell_of(mid[i], 1), cell_of(mid[i], 2)};
    for (std::size_t ax = (ci[0] ? ci[0] - 1 : 0); ax <= std::min(ci[0] + 1, nc[0] - 1); ++ax)
      for (std::size_t ay = (ci[1] ? ci[1] - 1 : 0); ay <= std::min(ci[1] + 1, nc[1] - 1); ++ay)
        for (std::size_t az = (ci[2] ? ci[2] - 1 : 0); az <= std::min(ci[2] + 1, nc[2] - 1); ++az) {
          const std::size_t k = (ax * nc[1] + ay) * nc[2] + az;
          for (std::size_t q = start[k]; q < start[k + 1]; ++q) {
            const std::size_t j = order[q];
            if (j <= i) continue;
            if (cyl_[i].filament == cyl_[j].filament &&
                (cyl_[i].cylinder == cyl_[j].cylinder + 1 || cyl_[j].cylinder == cyl_[i].cylinder + 1))
              continue;
            if (norm2(mid[i] - mid[j]) > cell2) continue;
            const Vec3 ri = bead(x, cyl_[i].b0), rj = bead(x, cyl_[j].b0);
            const double d = segment_distance(ri, bead(x, cyl_[i].b0 + 1) - ri, rj, bead(x, cyl_[j].b0 + 1) - rj);
            if (d < range) found.push_back({{static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(j)}, d});
          }
        }
  }
  // Canonical order: the summation order, hence the energy to the last bit, does not
  // depend on when the list was built.
  std::sort(found.begin(), found.end());
  build_distance_.clear();
  for (const auto& [pair, d] : found) {
    candidates_.push_back(pair);
    build_distance_.push_back(d);
  }
}

}  // namespace cytoquake::sim
