#include "sim/chemistry/mechanochemistry.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "sim/core/tensions.hpp"
#include "sim/mechanics/terms/boundary_repulsion.hpp"
#include "sim/mechanics/terms/excluded_volume.hpp"

namespace cytoquake::sim {

namespace {

constexpr int kMinus = 0, kPlus = 1;

std::size_t sp(Species s) { return static_cast<std::size_t>(s); }

// Total copies of a species in the box, from its concentration.
std::int64_t total_copies(double concentration_uM, double copies_per_uM_box) {
  return std::llround(concentration_uM * copies_per_uM_box);
}

std::vector<std::int64_t> spread(std::int64_t total, std::size_t n) {
  std::vector<std::int64_t> v(n, total / static_cast<std::int64_t>(n));
  for (std::int64_t k = 0; k < total % static_cast<std::int64_t>(n); ++k) ++v[static_cast<std::size_t>(k)];
  return v;
}

// Filled below: the initial copies of G-actin, free linkers and free motors.
std::vector<std::vector<std::int64_t>> initial_copies(const Network& net, const ChemistryParams& chem,
                                                      const CompartmentGrid& grid) {
  const double box_volume_factor = copies_per_micromolar(chem.compartment_size) * static_cast<double>(grid.size());
  const std::int64_t nl = total_copies(chem.linker_concentration, box_volume_factor) -
                          static_cast<std::int64_t>(net.linkers.size());
  const std::int64_t nm = total_copies(chem.motor_concentration, box_volume_factor) -
                          static_cast<std::int64_t>(net.motors.size());
  if (nl < 0 || nm < 0)
    throw std::invalid_argument("the network has more bound linkers or motors than their concentrations provide");
  return {spread(total_copies(chem.actin_concentration, box_volume_factor), grid.size()), spread(nl, grid.size()),
          spread(nm, grid.size())};
}

std::vector<double> diffusion_rates(const ChemistryParams& chem) {
  // D in um^2/s over L_comp^2 in um^2.
  const double l_um = chem.compartment_size * 1e-3;
  return {chem.actin_diffusion / (l_um * l_um), chem.linker_diffusion / (l_um * l_um),
          chem.motor_diffusion / (l_um * l_um)};
}

Vec3 end_direction(const Filament& f, int end) {
  const std::size_t n = f.beads.size();
  const Vec3 d = end == kPlus ? f.beads[n - 1] - f.beads[n - 2] : f.beads[0] - f.beads[1];
  const double l = norm(d);
  return l > 0.0 ? (1.0 / l) * d : Vec3{0.0, 0.0, 0.0};
}

}  // namespace

std::string_view to_string(ReactionKind k) {
  switch (k) {
    case ReactionKind::Diffusion: return "diffusion";
    case ReactionKind::PolymerizationPlus: return "polymerization_plus";
    case ReactionKind::PolymerizationMinus: return "polymerization_minus";
    case ReactionKind::DepolymerizationPlus: return "depolymerization_plus";
    case ReactionKind::DepolymerizationMinus: return "depolymerization_minus";
    case ReactionKind::LinkerBinding: return "linker_binding";
    case ReactionKind::LinkerUnbinding: return "linker_unbinding";
    case ReactionKind::MotorBinding: return "motor_binding";
    case ReactionKind::MotorUnbinding: return "motor_unbinding";
    case ReactionKind::MotorWalking: return "motor_walking";
    case ReactionKind::Count: break;
  }
  return "unknown";
}

Mechanochemistry::Mechanochemistry(Network& net, const MechanicsParams& mech, const ChemistryParams& chem,
                                   std::mt19937_64& rng)
    : Mechanochemistry(net, mech, chem, rng, ChemistryState{}) {}

Mechanochemistry::Mechanochemistry(Network& net, const MechanicsParams& mech, const ChemistryParams& chem,
                                   std::mt19937_64& rng, const ChemistryState& st)
    : net_(net),
      mech_(mech),
      chem_(chem),
      rng_(rng),
      grid_(net.box, chem.compartment_size),
      diffusion_(grid_, diffusion_rates(chem), st.copies.empty() ? initial_copies(net, chem, grid_) : st.copies,
                 rng),
      copies_per_uM_(copies_per_micromolar(chem.compartment_size)),
      full_cylinder_length_(MechanicsDerived(mech).full_cylinder_length),
      motor_binding_constant_(0.5 * static_cast<double>(chem.motor_heads_min + chem.motor_heads_max) *
                              chem.motor_head_binding) {
  chem_.validate();
  const bool fresh = st.copies.empty();
  linker_slots_ = static_cast<std::size_t>(free_total(Species::Linker)) + net_.linkers.size();
  motor_slots_ = static_cast<std::size_t>(free_total(Species::Motor)) + net_.motors.size();
  poly_base_ = diffusion_.num_reactions();
  depoly_base_ = poly_base_ + 2 * grid_.size();
  binding_base_ = depoly_base_ + 2 * net_.filaments.size();
  linker_slot_base_ = binding_base_ + 2 * grid_.size();
  motor_slot_base_ = linker_slot_base_ + linker_slots_;
  num_reactions_ = motor_slot_base_ + 3 * motor_slots_;

  linker_of_slot_.assign(linker_slots_, -1);
  motor_of_slot_.assign(motor_slots_, -1);
  linker_slot_rate_.assign(linker_slots_, 0.0);
  motor_unbind_rate_.assign(motor_slots_, 0.0);
  motor_walk_rate_.assign(motor_slots_, 0.0);
  motor_rates_.assign(motor_slots_, MotorRates(chem_, full_cylinder_length_, chem_.motor_heads_min));
  if (fresh) {
    linker_tension_.assign(net_.linkers.size(), 0.0);
    motor_tension_.assign(net_.motors.size(), 0.0);
    end_load_.assign(2 * net_.filaments.size(), 0.0);
    for (std::size_t i = 0; i < net_.linkers.size(); ++i) linker_slot_.push_back(static_cast<std::int64_t>(i));
    for (std::size_t i = 0; i < net_.motors.size(); ++i) motor_slot_.push_back(static_cast<std::int64_t>(i));
  } else {
    if (st.linker_tension.size() != net_.linkers.size() || st.motor_tension.size() != net_.motors.size() ||
        st.linker_slot.size() != net_.linkers.size() || st.motor_slot.size() != net_.motors.size() ||
        st.end_load.size() != 2 * net_.filaments.size())
      throw std::invalid_argument("chemistry checkpoint does not match its network");
    linker_tension_ = st.linker_tension;
    motor_tension_ = st.motor_tension;
    linker_slot_ = st.linker_slot;
    motor_slot_ = st.motor_slot;
    end_load_ = st.end_load;
  }
  for (std::size_t i = 0; i < linker_slot_.size(); ++i) {
    const auto s = static_cast<std::size_t>(linker_slot_[i]);
    if (s >= linker_slots_ || linker_of_slot_[s] >= 0) throw std::invalid_argument("chemistry checkpoint: bad linker slot");
    linker_of_slot_[s] = static_cast<std::int64_t>(i);
    linker_slot_rate_[s] = linker_unbinding_rate(chem_, linker_tension_[i]);
  }
  for (std::size_t i = 0; i < motor_slot_.size(); ++i) {
    const auto s = static_cast<std::size_t>(motor_slot_[i]);
    if (s >= motor_slots_ || motor_of_slot_[s] >= 0) throw std::invalid_argument("chemistry checkpoint: bad motor slot");
    motor_of_slot_[s] = static_cast<std::int64_t>(i);
    const Motor& m = net_.motors[i];
    motor_rates_[s] = MotorRates(chem_, full_cylinder_length_, m.heads_total);
    motor_unbind_rate_[s] = motor_rates_[s].unbinding(chem_, m.heads_total, motor_tension_[i]);
    motor_walk_rate_[s] = motor_rates_[s].walking(chem_, motor_tension_[i]);
  }
  end_comp_.assign(2 * net_.filaments.size(), 0);
  ends_in_comp_.assign(2 * grid_.size(), {});
  for (std::size_t f = 0; f < net_.filaments.size(); ++f) {
    for (int e : {kMinus, kPlus}) {
      const auto& fil = net_.filaments[f];
      const std::size_t c = grid_.index_of(e == kPlus ? fil.beads.back() : fil.beads.front());
      end_comp_[2 * f + e] = static_cast<std::uint32_t>(c);
      ends_in_comp_[2 * c + e].push_back(static_cast<std::uint32_t>(f));  // ascending: f grows
    }
  }
  set_end_ratchets();
  cylinder_shift_.assign(net_.filaments.size(), 0);
  build_pairs(Species::Linker);
  if (free_total(Species::Motor) > 0) build_pairs(Species::Motor);
}

std::size_t Mechanochemistry::polymerization_reaction(std::size_t comp, int end) const {
  return poly_base_ + 2 * comp + (end == kPlus ? 0 : 1);
}

std::size_t Mechanochemistry::depolymerization_reaction(std::size_t f, int end) const {
  return depoly_base_ + 2 * f + (end == kPlus ? 0 : 1);
}

ReactionKind Mechanochemistry::kind(std::size_t r) const {
  if (r < poly_base_) return ReactionKind::Diffusion;
  if (r < depoly_base_)
    return (r - poly_base_) % 2 == 0 ? ReactionKind::PolymerizationPlus : ReactionKind::PolymerizationMinus;
  if (r < binding_base_)
    return (r - depoly_base_) % 2 == 0 ? ReactionKind::DepolymerizationPlus : ReactionKind::DepolymerizationMinus;
  if (r < linker_slot_base_) return (r - binding_base_) % 2 == 0 ? ReactionKind::LinkerBinding : ReactionKind::MotorBinding;
  if (r < motor_slot_base_) return ReactionKind::LinkerUnbinding;
  return (r - motor_slot_base_) % 3 == 0 ? ReactionKind::MotorUnbinding : ReactionKind::MotorWalking;
}

double Mechanochemistry::propensity(std::size_t r) const {
  if (r < poly_base_) return diffusion_.propensity(r);
  if (r < depoly_base_) {
    const std::size_t c = (r - poly_base_) / 2;
    const int end = (r - poly_base_) % 2 == 0 ? kPlus : kMinus;
    const double k0 = end == kPlus ? chem_.polymerization_plus : chem_.polymerization_minus;
    const auto n = static_cast<double>(copies(Species::Actin, c));
    return k0 / copies_per_uM_ * n * ratchet_sum_[2 * c + end];
  }
  if (r < binding_base_) {
    const std::size_t f = (r - depoly_base_) / 2;
    if (!can_depolymerize(net_, f)) return 0.0;
    return (r - depoly_base_) % 2 == 0 ? chem_.depolymerization_plus : chem_.depolymerization_minus;
  }
  if (r < linker_slot_base_) {
    const std::size_t c = (r - binding_base_) / 2;
    const bool motor = (r - binding_base_) % 2 == 1;
    const BindingSitePairs& ps = motor ? motor_pairs_ : linker_pairs_;
    if (!ps.built()) return 0.0;
    const double k = motor ? motor_binding_constant_ : chem_.linker_binding;
    const auto n = static_cast<double>(copies(motor ? Species::Motor : Species::Linker, c));
    return k / copies_per_uM_ * n * ps.rate_weight(c);
  }
  if (r < motor_slot_base_) {
    const std::size_t s = r - linker_slot_base_;
    return linker_of_slot_[s] >= 0 ? linker_slot_rate_[s] : 0.0;
  }
  const std::size_t q = r - motor_slot_base_, s = q / 3;
  if (motor_of_slot_[s] < 0) return 0.0;
  return q % 3 == 0 ? motor_unbind_rate_[s] : motor_walk_rate_[s];
}

std::span<const std::uint32_t> Mechanochemistry::dependents(std::size_t) const { return deps_; }

// ---------------------------------------------------------------------------------------
// Dependency bookkeeping. fire() collects every reaction whose propensity it may change;
// the NRM reads them through dependents() right after.

void Mechanochemistry::note_species_change(Species s, std::size_t comp) {
  deps_.push_back(static_cast<std::uint32_t>(diffusion_.reaction(sp(s), comp)));
  if (s == Species::Actin) {
    deps_.push_back(static_cast<std::uint32_t>(polymerization_reaction(comp, kPlus)));
    deps_.push_back(static_cast<std::uint32_t>(polymerization_reaction(comp, kMinus)));
  } else {
    note_binding_change(s, comp);
  }
}

void Mechanochemistry::note_binding_change(Species s, std::size_t comp) {
  deps_.push_back(static_cast<std::uint32_t>(binding_base_ + 2 * comp + (s == Species::Motor ? 1 : 0)));
}

void Mechanochemistry::add_slot_dependents(std::size_t first, std::size_t count) {
  for (std::size_t q = 0; q < count; ++q) deps_.push_back(static_cast<std::uint32_t>(first + q));
}

bool Mechanochemistry::update_end_compartment(std::size_t f, int end) {
  const auto& fil = net_.filaments[f];
  const auto c = static_cast<std::uint32_t>(grid_.index_of(end == kPlus ? fil.beads.back() : fil.beads.front()));
  const std::uint32_t old = end_comp_[2 * f + end];
  if (c == old) return false;
  const auto id = static_cast<std::uint32_t>(f);
  auto& from = ends_in_comp_[2 * old + end];
  from.erase(std::lower_bound(from.begin(), from.end(), id));
  auto& to = ends_in_comp_[2 * c + end];
  to.insert(std::lower_bound(to.begin(), to.end(), id), id);
  end_comp_[2 * f + end] = c;
  sum_ratchets(2 * old + end);
  sum_ratchets(2 * c + end);
  return true;
}

void Mechanochemistry::sum_ratchets(std::size_t list) {
  const auto end = static_cast<std::size_t>(list % 2);
  double sum = 0.0;
  for (const std::uint32_t f : ends_in_comp_[list]) sum += end_ratchet_[2 * f + end];
  ratchet_sum_[list] = sum;
}

std::size_t Mechanochemistry::compartment_of_element(const BindingSite& a, const BindingSite& b) const {
  return grid_.index_of(0.5 * (site_position(net_, a) + site_position(net_, b)));
}

// ---------------------------------------------------------------------------------------
// Free binding sites and site pairs.

double Mechanochemistry::site_spacing(Species s) const {
  const auto n = s == Species::Motor ? chem_.motor_sites_per_cylinder : chem_.linker_sites_per_cylinder;
  return full_cylinder_length_ / static_cast<double>(n);
}

void Mechanochemistry::build_pairs(Species s) {
  const bool motor = s == Species::Motor;
  const BindingSitePairs::Window w{motor ? chem_.motor_sites_per_cylinder : chem_.linker_sites_per_cylinder,
                                   site_spacing(s), motor ? chem_.motor_min_distance : chem_.linker_min_distance,
                                   motor ? chem_.motor_max_distance : chem_.linker_max_distance, motor};
  std::vector<BindingSite> held;
  if (motor) {
    for (const auto& m : net_.motors) held.push_back(m.a), held.push_back(m.b);
  } else {
    for (const auto& l : net_.linkers) held.push_back(l.a), held.push_back(l.b);
  }
  pairs(s).build(site_context(), w, held);
}

void Mechanochemistry::invalidate_filament_sites(std::uint32_t f) {
  const SiteContext ctx = site_context();
  linker_pairs_.invalidate_filament(ctx, f);
  motor_pairs_.invalidate_filament(ctx, f);
}

void Mechanochemistry::ensure_motor_pairs() {
  if (motor_pairs_.built()) return;
  // The first free motor of this chemistry step: its binding partners are the free site
  // pairs of the configuration now (a stopping time, so the method stays exact).
  build_pairs(Species::Motor);
  for (std::size_t c = 0; c < grid_.size(); ++c) note_binding_change(Species::Motor, c);
}

std::size_t Mechanochemistry::free_pairs(Species s) const {
  std::size_t n = 0;
  for (const std::size_t v : free_pairs_by_compartment(s)) n += v;
  return n;
}

std::size_t Mechanochemistry::free_pairs(Species s, std::size_t c) const {
  if (c >= grid_.size()) throw std::out_of_range("free_pairs: no compartment " + std::to_string(c));
  return free_pairs_by_compartment(s)[c];
}

std::vector<std::size_t> Mechanochemistry::free_pairs_by_compartment(Species s) const {
  return pairs(s).free_pairs_by_compartment(site_context());
}

double Mechanochemistry::candidate_pairs(Species s, std::size_t c) const {
  if (!pairs(s).built()) return 0.0;
  if (c >= grid_.size()) throw std::out_of_range("candidate_pairs: no compartment " + std::to_string(c));
  return pairs(s).rate_weight(c);
}

// ---------------------------------------------------------------------------------------
// Events.

void Mechanochemistry::fire(std::size_t r) {
  deps_.clear();
  if (r < poly_base_) {
    diffusion_.fire(r);
    const auto d = diffusion_.dependents(r);
    deps_.assign(d.begin(), d.end());
    const auto& hop = diffusion_.last_hop();
    const auto s = static_cast<Species>(hop.species);
    for (const std::size_t c : {hop.from, hop.to}) {
      if (s == Species::Actin) {
        deps_.push_back(static_cast<std::uint32_t>(polymerization_reaction(c, kPlus)));
        deps_.push_back(static_cast<std::uint32_t>(polymerization_reaction(c, kMinus)));
      } else {
        note_binding_change(s, c);
      }
    }
    ++counts_[static_cast<std::size_t>(ReactionKind::Diffusion)];
    return;
  }
  if (r < depoly_base_) {
    fire_polymerization((r - poly_base_) / 2, (r - poly_base_) % 2 == 0 ? kPlus : kMinus);
    return;
  }
  if (r < binding_base_) {
    fire_end((r - depoly_base_) / 2, (r - depoly_base_) % 2 == 0 ? kPlus : kMinus, false);
    return;
  }
  if (r < linker_slot_base_) {
    fire_binding((r - binding_base_) % 2 == 1 ? Species::Motor : Species::Linker, (r - binding_base_) / 2);
    return;
  }
  if (r < motor_slot_base_) {
    const std::size_t slot = r - linker_slot_base_;
    const auto i = static_cast<std::size_t>(linker_of_slot_.at(slot));
    const std::size_t comp = compartment_of_element(net_.linkers[i].a, net_.linkers[i].b);
    remove_linker(i, true);
    diffusion_.add_copies(sp(Species::Linker), comp, 1);
    note_species_change(Species::Linker, comp);
    ++counts_[static_cast<std::size_t>(ReactionKind::LinkerUnbinding)];
    return;
  }
  const std::size_t q = r - motor_slot_base_, slot = q / 3;
  const auto i = static_cast<std::size_t>(motor_of_slot_.at(slot));
  if (q % 3 == 0) {
    const std::size_t comp = compartment_of_element(net_.motors[i].a, net_.motors[i].b);
    remove_motor(i, true);
    diffusion_.add_copies(sp(Species::Motor), comp, 1);
    note_species_change(Species::Motor, comp);
    add_slot_dependents(motor_slot_base_ + 3 * slot, 3);
    ++counts_[static_cast<std::size_t>(ReactionKind::MotorUnbinding)];
    ensure_motor_pairs();
    return;
  }
  const int end = q % 3 == 1 ? 0 : 1;
  BindingSite target;
  if (walk_target(net_.motors[i], end, target)) {
    (end == 0 ? net_.motors[i].a : net_.motors[i].b) = target;
    motor_pairs_.invalidate_near(site_context(), target);
    ++counts_[static_cast<std::size_t>(ReactionKind::MotorWalking)];
  }
}

bool Mechanochemistry::walk_target(const Motor& m, int end, BindingSite& target) const {
  // One site spacing (d_site) towards the plus end, onto the next cylinder if needed;
  // blocked at the plus end and by another motor end on the target site.
  const BindingSite& b = end == 0 ? m.a : m.b;
  const Filament& fil = net_.filaments[b.filament];
  const double spacing = site_spacing(Species::Motor);
  auto rest = [&](std::size_t c) { return cylinder_rest_length(fil, c, mech_); };
  double x = b.position * rest(b.cylinder) + spacing;
  std::size_t c = b.cylinder;
  if (x > rest(c)) {
    x -= rest(c);
    ++c;
    if (c >= fil.num_cylinders() || x > rest(c)) return false;
  }
  target = {b.filament, c, x / rest(c)};
  for (const Motor& o : net_.motors)
    for (const BindingSite* s : {&o.a, &o.b})
      if (s != &b && s->filament == target.filament && s->cylinder == c &&
          std::abs(s->position - target.position) * rest(c) < 0.5 * spacing)
        return false;
  return true;
}

void Mechanochemistry::fire_polymerization(std::size_t comp, int end) {
  // The growing end, with probability r_e / sum r_e over the ends of this kind in comp.
  const auto& ends = ends_in_comp_[2 * comp + end];
  if (ends.empty()) throw std::logic_error("polymerisation in a compartment without such an end");
  const double u = unit_uniform(rng_) * ratchet_sum_[2 * comp + end];
  std::size_t pick = ends.size() - 1;  // (where rounding leaves u at the sum)
  double cumulative = 0.0;
  for (std::size_t k = 0; k < ends.size(); ++k) {
    cumulative += end_ratchet_[2 * ends[k] + end];
    if (u < cumulative) {
      pick = k;
      break;
    }
  }
  fire_end(ends[pick], end, true);
}

void Mechanochemistry::fire_end(std::size_t f, int end, bool poly) {
  const FilamentEnd fe = end == kPlus ? FilamentEnd::Plus : FilamentEnd::Minus;
  const std::size_t comp = end_comp_[2 * f + end];
  const std::size_t nc_before = net_.filaments[f].num_cylinders();
  if (poly) {
    diffusion_.add_copies(sp(Species::Actin), comp, -1);
    note_species_change(Species::Actin, comp);
    polymerize(net_, f, fe, mech_);
    ++counts_[static_cast<std::size_t>(end == kPlus ? ReactionKind::PolymerizationPlus : ReactionKind::PolymerizationMinus)];
  } else {
    UnboundElements u = depolymerize(net_, f, fe, mech_);
    diffusion_.add_copies(sp(Species::Actin), comp, 1);
    note_species_change(Species::Actin, comp);
    // Lost elements (already removed from the network by depolymerize) go back to the
    // compartment of the end that lost their site.
    for (auto it = u.linker_indices.rbegin(); it != u.linker_indices.rend(); ++it) {
      const auto slot = static_cast<std::size_t>(linker_slot_[*it]);
      remove_linker(*it, false);
      deps_.push_back(static_cast<std::uint32_t>(linker_slot_base_ + slot));
      diffusion_.add_copies(sp(Species::Linker), comp, 1);
      ++counts_[static_cast<std::size_t>(ReactionKind::LinkerUnbinding)];
    }
    for (auto it = u.motor_indices.rbegin(); it != u.motor_indices.rend(); ++it) {
      const auto slot = static_cast<std::size_t>(motor_slot_[*it]);
      remove_motor(*it, false);
      add_slot_dependents(motor_slot_base_ + 3 * slot, 3);
      diffusion_.add_copies(sp(Species::Motor), comp, 1);
      ++counts_[static_cast<std::size_t>(ReactionKind::MotorUnbinding)];
    }
    if (!u.linker_indices.empty()) note_species_change(Species::Linker, comp);
    if (!u.motor_indices.empty()) {
      note_species_change(Species::Motor, comp);
      ensure_motor_pairs();
    }
    ++counts_[static_cast<std::size_t>(end == kPlus ? ReactionKind::DepolymerizationPlus
                                                     : ReactionKind::DepolymerizationMinus)];
  }
  const std::size_t nc_after = net_.filaments[f].num_cylinders();
  if (end == kMinus) cylinder_shift_[f] += static_cast<std::int32_t>(nc_after) - static_cast<std::int32_t>(nc_before);
  invalidate_filament_sites(static_cast<std::uint32_t>(f));
  // (comp's polymerisation reactions are listed with its actin change above)
  if (update_end_compartment(f, end))
    deps_.push_back(static_cast<std::uint32_t>(polymerization_reaction(end_comp_[2 * f + end], end)));
  // the filament's length decides whether either end can depolymerise
  deps_.push_back(static_cast<std::uint32_t>(depolymerization_reaction(f, kPlus)));
  deps_.push_back(static_cast<std::uint32_t>(depolymerization_reaction(f, kMinus)));
}

void Mechanochemistry::fire_binding(Species s, std::size_t comp) {
  const auto drawn = pairs(s).draw(site_context(), rng_, comp);
  if (!drawn) return;  // a candidate that is not a free pair of comp: nothing changes (thinning)
  const auto [a, b] = *drawn;
  const double l0 = norm(site_position(net_, a) - site_position(net_, b));
  diffusion_.add_copies(sp(s), comp, -1);
  note_species_change(s, comp);
  if (s == Species::Linker) {
    const auto slot = static_cast<std::size_t>(std::find(linker_of_slot_.begin(), linker_of_slot_.end(), -1) -
                                               linker_of_slot_.begin());
    if (slot >= linker_slots_) throw std::logic_error("no free linker slot");
    net_.linkers.push_back({a, b, l0});
    linker_tension_.push_back(0.0);
    linker_slot_.push_back(static_cast<std::int64_t>(slot));
    linker_of_slot_[slot] = static_cast<std::int64_t>(net_.linkers.size() - 1);
    linker_slot_rate_[slot] = linker_unbinding_rate(chem_, 0.0);
    deps_.push_back(static_cast<std::uint32_t>(linker_slot_base_ + slot));
    ++counts_[static_cast<std::size_t>(ReactionKind::LinkerBinding)];
    return;
  }
  const auto slot = static_cast<std::size_t>(std::find(motor_of_slot_.begin(), motor_of_slot_.end(), -1) -
                                             motor_of_slot_.begin());
  if (slot >= motor_slots_) throw std::logic_error("no free motor slot");
  const auto heads = chem_.motor_heads_min +
                     static_cast<std::int64_t>(uniform_index(
                         rng_, static_cast<std::uint64_t>(chem_.motor_heads_max - chem_.motor_heads_min + 1)));
  motor_rates_[slot] = MotorRates(chem_, full_cylinder_length_, heads);
  net_.motors.push_back({a, b, l0, heads, motor_rates_[slot].heads_bound(chem_, heads, 0.0)});
  motor_tension_.push_back(0.0);
  motor_slot_.push_back(static_cast<std::int64_t>(slot));
  motor_of_slot_[slot] = static_cast<std::int64_t>(net_.motors.size() - 1);
  motor_unbind_rate_[slot] = motor_rates_[slot].unbinding(chem_, heads, 0.0);
  motor_walk_rate_[slot] = motor_rates_[slot].walking(chem_, 0.0);
  add_slot_dependents(motor_slot_base_ + 3 * slot, 3);
  ++counts_[static_cast<std::size_t>(ReactionKind::MotorBinding)];
}

namespace {
// Drops element i of an element vector and of its parallel bookkeeping arrays; slot indices
// of later elements move down by one.
template <class Element>
void remove_element(std::size_t i, bool from_network, std::vector<Element>& elements, std::vector<double>& tension,
                    std::vector<std::int64_t>& slot_of_element, std::vector<std::int64_t>& element_of_slot) {
  const auto at = static_cast<std::ptrdiff_t>(i);
  element_of_slot[static_cast<std::size_t>(slot_of_element[i])] = -1;
  if (from_network) elements.erase(elements.begin() + at);
  tension.erase(tension.begin() + at);
  slot_of_element.erase(slot_of_element.begin() + at);
  for (auto& e : element_of_slot)
    if (e > static_cast<std::int64_t>(i)) --e;
}
}  // namespace

void Mechanochemistry::remove_linker(std::size_t i, bool from_network) {
  remove_element(i, from_network, net_.linkers, linker_tension_, linker_slot_, linker_of_slot_);
}

void Mechanochemistry::remove_motor(std::size_t i, bool from_network) {
  remove_element(i, from_network, net_.motors, motor_tension_, motor_slot_, motor_of_slot_);
}

// ---------------------------------------------------------------------------------------

void Mechanochemistry::update_mechanics(ForceField& ff, const PairMemo* exact_pairs) {
  const std::vector<double> x = net_.positions();
  // Tensions at the minimised configuration, then N_bound(F) of every motor for the next step.
  for (std::size_t i = 0; i < net_.linkers.size(); ++i) {
    linker_tension_[i] = linker_tension(net_, net_.linkers[i], mech_);
    linker_slot_rate_[static_cast<std::size_t>(linker_slot_[i])] = linker_unbinding_rate(chem_, linker_tension_[i]);
  }
  for (std::size_t i = 0; i < net_.motors.size(); ++i) {
    Motor& m = net_.motors[i];
    const auto slot = static_cast<std::size_t>(motor_slot_[i]);
    const double t = motor_tension(net_, m, mech_);
    motor_tension_[i] = t;
    m.heads_bound = motor_rates_[slot].heads_bound(chem_, m.heads_total, t);
    motor_unbind_rate_[slot] = motor_rates_[slot].unbinding(chem_, m.heads_total, t);
    motor_walk_rate_[slot] = motor_rates_[slot].walking(chem_, t);
  }
  // Loads on the ends: the forces that resist growth (excluded volume and walls). Only the
  // elements that touch an end bead are evaluated; they are added in the order of the bulk
  // loop, so each end's force is the same number as from the whole term.
  ff.update(x);
  const auto offsets = net_.bead_offsets();
  std::vector<char> is_end(net_.num_beads(), 0);
  for (std::size_t f = 0; f < net_.filaments.size(); ++f) {
    is_end[offsets[f]] = 1;
    is_end[offsets[f] + net_.filaments[f].beads.size() - 1] = 1;
  }
  std::vector<double> fext(x.size(), 0.0);
  const std::array<const ForceTerm*, 2> load_terms{&ff.excluded_volume(), &ff.boundary()};
  std::size_t cursor = 0;
  for (const ForceTerm* term : load_terms) {
    const bool pairs = term == load_terms[0] && exact_pairs != nullptr;
    for (std::size_t e = 0; e < term->num_elements(); ++e) {
      const ElementBeads eb = term->element_beads(e);
      bool touches = false;
      for (auto b : eb.beads()) touches = touches || is_end[b] != 0;
      if (!touches) continue;
      if (pairs) {
        // The stored gradient is minus the forces the element adds to a zeroed array: the
        // same sums as add_element_forces.
        if (const PairMemo::Entry* hit = exact_pairs->find(PairMemo::coords_of(x, eb.index), cursor)) {
          for (std::size_t k = 0; k < 4; ++k)
            for (std::size_t c = 0; c < 3; ++c) fext[3 * eb.index[k] + c] += -hit->grad[3 * k + c];
          continue;
        }
      }
      term->add_element_forces(x, e, fext);
    }
  }
  for (std::size_t f = 0; f < net_.filaments.size(); ++f) {
    const Filament& fil = net_.filaments[f];
    for (int e : {kMinus, kPlus}) {
      const std::size_t bead = offsets[f] + (e == kPlus ? fil.beads.size() - 1 : 0);
      const Vec3 force{fext[3 * bead], fext[3 * bead + 1], fext[3 * bead + 2]};
      end_load_[2 * f + e] = std::max(0.0, -dot(force, end_direction(fil, e)));
      update_end_compartment(f, e);
    }
  }
  set_end_ratchets();
  std::fill(cylinder_shift_.begin(), cylinder_shift_.end(), 0);
  build_pairs(Species::Linker);
  if (free_total(Species::Motor) > 0) build_pairs(Species::Motor);
  else motor_pairs_.clear();
}

void Mechanochemistry::set_end_ratchets() {
  end_ratchet_.resize(end_load_.size());
  for (std::size_t k = 0; k < end_load_.size(); ++k) end_ratchet_[k] = ratchet_factor(end_load_[k], chem_.ratchet_force);
  ratchet_sum_.resize(ends_in_comp_.size());
  for (std::size_t list = 0; list < ends_in_comp_.size(); ++list) sum_ratchets(list);
}

std::vector<ReactionState> Mechanochemistry::reactions_from_layout_1(const std::vector<ReactionState>& old, double t) {
  // Layout 1: a jump reaction per (species, compartment, neighbour), species-major; four
  // reactions per filament (polymerisation plus, minus, depolymerisation plus, minus); then
  // binding and the slots as now.
  std::size_t jumps = 0;
  for (std::size_t c = 0; c < grid_.size(); ++c) jumps += grid_.neighbors(c).size();
  jumps *= kNumSpecies;
  const std::size_t filaments = net_.filaments.size();
  const std::size_t shared = num_reactions_ - binding_base_;
  const std::size_t expected = jumps + 4 * filaments + shared;
  if (old.size() != expected)
    throw std::invalid_argument("checkpoint of reaction layout 1: " + std::to_string(old.size()) +
                                " reactions saved, " + std::to_string(expected) +
                                " expected for its network and compartment grid");
  std::vector<ReactionState> s(num_reactions_);
  for (std::size_t r = 0; r < depoly_base_; ++r) s[r] = {unit_exponential(rng_), t, propensity(r)};
  for (std::size_t f = 0; f < filaments; ++f) {
    s[depolymerization_reaction(f, kPlus)] = old[jumps + 4 * f + 2];
    s[depolymerization_reaction(f, kMinus)] = old[jumps + 4 * f + 3];
  }
  std::copy(old.end() - static_cast<std::ptrdiff_t>(shared), old.end(),
            s.begin() + static_cast<std::ptrdiff_t>(binding_base_));
  return s;
}

ChemistryState Mechanochemistry::state() const {
  return {diffusion_.all_copies(), linker_tension_, motor_tension_, end_load_, linker_slot_, motor_slot_};
}

std::array<std::int64_t, kNumReactionKinds> Mechanochemistry::take_counts() {
  auto c = counts_;
  counts_.fill(0);
  return c;
}

}  // namespace cytoquake::sim
