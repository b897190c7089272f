#include "sim/params.hpp"

#include <array>

namespace cytoquake::sim {

namespace {
// Upper bound on monomers per cylinder: keeps l0 physically a "cylinder" of a discretised
// filament and the integer arithmetic of later chemistry far from overflow.
constexpr double kMaxCylinderMonomers = 1000.0;
constexpr double kMaxIterations = 1.0e9;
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

std::span<const ParamField<MinimizerParams>> MinimizerParams::fields() {
  using P = MinimizerParams;
  static const std::array<ParamField<P>, 7> table{{
      {"force_tolerance", &P::force_tolerance, Range::above(0.0), "pN"},
      {"max_iterations", &P::max_iterations, Range::closed(1.0, kMaxIterations), ""},
      {"max_initial_displacement", &P::max_initial_displacement, Range::above(0.0), "nm"},
      {"preconditioner_refresh", &P::preconditioner_refresh, Range::closed(0.0, kMaxIterations), ""},
      {"preconditioner_cross_links", &P::preconditioner_cross_links, Range::closed(0.0, 1.0), ""},
      {"far_pair_distance", &P::far_pair_distance, Range::at_least(0.0), "nm"},
      {"far_pair_min_distance", &P::far_pair_min_distance, Range::at_least(0.0), "nm"},
  }};
  return table;
}

void MinimizerParams::validate() const {
  validate_fields<MinimizerParams>(*this, "minimizer", fields());
  if (far_pair_distance > 0.0 && !(far_pair_min_distance < far_pair_distance))
    throw ParamError("minimizer.far_pair_min_distance",
                     "minimizer.far_pair_min_distance = " + std::to_string(far_pair_min_distance) +
                         " nm must be below minimizer.far_pair_distance = " + std::to_string(far_pair_distance) +
                         " nm (valid range [0, far_pair_distance))");
}

}  // namespace cytoquake::sim
