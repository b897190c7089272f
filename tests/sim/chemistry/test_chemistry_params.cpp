// The chemistry parameters: copies per micromolar of a compartment, validation.
#include <gtest/gtest.h>

#include <cmath>

#include "sim/chemistry/chemistry_params.hpp"
#include "sim/chemistry/rates.hpp"

using namespace cytoquake::sim;

TEST(Chemistry, CopiesPerMicromolar) {
  EXPECT_NEAR(copies_per_micromolar(500.0), 75.2767595, 1e-6);  // "1 uM = 75.3 copies"
  EXPECT_NEAR(copies_per_micromolar(1000.0), 8 * 75.2767595, 1e-5);
}

TEST(Chemistry, ParamsValidate) {
  ChemistryParams p;
  EXPECT_NO_THROW(p.validate());
  p.linker_min_distance = 50.0;
  EXPECT_THROW(p.validate(), ParamError);
  p = {};
  p.motor_heads_min = 30;
  EXPECT_THROW(p.validate(), ParamError);
  p = {};
  p.motor_head_binding = 0.0;
  EXPECT_THROW(p.validate(), ParamError);
}
