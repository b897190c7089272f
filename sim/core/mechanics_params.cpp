#include "sim/core/mechanics_params.hpp"

#include <array>

namespace cytoquake::sim {

namespace {
// Upper bound on monomers per cylinder: keeps l0 physically a "cylinder" of a discretised
// filament and the integer arithmetic of later chemistry far from overflow.
constexpr double kMaxCylinderMonomers = 1000.0;
}  // namespace

// The upper bounds lie far beyond any measured value; each keeps the stiffness scales of the
// terms, and so the minimiser's conditioning, within what double precision resolves.
std::span<const ParamField<MechanicsParams>> MechanicsParams::fields() {
  using P = MechanicsParams;
  static const std::array<ParamField<P>, 11> table{{
      {"filament_stretching_k", &P::filament_stretching_k, Range::closed(0.0, 1e5), "pN/nm",
       "above E A / l of the shortest actin cylinder (4.4e4 pN over one 2.7 nm monomer, 1.6e4 pN/nm)"},
      {"filament_bending_eps", &P::filament_bending_eps, Range::closed(0.0, 1e6), "pN nm",
       "above a microtubule's kT l_p / l (l_p = 5 mm over 54 nm, 4e5 pN nm)"},
      {"linker_stretching_k", &P::linker_stretching_k, Range::closed(0.0, 1e4), "pN/nm",
       "1000 times the stiffest measured cross-linker (0.1-10 pN/nm), stiffer than actin itself"},
      {"motor_head_stretching_k", &P::motor_head_stretching_k, Range::closed(0.0, 1e4), "pN/nm",
       "1000 times a myosin head's 1-10 pN/nm"},
      {"excluded_volume_k", &P::excluded_volume_k, Range::closed(0.0, 1e10), "pN nm^5",
       "1e5 times the reference study's 1e5 pN nm^5"},
      {"excluded_volume_cutoff", &P::excluded_volume_cutoff, Range::above_to(0.0, 1000.0), "nm",
       "beyond 1 um every cylinder pair of a cell-sized box is a neighbour (the pair list grows with the cube)"},
      {"boundary_eps", &P::boundary_eps, Range::closed(0.0, 1e6), "pN nm", "2.5e4 times the reference 41 pN nm"},
      {"boundary_screening_length", &P::boundary_screening_length, Range::above_to(0.0, 1000.0), "nm",
       "a wall felt 1 um inside the box is no wall"},
      {"monomer_length", &P::monomer_length, Range::above_to(0.0, 100.0), "nm",
       "above every filament subunit (actin 2.7 nm, tubulin dimer 8 nm)"},
      {"cylinder_monomers", &P::cylinder_monomers, Range::closed(1.0, kMaxCylinderMonomers), "",
       "a cylinder is a short segment of a discretised filament; integer arithmetic stays far from overflow"},
      {"kT", &P::kT, Range::above_to(0.0, 100.0), "pN nm", "4.1 pN nm at 300 K; 100 pN nm is 7,000 K"},
  }};
  return table;
}

}  // namespace cytoquake::sim
