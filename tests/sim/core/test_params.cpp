// The mechanics and minimiser parameters: Table S1 defaults, ranges, range descriptions.
#include <gtest/gtest.h>

#include <cmath>

#include "sim/chemistry/chemistry_params.hpp"
#include "sim/core/mechanics_params.hpp"
#include "sim/minimize/minimizer_params.hpp"
#include "sim/run/run_params.hpp"

using namespace cytoquake::sim;

TEST(Params, DefaultsAreTheReferenceTableAndValid) {
  MechanicsParams p;
  EXPECT_EQ(p.filament_stretching_k, 100.0);
  EXPECT_EQ(p.filament_bending_eps, 1344.0);
  EXPECT_EQ(p.linker_stretching_k, 8.0);
  EXPECT_EQ(p.motor_head_stretching_k, 2.5);
  EXPECT_EQ(p.excluded_volume_k, 1.0e5);
  EXPECT_EQ(p.boundary_eps, 41.0);
  EXPECT_EQ(p.boundary_screening_length, 2.7);
  EXPECT_EQ(p.monomer_length, 2.7);
  EXPECT_EQ(p.cylinder_monomers, 20);
  EXPECT_EQ(p.kT, 4.1);
  EXPECT_NO_THROW(p.validate());
  EXPECT_DOUBLE_EQ(MechanicsDerived(p).full_cylinder_length, 54.0);
  MinimizerParams m;
  EXPECT_EQ(m.force_tolerance, 1.0);
  EXPECT_EQ(m.max_iterations, 100000);
  EXPECT_NO_THROW(m.validate());
}

TEST(Params, ZeroDisablesButNegativeIsRejected) {
  MechanicsParams p;
  p.filament_stretching_k = 0.0;
  EXPECT_NO_THROW(p.validate());
  p.filament_stretching_k = -1.0;
  try {
    p.validate();
    FAIL() << "expected ParamError";
  } catch (const ParamError& e) {
    EXPECT_EQ(e.key(), "filament_stretching_k");
    EXPECT_NE(std::string(e.what()).find("[0, 100000]"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("mechanics.filament_stretching_k"), std::string::npos) << e.what();
  }
}

TEST(Params, EveryNumericKeyHasAPhysicalUpperBoundWithItsReason) {
  auto check = [](auto fields) {
    for (const auto& f : fields) {
      if (f.key == "preconditioner_cross_links") continue;  // a boolean: no range
      EXPECT_TRUE(std::isfinite(f.range.hi)) << f.key;
      EXPECT_FALSE(f.bound_reason.empty()) << f.key;
    }
  };
  check(MechanicsParams::fields());
  check(MinimizerParams::fields());
  check(ChemistryParams::fields());
  check(RunParams::fields());
  MechanicsParams m;
  m.filament_stretching_k = 2e5;
  EXPECT_THROW(m.validate(), ParamError);
  ChemistryParams c;
  c.polymerization_plus = 1e300;
  EXPECT_THROW(c.validate(), ParamError);
  c.polymerization_plus = 1000.0;  // the diffusion limit itself is valid
  EXPECT_NO_THROW(c.validate());
}

TEST(Params, StrictlyPositiveAndIntegerRanges) {
  MechanicsParams p;
  p.kT = 0.0;
  EXPECT_THROW(p.validate(), ParamError);
  p = {};
  p.cylinder_monomers = 0;
  EXPECT_THROW(p.validate(), ParamError);
  p = {};
  p.excluded_volume_cutoff = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(p.validate(), ParamError);
  p = {};
  p.boundary_eps = std::numeric_limits<double>::infinity();
  EXPECT_THROW(p.validate(), ParamError);
  MinimizerParams m;
  m.max_iterations = 0;
  EXPECT_THROW(m.validate(), ParamError);
  m = {};
  m.force_tolerance = -0.5;
  EXPECT_THROW(m.validate(), ParamError);
}

TEST(Params, RangeDescriptions) {
  EXPECT_EQ(Range::at_least(0).describe(), "[0, inf)");
  EXPECT_EQ(Range::above(0).describe(), "(0, inf)");
  EXPECT_EQ(Range::closed(1, 1000).describe(), "[1, 1000]");
  EXPECT_TRUE(Range::closed(1, 2).contains(2));
  EXPECT_FALSE(Range::above(0).contains(0));
}

TEST(Params, IntegerRangesCompareExactly) {
  // 2^53 + 1 rounds to 2^53 as a double; as an integer it is outside [0, 2^53].
  const Range seed = Range::closed(0.0, 9007199254740992.0);
  EXPECT_TRUE(seed.contains_integer(9007199254740992));
  EXPECT_FALSE(seed.contains_integer(9007199254740993));
  EXPECT_FALSE(seed.contains_integer(-1));
  EXPECT_TRUE(Range::above(0).contains_integer(1));
  EXPECT_FALSE(Range::above(0).contains_integer(0));
  EXPECT_TRUE(Range::at_least(0).contains_integer(std::numeric_limits<std::int64_t>::max()));
  EXPECT_FALSE(Range::closed(0.5, 2.5).contains_integer(0));
  EXPECT_TRUE(Range::closed(0.5, 2.5).contains_integer(1));
  EXPECT_FALSE(Range::closed(0.5, 2.5).contains_integer(3));
  RunParams r;
  r.seed = 9007199254740993;
  EXPECT_THROW(r.validate(), ParamError);
}
