#include "io/stats_report.hpp"

namespace cytoquake::io {

TrajectorySchema stats_report_schema() {
  auto f = [](const char* name, const char* unit = "") { return Column{name, ColumnType::Float64, unit}; };
  auto i = [](const char* name) { return Column{name, ColumnType::Int64, ""}; };
  TableSchema runs{kStatsRunsTable, {}, {}};
  runs.scalars = {i("input"), i("cycles"), i("n_release"), i("n_gain"),
                  f("mean_neg_kT", "kT"), f("mean_pos_kT", "kT"), f("eta_neg"), f("eta_pos"),
                  f("eta_neg_lo"), f("eta_neg_hi"), f("eta_pos_lo"), f("eta_pos_hi"),
                  f("sigma_neg_kT", "kT"), f("sigma_pos_kT", "kT"), f("k_neg"), f("k_pos"),
                  f("lambda_neg_kT", "kT"), f("lambda_pos_kT", "kT"), f("k_neg_mle"), f("k_pos_mle"),
                  f("k_neg_mle_lo"), f("k_neg_mle_hi"), f("k_pos_mle_lo"), f("k_pos_mle_hi"),
                  f("lambda_neg_mle_kT", "kT"), f("lambda_pos_mle_kT", "kT"), f("weibull_plot_slope_neg"),
                  f("weibull_plot_slope_pos"), i("n_release_gt_threshold"), i("n_accum_gt_threshold"), f("beta"),
                  f("H_a"), f("U_mean_kT", "kT"), f("U_drift_kT_per_1000s", "kT"),
                  f("U_drift_se_kT_per_1000s", "kT")};
  runs.arrays = {f("ccdf_neg_x", "kT"), f("ccdf_neg_p"), f("ccdf_pos_x", "kT"), f("ccdf_pos_p"),
                 f("weibull_neg_ln_u"), f("weibull_neg_q"), f("weibull_pos_ln_u"), f("weibull_pos_q"),
                 f("psd_frequency", "Hz"), f("psd_density", "kT^2/Hz"), Column{"semivariogram_lag", ColumnType::Int64, "cycles"},
                 f("semivariogram_gamma", "kT^2")};
  return {{runs}};
}

}  // namespace cytoquake::io
