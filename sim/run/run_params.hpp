#pragma once
// Parameters of a simulation run ([run] section of a condition file). Field names equal the
// config keys. Units: nm, s.
#include <cstdint>
#include <span>

#include "sim/core/param_spec.hpp"

namespace cytoquake::sim {

struct RunParams {
  double box_size = 1000.0;           ///< nm, cubic box side (a whole number of compartments)
  std::int64_t filaments = 50;        ///< seed filaments of one full cylinder
  double dt = 0.05;                   ///< s, chemistry per cycle
  double duration = 2000.0;           ///< s, total simulated time
  std::int64_t snapshot_every = 20;   ///< cycles between snapshots (1: every cycle)
  double flush_interval = 2.0;        ///< s of wall time between trajectory flushes (each with a checkpoint)
  std::int64_t seed = 1;              ///< RNG seed (the command line may override it)

  static std::span<const ParamField<RunParams>> fields();
  void validate() const { validate_fields<RunParams>(*this, "run", fields()); }
};

}  // namespace cytoquake::sim
