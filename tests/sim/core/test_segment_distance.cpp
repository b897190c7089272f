// Minimum distance between segments: skew, parallel, beyond an end, collinear, degenerate.
#include <gtest/gtest.h>

#include "sim/core/segment_distance.hpp"

using namespace cytoquake::sim;

TEST(SegmentDistance, KnownCases) {
  EXPECT_NEAR(segment_distance({0, 0, 0}, {10, 0, 0}, {5, 3, 0}, {0, 0, 10}), 3.0, 1e-12);  // skew
  EXPECT_NEAR(segment_distance({0, 0, 0}, {10, 0, 0}, {2, 4, 0}, {5, 0, 0}), 4.0, 1e-12);   // parallel
  EXPECT_NEAR(segment_distance({0, 0, 0}, {10, 0, 0}, {13, 4, 0}, {5, 0, 0}), 5.0, 1e-12);  // parallel, beyond the end
  EXPECT_NEAR(segment_distance({0, 0, 0}, {10, 0, 0}, {13, 0, 0}, {5, 0, 0}), 3.0, 1e-12);  // collinear gap
  EXPECT_NEAR(segment_distance({0, 0, 0}, {0, 0, 0}, {3, 4, 0}, {0, 0, 0}), 5.0, 1e-12);    // two points
  EXPECT_NEAR(segment_distance({0, 0, 0}, {0, 0, 0}, {3, -2, 0}, {0, 4, 0}), 3.0, 1e-12);   // point and segment
}
