#include "stability/measures.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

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
  c.computed_unstable = c.unstable;
  c.computed_soft = c.soft;
  c.computed_stiff = c.stiff;
  const std::size_t stable = c.soft + c.stiff;
  const double undefined = std::numeric_limits<double>::quiet_NaN();
  c.mean_ipr_stable = stable ? ipr_sum / static_cast<double>(stable) : undefined;
  c.geometric_mean_stable = above ? std::exp(log_sum / static_cast<double>(above)) : undefined;
  return c;
}

void set_exact_counts(ModeCounts& c, std::int64_t below_minus_tau, std::int64_t below_lambda_t, std::int64_t dofs) {
  if (below_minus_tau < 0 || below_lambda_t < below_minus_tau || below_lambda_t > dofs)
    throw std::invalid_argument("set_exact_counts: inconsistent inertia counts " + std::to_string(below_minus_tau) +
                                " <= " + std::to_string(below_lambda_t) + " <= " + std::to_string(dofs));
  c.unstable = static_cast<std::size_t>(below_minus_tau);
  c.soft = static_cast<std::size_t>(below_lambda_t - below_minus_tau);
  c.stiff = static_cast<std::size_t>(dofs - below_lambda_t);
}

}  // namespace cytoquake::stability
