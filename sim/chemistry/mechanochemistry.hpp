#pragma once
// The reactions of the mechanochemical model as one ReactionSystem for the Next Reaction
// Method (docs/model.md, "Chemistry"; docs/simulator-design.md):
//
//   diffusion of G-actin, free alpha-actinin and free NMIIA between compartments;
//   (de)polymerisation at both ends of every filament (Brownian ratchet on polymerisation);
//   binding of alpha-actinin and of NMIIA to free site pairs in the binding windows, one
//   reaction per compartment and species whose propensity is k / N_c * n_free(c) * P(c),
//   P(c) the number of free site pairs whose midpoint lies in compartment c (a sum of
//   identical pair reactions; the pair that binds is drawn uniformly);
//   unbinding of every bound linker (slip bond) and motor (catch bond), and walking of each
//   motor end towards the plus end of its filament.
//
// The network is changed event by event. Force-sensitive rates use the tensions and end
// loads of the last minimisation (`update_mechanics`), which also rebuilds the free site
// pairs; every first-order rate is therefore constant during one chemistry step.
#include <array>
#include <cstdint>
#include <random>
#include <span>
#include <string_view>
#include <vector>

#include "sim/chemistry/chemistry_params.hpp"
#include "sim/chemistry/compartments.hpp"
#include "sim/chemistry/next_reaction.hpp"
#include "sim/chemistry/rates.hpp"
#include "sim/chemistry/filament_dynamics.hpp"
#include "sim/mechanics/force_field.hpp"
#include "sim/core/network.hpp"
#include "sim/core/mechanics_params.hpp"

namespace cytoquake::sim {

enum class Species : std::uint8_t { Actin = 0, Linker = 1, Motor = 2 };
inline constexpr std::size_t kNumSpecies = 3;

enum class ReactionKind : std::uint8_t {
  Diffusion,
  PolymerizationPlus,
  PolymerizationMinus,
  DepolymerizationPlus,
  DepolymerizationMinus,
  LinkerBinding,
  LinkerUnbinding,
  MotorBinding,
  MotorUnbinding,
  MotorWalking,
  Count
};
inline constexpr std::size_t kNumReactionKinds = static_cast<std::size_t>(ReactionKind::Count);
/// snake_case names, used as trajectory column names ("n_" + name).
std::string_view to_string(ReactionKind k);

/// Uniform integer in [0, n) from the raw engine output by rejection: platform-independent
/// (std::uniform_int_distribution is not specified exactly).
std::uint64_t uniform_index(std::mt19937_64& rng, std::uint64_t n);

/// The persistent part of the chemistry: what, with the network and the NRM state, makes up
/// a checkpoint. Everything else is rebuilt from it.
struct ChemistryState {
  std::vector<std::vector<std::int64_t>> copies;  ///< [species][compartment]
  std::vector<double> linker_tension;             ///< pN, per network linker
  std::vector<double> motor_tension;              ///< pN, per network motor
  std::vector<double> end_load;                   ///< pN, compressive load, [2 f + (0 minus, 1 plus)]
  std::vector<std::int64_t> linker_slot;          ///< per network linker: its reaction slot
  std::vector<std::int64_t> motor_slot;           ///< per network motor
};

class Mechanochemistry : public ReactionSystem {
 public:
  /// The network must outlive this object; it is changed by fire(). Initial copy numbers:
  /// the total for each species from its concentration over the box volume, spread evenly
  /// (the first compartments get one more when it does not divide).
  Mechanochemistry(Network& net, const MechanicsParams& mech, const ChemistryParams& chem, std::mt19937_64& rng);
  /// Restores a checkpointed state (for the network it was taken with).
  Mechanochemistry(Network& net, const MechanicsParams& mech, const ChemistryParams& chem, std::mt19937_64& rng,
                   const ChemistryState& state);

  std::size_t num_reactions() const override { return num_reactions_; }
  double propensity(std::size_t r) const override;
  void fire(std::size_t r) override;
  /// The reactions the last fire() may have changed (the NRM asks right after firing).
  std::span<const std::uint32_t> dependents(std::size_t r) const override;

  ReactionKind kind(std::size_t r) const;

  /// After a minimisation at the network's current positions: tensions of linkers and
  /// motors (and the motors' N_bound(F)), compressive loads on the filament ends from the
  /// excluded-volume and boundary forces, compartments of the ends, and the free site pairs.
  /// The caller then refreshes every non-diffusion propensity (refresh_range()).
  void update_mechanics(ForceField& ff);
  /// Reactions whose propensities update_mechanics() may have changed: [first, last).
  std::pair<std::size_t, std::size_t> refresh_range() const { return {diffusion_reactions_, num_reactions_}; }

