#pragma once
// Tensions of the network's elements (pN, > 0 stretched), all T = k (l - l0) of their
// spring: k = filament_stretching_k and l0 = cylinder_rest_length for a cylinder,
// k = linker_stretching_k for a linker, k = K_head N_bound for a motor. These are the forces
// that the force-sensitive rates see (through max(0, T)) and that snapshots and VTK files
// record.
#include <vector>

#include "sim/core/network.hpp"
#include "sim/core/mechanics_params.hpp"

namespace cytoquake::sim {

struct ElementTensions {
  std::vector<double> cylinders;  ///< in filament order, cylinder order within a filament
  std::vector<double> linkers;
  std::vector<double> motors;
};

/// The tension of a harmonic spring of stiffness k (pN/nm) at length l (nm), pN.
constexpr double spring_tension(double k, double length, double rest_length) { return k * (length - rest_length); }

ElementTensions element_tensions(const Network& net, const MechanicsParams& p);
double cylinder_tension(const Filament& f, std::size_t c, const MechanicsParams& p);
double linker_tension(const Network& net, const Linker& l, const MechanicsParams& p);
double motor_tension(const Network& net, const Motor& m, const MechanicsParams& p);

}  // namespace cytoquake::sim
