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
#include "sim/mechanics/terms/cylinder_pair_integral.hpp"  // segment_distance

namespace cytoquake::sim {

namespace {

constexpr int kMinus = 0, kPlus = 1;
constexpr std::int64_t kNoSlot = -1;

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

std::uint64_t uniform_index(std::mt19937_64& rng, std::uint64_t n) {
  if (n == 0) throw std::invalid_argument("uniform_index: empty range");
  // Largest multiple of n that fits, so that every residue is equally likely.
  const std::uint64_t limit = std::numeric_limits<std::uint64_t>::max() - std::numeric_limits<std::uint64_t>::max() % n;
  for (;;) {
    const std::uint64_t v = rng();
    if (v < limit) return v % n;
  }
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
      diffusion_(grid_, diffusion_rates(chem),
                 st.copies.empty() ? initial_copies(net, chem, grid_) : st.copies),
      copies_per_uM_(copies_per_micromolar(chem.compartment_size)),
      full_cylinder_length_(mech.monomer_length * static_cast<double>(mech.cylinder_monomers)),
      motor_binding_constant_(0.5 * static_cast<double>(chem.motor_heads_min + chem.motor_heads_max) *
                              chem.motor_head_binding) {
  chem_.validate();
  const bool fresh = st.copies.empty();
  linker_slots_ = static_cast<std::size_t>(free_total(Species::Linker)) + net_.linkers.size();
  motor_slots_ = static_cast<std::size_t>(free_total(Species::Motor)) + net_.motors.size();
  diffusion_reactions_ = diffusion_.num_reactions();
  end_base_ = diffusion_reactions_;
  binding_base_ = end_base_ + 4 * net_.filaments.size();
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
  ends_in_comp_.assign(grid_.size(), {});
  for (std::size_t f = 0; f < net_.filaments.size(); ++f) {
    for (int e : {kMinus, kPlus}) {
      const auto& fil = net_.filaments[f];
      const std::size_t c = grid_.index_of(e == kPlus ? fil.beads.back() : fil.beads.front());
      end_comp_[2 * f + e] = static_cast<std::uint32_t>(c);
      ends_in_comp_[c].push_back(static_cast<std::uint32_t>(end_base_ + 4 * f + (e == kPlus ? 0 : 1)));
    }
  }
  cylinder_shift_.assign(net_.filaments.size(), 0);
  build_pairs(linker_pairs_, Species::Linker);
  if (free_total(Species::Motor) > 0) build_pairs(motor_pairs_, Species::Motor);
}

ReactionKind Mechanochemistry::kind(std::size_t r) const {
  if (r < end_base_) return ReactionKind::Diffusion;
  if (r < binding_base_) {
    switch ((r - end_base_) % 4) {
      case 0: return ReactionKind::PolymerizationPlus;
      case 1: return ReactionKind::PolymerizationMinus;
      case 2: return ReactionKind::DepolymerizationPlus;
      default: return ReactionKind::DepolymerizationMinus;
    }
  }
  if (r < linker_slot_base_) return (r - binding_base_) % 2 == 0 ? ReactionKind::LinkerBinding : ReactionKind::MotorBinding;
  if (r < motor_slot_base_) return ReactionKind::LinkerUnbinding;
  return (r - motor_slot_base_) % 3 == 0 ? ReactionKind::MotorUnbinding : ReactionKind::MotorWalking;
}

double Mechanochemistry::propensity(std::size_t r) const {
  if (r < end_base_) return diffusion_.propensity(r);
  if (r < binding_base_) {
    const std::size_t f = (r - end_base_) / 4, k = (r - end_base_) % 4;
    if (k < 2) {
      const int end = k == 0 ? kPlus : kMinus;
      const double k0 = end == kPlus ? chem_.polymerization_plus : chem_.polymerization_minus;
      const auto n = static_cast<double>(copies(Species::Actin, end_comp_[2 * f + end]));
      return ratchet_rate(k0 / copies_per_uM_ * n, end_load_[2 * f + end], chem_.ratchet_force);
    }
    if (!can_depolymerize(net_, f)) return 0.0;
    return k == 2 ? chem_.depolymerization_plus : chem_.depolymerization_minus;
  }
  if (r < linker_slot_base_) {
    const std::size_t c = (r - binding_base_) / 2;
    const bool motor = (r - binding_base_) % 2 == 1;
    const PairSet& ps = motor ? motor_pairs_ : linker_pairs_;
    if (!ps.built) return 0.0;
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
  const auto [first, last] = diffusion_.channels_from(sp(s), comp);
  for (std::size_t q = first; q < last; ++q) deps_.push_back(static_cast<std::uint32_t>(q));
  if (s == Species::Actin) {
    deps_.insert(deps_.end(), ends_in_comp_[comp].begin(), ends_in_comp_[comp].end());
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

void Mechanochemistry::update_end_compartment(std::size_t f, int end) {
  const auto& fil = net_.filaments[f];
  const auto c = static_cast<std::uint32_t>(grid_.index_of(end == kPlus ? fil.beads.back() : fil.beads.front()));
  const std::uint32_t old = end_comp_[2 * f + end];
  if (c == old) return;
  const auto r = static_cast<std::uint32_t>(end_base_ + 4 * f + (end == kPlus ? 0 : 1));
  auto& v = ends_in_comp_[old];
  v.erase(std::find(v.begin(), v.end(), r));
  ends_in_comp_[c].push_back(r);
  end_comp_[2 * f + end] = c;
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

BindingSite Mechanochemistry::site_now(const Site& s) const {
  const std::size_t c = static_cast<std::size_t>(static_cast<std::int64_t>(s.cylinder) + cylinder_shift_[s.filament]);
  const double l0 = static_cast<double>(net_.filaments[s.filament].cylinder_monomers[c]) * mech_.monomer_length;
  return {s.filament, c, s.anchor_plus ? 1.0 - s.distance / l0 : s.distance / l0};
}

void Mechanochemistry::build_pairs(PairSet& ps, Species s) {
  const double spacing = site_spacing(s);
  const auto per_cyl = s == Species::Motor ? chem_.motor_sites_per_cylinder : chem_.linker_sites_per_cylinder;
  const double dmin = s == Species::Motor ? chem_.motor_min_distance : chem_.linker_min_distance;
  const double dmax = s == Species::Motor ? chem_.motor_max_distance : chem_.linker_max_distance;
  // Cleared, not replaced: the arrays keep their capacity from the last build.
  ps.sites.clear();
  ps.site_valid.clear();
  ps.points.clear();
  ps.group_first.clear();
  ps.group_pairs.clear();
  ps.comp_gp_start.assign(grid_.size() + 1, 0);
  ps.comp_gp_list.clear();
  ps.comp_weight_end.clear();
  ps.filament_site_start.clear();
  ps.by_sites = s == Species::Motor;
  ps.comp_site_start.assign(grid_.size() + 1, 0);
  ps.comp_site_list.clear();
  ps.dmin2 = dmin * dmin;
  ps.dmax2 = dmax * dmax;
  ps.built = false;
  // Sites held by bound elements of this species, per (filament, cylinder): positions along
  // the cylinder in nm from bead c.
  std::vector<std::vector<std::vector<double>>> held(net_.filaments.size());
  for (std::size_t f = 0; f < net_.filaments.size(); ++f) held[f].resize(net_.filaments[f].num_cylinders());
  auto hold = [&](const BindingSite& b) {
    const double l0 = static_cast<double>(net_.filaments[b.filament].cylinder_monomers[b.cylinder]) * mech_.monomer_length;
    held[b.filament][b.cylinder].push_back(b.position * l0);
  };
  if (s == Species::Motor) {
    for (const auto& m : net_.motors) hold(m.a), hold(m.b);
  } else {
    for (const auto& l : net_.linkers) hold(l.a), hold(l.b);
  }
  std::vector<Vec3>& points = ps.points;
  // Sites come in groups, one per cylinder, contiguous in ps.sites; every site of a group
  // lies on the segment between the group's first and last site.
  struct Group {
    std::uint32_t first, last, filament;  // sites [first, last)
    Vec3 a, b, centre;
    double half;
  };
  std::vector<Group> groups;
  ps.filament_site_start.push_back(0);
  for (std::size_t f = 0; f < net_.filaments.size(); ++f) {
    const Filament& fil = net_.filaments[f];
    const std::size_t nc = fil.num_cylinders();
    for (std::size_t c = 0; c < nc; ++c) {
      const auto first = static_cast<std::uint32_t>(ps.sites.size());
      const double l0 = static_cast<double>(fil.cylinder_monomers[c]) * mech_.monomer_length;
      // The minus-end cylinder of a longer filament grows at its minus end: its sites are
      // measured from its plus bead so that they stay put while it grows.
      const bool anchor_plus = c == 0 && nc > 1;
      for (std::int64_t k = 0; k < per_cyl; ++k) {
        const double d = (static_cast<double>(k) + 0.5) * spacing;
        if (d >= l0) break;
        const double from_c = anchor_plus ? l0 - d : d;
        bool taken = false;
        for (double h : held[f][c]) taken = taken || std::abs(h - from_c) < 0.5 * spacing;
        if (taken) continue;
        // Pairs may be built in the middle of a chemistry step (the NMIIA pairs, when the
        // first minifilament is freed), after minus-end cylinders were added or removed.
        Site site{static_cast<std::uint32_t>(f), static_cast<std::int32_t>(c) - cylinder_shift_[f], d, anchor_plus};
        ps.sites.push_back(site);
        points.push_back(site_position(net_, {f, c, from_c / l0}));
      }
      const auto last = static_cast<std::uint32_t>(ps.sites.size());
      if (last > first) {
        const Vec3 a = points[first], b = points[last - 1];
        groups.push_back({first, last, static_cast<std::uint32_t>(f), a, b, 0.5 * (a + b), 0.5 * norm(b - a)});
      }
    }
    ps.filament_site_start.push_back(static_cast<std::uint32_t>(ps.sites.size()));
  }
  const std::size_t ns = ps.sites.size();
  ps.site_valid.assign(ns, true);
  if (ps.by_sites) {
    // Each site under every compartment within d_max / 2 of it (widened by the margin).
    const double reach = 0.5 * dmax * (1.0 + kPairMargin);
    std::vector<std::uint32_t> site_comps, site_comp_start{0}, touched;
    for (const Vec3& p : points) {
      compartments_in_box(p - Vec3{reach, reach, reach}, p + Vec3{reach, reach, reach}, touched);
      for (const std::uint32_t c : touched) site_comps.push_back(c), ++ps.comp_site_start[c + 1];
      site_comp_start.push_back(static_cast<std::uint32_t>(site_comps.size()));
    }
    for (std::size_t c = 0; c < grid_.size(); ++c) ps.comp_site_start[c + 1] += ps.comp_site_start[c];
    ps.comp_site_list.resize(ps.comp_site_start[grid_.size()]);
    std::vector<std::uint32_t> fill(ps.comp_site_start.begin(), ps.comp_site_start.end() - 1);
    for (std::uint32_t i = 0; i < ns; ++i)
      for (std::uint32_t q = site_comp_start[i]; q < site_comp_start[i + 1]; ++q) ps.comp_site_list[fill[site_comps[q]]++] = i;
    ps.built = true;
    return;
  }
  // Two groups' site distances lie between their centres' distance minus their half-lengths
  // and the largest distance of their end points (the distance is convex along both
  // segments). A group pair whose bounds clear the window on one side by kPairMargin needs no
  // per-site test: its sites are all in (all_in) or all out (dropped), exactly as the tests
  // would find (the margin is far above the rounding of the positions). Group pairs are
  // found with a cell list of the centres.
  double half_max = 0.0;
  for (const Group& g : groups) half_max = std::max(half_max, g.half);
  const double margin = kPairMargin * dmax;
  const double range = dmax + 2.0 * half_max + margin;
  std::array<std::size_t, 3> nc{};
  for (int a = 0; a < 3; ++a) nc[a] = std::max<std::size_t>(1, static_cast<std::size_t>(net_.box[a] / range));
  auto cell_coord = [&](const Vec3& p, int a) {
    const double v = p[a] / net_.box[a] * static_cast<double>(nc[a]);
    return static_cast<std::size_t>(std::clamp(v, 0.0, static_cast<double>(nc[a] - 1)));
  };
  const std::size_t ng = groups.size();
  const std::size_t ncells = nc[0] * nc[1] * nc[2];
  std::vector<std::uint32_t> cell_start(ncells + 1, 0), cell_groups(ng), group_cell(ng);
  for (std::size_t g = 0; g < ng; ++g) {
    const Vec3& p = groups[g].centre;
    group_cell[g] = static_cast<std::uint32_t>((cell_coord(p, 0) * nc[1] + cell_coord(p, 1)) * nc[2] + cell_coord(p, 2));
    ++cell_start[group_cell[g] + 1];
  }
  for (std::size_t c = 0; c < ncells; ++c) cell_start[c + 1] += cell_start[c];
  {
    std::vector<std::uint32_t> fill(cell_start.begin(), cell_start.end() - 1);
    for (std::size_t g = 0; g < ng; ++g) cell_groups[fill[group_cell[g]]++] = static_cast<std::uint32_t>(g);
  }
  // The midpoint of a site pair of two groups lies in the parallelogram spanned by the
  // midpoints of their end points; every compartment that box (widened by the margin) meets
  // may hold some. Exactly one: every midpoint is in it, and the pairs need no placing.
  auto compartments = [&](const Vec3& a0, const Vec3& a1, const Vec3& b0, const Vec3& b1, double m,
                          std::vector<std::uint32_t>& out) {
    const Vec3 c[4] = {0.5 * (a0 + b0), 0.5 * (a0 + b1), 0.5 * (a1 + b0), 0.5 * (a1 + b1)};
    Vec3 lo = c[0], hi = c[0];
    for (const Vec3& v : c)
      for (int d = 0; d < 3; ++d) {
        lo[d] = std::min(lo[d], v[d]);
        hi[d] = std::max(hi[d], v[d]);
      }
    compartments_in_box(lo - Vec3{m, m, m}, hi + Vec3{m, m, m}, out);
  };
  for (std::size_t g = 0; g < ng; ++g) ps.group_first.push_back(groups[g].first);
  ps.group_first.push_back(static_cast<std::uint32_t>(ns));
  std::vector<std::uint32_t> touched;
  std::vector<std::uint32_t> gp_comp_start{0}, gp_comp;  // compartments of each group pair
  for (std::size_t g = 0; g < ng; ++g) {
    const Group& G = groups[g];
    const Vec3& p = G.centre;
    const std::size_t cx = cell_coord(p, 0), cy = cell_coord(p, 1), cz = cell_coord(p, 2);
    for (std::size_t x = cx > 0 ? cx - 1 : 0; x <= std::min(cx + 1, nc[0] - 1); ++x)
      for (std::size_t y = cy > 0 ? cy - 1 : 0; y <= std::min(cy + 1, nc[1] - 1); ++y)
        for (std::size_t z = cz > 0 ? cz - 1 : 0; z <= std::min(cz + 1, nc[2] - 1); ++z) {
          const std::size_t cell = (x * nc[1] + y) * nc[2] + z;
          for (std::uint32_t q = cell_start[cell]; q < cell_start[cell + 1]; ++q) {
            const std::uint32_t h = cell_groups[q];
            const Group& H = groups[h];
            if (h <= g || H.filament == G.filament) continue;
            // Bounds from the centres (a site is within `half` of its group's centre): the
            // segment distance would discard a few more all-out group pairs, whose site pairs
            // cost only rejected draws, at the price of one per group pair (most of them, for
            // the NMIIA window in a contracted network).
            const double dc = norm(H.centre - G.centre), spread = G.half + H.half;
            const double lo = std::max(0.0, dc - spread);
            if (lo > dmax + margin || dc + spread < dmin - margin) continue;
            const double hi = std::sqrt(std::max({norm2(H.a - G.a), norm2(H.b - G.a), norm2(H.a - G.b), norm2(H.b - G.b)}));
            if (hi < dmin - margin) continue;
            compartments(G.a, G.b, H.a, H.b, margin, touched);
            ps.group_pairs.push_back({static_cast<std::uint32_t>(g), h, touched.size() == 1 ? touched[0] : kCompartmentUnset,
                                      lo >= dmin + margin && hi <= dmax - margin});
            for (const std::uint32_t c : touched) ++ps.comp_gp_start[c + 1], gp_comp.push_back(c);
            gp_comp_start.push_back(static_cast<std::uint32_t>(gp_comp.size()));
          }
        }
  }
  // Grouped by compartment, each in the order of the loops above (fixed by the positions
  // alone: deterministic).
  const std::size_t ncomp = grid_.size();
  for (std::size_t c = 0; c < ncomp; ++c) ps.comp_gp_start[c + 1] += ps.comp_gp_start[c];
  ps.comp_gp_list.resize(ps.comp_gp_start[ncomp]);
  ps.comp_weight_end.resize(ps.comp_gp_start[ncomp]);
  {
    std::vector<std::uint32_t> fill(ps.comp_gp_start.begin(), ps.comp_gp_start.end() - 1);
    for (std::size_t k = 0; k < ps.group_pairs.size(); ++k)
      for (std::uint32_t q = gp_comp_start[k]; q < gp_comp_start[k + 1]; ++q)
        ps.comp_gp_list[fill[gp_comp[q]]++] = static_cast<std::uint32_t>(k);
  }
  std::uint64_t weight = 0;
  for (std::size_t q = 0; q < ps.comp_gp_list.size(); ++q) {
    const GroupPair& gp = ps.group_pairs[ps.comp_gp_list[q]];
    weight += static_cast<std::uint64_t>(ps.group_first[gp.g + 1] - ps.group_first[gp.g]) *
              (ps.group_first[gp.h + 1] - ps.group_first[gp.h]);
    ps.comp_weight_end[q] = weight;
  }
  ps.built = true;
}

void Mechanochemistry::compartments_in_box(const Vec3& lo, const Vec3& hi, std::vector<std::uint32_t>& out) const {
  const auto from = grid_.coords(grid_.index_of(lo)), to = grid_.coords(grid_.index_of(hi));
  const auto& n = grid_.dims();
  out.clear();
  for (std::size_t x = from[0]; x <= to[0]; ++x)
    for (std::size_t y = from[1]; y <= to[1]; ++y)
      for (std::size_t z = from[2]; z <= to[2]; ++z) out.push_back(static_cast<std::uint32_t>((x * n[1] + y) * n[2] + z));
}

bool Mechanochemistry::in_window(const PairSet& ps, std::uint32_t i, std::uint32_t j) {
  const Vec3 d = ps.points[j] - ps.points[i];
  const double r2 = dot(d, d);
  return r2 >= ps.dmin2 && r2 <= ps.dmax2;
}

std::uint32_t Mechanochemistry::midpoint_compartment(const PairSet& ps, std::uint32_t i, std::uint32_t j) const {
  return static_cast<std::uint32_t>(grid_.index_of(0.5 * (ps.points[std::min(i, j)] + ps.points[std::max(i, j)])));
}

std::uint32_t Mechanochemistry::pair_compartment(const PairSet& ps, const GroupPair& gp, std::uint32_t i,
                                                 std::uint32_t j) const {
  if (!gp.all_in && !in_window(ps, i, j)) return kCompartmentUnset;
  return gp.comp != kCompartmentUnset ? gp.comp : midpoint_compartment(ps, i, j);
}

std::uint32_t Mechanochemistry::site_pair_compartment(const PairSet& ps, std::uint32_t i, std::uint32_t j) const {
  if (ps.sites[i].filament == ps.sites[j].filament || !in_window(ps, i, j)) return kCompartmentUnset;
  return midpoint_compartment(ps, i, j);
}

// After a (de)polymerisation of filament f: sites whose cylinder or monomer is gone.
void Mechanochemistry::invalidate_filament_sites(std::uint32_t f) {
  const Filament& fil = net_.filaments[f];
  for (PairSet* ps : {&linker_pairs_, &motor_pairs_}) {
    if (!ps->built) continue;
    for (std::uint32_t i = ps->filament_site_start[f]; i < ps->filament_site_start[f + 1]; ++i) {
      if (!ps->site_valid[i]) continue;
      const Site& site = ps->sites[i];
      const std::int64_t c = static_cast<std::int64_t>(site.cylinder) + cylinder_shift_[f];
      const bool gone = c < 0 || c >= static_cast<std::int64_t>(fil.num_cylinders()) ||
                        site.distance >= static_cast<double>(fil.cylinder_monomers[static_cast<std::size_t>(c)]) *
                                             mech_.monomer_length;
      if (gone) invalidate_site(*ps, i);
    }
  }
}

// A motor end moved onto b: the free motor site under it is taken.
void Mechanochemistry::invalidate_sites_near(PairSet& ps, Species s, const BindingSite& b) {
  if (!ps.built) return;
  const double half = 0.5 * site_spacing(s);
  const double l0 = static_cast<double>(net_.filaments[b.filament].cylinder_monomers[b.cylinder]) * mech_.monomer_length;
  for (std::uint32_t i = ps.filament_site_start[b.filament]; i < ps.filament_site_start[b.filament + 1]; ++i) {
    if (!ps.site_valid[i]) continue;
    const Site& site = ps.sites[i];
    if (static_cast<std::int64_t>(site.cylinder) + cylinder_shift_[b.filament] != static_cast<std::int64_t>(b.cylinder))
      continue;
    if (std::abs(site_now(site).position - b.position) * l0 < half) invalidate_site(ps, i);
  }
}

void Mechanochemistry::ensure_motor_pairs() {
  if (motor_pairs_.built) return;
  // The first free motor of this chemistry step: its binding partners are the free site
  // pairs of the configuration now (a stopping time, so the method stays exact).
  build_pairs(motor_pairs_, Species::Motor);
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
  const PairSet& ps = s == Species::Motor ? motor_pairs_ : linker_pairs_;
  std::vector<std::size_t> n(grid_.size(), 0);
  if (!ps.built) return n;
  auto count = [&](std::uint32_t c) {
    if (c != kCompartmentUnset) ++n[c];
  };
  if (ps.by_sites) {
    const auto ns = static_cast<std::uint32_t>(ps.sites.size());
    for (std::uint32_t i = 0; i < ns; ++i)
      for (std::uint32_t j = i + 1; j < ns; ++j)
        if (ps.site_valid[i] && ps.site_valid[j]) count(site_pair_compartment(ps, i, j));
    return n;
  }
  // Each group pair once (it may be listed under several compartments).
  for (const GroupPair& gp : ps.group_pairs)
    for (std::uint32_t i = ps.group_first[gp.g]; i < ps.group_first[gp.g + 1]; ++i)
      for (std::uint32_t j = ps.group_first[gp.h]; j < ps.group_first[gp.h + 1]; ++j)
        if (ps.site_valid[i] && ps.site_valid[j]) count(pair_compartment(ps, gp, i, j));
  return n;
}

double Mechanochemistry::candidate_pairs(Species s, std::size_t c) const {
  const PairSet& ps = s == Species::Motor ? motor_pairs_ : linker_pairs_;
  if (!ps.built) return 0.0;
  if (c >= grid_.size()) throw std::out_of_range("candidate_pairs: no compartment " + std::to_string(c));
  return ps.rate_weight(c);
}

// ---------------------------------------------------------------------------------------
// Events.

void Mechanochemistry::fire(std::size_t r) {
  deps_.clear();
  if (r < end_base_) {
    diffusion_.fire(r);
    const auto d = diffusion_.dependents(r);
    deps_.assign(d.begin(), d.end());
    const auto s = static_cast<Species>(diffusion_.channel_species(r));
    const auto [from, to] = diffusion_.channel_compartments(r);
    if (s == Species::Actin) {
      deps_.insert(deps_.end(), ends_in_comp_[from].begin(), ends_in_comp_[from].end());
      deps_.insert(deps_.end(), ends_in_comp_[to].begin(), ends_in_comp_[to].end());
    } else {
      note_binding_change(s, from);
      note_binding_change(s, to);
    }
    ++counts_[static_cast<std::size_t>(ReactionKind::Diffusion)];
    return;
  }
  if (r < binding_base_) {
    fire_end((r - end_base_) / 4, static_cast<int>((r - end_base_) % 4));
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
    invalidate_sites_near(motor_pairs_, Species::Motor, target);
    ++counts_[static_cast<std::size_t>(ReactionKind::MotorWalking)];
  }
}

bool Mechanochemistry::walk_target(const Motor& m, int end, BindingSite& target) const {
  // One site spacing (d_site) towards the plus end, onto the next cylinder if needed;
  // blocked at the plus end and by another motor end on the target site.
  const BindingSite& b = end == 0 ? m.a : m.b;
  const Filament& fil = net_.filaments[b.filament];
  const double spacing = site_spacing(Species::Motor);
  auto rest = [&](std::size_t c) { return static_cast<double>(fil.cylinder_monomers[c]) * mech_.monomer_length; };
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

void Mechanochemistry::fire_end(std::size_t f, int k) {
  const bool poly = k < 2;
  const int end = (k == 0 || k == 2) ? kPlus : kMinus;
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
  update_end_compartment(f, end);
  for (std::size_t q = 0; q < 4; ++q) deps_.push_back(static_cast<std::uint32_t>(end_base_ + 4 * f + q));
}

void Mechanochemistry::fire_binding(Species s, std::size_t comp) {
  PairSet& ps = s == Species::Motor ? motor_pairs_ : linker_pairs_;
  if (!ps.built || ps.rate_weight(comp) == 0.0) throw std::logic_error("binding fired without candidate site pairs");
  std::uint32_t i = 0, j = 0;
  if (ps.by_sites) {
    // An ordered pair of the compartment's sites, uniform; the same tests.
    const std::uint32_t first = ps.comp_site_start[comp], n = ps.comp_site_start[comp + 1] - first;
    i = ps.comp_site_list[first + static_cast<std::uint32_t>(uniform_index(rng_, n))];
    j = ps.comp_site_list[first + static_cast<std::uint32_t>(uniform_index(rng_, n))];
    if (!ps.site_valid[i] || !ps.site_valid[j] || site_pair_compartment(ps, i, j) != comp) return;
  } else {
    // One draw, uniform over the compartment's candidate pairs (a group pair with probability
    // proportional to its size); unless both sites are free, it is in the window and its
    // midpoint in this compartment, the event changes nothing (thinning).
    const std::uint32_t first = ps.comp_gp_start[comp], last = ps.comp_gp_start[comp + 1];
    const std::uint64_t base = first == 0 ? 0 : ps.comp_weight_end[first - 1];
    const std::uint64_t k = base + uniform_index(rng_, ps.weight(comp));
    const auto at = static_cast<std::size_t>(
        std::upper_bound(ps.comp_weight_end.begin() + first, ps.comp_weight_end.begin() + last, k) - ps.comp_weight_end.begin());
    const GroupPair& gp = ps.group_pairs[ps.comp_gp_list[at]];
    const std::uint64_t local = k - (at == 0 ? 0 : ps.comp_weight_end[at - 1]);
    const std::uint64_t nh = ps.group_first[gp.h + 1] - ps.group_first[gp.h];
    i = ps.group_first[gp.g] + static_cast<std::uint32_t>(local / nh);
    j = ps.group_first[gp.h] + static_cast<std::uint32_t>(local % nh);
    if (!ps.site_valid[i] || !ps.site_valid[j] || pair_compartment(ps, gp, i, j) != comp) return;
  }
  const BindingSite a = site_now(ps.sites[i]), b = site_now(ps.sites[j]);
  const double l0 = norm(site_position(net_, a) - site_position(net_, b));
  invalidate_site(ps, i);
  invalidate_site(ps, j);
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

void Mechanochemistry::update_mechanics(ForceField& ff) {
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
  for (const ForceTerm* term : load_terms) {
    for (std::size_t e = 0; e < term->num_elements(); ++e) {
      const ElementBeads eb = term->element_beads(e);
      bool touches = false;
      for (auto b : eb.beads()) touches = touches || is_end[b] != 0;
      if (touches) term->add_element_forces(x, e, fext);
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
  std::fill(cylinder_shift_.begin(), cylinder_shift_.end(), 0);
  build_pairs(linker_pairs_, Species::Linker);
  if (free_total(Species::Motor) > 0) build_pairs(motor_pairs_, Species::Motor);
  else motor_pairs_ = PairSet{};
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
