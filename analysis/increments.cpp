#include "analysis/increments.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace cytoquake::analysis {

IncrementSamples increments_in_window(std::span<const double> t, std::span<const double> U,
                                      std::span<const double> dU, double kT, const TimeWindow& window) {
  if (t.size() != dU.size() || t.size() != U.size())
    throw std::invalid_argument("increments_in_window: t, U and dU have " + std::to_string(t.size()) + ", " +
                                std::to_string(U.size()) + " and " + std::to_string(dU.size()) + " rows");
  if (!(kT > 0.0 && std::isfinite(kT)))
    throw std::invalid_argument("increments_in_window: kT = " + std::to_string(kT) + " must be positive");
  IncrementSamples s;
  bool found = false;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (i > 0 && t[i] < t[i - 1])
      throw std::invalid_argument("increments_in_window: t decreases at row " + std::to_string(i));
    if (!(t[i] >= window.start && t[i] < window.until)) continue;
    if (!found) s.first_row = i, found = true;
    const double x = dU[i] / kT;
    s.all.push_back(x);
    s.energy.push_back(U[i] / kT);
    if (x < 0.0) s.release.push_back(-x);
    else if (x > 0.0) s.gain.push_back(x);
  }
  return s;
}

}  // namespace cytoquake::analysis
