#include "sim/chemistry/rates.hpp"

#include <algorithm>
#include <cmath>

namespace cytoquake::sim {

double ratchet_factor(double compressive_load, double f0) { return std::exp(-std::max(0.0, compressive_load) / f0); }

double ratchet_rate(double k0, double compressive_load, double f0) { return k0 * ratchet_factor(compressive_load, f0); }

double linker_unbinding_rate(const ChemistryParams& p, double tension) {
  return p.linker_unbinding * std::exp(tensile_load(tension) / p.linker_slip_force);
}

MotorRates::MotorRates(const ChemistryParams& p, double full_cylinder_length, std::int64_t heads_total) {
  const double kb = p.motor_head_binding, ku = p.motor_head_unbinding;
  duty_ratio = kb / (ku + kb);
  const double site_spacing = full_cylinder_length / static_cast<double>(p.motor_sites_per_cylinder);
  stepping_fraction = p.motor_step / site_spacing;
  walk0 = stepping_fraction * (1.0 - duty_ratio) / duty_ratio * kb;
  const double n = static_cast<double>(heads_total);
  // exp(N ln(x)) - 1 with expm1 for accuracy when N ln(x) is small.
  unbind0 = kb * n / std::expm1(n * std::log((ku + kb) / ku));
}

double MotorRates::heads_bound(const ChemistryParams& p, std::int64_t heads_total, double tension) const {
  const double n = static_cast<double>(heads_total);
  return std::min(n, duty_ratio * n + p.motor_beta * tensile_load(tension) / n);
}

double MotorRates::walking(const ChemistryParams& p, double tension) const {
  const double f = tensile_load(tension);
  return std::max(0.0, walk0 * (p.motor_stall_force - f) / (p.motor_stall_force + f / p.motor_alpha));
}

double MotorRates::unbinding(const ChemistryParams& p, std::int64_t heads_total, double tension) const {
  const double f = tensile_load(tension);
  const double nb = heads_bound(p, heads_total, tension);
  return unbind0 * std::max(p.motor_min_unbinding_factor, std::exp(-f / (nb * p.motor_catch_force)));
}

}  // namespace cytoquake::sim
