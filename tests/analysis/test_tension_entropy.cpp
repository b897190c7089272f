// Tension entropy (study, "Entropy of spatial tension distribution"): a uniform tension field
// over every voxel gives ln(number of voxels), a single loaded element 0; elements on a face
// go to the boundary voxel; signs do not matter (|T|); zero total tension is NaN.
#include <gtest/gtest.h>

#include <cmath>

#include "analysis/tension_entropy.hpp"
#include "support/networks.hpp"

using namespace cytoquake::analysis;

namespace {

// One single-cylinder filament centred in every voxel of a 4 x 4 x 4 grid of 100 nm voxels.
cytoquake::sim::Network one_cylinder_per_voxel() {
  cytoquake::sim::Network net = cqtest::cubic_box(400.0);
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 4; ++k)
        net.filaments.push_back(cqtest::straight_filament({100.0 * i + 30, 100.0 * j + 50, 100.0 * k + 50}, {1, 0, 0}, 1, 40.0));
  return net;
}

}  // namespace

TEST(TensionEntropy, UniformFieldIsLnOfTheVoxelCountAndOneElementZero) {
  const auto net = one_cylinder_per_voxel();
  cytoquake::sim::ElementTensions t;
  t.cylinders.assign(64, 2.5);
  for (std::size_t c = 0; c < 64; c += 2) t.cylinders[c] = -2.5;  // compression counts as |T|
  EXPECT_NEAR(tension_entropy(net, t, 100.0), std::log(64.0), 1e-12);
  // 200 nm voxels: 8 voxels of 8 elements each.
  EXPECT_NEAR(tension_entropy(net, t, 200.0), std::log(8.0), 1e-12);
  t.cylinders.assign(64, 0.0);
  t.cylinders[17] = 4.0;
  EXPECT_DOUBLE_EQ(tension_entropy(net, t, 100.0), 0.0);
  t.cylinders.assign(64, 0.0);
  EXPECT_TRUE(std::isnan(tension_entropy(net, t, 100.0)));
}

TEST(TensionEntropy, FacesGoToTheBoundaryVoxelAndBadInputThrows) {
  cytoquake::sim::Network net = cqtest::cubic_box(200.0);
  // Centres at x = 200 (the face) and x = -5 (beyond it, soft walls): the two boundary voxels.
  net.filaments.push_back(cqtest::straight_filament({180, 50, 50}, {1, 0, 0}, 1, 40.0));
  net.filaments.push_back(cqtest::straight_filament({-25, 50, 50}, {1, 0, 0}, 1, 40.0));
  cytoquake::sim::ElementTensions t;
  t.cylinders = {1.0, 3.0};
  const double p = 0.25, q = 0.75;
  EXPECT_NEAR(tension_entropy(net, t, 100.0), -(p * std::log(p) + q * std::log(q)), 1e-12);
  EXPECT_EQ(voxels_along(1000.0, 100.0), 10u);
  EXPECT_EQ(voxels_along(1050.0, 100.0), 11u);
  EXPECT_THROW(tension_entropy(net, t, 0.0), std::invalid_argument);
  t.cylinders = {1.0};
  EXPECT_THROW(tension_entropy(net, t, 100.0), std::invalid_argument);
}
