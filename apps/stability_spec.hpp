#pragma once
// The streaming stability analysis of `simulate --stability`: what to analyse (stored with
// the run as its "stability" attribute, so that --resume goes on the same way), and the
// /stability record of one analysed configuration (shared with `modes --out`).
#include <cstdint>
#include <limits>
#include <string>

#include "apps/spectrum_choice.hpp"
#include "io/trajectory.hpp"
#include "stability/analysis.hpp"

namespace cytoquake::app {

struct StabilitySpec {
  std::int64_t every = 0;  ///< analyse every N-th cycle (0: off)
  double from = 0.0;       ///< s: only cycles ending at t >= from
  double until = std::numeric_limits<double>::infinity();  ///< s: only cycles ending at t < until
  /// Records with every field (true), or without the heavy arrays (residuals, density of
  /// states, spacing histograms; `store=minimal`), which forecasting from every cycle needs not.
  bool store_full = true;
  SpectrumChoice spectrum;
  /// Everything else of the analysis; its spectrum is set from `spectrum` by
  /// analysis_options().
  stability::AnalysisOptions options;

  /// "every=N[,from=S][,until=S][,store=full|minimal]" from the command line into `spec`;
  /// UsageError naming the part and the valid values.
  static void parse_schedule(const std::string& s, StabilitySpec& spec);
  /// Whether the cycle with this index, ending at time t (s), is analysed.
  bool analyses(std::int64_t cycle, double t) const { return cycle % every == 0 && t >= from && t < until; }
  /// The options with the spectrum resolved; throws std::invalid_argument as
  /// SpectrumChoice::request() does.
  stability::AnalysisOptions analysis_options() const;
  std::string describe() const;  ///< stored as the run's "stability" attribute (JSON)
  static StabilitySpec from_description(const std::string& json, const std::string& source);
};

/// The /stability record of one analysed configuration (with the projection of the motion
/// to the next cycle, if any); columns as io::run_schema().
io::Record stability_record(const stability::ConfigurationAnalysis& a, std::int64_t cycle, double t,
                            const stability::MotionProjection* p, bool store_full = true);

}  // namespace cytoquake::app
