#pragma once
// The file `cytoquake forecast --out FORECAST.h5` writes (docs/forecast.md, "Output file"): a
// trajectory-format file (sealed, crash-safe; docs/trajectory-format.md) with two tables:
//
//   /runs         one record per input run: its samples (cycle, time, label), events, the
//                 spectral columns before and after dropping constant ones, the explained
//                 variance of each principal component and their sum;
//   /evaluations  one record per training (repeat x realisation): the split's sizes, the ROC
//                 AUC (balanced test set) and PR AUC* (whole test set), both curves, and the
//                 test samples (indices over the runs' samples in order) with their scores.
//
// Root attributes: `provenance` (JSON: inputs, window, options), `result` (JSON: the summary
// the command prints with --json), `forecast_version`, `program_version`.
#include <cstdint>

#include "io/trajectory.hpp"

namespace cytoquake::io {

inline constexpr const char* kForecastRunsTable = "runs";
inline constexpr const char* kForecastEvaluationsTable = "evaluations";
inline constexpr std::int64_t kForecastFileVersion = 1;

TrajectorySchema forecast_report_schema();

}  // namespace cytoquake::io
