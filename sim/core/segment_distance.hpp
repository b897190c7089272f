#pragma once
// The minimum distance between two line segments: the geometry that decides which cylinders
// interact (excluded volume), which may be placed side by side (network builder) and how far
// a linearised pair may move (the minimiser's far-pair model). Units nm.
#include "sim/core/vec3.hpp"

namespace cytoquake::sim {

/// Minimum distance between the segments [p0, p0 + a] and [q0, q0 + b] (handles parallel
/// and degenerate segments).
double segment_distance(const Vec3& p0, const Vec3& a, const Vec3& q0, const Vec3& b);

}  // namespace cytoquake::sim
