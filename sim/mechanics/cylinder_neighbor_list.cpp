#include "sim/mechanics/cylinder_neighbor_list.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <unordered_map>

#include "sim/core/cell_list.hpp"
#include "sim/core/segment_distance.hpp"

namespace cytoquake::sim {

CylinderNeighborList::CylinderNeighborList(const Network& net, double cutoff)
    : cutoff_(cutoff), bead_ids_(net.bead_id_list()) {
  const auto off = net.bead_offsets();
  for (std::size_t fi = 0; fi < net.filaments.size(); ++fi)
    for (std::size_t c = 0; c < net.filaments[fi].num_cylinders(); ++c)
      cyl_.push_back(
          {static_cast<std::uint32_t>(off[fi] + c), static_cast<std::uint32_t>(fi), static_cast<std::uint32_t>(c)});
  cyl_from_bead_.assign(net.num_beads(), kNoCylinder);
  // Without one id per bead (a network built without ids) only an identical list is adopted.
  if (bead_ids_.size() != net.num_beads()) bead_ids_.clear();
  for (std::uint32_t c = 0; c < cyl_.size(); ++c) cyl_from_bead_[cyl_[c].b0] = c;
}

bool CylinderNeighborList::adopt(const CylinderNeighborList& other) {
  if (other.cutoff_ != cutoff_ || other.x_at_build_.empty() || !other.fresh_.empty()) return false;
  updated_at_.clear();  // the next update() recomputes the active pairs
  if (other.cyl_ == cyl_ && other.bead_ids_ == bead_ids_) {
    candidates_ = other.candidates_;
    build_distance_ = other.build_distance_;
    x_at_build_ = other.x_at_build_;
    fresh_.clear();
    fresh_beads_.clear();
    return true;
  }
  if (bead_ids_.empty() || other.bead_ids_.empty()) return false;
  // Bead and cylinder indices of other -> this, by bead id (a cylinder is its two beads).
  std::unordered_map<std::uint64_t, std::uint32_t> bead_of;
  bead_of.reserve(bead_ids_.size());
  for (std::uint32_t b = 0; b < bead_ids_.size(); ++b) bead_of.emplace(bead_ids_[b], b);
  constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
  std::vector<std::uint32_t> bead_map(other.bead_ids_.size(), kNone);
  for (std::uint32_t b = 0; b < other.bead_ids_.size(); ++b)
    if (const auto it = bead_of.find(other.bead_ids_[b]); it != bead_of.end()) bead_map[b] = it->second;
  std::vector<std::uint32_t> cyl_map(other.cyl_.size(), kNone);
  std::vector<bool> matched(cyl_.size(), false);
  for (std::uint32_t c = 0; c < other.cyl_.size(); ++c) {
    const std::uint32_t a = bead_map[other.cyl_[c].b0], b = bead_map[other.cyl_[c].b0 + 1];
    if (a == kNone || b == kNone || b != a + 1 || cyl_from_bead_[a] == kNoCylinder) continue;
    cyl_map[c] = cyl_from_bead_[a];
    matched[cyl_from_bead_[a]] = true;
  }
  Found kept;
  kept.reserve(other.candidates_.size());
  for (std::size_t k = 0; k < other.candidates_.size(); ++k) {
    const auto [i, j] = other.candidates_[k];
    const std::uint32_t a = cyl_map[i], b = cyl_map[j];
    if (a != kNone && b != kNone) kept.push_back({{std::min(a, b), std::max(a, b)}, other.build_distance_[k]});
  }
  set_candidates(kept);
  x_at_build_.assign(3 * cyl_from_bead_.size(), 0.0);
  fresh_beads_.clear();
  std::vector<bool> has_point(bead_ids_.size(), false);
  for (std::uint32_t b = 0; b < other.bead_ids_.size(); ++b)
    if (bead_map[b] != kNone) {
      std::copy_n(&other.x_at_build_[3 * b], 3, &x_at_build_[3 * bead_map[b]]);
      has_point[bead_map[b]] = true;
    }
  for (std::uint32_t b = 0; b < bead_ids_.size(); ++b)
    if (!has_point[b]) fresh_beads_.push_back(b);
  fresh_.clear();
  for (std::uint32_t c = 0; c < cyl_.size(); ++c)
    if (!matched[c]) fresh_.push_back(c);
  add_fresh_pending_ = true;
  return true;
}

void CylinderNeighborList::add_fresh(std::span<const double> x) {
  for (const std::uint32_t b : fresh_beads_) std::copy_n(&x[3 * b], 3, &x_at_build_[3 * b]);
  fresh_beads_.clear();
  if (fresh_.empty()) return;
  fresh_searches_ += fresh_.size();
  std::vector<bool> is_fresh(cyl_.size(), false);
  for (const std::uint32_t c : fresh_) is_fresh[c] = true;
  // Each fresh cylinder against every cylinder (a few per cycle: cheaper than a cell list), at
  // the build points, which is what the skin test of update() measures moves from.
  const double range = cutoff_ + kSkin;
  Found found;
  // Midpoints and half-lengths at the build points: two segments closer than `range` have
  // midpoints closer than range plus their half-lengths (most pairs fail that cheap test).
  const std::size_t nc = cyl_.size();
  std::vector<Vec3> mid(nc);
  std::vector<double> half(nc);
  double half_max = 0.0;
  Vec3 lo{std::numeric_limits<double>::max(), std::numeric_limits<double>::max(), std::numeric_limits<double>::max()};
  Vec3 hi = -lo;
  for (std::size_t c = 0; c < nc; ++c) {
    const Vec3 r0 = bead(x_at_build_, cyl_[c].b0), r1 = bead(x_at_build_, cyl_[c].b0 + 1);
    mid[c] = 0.5 * (r0 + r1);
    half[c] = 0.5 * norm(r1 - r0);
    half_max = std::max(half_max, half[c]);
    for (int d = 0; d < 3; ++d) {
      lo[d] = std::min(lo[d], mid[c][d]);
      hi[d] = std::max(hi[d], mid[c][d]);
    }
  }
  auto consider = [&](std::uint32_t i, const Vec3& ri, const Vec3& ai, std::uint32_t j) {
    if ((is_fresh[j] && j <= i) || !pair_allowed(i, j)) return;  // pairs of two fresh ones once
    const double reach = range + half[i] + half[j];
    if (norm2(mid[j] - mid[i]) > reach * reach * (1.0 + kDistanceMargin)) return;
    const Vec3 rj = bead(x_at_build_, cyl_[j].b0);
    const double d = segment_distance(ri, ai, rj, bead(x_at_build_, cyl_[j].b0 + 1) - rj);
    if (d < range) found.push_back({{std::min(i, j), std::max(i, j)}, d});
  };
  if (fresh_.size() < kFreshCellListFrom) {
    for (const std::uint32_t i : fresh_) {
      const Vec3 ri = bead(x_at_build_, cyl_[i].b0), ai = bead(x_at_build_, cyl_[i].b0 + 1) - ri;
      for (std::uint32_t j = 0; j < nc; ++j) consider(i, ri, ai, j);
    }
  } else {
    // Many fresh cylinders: the others from the cells around each one. Every partner that
    // can pass the midpoint test lies within range + 2 half_max of it (the margin aside, far
    // below the cells' extra width), so the pairs found are the same as by the full scan.
    const double cell = (range + 2.0 * half_max) * (1.0 + 1e-6);
    const CellList cells(lo, {hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]}, cell, mid);
    for (const std::uint32_t i : fresh_) {
      const Vec3 ri = bead(x_at_build_, cyl_[i].b0), ai = bead(x_at_build_, cyl_[i].b0 + 1) - ri;
      cells.for_each_near(cells.cell_of(mid[i]), [&](std::uint32_t j) { consider(i, ri, ai, j); });
    }
  }
  std::sort(found.begin(), found.end());
  // The pairs of the other cylinders stay, in their (sorted) order; merged with the new ones.
  std::vector<Pair> pairs;
  std::vector<double> dist;
  pairs.reserve(candidates_.size() + found.size());
  dist.reserve(candidates_.size() + found.size());
  std::size_t q = 0;
  for (std::size_t k = 0; k <= candidates_.size(); ++k) {
    const bool more = k < candidates_.size();
    if (more && (is_fresh[candidates_[k].first] || is_fresh[candidates_[k].second])) continue;
    for (; q < found.size() && (!more || found[q].first < candidates_[k]); ++q) {
      pairs.push_back(found[q].first);
      dist.push_back(found[q].second);
    }
    if (!more) break;
    pairs.push_back(candidates_[k]);
    dist.push_back(build_distance_[k]);
  }
  candidates_ = std::move(pairs);
  build_distance_ = std::move(dist);
  fresh_.clear();
}

