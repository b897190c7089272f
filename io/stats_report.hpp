#pragma once
// The file `cytoquake stats --out REPORT.h5` writes (docs/statistics.md, "Report file"): a
// trajectory-format file (sealed, crash-safe; docs/trajectory-format.md) with one table,
// /runs, one record per analysed input: every number of the JSON report as a scalar column,
// the curves (CCDFs, Weibull plots, PSD, semivariogram) as ragged arrays. The root attribute
// `provenance` holds the JSON provenance (inputs, window, options); the column `input` indexes
// its `inputs`.
#include "io/trajectory.hpp"

namespace cytoquake::io {

inline constexpr const char* kStatsRunsTable = "runs";
inline constexpr std::int64_t kStatsReportVersion = 1;

TrajectorySchema stats_report_schema();

}  // namespace cytoquake::io
