#pragma once
// Structural changes of a network from (de)polymerisation, one monomer at a time
// (docs/simulator-design.md, "Filament ends and cylinders"):
//
// - Polymerisation at an end whose cylinder is not full moves that end's bead outward by one
//   monomer length along the cylinder; at a full cylinder (cylinder_monomers) it starts a new
//   cylinder of one monomer with a new bead (a fresh id) one monomer length beyond.
// - Depolymerisation moves the end bead inward by one monomer length, or removes the end
//   cylinder and its bead when it had one monomer. The minimal filament, one cylinder of one
//   monomer, cannot depolymerise.
// - Bound linkers and motors keep their monomer: a site's position is rescaled so that its
//   point stays where it was; a site whose monomer disappears unbinds (its element is removed
//   from the network and returned to the caller). New cylinders at the minus end shift the
//   cylinder indices of that filament's sites.
#include <cstddef>
#include <vector>

#include "sim/core/network.hpp"
#include "sim/core/mechanics_params.hpp"

namespace cytoquake::sim {

enum class FilamentEnd { Minus, Plus };

/// Elements unbound by a depolymerisation (their former data, for the chemistry).
struct UnboundElements {
  std::vector<Linker> linkers;
  std::vector<Motor> motors;
  std::vector<std::size_t> linker_indices;  ///< their indices in net.linkers before the removal, ascending
  std::vector<std::size_t> motor_indices;   ///< likewise in net.motors
};

/// True unless the filament is minimal (one cylinder of one monomer).
bool can_depolymerize(const Network& net, std::size_t filament);

/// Adds one monomer at `end`. Returns true when a new cylinder (and bead) was created.
bool polymerize(Network& net, std::size_t filament, FilamentEnd end, const MechanicsParams& p);

/// Removes one monomer at `end`; throws std::logic_error for a minimal filament.
UnboundElements depolymerize(Network& net, std::size_t filament, FilamentEnd end, const MechanicsParams& p);

}  // namespace cytoquake::sim
