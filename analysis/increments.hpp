#pragma once
// The energy increments of a run over a window of its cycles, as the reference study analyses
// them (SI, "Statistics of dU"): dU_i = U_i - U_(i-1) of every cycle i whose end time t_i lies
// in [start, until), in k_B T. The study's U(t + dt) - U(t) is the same increment, indexed by
// its end. Releases (dU < 0) and gains (dU > 0) are separate samples, releases as |dU|;
// increments of exactly 0 belong to neither.
#include <cstddef>
#include <limits>
#include <span>
#include <vector>

namespace cytoquake::analysis {

/// A window of simulated time, s: [start, until).
struct TimeWindow {
  double start = 1000.0;                                     ///< s; the study's QSS start
  double until = std::numeric_limits<double>::infinity();    ///< s; exclusive
};

struct IncrementSamples {
  std::vector<double> all;      ///< dU_i / kT of every row in the window, in row order
  std::vector<double> release;  ///< |dU_i| / kT of the rows with dU_i < 0, in row order
  std::vector<double> gain;     ///< dU_i / kT of the rows with dU_i > 0, in row order
  std::vector<double> energy;   ///< U_i / kT of the same rows
  std::size_t first_row = 0;    ///< index of the first row in the window (rows are contiguous)
};

/// `t` (s), `U` and `dU` (pN nm) are a run's /cycles columns; `kT` in pN nm (> 0). Rows are
/// taken where start <= t_i < until. Throws std::invalid_argument for columns of different
/// lengths, a non-positive kT or times that decrease.
IncrementSamples increments_in_window(std::span<const double> t, std::span<const double> U,
                                      std::span<const double> dU, double kT, const TimeWindow& window);

}  // namespace cytoquake::analysis
