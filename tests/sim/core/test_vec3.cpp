// The bead helpers of the flat coordinate arrays.
#include <gtest/gtest.h>

#include <vector>

#include "sim/core/vec3.hpp"

using namespace cytoquake::sim;

TEST(Vec3, MaxBeadNormIsEuclidean) {
  const std::vector<double> f{3, 4, 0, 1, 1, 1, 0, 0, -6};
  EXPECT_DOUBLE_EQ(max_bead_norm(f), 6.0);
  EXPECT_EQ(max_bead_norm(std::vector<double>{}), 0.0);
}

TEST(Vec3, BeadsOfAFlatArray) {
  std::vector<double> x{1, 2, 3, 4, 5, 6};
  EXPECT_EQ(bead(x, 1), (Vec3{4, 5, 6}));
  add_to_bead(x, 0, {1, 1, 1});
  EXPECT_EQ(bead(x, 0), (Vec3{2, 3, 4}));
}
