// The increments of a window: the rows selected by their end time, k_B T units, releases as
// magnitudes, zero increments in neither sample, and the errors.
#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

#include "analysis/increments.hpp"

using namespace cytoquake::analysis;

TEST(Increments, RowsInTheWindowInKT) {
  const std::vector<double> t{0.05, 0.10, 0.15, 0.20, 0.25};
  const std::vector<double> U{10.0, 2.0, 2.0, 14.3, 6.1};
  const std::vector<double> dU{10.0, -8.2, 0.0, 12.3, -8.2};
  const auto s = increments_in_window(t, U, dU, 4.1, {0.10, 0.25});
  EXPECT_EQ(s.first_row, 1u);
  ASSERT_EQ(s.all.size(), 3u);  // t = 0.10, 0.15, 0.20; 0.25 is excluded
  EXPECT_DOUBLE_EQ(s.all[0], -2.0);
  EXPECT_EQ(s.release, (std::vector<double>{8.2 / 4.1}));
  EXPECT_EQ(s.gain, (std::vector<double>{12.3 / 4.1}));
  EXPECT_EQ(s.energy.size(), 3u);
  EXPECT_DOUBLE_EQ(s.energy[2], 14.3 / 4.1);
  EXPECT_TRUE(increments_in_window(t, U, dU, 4.1, {5.0, 6.0}).all.empty());
}

TEST(Increments, BadColumnsAreErrors) {
  const std::vector<double> t{0.1, 0.05}, U{1.0, 2.0}, dU{1.0, 1.0};
  EXPECT_THROW(increments_in_window(t, U, dU, 4.1, {}), std::invalid_argument);  // t decreases
  EXPECT_THROW(increments_in_window(std::vector<double>{0.1}, U, dU, 4.1, {}), std::invalid_argument);
  EXPECT_THROW(increments_in_window(std::vector<double>{0.1, 0.2}, U, dU, 0.0, {}), std::invalid_argument);
}
