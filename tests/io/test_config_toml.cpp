// The condition/parameter file: every key optional, the documented keys, exact round trip
// through format_config, errors naming file, line, key and range.
#include <gtest/gtest.h>

#include <cmath>

#include "io/config_toml.hpp"
#include "io/format_error.hpp"
#include "support/expect.hpp"

using namespace cytoquake::io;

namespace {
std::string error_of(const std::string& text) {
  try {
    parse_config(text, "params.toml");
  } catch (const FormatError& e) {
    return e.what();
  }
  return "";
}
void expect_error(const std::string& text, std::initializer_list<const char*> fragments) {
  cqtest::expect_contains(error_of(text), fragments, text);
}
}  // namespace

TEST(ConfigToml, EveryKeyOptional) {
  const Config c = parse_config("", "empty.toml");
  EXPECT_EQ(c.mechanics.filament_stretching_k, 100.0);
  EXPECT_EQ(c.minimizer.max_iterations, 100000);
}

TEST(ConfigToml, ParsesTheDocumentedKeys) {
  const Config c = parse_config(R"(
[mechanics]
filament_stretching_k = 90.0      # pN/nm
filament_bending_eps = 1000.0
linker_stretching_k = 0           # integers are accepted for real-valued keys
motor_head_stretching_k = 2.0
excluded_volume_k = 1.0e4
excluded_volume_cutoff = 75.0
boundary_eps = 20.5
boundary_screening_length = 3.0
monomer_length = 2.5
cylinder_monomers = 16
kT = 4.28
[minimizer]
force_tolerance = 0.5
max_iterations = 500
)",
                                "p.toml");
  EXPECT_EQ(c.mechanics.filament_stretching_k, 90.0);
  EXPECT_EQ(c.mechanics.linker_stretching_k, 0.0);
  EXPECT_EQ(c.mechanics.excluded_volume_cutoff, 75.0);
  EXPECT_EQ(c.mechanics.cylinder_monomers, 16);
  EXPECT_EQ(c.mechanics.kT, 4.28);
  EXPECT_EQ(c.minimizer.force_tolerance, 0.5);
  EXPECT_EQ(c.minimizer.max_iterations, 500);
}

TEST(ConfigToml, RoundTripThroughFormat) {
  Config c;
  c.mechanics.boundary_eps = 0.1 + 0.2;
  c.mechanics.cylinder_monomers = 7;
  c.minimizer.force_tolerance = 1e-3;
  c.chemistry.linker_concentration = 5.48;
  c.run.snapshot_every = 7;
  const Config back = parse_config(format_config(c), "formatted");
  EXPECT_EQ(back.chemistry.linker_concentration, 5.48);
  EXPECT_EQ(back.run.snapshot_every, 7);
  EXPECT_EQ(back.mechanics.boundary_eps, c.mechanics.boundary_eps);
  EXPECT_EQ(back.mechanics.cylinder_monomers, 7);
  EXPECT_EQ(back.minimizer.force_tolerance, 1e-3);
}

TEST(ConfigToml, ErrorsNameKeyLineAndRange) {
  expect_error("[mechanics]\nfilament_stretching_k = -1.0\n",
               {"params.toml:2", "mechanics.filament_stretching_k", "[0, 100000] pN/nm"});
  expect_error("[mechanics]\n\nkT = 0\n", {"params.toml:3", "mechanics.kT", "(0, 100] pN nm"});
  expect_error("[mechanics]\nfilament_stretchin_k = 1.0\n", {"params.toml:2", "unknown key", "filament_stretching_k"});
  expect_error("[mechanics]\nfilament_stretching_k = \"stiff\"\n", {"params.toml:2", "must be a number", "[0, 100000]"});
  expect_error("[mechanics]\ncylinder_monomers = 20.0\n", {"params.toml:2", "must be an integer", "[1, 1000]"});
  expect_error("[mechanics]\ncylinder_monomers = 0\n", {"params.toml:2", "cylinder_monomers = 0", "[1, 1000]"});
  expect_error("[minimizer]\nmax_iterations = 0\n", {"params.toml:2", "minimizer.max_iterations"});
  expect_error("[minimizer]\nforce_tolerance = nan\n", {"params.toml:2", "force_tolerance"});
  expect_error("[minimiser]\nforce_tolerance = 1.0\n", {"params.toml:1", "unknown section", "minimizer"});
  expect_error("[chemistry]\nlinker_min_distance = 45.0\n",
               {"params.toml", "linker_min_distance", "linker_max_distance"});
  expect_error("[run]\ndt = 0\n", {"params.toml:2", "run.dt = 0 ", "[1e-06, 100] s"});
  expect_error("[run]\ndt = 1e-300\n", {"params.toml:2", "run.dt = 1e-300 "});
  expect_error("[chemistry]\nmotor_sites_per_cylinder = 0\n", {"params.toml:2", "motor_sites_per_cylinder"});
  expect_error("mechanics = 3\n", {"params.toml:1", "must be a table"});
  expect_error("[mechanics]\nkT = = 4\n", {"params.toml:2", "invalid TOML"});
}

