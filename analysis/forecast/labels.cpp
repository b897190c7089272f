#include "analysis/forecast/labels.hpp"

#include <stdexcept>
#include <string>

namespace cytoquake::analysis {

std::vector<std::uint8_t> forecast_labels(std::span<const double> next_increment_kT, double threshold_kT,
                                          std::size_t window, ForecastTarget target) {
  if (!(threshold_kT > 0.0))
    throw std::invalid_argument("forecast labels: the threshold " + std::to_string(threshold_kT) +
                                " k_BT must be > 0");
  const std::size_t n = next_increment_kT.size();
  std::vector<std::uint8_t> label(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const double d = next_increment_kT[i];
    const bool event = target == ForecastTarget::Release ? d <= -threshold_kT : d >= threshold_kT;
    if (!event) continue;
    for (std::size_t k = i >= window ? i - window : 0; k <= i; ++k) label[k] = 1;
  }
  return label;
}

}  // namespace cytoquake::analysis
