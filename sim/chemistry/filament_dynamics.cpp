#include "sim/chemistry/filament_dynamics.hpp"

#include <stdexcept>
#include <string>

namespace cytoquake::sim {

namespace {

// Unit vector from bead `from` to bead `to` of a filament.
Vec3 direction(const Filament& f, std::size_t from, std::size_t to) {
  const Vec3 d = f.beads[to] - f.beads[from];
  const double l = norm(d);
  if (!(l > 0.0)) throw std::logic_error("filament end cylinder has zero length");
  return (1.0 / l) * d;
}

// Applies fn(site) to every binding site on cylinder `c` of filament `f`.
template <class Fn>
void for_sites_on(Network& net, std::size_t f, std::size_t c, Fn fn) {
  for (auto& l : net.linkers)
    for (BindingSite* s : {&l.a, &l.b})
      if (s->filament == f && s->cylinder == c) fn(*s);
  for (auto& m : net.motors)
    for (BindingSite* s : {&m.a, &m.b})
      if (s->filament == f && s->cylinder == c) fn(*s);
}

template <class Fn>
void for_sites_of(Network& net, std::size_t f, Fn fn) {
  for (auto& l : net.linkers)
    for (BindingSite* s : {&l.a, &l.b})
      if (s->filament == f) fn(*s);
  for (auto& m : net.motors)
    for (BindingSite* s : {&m.a, &m.b})
      if (s->filament == f) fn(*s);
}

// Moves the elements of `all` with a site for which `gone` is true to `lost` (their former
// indices to `lost_index`), keeping the order of the rest.
template <class Element, class Pred>
void split_lost(std::vector<Element>& all, Pred gone, std::vector<Element>& lost, std::vector<std::size_t>& lost_index) {
  std::vector<Element> keep;
  for (std::size_t i = 0; i < all.size(); ++i) {
    if (gone(all[i].a) || gone(all[i].b)) {
      lost.push_back(all[i]);
      lost_index.push_back(i);
    } else {
      keep.push_back(all[i]);
    }
  }
  all = std::move(keep);
}

// Removes every element with a site for which `gone` is true; returns them.
template <class Pred>
UnboundElements unbind_if(Network& net, Pred gone) {
  UnboundElements out;
  split_lost(net.linkers, gone, out.linkers, out.linker_indices);
  split_lost(net.motors, gone, out.motors, out.motor_indices);
  return out;
}

std::string where(std::size_t f) { return "filament " + std::to_string(f); }

// Current length of the end cylinder (from bead `inner` to the end bead `outer`), which must
// exceed one monomer length for the end bead to move inward by one.
double shortened_length(const Filament& f, std::size_t inner, std::size_t outer, double step, std::size_t fi) {
  const double l = norm(f.beads[outer] - f.beads[inner]);
  if (!(l > step))
    throw std::logic_error(where(fi) + ": end cylinder of " + std::to_string(l) +
                           " nm is too short to lose a monomer of " + std::to_string(step) + " nm");
  return l;
}

}  // namespace

bool can_depolymerize(const Network& net, std::size_t filament) {
  const Filament& f = net.filaments.at(filament);
  return !(f.num_cylinders() == 1 && f.cylinder_monomers[0] <= 1);
}

bool polymerize(Network& net, std::size_t fi, FilamentEnd end, const MechanicsParams& p) {
  Filament& f = net.filaments.at(fi);
  const std::size_t nc = f.num_cylinders();
  if (nc == 0) throw std::logic_error(where(fi) + " has no cylinder");
  const double step = p.monomer_length;
  if (end == FilamentEnd::Plus) {
    const std::size_t c = nc - 1;
    const Vec3 u = direction(f, c, c + 1);
    const auto m = f.cylinder_monomers[c];
    if (m < p.cylinder_monomers) {
      // The plus bead moves out by one monomer; each site's point stays where it is:
      // s' = s l / (l + step), l the cylinder's current length.
      const double l = norm(f.beads[c + 1] - f.beads[c]);
      for_sites_on(net, fi, c, [&](BindingSite& s) { s.position = s.position * l / (l + step); });
      f.beads[c + 1] += step * u;
      f.cylinder_monomers[c] = m + 1;
      return false;
    }
    f.beads.push_back(f.beads.back() + step * u);
    f.cylinder_monomers.push_back(1);
    f.bead_ids.push_back(net.next_bead_id++);
    return true;
  }
  const Vec3 u = direction(f, 1, 0);  // outward at the minus end
  const auto m = f.cylinder_monomers[0];
  if (m < p.cylinder_monomers) {
    // The minus bead moves out: each site keeps its distance to bead 1, (1 - s') (l + step) = (1 - s) l.
    const double l = norm(f.beads[1] - f.beads[0]);
    for_sites_on(net, fi, 0, [&](BindingSite& s) { s.position = 1.0 - (1.0 - s.position) * l / (l + step); });
    f.beads[0] += step * u;
    f.cylinder_monomers[0] = m + 1;
    return false;
  }
  for_sites_of(net, fi, [](BindingSite& s) { ++s.cylinder; });
  f.beads.insert(f.beads.begin(), f.beads.front() + step * u);
  f.cylinder_monomers.insert(f.cylinder_monomers.begin(), 1);
  f.bead_ids.insert(f.bead_ids.begin(), net.next_bead_id++);
  return true;
}

UnboundElements depolymerize(Network& net, std::size_t fi, FilamentEnd end, const MechanicsParams& p) {
  if (!can_depolymerize(net, fi)) throw std::logic_error(where(fi) + " is minimal and cannot depolymerise");
  Filament& f = net.filaments.at(fi);
  const std::size_t nc = f.num_cylinders();
  const double step = p.monomer_length;
  if (end == FilamentEnd::Plus) {
    const std::size_t c = nc - 1;
    const auto m = f.cylinder_monomers[c];
    if (m > 1) {
      const double l = shortened_length(f, c, c + 1, step, fi);
      // Sites beyond the new tip (s l > l - step) lose their monomer and unbind; the others
      // keep their points: s' = s l / (l - step).
      UnboundElements out = unbind_if(
          net, [&](const BindingSite& s) { return s.filament == fi && s.cylinder == c && s.position * l > l - step; });
      for_sites_on(net, fi, c, [&](BindingSite& s) { s.position = s.position * l / (l - step); });
      f.beads[c + 1] -= step * direction(f, c, c + 1);
      f.cylinder_monomers[c] = m - 1;
      return out;
    }
    UnboundElements out = unbind_if(net, [&](const BindingSite& s) { return s.filament == fi && s.cylinder == c; });
    f.beads.pop_back();
    f.cylinder_monomers.pop_back();
    f.bead_ids.pop_back();
    return out;
  }
  const auto m = f.cylinder_monomers[0];
  if (m > 1) {
    const double l = shortened_length(f, 1, 0, step, fi);
    UnboundElements out = unbind_if(net, [&](const BindingSite& s) {
      return s.filament == fi && s.cylinder == 0 && (1.0 - s.position) * l > l - step;
    });
    for_sites_on(net, fi, 0, [&](BindingSite& s) { s.position = 1.0 - (1.0 - s.position) * l / (l - step); });
    f.beads[0] -= step * direction(f, 1, 0);
    f.cylinder_monomers[0] = m - 1;
    return out;
  }
  UnboundElements out = unbind_if(net, [&](const BindingSite& s) { return s.filament == fi && s.cylinder == 0; });
  for_sites_of(net, fi, [](BindingSite& s) { --s.cylinder; });
  f.beads.erase(f.beads.begin());
  f.cylinder_monomers.erase(f.cylinder_monomers.begin());
  f.bead_ids.erase(f.bead_ids.begin());
  return out;
}

}  // namespace cytoquake::sim
