#include "io/forecast_report.hpp"

namespace cytoquake::io {

TrajectorySchema forecast_report_schema() {
  auto f = [](const char* name, const char* unit = "") { return Column{name, ColumnType::Float64, unit}; };
  auto i = [](const char* name, const char* unit = "") { return Column{name, ColumnType::Int64, unit}; };
  TableSchema runs{kForecastRunsTable,
                   {i("input"), i("samples"), i("events"), i("spectral_columns"), i("varying_columns"),
                    f("explained_variance_total")},
                   {f("explained_variance"), i("sample_cycle"), f("sample_t", "s"), i("label")}};
  TableSchema evaluations{kForecastEvaluationsTable,
                          {i("repeat"), i("realisation"), i("train_samples"), i("test_samples"), i("test_events"),
                           i("balanced_samples"), f("roc_auc"), f("pr_auc_star")},
                          {f("roc_fpr"), f("roc_tpr"), f("roc_thresholds"), f("pr_recall"), f("pr_precision"),
                           f("pr_thresholds"), i("test_sample"), f("test_score")}};
  return {{runs, evaluations}};
}

}  // namespace cytoquake::io
