#pragma once
// Force-sensitive rates of the mechanochemical model (reference study, SI "Mechanochemical
// coupling"; parallel cluster model of Erdmann et al. 2013 for the motors). Forces in pN;
// T is an element's tension (> 0 stretched); every rate below that depends on "F" uses the
// tension max(0, T): compression counts as zero. Rates in 1/s.
#include <cstdint>

#include "sim/chemistry/chemistry_params.hpp"

namespace cytoquake::sim {

/// max(0, T): the load that force-sensitive rates see.
inline double tensile_load(double tension) { return tension > 0.0 ? tension : 0.0; }

/// Brownian ratchet: k0 exp(-F / F0), F the compressive load on the growing end along its
/// direction (>= 0; a pulled end has F = 0).
double ratchet_rate(double k0, double compressive_load, double f0);
/// exp(-F / F0) of ratchet_rate: ratchet_rate(k0, F, F0) == k0 * ratchet_factor(F, F0) to the
/// bit (the chemistry keeps one factor per end between mechanical updates).
double ratchet_factor(double compressive_load, double f0);

/// alpha-actinin slip bond: k0 exp(F / F0), F = max(0, T).
double linker_unbinding_rate(const ChemistryParams& p, double tension);

/// The parallel cluster model of one NMIIA minifilament.
struct MotorRates {
  double duty_ratio;         ///< rho = k_hb / (k0_hu + k_hb)
  double stepping_fraction;  ///< s = d_step / d_site, d_site = cylinder length / sites per cylinder
  double walk0;              ///< k0_walk = s (1 - rho) / rho k_hb
  double unbind0;            ///< k0_unbind = k_hb N / (exp(N ln((k0_hu + k_hb)/k0_hu)) - 1)

  /// full_cylinder_length in nm (54), heads_total N_total.
  MotorRates(const ChemistryParams& p, double full_cylinder_length, std::int64_t heads_total);

  /// N_bound(F) = min(N_total, rho N_total + beta F / N_total), F = max(0, T).
  double heads_bound(const ChemistryParams& p, std::int64_t heads_total, double tension) const;
  /// max(0, k0_walk (F_stall - F) / (F_stall + F / alpha)).
  double walking(const ChemistryParams& p, double tension) const;
  /// Catch bond: k0_unbind max(min_factor, exp(-F / (N_bound(F) F0))).
  double unbinding(const ChemistryParams& p, std::int64_t heads_total, double tension) const;
};

/// Filament binding rate of a minifilament with N_total heads: N_total k_head,bind (1/s).
inline double motor_binding_rate(const ChemistryParams& p, std::int64_t heads_total) {
  return static_cast<double>(heads_total) * p.motor_head_binding;
}

}  // namespace cytoquake::sim