  ChemistryState state() const;
  /// Events that changed the state, by kind, since the last call (a walking step blocked at
  /// the plus end or by another motor is not counted; elements lost with their monomer count
  /// as unbinding).
  std::array<std::int64_t, kNumReactionKinds> take_counts();
  std::int64_t copies(Species s, std::size_t c) const { return diffusion_.copies(static_cast<std::size_t>(s), c); }
  std::int64_t free_total(Species s) const { return diffusion_.total(static_cast<std::size_t>(s)); }
  const CompartmentGrid& grid() const { return grid_; }
  /// Free site pairs in the window (counted on demand, by a pass over the candidates: a
  /// diagnostic; 0 when the species' pairs are not built).
  std::size_t free_pairs(Species s) const;
  /// Free site pairs in the window whose midpoint lies in compartment c (on demand).
  std::size_t free_pairs(Species s, std::size_t c) const;
  /// The same for every compartment, in one pass.
  std::vector<std::size_t> free_pairs_by_compartment(Species s) const;
  /// The number of site pairs a binding in compartment c draws from (>= free_pairs(s, c));
  /// its propensity is k_bind / (copies per uM) * free copies * candidate_pairs.
  double candidate_pairs(Species s, std::size_t c) const;
  const std::vector<double>& linker_tensions() const { return linker_tension_; }
  const std::vector<double>& motor_tensions() const { return motor_tension_; }

 private:
  struct Site {
    std::uint32_t filament;
    /// Cylinder index minus the filament's cylinder_shift_ when the pairs were built, so that
    /// cylinder + cylinder_shift_ is always the current index (may be negative).
    std::int32_t cylinder;
    double distance;                   ///< nm from the anchor bead, along the cylinder's rest length
    bool anchor_plus;                  ///< measured from bead cylinder + 1 (the minus-end cylinder)
  };
  /// Relative margin (of the window's upper end) by which a cylinder pair's distance bounds
  /// must clear the window for its site pairs to be decided without per-site tests.
  static constexpr double kPairMargin = 1e-9;
  static constexpr std::uint32_t kCompartmentUnset = 0xffffffffu;
  // The free site pairs in the distance window are neither listed nor counted: a cylinder's
  // sites form a group, and the group pairs whose distance bounds overlap the window are
  // kept, each under every compartment its pair midpoints may lie in. A compartment's binding
  // propensity uses all site pairs of its group pairs (an upper bound), and a firing draws
  // one of them uniformly and binds it only if both sites are free, it is in the window and
  // its midpoint is in the compartment: the thinning of a Poisson process, exact (Lewis and
  // Shedler 1979; the rejection-based SSA of Thanh et al. 2014), with the rate per valid
  // pair unchanged (docs/model.md). A group pair whose bounds lie inside the window (all_in)
  // has all its site pairs in it.
  struct GroupPair {
    std::uint32_t g, h;  ///< groups, g < h (so every site of g is below every site of h)
    std::uint32_t comp;  ///< the compartment of all its pair midpoints, or kCompartmentUnset
    bool all_in;
  };
  struct PairSet {
    /// NMIIA: the candidates of compartment c are the ordered pairs of the sites within
    /// d_max / 2 of it (every pair whose midpoint is in c and whose distance is below d_max
    /// has both sites there), so no pairs are built at all: the 175-225 nm window holds a few
    /// percent of a contracted network's site pairs, and bindings are rare (~0.5 per cycle),
    /// so the rejected draws cost far less than a group-pair build. alpha-actinin's 30-40 nm
    /// window holds ~1e-5 of them: group pairs (below).
    bool by_sites = false;
    std::vector<std::uint32_t> comp_site_start, comp_site_list;  ///< CSR (by_sites)
    std::vector<Site> sites;
    std::vector<bool> site_valid;
    std::vector<Vec3> points;                  ///< site positions at the build, nm
    std::vector<std::uint32_t> group_first;    ///< CSR over sites: group k = [first[k], first[k+1])
    std::vector<GroupPair> group_pairs;
    /// CSR over compartments: the group pairs whose midpoints may lie in each one, and the
    /// running sum of their sizes |g| |h| (over the whole list).
    std::vector<std::uint32_t> comp_gp_start, comp_gp_list;
    std::vector<std::uint64_t> comp_weight_end;
    std::vector<std::uint32_t> filament_site_start;  ///< CSR: sites of each filament
    double dmin2 = 0.0, dmax2 = 0.0;           ///< the window, nm^2
    bool built = false;
    /// The number of candidate pairs of compartment c (the propensity's bound): the site
    /// pairs of its group pairs, or with by_sites half the ordered pairs of its sites (each
    /// unordered pair is drawn in either order).
    double rate_weight(std::size_t c) const {
      if (!by_sites) return static_cast<double>(weight(c));
      const double n = comp_site_start[c + 1] - comp_site_start[c];
      return 0.5 * n * n;
    }
    /// Site pairs of the group pairs of compartment c.
    std::uint64_t weight(std::size_t c) const {
      const std::uint32_t a = comp_gp_start[c], b = comp_gp_start[c + 1];
      return a == b ? 0 : comp_weight_end[b - 1] - (a == 0 ? 0 : comp_weight_end[a - 1]);
    }
  };
  // The compartment of site pair (i, j) of group pair gp if it is in the window, else
  // kCompartmentUnset.
  std::uint32_t pair_compartment(const PairSet& ps, const GroupPair& gp, std::uint32_t i, std::uint32_t j) const;
  // The same for two sites of a by_sites set (kCompartmentUnset also for one filament).
  std::uint32_t site_pair_compartment(const PairSet& ps, std::uint32_t i, std::uint32_t j) const;
  static bool in_window(const PairSet& ps, std::uint32_t i, std::uint32_t j);
  // The compartment of the midpoint of sites i and j (in index order, so the same number
  // wherever it is computed).
  std::uint32_t midpoint_compartment(const PairSet& ps, std::uint32_t i, std::uint32_t j) const;
  // Every compartment that the box [lo, hi] meets (index_of is monotonic in each coordinate).
  void compartments_in_box(const Vec3& lo, const Vec3& hi, std::vector<std::uint32_t>& out) const;
  void build_pairs(PairSet& ps, Species s);
  void invalidate_site(PairSet& ps, std::uint32_t site) { ps.site_valid[site] = false; }
  void ensure_motor_pairs();
  void invalidate_filament_sites(std::uint32_t f);
  void invalidate_sites_near(PairSet& ps, Species s, const BindingSite& b);
  BindingSite site_now(const Site& s) const;
  double site_spacing(Species s) const;
  void note_binding_change(Species s, std::size_t comp);
  void note_species_change(Species s, std::size_t comp);
  void add_slot_dependents(std::size_t slot_reaction_first, std::size_t count);
  void update_end_compartment(std::size_t f, int end);
  std::size_t compartment_of_element(const BindingSite& a, const BindingSite& b) const;
  /// Drops element i from the slot bookkeeping, and from the network unless depolymerize
  /// already removed it.
  void remove_linker(std::size_t i, bool from_network);
  void remove_motor(std::size_t i, bool from_network);
  bool walk_target(const Motor& m, int end, BindingSite& target) const;
  void fire_end(std::size_t f, int k);
  void fire_binding(Species s, std::size_t comp);

