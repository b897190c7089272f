#pragma once
// What a running simulation streams to its observers (the trajectory writer, the stability
// module, tests' recorders). The simulator depends on no observer.
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "sim/mechanics/force_field.hpp"
#include "sim/mechanics/pair_memo.hpp"
#include "sim/chemistry/mechanochemistry.hpp"
#include "sim/minimize/minimizer.hpp"
#include "sim/core/network.hpp"

namespace cytoquake::sim {

/// One completed cycle (chemistry for dt, the new mechanical state, minimisation, rate
/// update). Energies pN nm, forces pN, times s.
struct CycleRecord {
  std::int64_t cycle = 0;          ///< index from 0
  double t = 0.0;                  ///< s, simulated time at the end of the cycle
  double energy = 0.0;             ///< U after minimisation, pN nm
  /// U of the configuration the chemistry step handed to the minimiser (its first, exact
  /// evaluation), pN nm: energy - energy_before_minimization is what the minimisation released.
  double energy_before_minimization = 0.0;
  std::vector<TermEnergy> terms;   ///< U by term, in the force field's order
  double energy_change = 0.0;      ///< dU: U of this cycle minus U of the previous one
  std::array<std::int64_t, kNumReactionKinds> events{};  ///< state-changing events by kind
  std::int64_t minimizer_iterations = 0;
  std::int64_t minimizer_evaluations = 0;  ///< energy + force evaluations of the minimisation
  StopReason stop_reason = StopReason::ForceTolerance;
  double max_force = 0.0;          ///< pN, largest bead force after minimisation
  std::int64_t beads = 0, cylinders = 0, filaments = 0, linkers = 0, motors = 0;
  std::int64_t free_actin = 0;     ///< G-actin copies in the whole box
  // Wall-clock seconds spent in this cycle and its parts (not reproducible; never compared):
  // bookkeeping is the simulator's own work after minimisation, observer the time in the
  // observers' on_minimization_start and on_configuration (analyses, snapshot output).
  double wall_seconds = 0.0, chemistry_seconds = 0.0, minimization_seconds = 0.0, bookkeeping_seconds = 0.0;
  double observer_seconds = 0.0;
};

class Observer {
 public:
  virtual ~Observer() = default;
  virtual void on_cycle(const CycleRecord& record) { (void)record; }
  /// The minimised configuration of the cycle and the force field whose energy it minimises
  /// (valid only during the call; the field may be evaluated at any positions).
  virtual void on_configuration(const CycleRecord& record, const Network& net, ForceField& ff) {
    (void)record, (void)net, (void)ff;
  }
  /// Before cycle `cycle`'s minimisation: the network as the chemistry step left it, the
  /// positions x the minimisation starts from, its force field and the pair results of the
  /// previous cycle's last exact evaluation that its first evaluation looks up (all valid
  /// only during the call). The field may be evaluated or minimised at any positions (the
  /// benchmarks minimise copies of x with other minimiser settings): its active pairs at a
  /// point do not depend on where it was evaluated before, so the cycle's numbers do not
  /// change (tests/sim/run/test_simulation.cpp).
  virtual void on_minimization_start(std::int64_t cycle, const Network& net, ForceField& ff,
                                     std::span<const double> x, const PairMemo& memo) {
    (void)cycle, (void)net, (void)ff, (void)x, (void)memo;
  }
};

}  // namespace cytoquake::sim
