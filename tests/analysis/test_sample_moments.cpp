// Mean and sample sd over the defined values: NaN left out, ddof 1, NaN where undefined.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "analysis/sample_moments.hpp"

using namespace cytoquake::analysis;

TEST(SampleMoments, MeanAndSdLeaveOutUndefinedValues) {
  const double nan = std::nan("");
  const MeanSd a = mean_sd(std::vector<double>{1.0, nan, 3.0, 5.0});
  EXPECT_EQ(a.n, 3u);
  EXPECT_DOUBLE_EQ(a.mean, 3.0);
  EXPECT_DOUBLE_EQ(a.sd, 2.0);
  const MeanSd one = mean_sd(std::vector<double>{nan, 4.0});
  EXPECT_DOUBLE_EQ(one.mean, 4.0);
  EXPECT_TRUE(std::isnan(one.sd));
  EXPECT_TRUE(std::isnan(mean_sd(std::vector<double>{}).mean));
  EXPECT_TRUE(std::isnan(mean_sd(std::vector<double>{nan}).mean));
}
