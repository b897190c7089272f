#include "sim/core/param_spec.hpp"

#include <cmath>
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
