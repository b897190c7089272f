#include "sim/core/param_spec.hpp"

#include <cmath>
#include <cstdint>
#include <sstream>

namespace cytoquake::sim {

bool Range::contains(double v) const {
  if (std::isnan(v)) return false;
  // Every range we use is finite-valued: an infinite parameter is never meaningful.
  if (std::isinf(v)) return false;
  if (lo_open ? !(v > lo) : !(v >= lo)) return false;
  if (hi_open ? !(v < hi) : !(v <= hi)) return false;
  return true;
}

bool Range::contains_integer(std::int64_t v) const {
  // A finite bound within int64 compares exactly as an integer; an infinite one always passes.
  auto below = [v](double bound, bool open) {  // v above (or at, unless open) the lower bound
    if (std::isinf(bound)) return bound < 0;
    const double floor_bound = std::floor(bound);
    if (floor_bound >= 9.2e18) return false;
    if (floor_bound <= -9.2e18) return true;
    const auto b = static_cast<std::int64_t>(floor_bound);
    if (floor_bound != bound) return v > b;  // a fractional lower bound
    return open ? v > b : v >= b;
  };
  auto above = [v](double bound, bool open) {  // v below (or at) the upper bound
    if (std::isinf(bound)) return bound > 0;
    const double ceil_bound = std::ceil(bound);
    if (ceil_bound >= 9.2e18) return true;
    if (ceil_bound <= -9.2e18) return false;
    const auto b = static_cast<std::int64_t>(ceil_bound);
    if (ceil_bound != bound) return v < b;
    return open ? v < b : v <= b;
  };
  return below(lo, lo_open) && above(hi, hi_open);
}

std::string shortest(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

std::string Range::describe() const {
  auto num = [](double v) {
    if (std::isinf(v)) return std::string(v > 0 ? "inf" : "-inf");
    std::ostringstream os;
    os << v;
    return os.str();
  };
  return std::string(lo_open ? "(" : "[") + num(lo) + ", " + num(hi) + (hi_open ? ")" : "]");
}

}  // namespace cytoquake::sim
