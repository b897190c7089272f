// fast_atan2 against long double atan2: within two ulp everywhere, special values as libm.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "sim/mechanics/terms/fast_atan2.hpp"

using namespace cytoquake::sim;

TEST(FastAtan2, WithinTwoUlpOfTheExactValue) {
  // Against long double atan2 on random operands: both signs, magnitudes over 60 decades,
  // ratios near the table nodes and near 1; and the special values libm handles.
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0), e(-30.0, 30.0);
  double worst = 0.0;
  for (int i = 0; i < 300000; ++i) {
    double y = u(rng), x = u(rng);
    if (i % 3 == 1) {
      y *= std::pow(10.0, e(rng));
      x *= std::pow(10.0, e(rng));
    } else if (i % 3 == 2) {
      y = x * ((i % 17) / 16.0 + 1e-9 * u(rng));  // ratio at a node, either side
    }
    const double got = fast_atan2(y, x);
    const long double exact = std::atan2(static_cast<long double>(y), static_cast<long double>(x));
    const double ref = static_cast<double>(exact);
    const double ulp = std::nextafter(std::abs(ref), INFINITY) - std::abs(ref);
    const double err = static_cast<double>(std::abs(static_cast<long double>(got) - exact)) / ulp;
    worst = std::max(worst, err);
    ASSERT_LE(err, 2.0) << "y " << y << " x " << x;
  }
  for (const auto& [y, x] : {std::pair{0.0, 1.0}, {0.0, -1.0}, {-0.0, -1.0}, {1.0, 0.0}, {-1.0, 0.0}, {0.0, 0.0}})
    EXPECT_EQ(fast_atan2(y, x), std::atan2(y, x)) << y << " " << x;
  EXPECT_EQ(fast_atan2(1.0, INFINITY), std::atan2(1.0, INFINITY));
  EXPECT_TRUE(std::isnan(fast_atan2(NAN, 1.0)));
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f", worst);
  RecordProperty("worst_ulp", buf);
}
