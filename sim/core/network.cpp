#include "sim/core/network.hpp"

#include <cmath>
#include <sstream>
#include <unordered_map>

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
}

Vec3 site_position(const Network& net, const BindingSite& s) {
  const auto& f = net.filaments.at(s.filament);
  const Vec3& p0 = f.beads.at(s.cylinder);
  const Vec3& p1 = f.beads.at(s.cylinder + 1);
  return (1.0 - s.position) * p0 + s.position * p1;
}

}  // namespace cytoquake::sim
