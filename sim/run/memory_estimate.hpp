#pragma once
// An up-front estimate of a run's resident memory, from the sizes the parameters fix before
// anything is allocated: compartments, reaction slots of every linker and motor copy, and the
// cylinders the box's actin could make. The cost per item is measured (docs/reliability.md,
// "Memory"), not derived from sizeof: it includes the allocator's and the checkpoint's share.
#include <cstdint>
#include <string>

#include "sim/run/simulation.hpp"

namespace cytoquake::sim {

struct MemoryEstimate {
  double compartments = 0.0;      ///< reaction-diffusion compartments
  double linker_slots = 0.0;      ///< linker copies (each has a reaction slot, bound or free)
  double motor_slots = 0.0;       ///< motor copies
  double cylinders = 0.0;         ///< cylinders if every actin monomer of the box polymerised
  double bytes = 0.0;             ///< the estimated peak resident memory
  /// e.g. "8e+06 compartments x 6.5 KiB + 1.7e+09 linker copies x 350 B + ..."
  std::string breakdown() const;
};

/// The run's peak memory as estimated from `p` (validated or not; counts are doubles so that
/// absurd inputs do not overflow).
MemoryEstimate estimate_memory(const SimulationParams& p);

/// Physical memory of the machine, or the address-space limit of the process if lower;
/// bytes (0 when unknown).
double available_memory_bytes();

/// "612.3 GiB" and the like.
std::string format_bytes(double bytes);

}  // namespace cytoquake::sim
