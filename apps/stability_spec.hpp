#pragma once
// The streaming stability analysis of `simulate --stability`: what to analyse (stored with
// the run as its "stability" attribute, so that --resume goes on the same way), and the
// /stability record of one analysed configuration (shared with `modes --out`).
#include <cstdint>
#include <string>

#include "apps/spectrum_choice.hpp"
#include "io/trajectory.hpp"
#include "stability/analysis.hpp"

namespace cytoquake::app {

struct StabilitySpec {
  std::int64_t every = 0;  ///< analyse every N-th cycle (0: off)
  SpectrumChoice spectrum;
  /// Everything else of the analysis; its spectrum is set from `spectrum` by
  /// analysis_options().
  stability::AnalysisOptions options;

  /// "every=N" from the command line.
  static std::int64_t parse_every(const std::string& s);
  /// The options with the spectrum resolved; throws std::invalid_argument as
  /// SpectrumChoice::request() does.
  stability::AnalysisOptions analysis_options() const;
  std::string describe() const;  ///< stored as the run's "stability" attribute (JSON)
  static StabilitySpec from_description(const std::string& json, const std::string& source);
};

/// The /stability record of one analysed configuration (with the projection of the motion
/// to the next cycle, if any); columns as io::run_schema().
io::Record stability_record(const stability::ConfigurationAnalysis& a, std::int64_t cycle, double t,
                            const stability::MotionProjection* p);

}  // namespace cytoquake::app
