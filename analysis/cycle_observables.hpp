#pragma once
// The per-cycle observables of the reference study's correlates (displacement, tension
// entropy, filament-graph connectivity), computed from the minimised configurations of
// consecutive cycles. Row i of a run's /cycles describes the interval (t_(i-1), t_i]: the
// changes from configuration i-1 to i, and the state quantities of configuration i.
// The simulator streams them through an observer; `cytoquake observe` computes them from a
// trajectory's snapshots with this same class, so both give the same numbers bit for bit.
#include <cstdint>
#include <optional>
#include <vector>

#include "analysis/observables_params.hpp"
#include "sim/core/mechanics_params.hpp"
#include "sim/core/network.hpp"

namespace cytoquake::analysis {

struct CycleObservables {
  double displacement_nm = 0.0;                  ///< sum of the filaments' d from i-1 to i
  std::vector<double> filament_displacement_nm;  ///< d per filament of configuration i (NaN: no predecessor)
  double mean_filament_speed_nm_s = 0.0;         ///< mean over matched filaments of d / (t_i - t_(i-1))
  double tension_entropy = 0.0;                  ///< H of configuration i, nats
  double dH = 0.0;                               ///< H_i - H_(i-1), nats
  double mean_node_connectivity = 0.0;           ///< of configuration i's linker graph
  std::int64_t graph_components = 0;             ///< components of that graph
};

/// Follows a sequence of configurations. Changes (displacements, dH) need the configuration
/// before: they are NaN for the first one given to next() without a prime().
class CycleObservablesTracker {
 public:
  /// Throws sim::ParamError for parameters out of range.
  CycleObservablesTracker(const sim::MechanicsParams& mechanics, const ObservablesParams& params);
  /// The configuration before the first row (at time t, s), e.g. the one a run resumes from.
  void prime(const sim::Network& net, double t);
  /// The observables of configuration `net` at time t (s), after the last one given.
  CycleObservables next(const sim::Network& net, double t);
  /// Forgets the previous configuration (the next changes are NaN): for a gap in a sequence.
  void reset() { previous_.reset(); }

 private:
  sim::MechanicsParams mechanics_;
  ObservablesParams params_;
  struct Previous {
    sim::Network network;
    double t, tension_entropy;
  };
  std::optional<Previous> previous_;
  double entropy(const sim::Network& net) const;
};

}  // namespace cytoquake::analysis
