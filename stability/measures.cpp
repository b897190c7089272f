#include "stability/measures.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace cytoquake::stability {

ModeCounts classify_modes(std::span<const double> eigenvalues, std::span<const double> ipr, double tau,
                          double lambda_t) {
  if (eigenvalues.size() != ipr.size())
    throw std::invalid_argument("classify_modes: eigenvalues and ipr differ in size");
  if (!(tau >= 0.0)) throw std::invalid_argument("classify_modes: noise floor must be >= 0");
  ModeCounts c;
  double ipr_sum = 0.0, log_sum = 0.0;
  std::size_t above = 0;
  for (std::size_t k = 0; k < eigenvalues.size(); ++k) {
    const double l = eigenvalues[k];
    if (l < -tau) {
      ++c.unstable;
      continue;
    }
    if (l < lambda_t)
      ++c.soft;
    else
      ++c.stiff;
    ipr_sum += ipr[k];
    if (l > tau) {
      log_sum += std::log(l);
      ++above;
    }
  }
  const std::size_t stable = c.soft + c.stiff;
  const double undefined = std::numeric_limits<double>::quiet_NaN();
  c.mean_ipr_stable = stable ? ipr_sum / static_cast<double>(stable) : undefined;
  c.geometric_mean_stable = above ? std::exp(log_sum / static_cast<double>(above)) : undefined;
  return c;
}

}  // namespace cytoquake::stability
