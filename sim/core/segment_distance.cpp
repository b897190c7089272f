#include "sim/core/segment_distance.hpp"

#include <algorithm>

namespace cytoquake::sim {

double segment_distance(const Vec3& p0, const Vec3& a, const Vec3& q0, const Vec3& b) {
  // Closest points of two segments (Ericson, Real-Time Collision Detection, 5.1.9), with
  // clamping that covers parallel and zero-length segments.
  const Vec3 r = p0 - q0;
  const double A = dot(a, a), E = dot(b, b), F = dot(b, r);
  double s = 0.0, t = 0.0;
  if (A <= 0.0 && E <= 0.0) return norm(r);
  if (A <= 0.0) {
    t = std::clamp(F / E, 0.0, 1.0);
  } else {
    const double C = dot(a, r);
    if (E <= 0.0) {
      s = std::clamp(-C / A, 0.0, 1.0);
    } else {
      const double B = dot(a, b);
      const double denom = A * E - B * B;  // >= 0, 0 when parallel
      s = denom > 0.0 ? std::clamp((B * F - C * E) / denom, 0.0, 1.0) : 0.0;
      t = (B * s + F) / E;
      if (t < 0.0) {
        t = 0.0;
        s = std::clamp(-C / A, 0.0, 1.0);
      } else if (t > 1.0) {
        t = 1.0;
        s = std::clamp((B - C) / A, 0.0, 1.0);
      }
    }
  }
  return norm(r + s * a - t * b);
}

}  // namespace cytoquake::sim
