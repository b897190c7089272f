#include "io/stats_report.hpp"

#include <string>

#include "analysis/correlates.hpp"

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
                  f("U_drift_se_kT_per_1000s", "kT"),
                  i("snapshots_analysed"), f("Rg_nm", "nm"), f("Rg_sd_nm", "nm"), f("filament_length_mean_nm", "nm"),
                  f("filament_length_sd_nm", "nm"), f("bound_linkers"), f("bound_motors"),
                  f("largest_cluster_fraction"), f("spanning_fraction"), f("tension_entropy_mean", "nats"),
                  f("mean_node_connectivity_mean"), f("graph_components_mean"), f("displacement_mean_nm", "nm"),
                  f("minimization_release_mean_kT", "kT"), f("eta_displacement"), f("eta_filament_median"),
                  i("stability_records"), f("unstable_fraction"), f("soft_fraction"), f("mean_ipr_stable_mean"),
                  f("geometric_mean_stable_mean", "pN/nm"), f("mean_spacing_ratio_mean"), f("components_mean"),
                  f("lambda_p_median", "pN/nm"), f("spacing_histogram_max"), f("mean_ipr_stable_late"),
                  f("geometric_mean_stable_late", "pN/nm"), f("unstable_fraction_late")};
  runs.arrays = {f("ccdf_neg_x", "kT"), f("ccdf_neg_p"), f("ccdf_pos_x", "kT"), f("ccdf_pos_p"),
                 f("weibull_neg_ln_u"), f("weibull_neg_q"), f("weibull_pos_ln_u"), f("weibull_pos_q"),
                 f("psd_frequency", "Hz"), f("psd_density", "kT^2/Hz"), Column{"semivariogram_lag", ColumnType::Int64, "cycles"},
                 f("semivariogram_gamma", "kT^2"),
                 f("u_t", "s"), f("u_kT", "kT"),
                 f("snapshot_t", "s"), f("snapshot_rg_nm", "nm"), f("snapshot_length_mean_nm", "nm"),
                 f("snapshot_largest_cluster"), f("eta_filament")};
  for (const char* c : kStatsCorrelateColumns) {
    for (const char* k : analysis::kCategoryNames) runs.arrays.push_back(f(("corr_" + std::string(c) + "_" + k).c_str()));
    runs.arrays.push_back(f(("corr_" + std::string(c) + "_p").c_str()));
    runs.arrays.push_back(Column{"corr_" + std::string(c) + "_cycles", ColumnType::Int64, ""});
  }
  for (const char* k : analysis::kCategoryNames) {
    runs.arrays.push_back(f(("rank_size_" + std::string(k) + "_mean").c_str(), "nm"));
    runs.arrays.push_back(f(("rank_size_" + std::string(k) + "_sd").c_str(), "nm"));
  }
  for (const auto& c : {f("stab_t", "s"), f("stab_mean_ipr"), f("stab_geometric_mean", "pN/nm"), f("stab_unstable_fraction"),
                        f("stab_spacing_ratio"), f("stab_components"), f("stab_graph_components"),
                        f("kde_du_kT", "kT"), f("kde_log10_lambda_p"), f("kde_density"),
                        f("qss_eigenvalues", "pN/nm"), f("qss_ipr"), f("spacing_histogram_early"),
                        f("spacing_histogram_late")})
    runs.arrays.push_back(c);
  return {{runs}};
}

}  // namespace cytoquake::io
