#pragma once
// Tensions of the network's elements (pN, > 0 stretched): T = K (l - l0) for a cylinder
// (K = filament_stretching_k, l0 = monomers x monomer_length) and a linker, and
// T = K_head N_bound (l - l0) for a motor. These are the forces that the force-sensitive
// rates see (through max(0, T)) and that snapshots record.
#include <vector>

#include "sim/core/network.hpp"
#include "sim/core/mechanics_params.hpp"

namespace cytoquake::sim {

struct ElementTensions {
  std::vector<double> cylinders;  ///< in filament order, cylinder order within a filament
  std::vector<double> linkers;
  std::vector<double> motors;
};

ElementTensions element_tensions(const Network& net, const MechanicsParams& p);
double linker_tension(const Network& net, const Linker& l, const MechanicsParams& p);
double motor_tension(const Network& net, const Motor& m, const MechanicsParams& p);

}  // namespace cytoquake::sim
