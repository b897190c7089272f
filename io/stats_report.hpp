#pragma once
// The file `cytoquake stats --out REPORT.h5` writes (docs/statistics.md, "Report file"): a
// trajectory-format file (sealed, crash-safe; docs/trajectory-format.md) with one table,
// /runs, one record per analysed input: every number of the JSON report as a scalar column,
// the curves (CCDFs, Weibull plots, PSD, semivariogram, U(t), structure over the snapshots,
// the categories' values and p-values, rank-size curves, Hessian measures over time, the
// (dU, lambda_P) density, a QSS spectrum) as ragged arrays. The root attribute `provenance`
// holds the JSON provenance (inputs, window, options); the column `input` indexes its `inputs`.
#include <array>

#include "io/trajectory.hpp"

namespace cytoquake::io {

inline constexpr const char* kStatsRunsTable = "runs";
inline constexpr std::int64_t kStatsReportVersion = 3;

/// The observables the cytoquake categories are paired with, in report order: /cycles columns,
/// and the /stability columns lambda_p and soft_stiff_ratio (the study's n_soft / n_stiff).
/// Report columns corr_<name>_<category> hold the tested values, corr_<name>_p the 4 x 4
/// p-values (row-major, categories in analysis::kCategoryNames order), corr_<name>_cycles the
/// cycles of each category.
inline constexpr std::array<const char*, 6> kStatsCorrelateColumns{
    "displacement_nm", "n_motor_walking", "n_linker_unbinding", "dH", "lambda_p", "soft_stiff_ratio"};

TrajectorySchema stats_report_schema();

}  // namespace cytoquake::io
