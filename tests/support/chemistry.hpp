#pragma once
// Chemistry set-ups the tests share.
#include "sim/chemistry/chemistry_params.hpp"

namespace cqtest {

/// nm: a full cylinder at the default monomer length (20 x 2.7 nm).
inline constexpr double kFullCylinder = 54.0;

/// Chemistry with only alpha-actinin (no actin turnover, no motors), at `concentration` uM.
inline cytoquake::sim::ChemistryParams linkers_only(double concentration) {
  cytoquake::sim::ChemistryParams c;
  c.actin_concentration = 0.0;
  c.depolymerization_plus = 0.0;
  c.depolymerization_minus = 0.0;
  c.motor_concentration = 0.0;
  c.linker_concentration = concentration;
  return c;
}

}  // namespace cqtest
