#include "sim/core/mechanics_params.hpp"

#include <array>

namespace cytoquake::sim {

namespace {
// Upper bound on monomers per cylinder: keeps l0 physically a "cylinder" of a discretised
// filament and the integer arithmetic of later chemistry far from overflow.
constexpr double kMaxCylinderMonomers = 1000.0;
}  // namespace

std::span<const ParamField<MechanicsParams>> MechanicsParams::fields() {
  using P = MechanicsParams;
  static const std::array<ParamField<P>, 11> table{{
      {"filament_stretching_k", &P::filament_stretching_k, Range::at_least(0.0), "pN/nm"},
      {"filament_bending_eps", &P::filament_bending_eps, Range::at_least(0.0), "pN nm"},
      {"linker_stretching_k", &P::linker_stretching_k, Range::at_least(0.0), "pN/nm"},
      {"motor_head_stretching_k", &P::motor_head_stretching_k, Range::at_least(0.0), "pN/nm"},
      {"excluded_volume_k", &P::excluded_volume_k, Range::at_least(0.0), "pN nm^5"},
      {"excluded_volume_cutoff", &P::excluded_volume_cutoff, Range::above(0.0), "nm"},
      {"boundary_eps", &P::boundary_eps, Range::at_least(0.0), "pN nm"},
      {"boundary_screening_length", &P::boundary_screening_length, Range::above(0.0), "nm"},
      {"monomer_length", &P::monomer_length, Range::above(0.0), "nm"},
      {"cylinder_monomers", &P::cylinder_monomers, Range::closed(1.0, kMaxCylinderMonomers), ""},
      {"kT", &P::kT, Range::above(0.0), "pN nm"},
  }};
  return table;
}

}  // namespace cytoquake::sim
