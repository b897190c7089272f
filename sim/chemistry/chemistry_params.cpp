#include "sim/chemistry/chemistry_params.hpp"

#include <array>
#include <string>

namespace cytoquake::sim {

namespace {
constexpr double kMaxSites = 1000.0;
constexpr double kMaxHeads = 1e6;
}  // namespace

std::span<const ParamField<ChemistryParams>> ChemistryParams::fields() {
  using P = ChemistryParams;
  static const std::array<ParamField<P>, 31> table{{
      {"compartment_size", &P::compartment_size, Range::above(0.0), "nm"},
      {"actin_concentration", &P::actin_concentration, Range::at_least(0.0), "uM"},
      {"linker_concentration", &P::linker_concentration, Range::at_least(0.0), "uM"},
      {"motor_concentration", &P::motor_concentration, Range::at_least(0.0), "uM"},
      {"actin_diffusion", &P::actin_diffusion, Range::at_least(0.0), "um^2/s"},
      {"linker_diffusion", &P::linker_diffusion, Range::at_least(0.0), "um^2/s"},
      {"motor_diffusion", &P::motor_diffusion, Range::at_least(0.0), "um^2/s"},
      {"polymerization_plus", &P::polymerization_plus, Range::at_least(0.0), "uM^-1 s^-1"},
      {"polymerization_minus", &P::polymerization_minus, Range::at_least(0.0), "uM^-1 s^-1"},
      {"depolymerization_plus", &P::depolymerization_plus, Range::at_least(0.0), "s^-1"},
      {"depolymerization_minus", &P::depolymerization_minus, Range::at_least(0.0), "s^-1"},
      {"ratchet_force", &P::ratchet_force, Range::above(0.0), "pN"},
      {"linker_sites_per_cylinder", &P::linker_sites_per_cylinder, Range::closed(1.0, kMaxSites), ""},
      {"linker_binding", &P::linker_binding, Range::at_least(0.0), "uM^-1 s^-1"},
      {"linker_unbinding", &P::linker_unbinding, Range::at_least(0.0), "s^-1"},
      {"linker_slip_force", &P::linker_slip_force, Range::above(0.0), "pN"},
      {"linker_min_distance", &P::linker_min_distance, Range::at_least(0.0), "nm"},
      {"linker_max_distance", &P::linker_max_distance, Range::above(0.0), "nm"},
      {"motor_sites_per_cylinder", &P::motor_sites_per_cylinder, Range::closed(1.0, kMaxSites), ""},
      {"motor_heads_min", &P::motor_heads_min, Range::closed(1.0, kMaxHeads), ""},
      {"motor_heads_max", &P::motor_heads_max, Range::closed(1.0, kMaxHeads), ""},
      {"motor_head_binding", &P::motor_head_binding, Range::above(0.0), "s^-1"},
      {"motor_head_unbinding", &P::motor_head_unbinding, Range::above(0.0), "s^-1"},
      {"motor_beta", &P::motor_beta, Range::at_least(0.0), "pN^-1"},
      {"motor_step", &P::motor_step, Range::above(0.0), "nm"},
      {"motor_stall_force", &P::motor_stall_force, Range::above(0.0), "pN"},
      {"motor_alpha", &P::motor_alpha, Range::above(0.0), ""},
      {"motor_catch_force", &P::motor_catch_force, Range::above(0.0), "pN"},
      {"motor_min_unbinding_factor", &P::motor_min_unbinding_factor, Range::closed(0.0, 1.0), ""},
      {"motor_min_distance", &P::motor_min_distance, Range::at_least(0.0), "nm"},
      {"motor_max_distance", &P::motor_max_distance, Range::above(0.0), "nm"},
  }};
  return table;
}

void ChemistryParams::validate() const {
  validate_fields<ChemistryParams>(*this, "chemistry", fields());
  auto order = [](const char* lo, double a, const char* hi, double b) {
    if (!(a <= b))
      throw ParamError(lo, std::string("chemistry.") + lo + " = " + std::to_string(a) + " must not exceed chemistry." +
                               hi + " = " + std::to_string(b));
  };
  order("linker_min_distance", linker_min_distance, "linker_max_distance", linker_max_distance);
  order("motor_min_distance", motor_min_distance, "motor_max_distance", motor_max_distance);
  order("motor_heads_min", static_cast<double>(motor_heads_min), "motor_heads_max",
        static_cast<double>(motor_heads_max));
}

}  // namespace cytoquake::sim
