#pragma once
// atan2 for the excluded-volume kernels, about twice as fast as libm's and within 2 ulp of
// the exact value (tested against long double in tests/test_excluded_volume.cpp).
//
// Method: reduce to z = min(|x|,|y|) / max(|x|,|y|) in [0, 1]; take the node c = k/16 at or
// below z (k = 0..16) and use atan(z) = atan(c) + atan(w), w = (z - c) / (1 + c z) >= 0
// (no cancellation between the two terms), where z - c is exact (Sterbenz), so the only
// error carried into w is z's rounding; 0 <= w < 1/16, where the odd Taylor series to w^17
// is exact to 1e-23 relative. atan(c) comes from a table filled once (long double std::atan,
// kept as two doubles). Octant and sign are restored with pi/2 and pi split in two doubles.
// Non-finite operands and zeros go to std::atan2. (No fused multiply-add: the Debian build
// targets baseline x86-64, where std::fma is a slow library call.)
#include <algorithm>
#include <array>
#include <cmath>

namespace cytoquake::sim {

namespace detail {
// atan(k/16) as a sum of two doubles (hi + lo), so that the table adds no rounding error
// of its own when atan(w) cancels part of it (z just above a half-way point between nodes).
struct AtanTable {
  std::array<double, 17> hi{}, lo{};
  AtanTable() {
    for (int k = 0; k <= 16; ++k) {
      const long double exact = std::atan(static_cast<long double>(k) / 16.0L);
      hi[k] = static_cast<double>(exact);
      lo[k] = static_cast<double>(exact - static_cast<long double>(hi[k]));
    }
  }
};
inline const AtanTable kAtanTable;  // filled at program start: no guard on the hot path
}  // namespace detail

inline double fast_atan2(double y, double x) {
  const double ax = std::abs(x), ay = std::abs(y);
  if (!(ax > 0.0 && ay > 0.0) || !(ax < INFINITY && ay < INFINITY)) return std::atan2(y, x);
  const bool swap = ay > ax;
  const double n = std::min(ax, ay), d = std::max(ax, ay);
  const double z = n / d;
  // the node at or below z: w >= 0, so atan(c) and atan(w) never cancel
  const int k = static_cast<int>(16.0 * z);
  const double c = static_cast<double>(k) * 0.0625;
  // z - c is exact (Sterbenz: c <= z < 2c for k >= 1; c = 0 for k = 0)
  const double w = (z - c) / (1.0 + c * z);
  const double w2 = w * w;
  // atan(w) = w - w^3/3 + ... - w^15/15 + w^17/17 + O(w^19), 0 <= w < 1/16
  const double poly =
      w2 *
      (-1.0 / 3.0 +
       w2 * (1.0 / 5.0 +
             w2 * (-1.0 / 7.0 + w2 * (1.0 / 9.0 + w2 * (-1.0 / 11.0 +
                                                        w2 * (1.0 / 13.0 + w2 * (-1.0 / 15.0 + w2 * (1.0 / 17.0))))))));
  const double r0 = detail::kAtanTable.hi[k] + (w + (w * poly + detail::kAtanTable.lo[k]));
  constexpr double kPio2Hi = 1.5707963267948966192, kPio2Lo = 6.123233995736766036e-17;
  constexpr double kPiHi = 3.1415926535897932385, kPiLo = 1.2246467991473532072e-16;
  // selects rather than branches: the octant is data-dependent
  const double r1 = swap ? (kPio2Hi - r0) + kPio2Lo : r0;
  const double r2 = x < 0.0 ? (kPiHi - r1) + kPiLo : r1;
  return std::copysign(r2, y);
}

}  // namespace cytoquake::sim
