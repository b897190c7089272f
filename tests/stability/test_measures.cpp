// Mode measures: classification into unstable, soft and stiff, the density histogram.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <random>

#include "sim/mechanics/force_field.hpp"
#include "support/slepc_environment.hpp"
#include "stability/hessian.hpp"
#include "stability/measures.hpp"
#include "stability/modes.hpp"
#include "stability/projection.hpp"
#include "stability/slepc_session.hpp"
#include "stability/spacings.hpp"

using namespace cytoquake;
using namespace cytoquake::stability;

TEST(ClassifyModes, CountsAndMeans) {
  const std::vector<double> ev{-1.0, -1e-9, 0.0, 2e-9, 0.5, 2.0, 39.9, 40.0, 100.0};
  const std::vector<double> r{5, 6, 7, 8, 9, 10, 11, 12, 13};
  const ModeCounts c = classify_modes(ev, r, 1e-8, 40.0);
  EXPECT_EQ(c.unstable, 1u);
  EXPECT_EQ(c.soft, 6u);  // -1e-9, 0, 2e-9, 0.5, 2, 39.9
  EXPECT_EQ(c.stiff, 2u);
  EXPECT_DOUBLE_EQ(c.mean_ipr_stable, (6 + 7 + 8 + 9 + 10 + 11 + 12 + 13) / 8.0);
  EXPECT_NEAR(c.geometric_mean_stable,
              std::exp((std::log(0.5) + std::log(2.0) + std::log(39.9) + std::log(40.0) + std::log(100.0)) / 5.0),
              1e-12);
  EXPECT_THROW(classify_modes(ev, std::vector<double>(3), 0.0), std::invalid_argument);
}

TEST(ClassifyModes, MeansOverNoModeAreNaN) {
  // Every mode unstable: no stable mode to average over.
  const ModeCounts none = classify_modes(std::vector<double>{-3.0, -2.0}, std::vector<double>{4, 5}, 1e-8, 40.0);
  EXPECT_EQ(none.unstable, 2u);
  EXPECT_TRUE(std::isnan(none.mean_ipr_stable));
  EXPECT_TRUE(std::isnan(none.geometric_mean_stable));
  // Stable modes, all within the noise floor: the IPR mean exists, the geometric mean does not.
  const ModeCounts floppy = classify_modes(std::vector<double>{-1e-9, 1e-9}, std::vector<double>{4, 6}, 1e-8, 40.0);
  EXPECT_DOUBLE_EQ(floppy.mean_ipr_stable, 5.0);
  EXPECT_TRUE(std::isnan(floppy.geometric_mean_stable));
}

TEST(DensityHistogram, NormalizedCounts) {
  const std::vector<double> v{0.1, 0.2, 0.3, 1.5, 2.5, 2.6, -1.0};
  const auto h = density_histogram(v, 0.0, 3.0, 3);
  EXPECT_DOUBLE_EQ(h[0], 3.0 / 7.0);
  EXPECT_DOUBLE_EQ(h[1], 1.0 / 7.0);
  EXPECT_DOUBLE_EQ(h[2], 2.0 / 7.0);
  EXPECT_THROW(density_histogram(v, 1.0, 1.0, 3), std::invalid_argument);
}

TEST(ClassifyModes, ExactCountsFromInertiaKeepTheComputedOnesApart) {
  // Three computed pairs of a 10-dof matrix with 4 eigenvalues below -tau and 7 below lambda_T.
  ModeCounts c = classify_modes(std::vector<double>{-2.0, -1.5, 0.5}, std::vector<double>{3.0, 3.0, 3.0}, 0.1, 40.0);
  EXPECT_EQ(c.unstable, 2u);
  EXPECT_EQ(c.computed_unstable, 2u);
  set_exact_counts(c, 4, 7, 10);
  EXPECT_EQ(c.unstable, 4u);
  EXPECT_EQ(c.soft, 3u);
  EXPECT_EQ(c.stiff, 3u);
  EXPECT_EQ(c.computed_unstable, 2u);
  EXPECT_EQ(c.computed_soft, 1u);
  EXPECT_EQ(c.computed_stiff, 0u);
  EXPECT_THROW(set_exact_counts(c, 5, 4, 10), std::invalid_argument);
  EXPECT_THROW(set_exact_counts(c, 1, 11, 10), std::invalid_argument);
  EXPECT_THROW(set_exact_counts(c, -1, 4, 10), std::invalid_argument);
}
