#include "sim/core/network.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "sim/core/cell_list.hpp"
#include "sim/core/param_spec.hpp"
#include "sim/core/segment_distance.hpp"

namespace cytoquake::sim {

std::size_t Network::num_beads() const {
  std::size_t n = 0;
  for (const auto& f : filaments) n += f.beads.size();
  return n;
}

void Network::assign_bead_ids() {
  next_bead_id = 0;
  for (auto& f : filaments) {
    f.bead_ids.resize(f.beads.size());
    for (auto& id : f.bead_ids) id = next_bead_id++;
  }
}

std::size_t Network::num_cylinders() const {
  std::size_t n = 0;
  for (const auto& f : filaments) n += f.num_cylinders();
  return n;
}

std::vector<std::size_t> Network::bead_offsets() const {
  std::vector<std::size_t> off(filaments.size() + 1, 0);
  for (std::size_t i = 0; i < filaments.size(); ++i) off[i + 1] = off[i] + filaments[i].beads.size();
  return off;
}

std::vector<std::uint64_t> Network::bead_id_list() const {
  std::vector<std::uint64_t> ids;
  for (const auto& f : filaments) ids.insert(ids.end(), f.bead_ids.begin(), f.bead_ids.end());
  return ids;
}

std::vector<double> Network::positions() const {
  std::vector<double> x;
  x.reserve(3 * num_beads());
  for (const auto& f : filaments)
    for (const auto& b : f.beads) x.insert(x.end(), {b.x, b.y, b.z});
  return x;
}

void Network::set_positions(std::span<const double> x) {
  if (x.size() != 3 * num_beads())
    throw std::invalid_argument("Network::set_positions: expected " + std::to_string(3 * num_beads()) +
                                " coordinates, got " + std::to_string(x.size()));
  std::size_t k = 0;
  for (auto& f : filaments)
    for (auto& b : f.beads) {
      b = {x[k], x[k + 1], x[k + 2]};
      k += 3;
    }
}

namespace {

std::string fmt(double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}

void check_site(const Network& net, const BindingSite& s, const std::string& where) {
  if (s.filament >= net.filaments.size())
    throw NetworkError(where + ".filament = " + std::to_string(s.filament) + " is out of range [0, " +
                       std::to_string(net.filaments.size()) + ")");
  const auto nc = net.filaments[s.filament].num_cylinders();
  if (s.cylinder >= nc)
    throw NetworkError(where + ".cylinder = " + std::to_string(s.cylinder) + " is out of range [0, " +
                       std::to_string(nc) + ") for filament " + std::to_string(s.filament));
  if (!(s.position >= 0.0 && s.position <= 1.0))
    throw NetworkError(where + ".position = " + fmt(s.position) + " is outside [0, 1]");
}

// A spring from a site to itself has no direction (its force divides by its length), and no
// binding reaction makes one: the two ends must be different sites.
void check_distinct(const BindingSite& a, const BindingSite& b, const std::string& where) {
  if (a.filament == b.filament && a.cylinder == b.cylinder && a.position == b.position)
    throw NetworkError(where + ": both ends are on the same site (filament " + std::to_string(a.filament) +
                       ", cylinder " + std::to_string(a.cylinder) + ", position " + fmt(a.position) +
                       "); the ends must be different sites");
}

// Cylinders that cross (segment distance below kMinCylinderSeparation), found among the
// pairs with sample points in neighbouring cells: each cylinder is sampled at spacing <= h (h
// the median length), so two crossing segments have samples within h of each other. Throws
// on the first crossing pair, in cylinder order.
void check_no_crossing_cylinders(const Network& net) {
  struct Cyl {
    std::uint32_t f, c;
  };
  std::vector<Cyl> cyl;
  std::vector<double> len;
  for (std::uint32_t f = 0; f < net.filaments.size(); ++f)
    for (std::uint32_t c = 0; c + 1 < net.filaments[f].beads.size(); ++c) {
      cyl.push_back({f, c});
      len.push_back(norm(net.filaments[f].beads[c + 1] - net.filaments[f].beads[c]));
    }
  if (cyl.size() < 2) return;
  std::vector<double> sorted = len;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2), sorted.end());
  const double h = std::max(sorted[sorted.size() / 2], 1e-3);
  std::vector<Vec3> points;
  std::vector<std::uint32_t> owner;
  for (std::uint32_t i = 0; i < cyl.size(); ++i) {
    const auto& b = net.filaments[cyl[i].f].beads;
    const auto k = static_cast<std::size_t>(std::ceil(len[i] / h));
    for (std::size_t t = 0; t <= k; ++t) {
      points.push_back(b[cyl[i].c] + (static_cast<double>(t) / static_cast<double>(k)) * (b[cyl[i].c + 1] - b[cyl[i].c]));
      owner.push_back(i);
    }
  }
  Vec3 lo = points[0], hi = points[0];
  for (const auto& p : points)
    for (int d = 0; d < 3; ++d) lo[d] = std::min(lo[d], p[d]), hi[d] = std::max(hi[d], p[d]);
  const CellList cells(lo, {hi.x - lo.x, hi.y - lo.y, hi.z - lo.z}, 1.01 * h + kMinCylinderSeparation, points);
  std::unordered_set<std::uint64_t> tested;
  for (std::size_t q = 0; q < points.size(); ++q) {
    const std::uint32_t i = owner[q];
    cells.for_each_near(cells.cell_of(points[q]), [&](std::uint32_t r) {
      const std::uint32_t j = owner[r];
      if (j <= i) return;
      const Cyl& a = cyl[i];
      const Cyl& b = cyl[j];
      if (a.f == b.f && b.c == a.c + 1) return;  // adjacent: they share a bead
      if (!tested.insert((static_cast<std::uint64_t>(i) << 32) | j).second) return;
      const auto& ba = net.filaments[a.f].beads;
      const auto& bb = net.filaments[b.f].beads;
      const double d = segment_distance(ba[a.c], ba[a.c + 1] - ba[a.c], bb[b.c], bb[b.c + 1] - bb[b.c]);
      if (d < kMinCylinderSeparation)
        throw NetworkError("filaments[" + std::to_string(a.f) + "] cylinder " + std::to_string(a.c) +
                           " and filaments[" + std::to_string(b.f) + "] cylinder " + std::to_string(b.c) +
                           " cross: their segments are " + fmt(d) + " nm apart (at least " +
                           shortest(kMinCylinderSeparation) + " nm; the excluded-volume energy diverges there)");
    });
  }
}

}  // namespace

