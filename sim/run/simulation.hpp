#pragma once
// The mechanochemical simulation: the four-step cycle of the reference study (SI, "Simulation
// protocol"), driven by the Next Reaction Method on the Mechanochemistry reactions.
//
//   (1) stochastic chemistry for dt; (2) the new mechanical state from those reactions (the
//   network is changed event by event); (3) conjugate-gradient minimisation to the force
//   tolerance; (4) update of every force-sensitive rate from the new tensions and loads.
//
// Everything random comes from one std::mt19937_64 seeded once, so a seed fixes the whole
// trajectory, and state() captures everything needed to continue it bit for bit.
#include <cstdint>
#include <functional>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim/chemistry/chemistry_params.hpp"
#include "sim/chemistry/next_reaction.hpp"
#include "sim/mechanics/force_field.hpp"
#include "sim/chemistry/mechanochemistry.hpp"
#include "sim/core/network.hpp"
#include "sim/run/observer.hpp"
#include "sim/mechanics/pair_memo.hpp"
#include "sim/minimize/block_cholesky.hpp"
#include "sim/core/mechanics_params.hpp"
#include "sim/minimize/minimizer_params.hpp"
#include "sim/run/run_params.hpp"

namespace cytoquake::sim {

struct SimulationParams {
  MechanicsParams mechanics;
  MinimizerParams minimizer;
  ChemistryParams chemistry;
  RunParams run;
  /// Each section's validate(), plus the checks that tie them together (the box is a whole
  /// number of compartments). Throws std::invalid_argument naming the keys.
  void validate() const;
};

/// Everything a run needs to continue exactly where it stopped (a checkpoint).
struct SimulationState {
  Network network;
  ChemistryState chemistry;
  std::vector<ReactionState> reactions;  ///< NRM budgets, reference times, propensities
  double time = 0.0;                     ///< s
  std::int64_t cycle = 0;                ///< cycles completed
  double energy = 0.0;                   ///< U of the last minimised configuration, pN nm
  std::string rng;                       ///< the engine's state (operator<< text)
  /// N_bound of each motor in the last minimised configuration: the rate update after the
  /// minimisation changes it, and observers that resume need that configuration exactly.
  std::vector<double> configuration_heads_bound;
  /// The reaction order `reactions` follows (Mechanochemistry::kReactionLayout; layout 1 is
  /// converted on restore).
  std::int64_t reaction_layout = Mechanochemistry::kReactionLayout;
};

/// Thrown by Simulation::run_cycle when its cancel check asks to stop inside the chemistry
/// step. The simulation is then in the middle of a cycle and must not be used further; its
/// last complete state is the one saved before (a checkpoint).
class CycleCancelled : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The chemistry step polls the cancel check once per this many events.
inline constexpr std::size_t kCancelPollEvents = 64;

class Simulation {
 public:
  /// A fresh run: seed filaments of one full cylinder at random non-overlapping positions
  /// and orientations, the initial copy numbers, a first minimisation and rate update. The
  /// first minimisation polls `cancelled` as run_cycle does (and throws CycleCancelled).
  Simulation(const SimulationParams& p, std::uint64_t seed, std::function<bool()> cancelled = {});
  /// Continues from a checkpoint.
  Simulation(const SimulationParams& p, const SimulationState& state);
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  void add_observer(Observer& o) { observers_.push_back(&o); }
  /// A check polled during the chemistry step (every kCancelPollEvents events) and after every
  /// accepted step of the minimisation; when it returns true, run_cycle throws CycleCancelled.
  /// A step with a huge number of events or a minimisation that crawls then stays
  /// interruptible (a signal handler sets a flag the check reads; a caller's clock can
  /// enforce a wall-time budget per cycle).
  void set_cancel_check(std::function<bool()> cancelled) { cancelled_ = std::move(cancelled); }
  /// Runs one cycle and passes its record and configuration to every observer.
  CycleRecord run_cycle();

  SimulationState state() const;
  double time() const { return nrm_->time(); }
  std::int64_t cycles() const { return cycle_; }
  double energy() const { return energy_; }
  const Network& network() const { return *net_; }
  /// The last minimised configuration exactly as observers saw it (the network before the
  /// rate update changed the motors' N_bound).
  Network last_configuration() const;
  const Mechanochemistry& chemistry() const { return *chem_; }
  const SimulationParams& params() const { return p_; }

 private:
  void refresh_rates();
  /// Hooks that throw CycleCancelled from the minimisation of `what` when the check says so.
  MinimizerHooks cancel_hooks(const std::string& what) const;

  SimulationParams p_;
  std::mt19937_64 rng_;
  std::unique_ptr<Network> net_;
  std::unique_ptr<Mechanochemistry> chem_;
  std::unique_ptr<NextReactionMethod> nrm_;
  std::int64_t cycle_ = 0;
  double energy_ = 0.0;
  std::vector<double> configuration_heads_bound_;
  std::vector<Observer*> observers_;
  std::function<bool()> cancelled_;
  /// Excluded-volume pair results of the last exact evaluation, for the next cycle's first
  /// (a cache of numbers the evaluation would recompute bit for bit: not part of the state).
  PairMemo pair_memo_;
  BlockCholesky factor_memory_;  ///< the preconditioner's factorisation, kept between cycles (minimize)
  /// The last cycle's force field, whose neighbour lists the next one takes over when the
  /// cylinders are the same (also a cache: not part of the state).
  std::unique_ptr<ForceField> last_ff_;
};

}  // namespace cytoquake::sim