void CylinderNeighborList::update(std::span<const double> x) {
  // The same x as the last update (the minimiser's last exact evaluation, then the loads on
  // the ends): the same active pairs, and nothing left to do (its beads have their build
  // points, or moved less than half the skin from them).
  if (!add_fresh_pending_ && updated_at_.size() == x.size() && std::equal(x.begin(), x.end(), updated_at_.begin(),
      [](double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }))
    return;
  updated_at_.assign(x.begin(), x.end());
  active_.clear();
  if (cyl_.size() < 2) return;
  for (double v : x)
    if (!std::isfinite(v)) return;  // no pairs: the force terms report the non-finite position
  if (add_fresh_pending_ && x_at_build_.size() == x.size()) add_fresh(x);  // after an adoption
  add_fresh_pending_ = false;
  bool stale = x_at_build_.size() != x.size();
  const std::size_t nb = x.size() / 3;
  bead_move_.assign(nb, 0.0);
  if (!stale) {
    // Beads that moved more than half the skin since their build point get a new one, and
    // every cylinder holding one of them a new search (add_fresh); many such cylinders (a
    // large collective motion), a whole rebuild.
    const double limit2 = 0.25 * kSkin * kSkin;
    for (std::uint32_t b = 0; b < nb; ++b) {
      const double m2 = norm2(bead(x, b) - bead(x_at_build_, b));
      if (m2 <= limit2) {
        bead_move_[b] = std::sqrt(m2);
        continue;
      }
      fresh_beads_.push_back(b);  // its new build point is x: no move
      for (const std::uint32_t c : {cyl_from_bead_[b], b > 0 ? cyl_from_bead_[b - 1] : kNoCylinder})
        if (c != kNoCylinder && (fresh_.empty() || fresh_.back() != c)) fresh_.push_back(c);
    }
    std::sort(fresh_.begin(), fresh_.end());
    fresh_.erase(std::unique(fresh_.begin(), fresh_.end()), fresh_.end());
    if (fresh_.size() > cyl_.size() / kPartialFraction) stale = true;
    else add_fresh(x);
  }
  if (stale) {
    rebuild(x);
    bead_move_.assign(nb, 0.0);
  }
  // Every point of a segment moves at most as far as its farther bead, so a pair's segment
  // distance has changed by at most the sum of its two cylinders' largest bead moves since
  // their build points. Pairs that this bound keeps clear of the cut-off need no new distance
  // test; the margin covers the rounding of the distances, so the set is exactly the one the
  // tests would give.
  cyl_move_.resize(cyl_.size());
  for (std::size_t c = 0; c < cyl_.size(); ++c)
    cyl_move_[c] = std::max(bead_move_[cyl_[c].b0], bead_move_[cyl_[c].b0 + 1]);
  const double margin = kDistanceMargin * cutoff_;
  for (std::size_t k = 0; k < candidates_.size(); ++k) {
    const auto [i, j] = candidates_[k];
    const double d0 = build_distance_[k];
    const double change = cyl_move_[i] + cyl_move_[j] + margin;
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

void CylinderNeighborList::rebuild(std::span<const double> x) {
  ++rebuilds_;
  fresh_.clear();
  fresh_beads_.clear();
  x_at_build_.assign(x.begin(), x.end());
  Found found;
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
  const CellList cells(lo, {hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]}, cell, mid);
  const double cell2 = cell * cell;
  for (std::uint32_t i = 0; i < n; ++i)
    cells.for_each_near(cells.cell_of(mid[i]), [&](std::uint32_t j) {
      if (j <= i || !pair_allowed(i, j) || norm2(mid[i] - mid[j]) > cell2) return;
      const Vec3 ri = bead(x, cyl_[i].b0), rj = bead(x, cyl_[j].b0);
      const double d = segment_distance(ri, bead(x, cyl_[i].b0 + 1) - ri, rj, bead(x, cyl_[j].b0 + 1) - rj);
      if (d < range) found.push_back({{i, j}, d});
    });
  set_candidates(found);
}

void CylinderNeighborList::set_candidates(Found& found) {
  // Canonical order: the summation order, hence the energy to the last bit, does not
  // depend on when or how the list was built.
  std::sort(found.begin(), found.end());
  candidates_.clear();
  build_distance_.clear();
  for (const auto& [pair, d] : found) {
    candidates_.push_back(pair);
    build_distance_.push_back(d);
  }
}

}  // namespace cytoquake::sim