  Network& net_;
  MechanicsParams mech_;
  ChemistryParams chem_;
  std::mt19937_64& rng_;
  CompartmentGrid grid_;
  DiffusionSystem diffusion_;
  double copies_per_uM_;
  double full_cylinder_length_;
  double motor_binding_constant_;  ///< uM^-1 s^-1: E[N_total] k_head,bind

  std::size_t diffusion_reactions_ = 0, end_base_ = 0, binding_base_ = 0, linker_slot_base_ = 0,
              motor_slot_base_ = 0, num_reactions_ = 0;
  std::size_t linker_slots_ = 0, motor_slots_ = 0;

  // Per network element (parallel to net_.linkers / net_.motors).
  std::vector<double> linker_tension_, motor_tension_;
  std::vector<std::int64_t> linker_slot_, motor_slot_;
  // Per slot: the element index it holds, or -1.
  std::vector<std::int64_t> linker_of_slot_, motor_of_slot_;
  std::vector<MotorRates> motor_rates_;  ///< per motor slot
  std::vector<double> linker_slot_rate_, motor_unbind_rate_, motor_walk_rate_;  ///< per slot, 1/s

  std::vector<double> end_load_;             ///< [2 f + end]
  std::vector<std::uint32_t> end_comp_;      ///< [2 f + end]
  std::vector<std::vector<std::uint32_t>> ends_in_comp_;  ///< poly reactions per compartment
  std::vector<std::int32_t> cylinder_shift_;  ///< per filament: minus-end cylinders added since the pairs were built

  PairSet linker_pairs_, motor_pairs_;
  std::array<std::int64_t, kNumReactionKinds> counts_{};
  mutable std::vector<std::uint32_t> deps_;
};

}  // namespace cytoquake::sim
