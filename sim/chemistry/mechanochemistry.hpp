#pragma once
// The reactions of the mechanochemical model as one ReactionSystem for the Next Reaction
// Method (docs/model.md, "Chemistry"; docs/simulator-design.md):
//
//   diffusion of G-actin, free alpha-actinin and free NMIIA between compartments (one jump
//   reaction per species and compartment, sim/chemistry/compartments.hpp);
//   polymerisation at the plus and at the minus ends, one reaction per compartment and end
//   kind whose propensity is k / N_c * n_actin(c) * sum_e r_e over the ends e of that kind in
//   c, r_e the end's Brownian-ratchet factor (a sum of the per-end reactions; the end that
//   grows is drawn with probability r_e / sum r_e);
//   depolymerisation at both ends of every filament;
//   binding of alpha-actinin and of NMIIA to free site pairs in the binding windows, one
//   reaction per compartment and species whose propensity is k / N_c * n_free(c) * P(c),
//   P(c) the number of free site pairs whose midpoint lies in compartment c (a sum of
//   identical pair reactions; the pair that binds is drawn uniformly, by thinning from an
//   upper bound on P(c): sim/chemistry/binding_site_pairs.hpp);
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

#include "sim/chemistry/binding_site_pairs.hpp"
#include "sim/chemistry/chemistry_params.hpp"
#include "sim/chemistry/compartments.hpp"
#include "sim/chemistry/next_reaction.hpp"
#include "sim/chemistry/rates.hpp"
#include "sim/chemistry/uniform_index.hpp"
#include "sim/chemistry/filament_dynamics.hpp"
#include "sim/mechanics/force_field.hpp"
#include "sim/mechanics/pair_memo.hpp"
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
  /// `exact_pairs`: excluded-volume pair results of an exact evaluation (the minimiser's
  /// memo); an end's pair found there, by its coordinates bit for bit, is not evaluated
  /// again, which gives the same loads to the last bit.
  void update_mechanics(ForceField& ff, const PairMemo* exact_pairs = nullptr);
  /// Reactions whose propensities update_mechanics() may have changed: [first, last).
  std::pair<std::size_t, std::size_t> refresh_range() const { return {poly_base_, num_reactions_}; }

  /// The order of the reactions, which a checkpoint's NRM state follows. Layout 1 (written
  /// before 2026-12-25) had one jump reaction per neighbour and a polymerisation reaction per
  /// filament end; layout 2 is the one above.
  static constexpr std::int64_t kReactionLayout = 2;
  /// The NRM state of a layout-1 checkpoint of this chemistry (restored from the same
  /// checkpoint) at time t, in this layout: the reactions that both layouts have keep their
  /// budgets; the jump and polymerisation reactions, which layout 1 split, start with fresh
  /// unit budgets drawn from the engine, in reaction order (an exponential budget of a
  /// process that has not fired is again exponential: the resumed process is the same, its
  /// random numbers are not those layout 1 would have used). Throws std::invalid_argument when
  /// `old` does not have layout 1's number of reactions.
  std::vector<ReactionState> reactions_from_layout_1(const std::vector<ReactionState>& old, double t);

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
  SiteContext site_context() const { return {net_, mech_, grid_, cylinder_shift_}; }
  BindingSitePairs& pairs(Species s) { return s == Species::Motor ? motor_pairs_ : linker_pairs_; }
  const BindingSitePairs& pairs(Species s) const { return s == Species::Motor ? motor_pairs_ : linker_pairs_; }
  /// Builds the species' pair set at the network's positions (its bound elements' sites held).
  void build_pairs(Species s);
  /// The NMIIA pairs when the first minifilament of a chemistry step is freed.
  void ensure_motor_pairs();
  /// After a (de)polymerisation of filament f: both pair sets drop its lost sites.
  void invalidate_filament_sites(std::uint32_t f);
  double site_spacing(Species s) const;
  void note_binding_change(Species s, std::size_t comp);
  void note_species_change(Species s, std::size_t comp);
  void add_slot_dependents(std::size_t slot_reaction_first, std::size_t count);
  /// Moves end (f, end) to the compartment of its bead; true if that changed it.
  bool update_end_compartment(std::size_t f, int end);
  std::size_t polymerization_reaction(std::size_t comp, int end) const;
  std::size_t depolymerization_reaction(std::size_t f, int end) const;
  /// ratchet_sum_ of list 2 comp + end, summed in the list's (filament) order.
  void sum_ratchets(std::size_t list);
  void fire_polymerization(std::size_t comp, int end);
  std::size_t compartment_of_element(const BindingSite& a, const BindingSite& b) const;
  /// Drops element i from the slot bookkeeping, and from the network unless depolymerize
  /// already removed it.
  void remove_linker(std::size_t i, bool from_network);
  void remove_motor(std::size_t i, bool from_network);
  bool walk_target(const Motor& m, int end, BindingSite& target) const;
  void fire_end(std::size_t f, int end, bool poly);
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

  // Reaction layout: jumps [0, poly_base_) (species-major, DiffusionSystem's order);
  // polymerisation [poly_base_, depoly_base_), 2 per compartment (plus, minus);
  // depolymerisation [depoly_base_, binding_base_), 2 per filament (plus, minus); binding, 2
  // per compartment (alpha-actinin, NMIIA); one unbinding per linker slot; per motor slot its
  // unbinding and the walking of its two ends.
  std::size_t poly_base_ = 0, depoly_base_ = 0, binding_base_ = 0, linker_slot_base_ = 0, motor_slot_base_ = 0,
              num_reactions_ = 0;
  std::size_t linker_slots_ = 0, motor_slots_ = 0;

  // Per network element (parallel to net_.linkers / net_.motors).
  std::vector<double> linker_tension_, motor_tension_;
  std::vector<std::int64_t> linker_slot_, motor_slot_;
  // Per slot: the element index it holds, or -1.
  std::vector<std::int64_t> linker_of_slot_, motor_of_slot_;
  std::vector<MotorRates> motor_rates_;  ///< per motor slot
  std::vector<double> linker_slot_rate_, motor_unbind_rate_, motor_walk_rate_;  ///< per slot, 1/s

  std::vector<double> end_load_;             ///< [2 f + end]
  /// ratchet_factor(end_load_, ratchet_force), kept with end_load_ (the loads change only in
  /// update_mechanics()).
  std::vector<double> end_ratchet_;
  /// end_ratchet_ and every ratchet_sum_ from end_load_.
  void set_end_ratchets();
  std::vector<std::uint32_t> end_comp_;  ///< [2 f + end]
  /// [2 comp + end]: the filaments whose end of that kind lies in comp, ascending (so that
  /// the sums and the draw do not depend on the order of earlier moves).
  std::vector<std::vector<std::uint32_t>> ends_in_comp_;
  std::vector<double> ratchet_sum_;  ///< [2 comp + end]: sum of end_ratchet_ over ends_in_comp_
  std::vector<std::int32_t> cylinder_shift_;  ///< per filament: minus-end cylinders added since the pairs were built

  BindingSitePairs linker_pairs_, motor_pairs_;
  std::array<std::int64_t, kNumReactionKinds> counts_{};
  mutable std::vector<std::uint32_t> deps_;
};

}  // namespace cytoquake::sim