TEST(ConfigToml, BundledConditionsParse) {
  const double alpha[5] = {0.17, 1.495, 2.82, 4.15, 5.48};
  const double motor[5] = {0.003, 0.0215, 0.04, 0.06, 0.08};
  for (int i = 1; i <= 5; ++i)
    for (int j = 1; j <= 5; ++j) {
      const std::string path =
          std::string(CYTOQUAKE_DATA_DIR) + "/conditions/C" + std::to_string(i) + std::to_string(j) + ".toml";
      const Config c = read_config(path);
      EXPECT_EQ(c.chemistry.linker_concentration, alpha[i - 1]) << path;
      EXPECT_EQ(c.chemistry.motor_concentration, motor[j - 1]) << path;
      EXPECT_EQ(c.run.box_size, 1000.0);
      EXPECT_EQ(c.run.filaments, 50);
    }
  const int fil[4] = {50, 169, 400, 781};
  const char* side[4] = {"1000", "1500", "2000", "2500"};
  for (int k = 0; k < 4; ++k) {
    const Config c = read_config(std::string(CYTOQUAKE_DATA_DIR) + "/conditions/scaling/C33_L" + side[k] + ".toml");
    EXPECT_EQ(c.run.filaments, fil[k]);
    // Filaments per um^3 stay at 50 (to the rounding of the counts).
    EXPECT_NEAR(c.run.filaments / std::pow(c.run.box_size / 1000.0, 3), 50.0, 0.1);
  }
}

TEST(ConfigToml, MissingFileIsAFormatError) { EXPECT_THROW(read_config("/nonexistent/p.toml"), FormatError); }

TEST(ConfigToml, BooleanKeysAreBooleans) {
  EXPECT_TRUE(parse_config("[minimizer]\npreconditioner_cross_links = true\n", "p.toml").minimizer.preconditioner_cross_links);
  EXPECT_FALSE(parse_config("[minimizer]\npreconditioner_cross_links = false\n", "p.toml").minimizer.preconditioner_cross_links);
  // A condition file needs true or false ...
  expect_error("[minimizer]\npreconditioner_cross_links = 1\n",
               {"params.toml:2", "minimizer.preconditioner_cross_links", "must be a boolean (true or false)", "integer"});
  expect_error("[minimizer]\npreconditioner_cross_links = \"yes\"\n", {"params.toml:2", "must be a boolean"});
  // ... run files of format version 5 and older stored it as 0 or 1 (io/run_file.hpp).
  ConfigOptions legacy;
  legacy.integer_booleans = true;
  EXPECT_TRUE(parse_config("[minimizer]\npreconditioner_cross_links = 1\n", "old", legacy).minimizer.preconditioner_cross_links);
  EXPECT_FALSE(parse_config("[minimizer]\npreconditioner_cross_links = 0\n", "old", legacy).minimizer.preconditioner_cross_links);
  EXPECT_THROW(parse_config("[minimizer]\npreconditioner_cross_links = 2\n", "old", legacy), FormatError);
  // Written as TOML booleans.
  Config c;
  c.minimizer.preconditioner_cross_links = true;
  EXPECT_NE(format_config(c).find("preconditioner_cross_links = true\n"), std::string::npos) << format_config(c);
  EXPECT_TRUE(parse_config(format_config(c), "round trip").minimizer.preconditioner_cross_links);
}
