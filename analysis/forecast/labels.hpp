#pragma once
// The labels of the reference study's cytoquake forecast (SI, "Machine learning model"): the
// sample of cycle i (the configuration minimised at the end of cycle i) is an event when the
// next increment dU_(i+1) = U_(i+1) - U_i crosses the threshold (a release: dU <= -T; an
// accumulation: dU >= +T), and so are the `window` samples before it (the study's t_W = 3
// cycles = 0.15 s): the forecast is of an event within the next window + 1 cycles.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace cytoquake::analysis {

enum class ForecastTarget { Release, Accumulation };

/// `next_increment_kT[i]` is dU_(i+1) / k_B T for sample i (NaN where there is no next cycle:
/// such a sample can still be labelled by a later event within its window). Returns 1 for an
/// event sample, 0 otherwise. Throws std::invalid_argument for a threshold <= 0.
std::vector<std::uint8_t> forecast_labels(std::span<const double> next_increment_kT, double threshold_kT,
                                          std::size_t window, ForecastTarget target);

}  // namespace cytoquake::analysis
