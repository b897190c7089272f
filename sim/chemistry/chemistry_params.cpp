#include "sim/chemistry/chemistry_params.hpp"

#include <array>
#include <string>

namespace cytoquake::sim {

namespace {
constexpr double kMaxSites = 1000.0;
constexpr double kMaxHeads = 1000.0;
// Bimolecular association cannot beat diffusion: the Smoluchowski limit for proteins is
// about 1e9 M^-1 s^-1 = 1e3 uM^-1 s^-1.
constexpr double kDiffusionLimit = 1e3;
constexpr const char* kDiffusionLimitReason =
    "the diffusion limit of protein association, about 1e9 /M/s = 1e3 /uM/s";
// A bond that lives less than a microsecond is no bond: the two proteins' diffusive
// encounter alone takes longer.
constexpr double kMaxUnimolecularRate = 1e6;
constexpr const char* kUnimolecularReason = "a lifetime below 1 us is shorter than the encounter of the two proteins";
constexpr double kMaxDiffusion = 1e3;
constexpr const char* kDiffusionReason = "a small molecule in water diffuses at about 1e3 um^2/s; a protein slower";
constexpr double kMaxWindow = 1000.0;
constexpr const char* kWindowReason =
    "3 times the longest minifilament (300 nm); the candidate-pair search grows with the window's cube";
constexpr double kMaxBondForce = 1e3;
constexpr const char* kBondForceReason = "half the force that breaks a covalent bond (about 2 nN)";
}  // namespace

std::span<const ParamField<ChemistryParams>> ChemistryParams::fields() {
  using P = ChemistryParams;
  static const std::array<ParamField<P>, 31> table{{
      {"compartment_size", &P::compartment_size, Range::closed(10.0, 1e6), "nm",
       "below 10 nm (a few proteins across) reaction-diffusion compartments lose their bimolecular reactions; "
       "above, the box's 1 mm limit"},
      {"actin_concentration", &P::actin_concentration, Range::closed(0.0, 1e4), "uM",
       "10 mM of G-actin is 420 g/L, above the total protein density of cytoplasm (about 300 g/L)"},
      {"linker_concentration", &P::linker_concentration, Range::closed(0.0, 1e3), "uM",
       "1 mM of alpha-actinin (200 kDa) is 200 g/L, most of a cell's protein"},
      {"motor_concentration", &P::motor_concentration, Range::closed(0.0, 10.0), "uM",
       "10 uM of minifilaments of about 30 myosins is 300 uM of myosin, above skeletal muscle"},
      {"actin_diffusion", &P::actin_diffusion, Range::closed(0.0, kMaxDiffusion), "um^2/s", kDiffusionReason},
      {"linker_diffusion", &P::linker_diffusion, Range::closed(0.0, kMaxDiffusion), "um^2/s", kDiffusionReason},
      {"motor_diffusion", &P::motor_diffusion, Range::closed(0.0, kMaxDiffusion), "um^2/s", kDiffusionReason},
      {"polymerization_plus", &P::polymerization_plus, Range::closed(0.0, kDiffusionLimit), "uM^-1 s^-1",
       kDiffusionLimitReason},
      {"polymerization_minus", &P::polymerization_minus, Range::closed(0.0, kDiffusionLimit), "uM^-1 s^-1",
       kDiffusionLimitReason},
      {"depolymerization_plus", &P::depolymerization_plus, Range::closed(0.0, kMaxUnimolecularRate), "s^-1",
       kUnimolecularReason},
      {"depolymerization_minus", &P::depolymerization_minus, Range::closed(0.0, kMaxUnimolecularRate), "s^-1",
       kUnimolecularReason},
      {"ratchet_force", &P::ratchet_force, Range::above_to(0.0, 100.0), "pN",
       "F0 = kT / delta; 100 pN is a step of 0.04 nm, far below one monomer"},
      {"linker_sites_per_cylinder", &P::linker_sites_per_cylinder, Range::closed(1.0, kMaxSites), "",
       "also at most mechanics.cylinder_monomers: one site per monomer"},
      {"linker_binding", &P::linker_binding, Range::closed(0.0, kDiffusionLimit), "uM^-1 s^-1",
       kDiffusionLimitReason},
      {"linker_unbinding", &P::linker_unbinding, Range::closed(0.0, kMaxUnimolecularRate), "s^-1",
       kUnimolecularReason},
      {"linker_slip_force", &P::linker_slip_force, Range::above_to(0.0, kMaxBondForce), "pN", kBondForceReason},
      {"linker_min_distance", &P::linker_min_distance, Range::closed(0.0, kMaxWindow), "nm", kWindowReason},
      {"linker_max_distance", &P::linker_max_distance, Range::above_to(0.0, kMaxWindow), "nm", kWindowReason},
      {"motor_sites_per_cylinder", &P::motor_sites_per_cylinder, Range::closed(1.0, kMaxSites), "",
       "also at most mechanics.cylinder_monomers: one site per monomer"},
      {"motor_heads_min", &P::motor_heads_min, Range::closed(1.0, kMaxHeads), "",
       "a minifilament has 20-60 heads; 1000 is 16 times the largest"},
      {"motor_heads_max", &P::motor_heads_max, Range::closed(1.0, kMaxHeads), "",
       "a minifilament has 20-60 heads; 1000 is 16 times the largest"},
      {"motor_head_binding", &P::motor_head_binding, Range::above_to(0.0, kMaxUnimolecularRate), "s^-1",
       kUnimolecularReason},
      {"motor_head_unbinding", &P::motor_head_unbinding, Range::above_to(0.0, kMaxUnimolecularRate), "s^-1",
       kUnimolecularReason},
      {"motor_beta", &P::motor_beta, Range::closed(0.0, 100.0), "pN^-1",
       "at 100 /pN one pN of load binds more heads than a minifilament has"},
      {"motor_step", &P::motor_step, Range::above_to(0.0, 100.0), "nm",
       "above every myosin's step (5-36 nm) and a full cylinder (54 nm)"},
      {"motor_stall_force", &P::motor_stall_force, Range::above_to(0.0, 1e4), "pN",
       "100 times the reference study's 100 pN"},
      {"motor_alpha", &P::motor_alpha, Range::above_to(0.0, 100.0), "", "500 times the reference study's 0.2"},
      {"motor_catch_force", &P::motor_catch_force, Range::above_to(0.0, kMaxBondForce), "pN", kBondForceReason},
      {"motor_min_unbinding_factor", &P::motor_min_unbinding_factor, Range::closed(0.0, 1.0), "",
       "a factor of the unloaded rate"},
      {"motor_min_distance", &P::motor_min_distance, Range::closed(0.0, kMaxWindow), "nm", kWindowReason},
      {"motor_max_distance", &P::motor_max_distance, Range::above_to(0.0, kMaxWindow), "nm", kWindowReason},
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