void Network::validate(const MechanicsParams& params) const {
  const double slack = kWallPenetrationLengths * params.boundary_screening_length;
  for (int d = 0; d < 3; ++d)
    if (!(std::isfinite(box[d]) && box[d] > 0.0 && box[d] <= kMaxBoxSide))
      throw NetworkError("box_nm[" + std::to_string(d) + "] = " + fmt(box[d]) + " is outside (0, " + fmt(kMaxBoxSide) +
                         "] nm");
  for (std::size_t fi = 0; fi < filaments.size(); ++fi) {
    const auto& f = filaments[fi];
    const std::string where = "filaments[" + std::to_string(fi) + "]";
    if (f.beads.size() < 2)
      throw NetworkError(where + ".beads_nm has " + std::to_string(f.beads.size()) +
                         " beads; a filament needs at least 2");
    for (std::size_t b = 0; b < f.beads.size(); ++b) {
      const Vec3& p = f.beads[b];
      const std::string bw = where + ".beads_nm[" + std::to_string(b) + "]";
      if (!isfinite(p)) throw NetworkError(bw + " is not finite");
      for (int d = 0; d < 3; ++d)
        if (p[d] < -slack || p[d] > box[d] + slack)
          throw NetworkError(bw + " = (" + fmt(p.x) + ", " + fmt(p.y) + ", " + fmt(p.z) +
                             ") lies outside the box [0, " + fmt(box[0]) + "] x [0, " + fmt(box[1]) + "] x [0, " +
                             fmt(box[2]) + "] (beyond the soft wall's " + fmt(slack) + " nm)");
    }
    for (std::size_t c = 0; c + 1 < f.beads.size(); ++c) {
      const double len = norm(f.beads[c + 1] - f.beads[c]);
      if (!(len >= kMinCylinderLength))
        throw NetworkError(where + ": cylinder " + std::to_string(c) + " is " + fmt(len) + " nm long (beads " +
                           std::to_string(c) + " and " + std::to_string(c + 1) + " coincide; at least " +
                           fmt(kMinCylinderLength) + " nm)");
    }
    if (f.cylinder_monomers.size() != f.num_cylinders())
      throw NetworkError(where + ".cylinder_monomers has " + std::to_string(f.cylinder_monomers.size()) +
                         " entries for " + std::to_string(f.num_cylinders()) + " cylinders");
    for (std::size_t c = 0; c < f.cylinder_monomers.size(); ++c) {
      const auto m = f.cylinder_monomers[c];
      if (m < 1 || m > params.cylinder_monomers)
        throw NetworkError(where + ".cylinder_monomers[" + std::to_string(c) + "] = " + std::to_string(m) +
                           " is outside [1, " + std::to_string(params.cylinder_monomers) + "]");
    }
  }
  {
    std::unordered_map<std::uint64_t, std::string> seen;
    for (std::size_t fi = 0; fi < filaments.size(); ++fi) {
      const auto& f = filaments[fi];
      const std::string where = "filaments[" + std::to_string(fi) + "].bead_ids";
      if (f.bead_ids.size() != f.beads.size())
        throw NetworkError(where + " has " + std::to_string(f.bead_ids.size()) + " entries for " +
                           std::to_string(f.beads.size()) + " beads");
      for (std::size_t b = 0; b < f.bead_ids.size(); ++b) {
        const std::string here = where + "[" + std::to_string(b) + "]";
        const auto id = f.bead_ids[b];
        if (id >= next_bead_id)
          throw NetworkError(here + " = " + std::to_string(id) +
                             " is not below next_bead_id = " + std::to_string(next_bead_id));
        const auto [it, fresh] = seen.emplace(id, here);
        if (!fresh) throw NetworkError(here + " = " + std::to_string(id) + " repeats " + it->second);
      }
    }
  }
  for (std::size_t i = 0; i < linkers.size(); ++i) {
    const std::string where = "linkers[" + std::to_string(i) + "]";
    check_site(*this, linkers[i].a, where + ".a");
    check_site(*this, linkers[i].b, where + ".b");
    check_distinct(linkers[i].a, linkers[i].b, where);
    if (!(std::isfinite(linkers[i].rest_length) && linkers[i].rest_length >= 0.0))
      throw NetworkError(where + ".rest_length_nm = " + fmt(linkers[i].rest_length) + " must be finite and >= 0");
  }
  for (std::size_t i = 0; i < motors.size(); ++i) {
    const auto& m = motors[i];
    const std::string where = "motors[" + std::to_string(i) + "]";
    check_site(*this, m.a, where + ".a");
    check_site(*this, m.b, where + ".b");
    check_distinct(m.a, m.b, where);
    if (!(std::isfinite(m.rest_length) && m.rest_length >= 0.0))
      throw NetworkError(where + ".rest_length_nm = " + fmt(m.rest_length) + " must be finite and >= 0");
    if (m.heads_total < 1)
      throw NetworkError(where + ".heads_total = " + std::to_string(m.heads_total) + " must be >= 1");
    if (!(m.heads_bound >= 0.0 && m.heads_bound <= static_cast<double>(m.heads_total)))
      throw NetworkError(where + ".heads_bound = " + fmt(m.heads_bound) +
                         " is outside [0, heads_total = " + std::to_string(m.heads_total) + "]");
  }
  if (params.excluded_volume_k > 0.0) check_no_crossing_cylinders(*this);
}

Vec3 site_position(const Network& net, const BindingSite& s) {
  const auto& f = net.filaments.at(s.filament);
  const Vec3& p0 = f.beads.at(s.cylinder);
  const Vec3& p1 = f.beads.at(s.cylinder + 1);
  return (1.0 - s.position) * p0 + s.position * p1;
}

}  // namespace cytoquake::sim
