#include "analysis/filament_displacement.hpp"

#include <cmath>
#include <stdexcept>
#include <string>
#include <unordered_map>

namespace cytoquake::analysis {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void check_ids(const sim::Filament& f) {
  if (f.bead_ids.size() != f.beads.size())
    throw std::invalid_argument("filament displacement: a filament has " + std::to_string(f.beads.size()) +
                                " beads but " + std::to_string(f.bead_ids.size()) + " bead ids");
}

}  // namespace

double triangle_area(const sim::Vec3& a, const sim::Vec3& b, const sim::Vec3& c) {
  return 0.5 * sim::norm(sim::cross(b - a, c - a));
}

double contour_length(const std::vector<sim::Vec3>& beads) {
  double l = 0.0;
  for (std::size_t i = 1; i < beads.size(); ++i) l += sim::norm(beads[i] - beads[i - 1]);
  return l;
}

double filament_displacement(const sim::Filament& x, const sim::Filament& y) {
  check_ids(x);
  check_ids(y);
  // The aligned run: x's beads [xa, xb] equal y's [ya, yb] id by id.
  std::unordered_map<std::uint64_t, std::size_t> in_y;
  for (std::size_t j = 0; j < y.bead_ids.size(); ++j) in_y.emplace(y.bead_ids[j], j);
  std::size_t xa = x.beads.size(), xb = 0, ya = 0, shared = 0;
  for (std::size_t i = 0; i < x.bead_ids.size(); ++i) {
    const auto it = in_y.find(x.bead_ids[i]);
    if (it == in_y.end()) continue;
    if (shared == 0) xa = i, ya = it->second;
    else if (i != xb + 1 || it->second != ya + (i - xa))
      throw std::invalid_argument("filament displacement: the bead ids two configurations of a filament share are "
                                  "not one contiguous run in the same order");
    xb = i;
    ++shared;
  }
  if (shared == 0) return kNaN;
  const std::size_t yb = ya + (xb - xa);
  double area = 0.0;
  for (std::size_t k = 0; k + xa < xb; ++k) {
    const auto &x0 = x.beads[xa + k], &x1 = x.beads[xa + k + 1];
    const auto &y0 = y.beads[ya + k], &y1 = y.beads[ya + k + 1];
    area += triangle_area(x0, x1, y0) + triangle_area(x1, y1, y0);
  }
  // Beads beyond the aligned run, fanned from the other chain's aligned end bead.
  auto fan = [&](const std::vector<sim::Vec3>& chain, std::size_t from, std::size_t to, const sim::Vec3& apex) {
    for (std::size_t i = from; i < to; ++i) area += triangle_area(apex, chain[i], chain[i + 1]);
  };
  fan(x.beads, 0, xa, y.beads[ya]);                     // x's minus-end beads (x lost them)
  fan(y.beads, 0, ya, x.beads[xa]);                     // y's new minus-end beads
  fan(x.beads, xb, x.beads.size() - 1, y.beads[yb]);    // x's plus-end beads (x lost them)
  fan(y.beads, yb, y.beads.size() - 1, x.beads[xb]);    // y's new plus-end beads
  const double lengths = contour_length(x.beads) + contour_length(y.beads);
  return lengths > 0.0 ? 2.0 * area / lengths : kNaN;
}

NetworkDisplacement network_displacement(const sim::Network& before, const sim::Network& after) {
  std::unordered_map<std::uint64_t, std::size_t> owner;  // bead id -> filament of `before`
  for (std::size_t f = 0; f < before.filaments.size(); ++f)
    for (auto id : before.filaments[f].bead_ids) owner.emplace(id, f);
  NetworkDisplacement out;
  out.per_filament_nm.assign(after.filaments.size(), kNaN);
  for (std::size_t f = 0; f < after.filaments.size(); ++f) {
    const auto& y = after.filaments[f];
    for (auto id : y.bead_ids) {
      const auto it = owner.find(id);
      if (it == owner.end()) continue;
      const double d = filament_displacement(before.filaments[it->second], y);
      out.per_filament_nm[f] = d;
      if (!std::isnan(d)) {
        out.total_nm += d;
        ++out.matched;
      }
      break;
    }
  }
  return out;
}

}  // namespace cytoquake::analysis
