// `cytoquake stats`: the statistics of the energy increments of one or several runs (section 1
// of the reference study's "Statistics of dU"; analysis/energy_statistics.hpp), as a readable
// report or one JSON object.
#include <algorithm>
#include <array>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <random>
#include <set>
#include <sstream>
#include <stdexcept>

#include "analysis/energy_statistics.hpp"
#include "analysis/sample_moments.hpp"
#include "apps/stats_run_measures.hpp"
#include "apps/command_support.hpp"
#include "apps/commands.hpp"
#include "apps/usage_error.hpp"
#include "cytoquake/version.hpp"
#include "io/format_error.hpp"
#include "io/record_fields.hpp"
#include "io/run_file.hpp"
#include "io/atomic_file.hpp"
#include "io/stats_report.hpp"
#include "io/text_series.hpp"
#include "io/trajectory.hpp"

namespace cytoquake::app {

namespace {

using nlohmann::json;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

json interval(const analysis::Interval& i) { return json::array({i.lo, i.hi}); }

// The keys of one run's report (NaN becomes null in the JSON text).
json report_json(const analysis::EnergyStatistics& e) {
  return json{{"cycles", e.cycles},
              {"U_mean_kT", e.u_mean_kT},
              {"U_drift_kT_per_1000s", 1000.0 * e.drift.slope},
              {"U_drift_se_kT_per_1000s", 1000.0 * e.drift.slope_se},
              {"n_release", e.release.count},
              {"n_gain", e.gain.count},
              {"mean_neg_kT", e.release.mean},
              {"mean_pos_kT", e.gain.mean},
              {"eta_neg", e.release.eta},
              {"eta_pos", e.gain.eta},
              {"eta_neg_ci", interval(e.release.eta_ci)},
              {"eta_pos_ci", interval(e.gain.eta_ci)},
              {"sigma_neg_kT", e.release.sigma},
              {"sigma_pos_kT", e.gain.sigma},
              {"k_neg", e.release.lsq.k},
              {"k_pos", e.gain.lsq.k},
              {"lambda_neg_kT", e.release.lsq.lambda},
              {"lambda_pos_kT", e.gain.lsq.lambda},
              {"k_neg_mle", e.release.mle.k},
              {"k_pos_mle", e.gain.mle.k},
              {"k_neg_mle_ci", interval(e.release.k_mle_ci)},
              {"k_pos_mle_ci", interval(e.gain.k_mle_ci)},
              {"lambda_neg_mle_kT", e.release.mle.lambda},
              {"lambda_pos_mle_kT", e.gain.mle.lambda},
              {"weibull_plot_slope_neg", e.release.weibull_line.slope},
              {"weibull_plot_slope_pos", e.gain.weibull_line.slope},
              {"max_release_kT", e.release.ccdf.empty() ? kNaN : e.release.ccdf.back().x},
              {"max_gain_kT", e.gain.ccdf.empty() ? kNaN : e.gain.ccdf.back().x},
              {"n_release_gt_threshold", e.release.beyond_threshold},
              {"n_accum_gt_threshold", e.gain.beyond_threshold},
              {"beta", e.psd.exponent},
              {"beta_fit_hz", json::array({e.psd.x_min, e.psd.x_max})},
              {"H_a", e.hausdorff.exponent},
              {"H_a_fit_lags", json::array({e.hausdorff.x_min, e.hausdorff.x_max})},
              {"notes", e.notes}};
}

json correlate_json(const analysis::CorrelateReport& c) {
  json j{{"categories", analysis::kCategoryNames}};
  json n = json::array(), cycles = json::array(), median = json::array(), mean = json::array(), q1 = json::array(),
       q3 = json::array(), p = json::array(), stars = json::array();
  for (std::size_t a = 0; a < analysis::kNumCategories; ++a) {
    n.push_back(c.summary[a].n);
    cycles.push_back(c.cycles[a]);
    median.push_back(c.summary[a].median);
    mean.push_back(c.summary[a].mean);
    q1.push_back(c.summary[a].q1);
    q3.push_back(c.summary[a].q3);
    json prow = json::array(), srow = json::array();
    for (std::size_t b = 0; b < analysis::kNumCategories; ++b) {
      prow.push_back(c.tests[a][b].p);
      srow.push_back(a == b ? "" : analysis::significance_stars(c.tests[a][b].p));
    }
    p.push_back(prow);
    stars.push_back(srow);
  }
  j["n"] = n;
  j["cycles"] = cycles;
  j["median"] = median;
  j["mean"] = mean;
  j["q1"] = q1;
  j["q3"] = q3;
  j["p_value"] = p;
  j["stars"] = stars;
  j["undefined"] = c.undefined;
  return j;
}

// The run-file measures beyond dU: numbers at the top level (so that several runs get their
// mean and sd), the correlates as an object by column.
void add_measures_json(json& j, const RunMeasures& m) {
  j["snapshots_analysed"] = m.snapshots;
  j["Rg_nm"] = m.rg_mean_nm;
  j["Rg_sd_nm"] = m.rg_sd_nm;
  j["filament_length_mean_nm"] = m.filament_length_mean_nm;
  j["filament_length_sd_nm"] = m.filament_length_sd_nm;
  j["bound_linkers"] = m.linkers_mean;
  j["bound_motors"] = m.motors_mean;
  j["largest_cluster_fraction"] = m.largest_cluster_fraction;
  j["spanning_fraction"] = m.spanning_fraction;
  j["tension_entropy_mean"] = m.tension_entropy_mean;
  j["mean_node_connectivity_mean"] = m.mean_node_connectivity_mean;
  j["graph_components_mean"] = m.graph_components_mean;
  j["displacement_mean_nm"] = m.displacement_mean_nm;
  j["minimization_release_mean_kT"] = m.minimization_release_mean_kT;
  j["eta_displacement"] = m.eta_displacement;
  j["eta_filament_median"] = m.eta_filament_median;
  j["eta_filament"] = m.eta_filament;
  j["stability_records"] = m.stability_records;
  j["unstable_fraction"] = m.unstable_fraction;
  j["soft_fraction"] = m.soft_fraction;
  j["mean_ipr_stable_mean"] = m.mean_ipr_stable_mean;
  j["geometric_mean_stable_mean"] = m.geometric_mean_stable_mean;
  j["mean_spacing_ratio_mean"] = m.mean_spacing_ratio_mean;
  j["components_mean"] = m.components_mean;
  j["lambda_p_median"] = m.lambda_p_median;
  j["mean_ipr_stable_late"] = m.mean_ipr_stable_late;
  j["geometric_mean_stable_late"] = m.geometric_mean_stable_late;
  j["unstable_fraction_late"] = m.unstable_fraction_late;
  json corr = json::object();
  for (const auto& [name, c] : m.correlates) corr[name] = correlate_json(c);
  j["correlates"] = corr;
  for (const auto& n : m.notes) j["notes"].push_back(n);
}

void print_measures(std::ostream& os, const RunMeasures& m, const analysis::CorrelateOptions& co) {
  os << "  structure over " << m.snapshots << " snapshots: Rg " << fixed(m.rg_mean_nm, 1) << " +- "
     << fixed(m.rg_sd_nm, 1) << " nm, filament length " << fixed(m.filament_length_mean_nm / 1000.0, 3) << " +- "
     << fixed(m.filament_length_sd_nm / 1000.0, 3) << " um, bound linkers " << fixed(m.linkers_mean, 1)
     << ", motors " << fixed(m.motors_mean, 1) << ", largest cluster " << fixed(m.largest_cluster_fraction, 3)
     << " of the filaments, spanning the box in " << fixed(m.spanning_fraction, 3) << " of the snapshots\n";
  os << "  per cycle: displacement " << fixed(m.displacement_mean_nm, 1) << " nm (eta " << fixed(m.eta_displacement, 2)
     << "; median eta_f of single filaments " << fixed(m.eta_filament_median, 2) << "), tension entropy "
     << fixed(m.tension_entropy_mean, 3) << " nats, mean node connectivity " << fixed(m.mean_node_connectivity_mean, 3)
     << ", filament-graph components " << fixed(m.graph_components_mean, 1) << ", released by the minimisation "
     << fixed(m.minimization_release_mean_kT, 1) << " kT\n";
  if (!m.correlates.empty()) {
    os << "  categories (T = " << fixed(co.threshold_kT, 0) << " kT; middle ones drawn down to " << co.subsample
       << "): median [n] per release | small_release | small_gain | gain; rank-sum stars r-sr r-sg r-g sr-sg sr-g sg-g\n";
    for (const char* name : kCorrelateColumns) {
      const auto it = m.correlates.find(name);
      if (it == m.correlates.end()) continue;
      const auto& c = it->second;
      os << "    " << std::left << std::setw(20) << name << std::right;
      for (std::size_t a = 0; a < analysis::kNumCategories; ++a)
        os << " " << std::setw(9) << or_na(c.summary[a].median) << " [" << c.summary[a].n << "]";
      os << "  ";
      for (std::size_t a = 0; a < analysis::kNumCategories; ++a)
        for (std::size_t b = a + 1; b < analysis::kNumCategories; ++b)
          os << " " << analysis::significance_stars(c.tests[a][b].p);
      os << "\n";
    }
  }
  if (m.stability_records > 0)
    os << "  stability over " << m.stability_records << " records: unstable " << fixed(100.0 * m.unstable_fraction, 2)
       << "% of the modes, soft " << fixed(100.0 * m.soft_fraction, 1) << "%, mean IPR of the stable modes "
       << fixed(m.mean_ipr_stable_mean, 2) << ", geometric mean " << or_na(m.geometric_mean_stable_mean)
       << " pN/nm, mean spacing ratio " << or_na(m.mean_spacing_ratio_mean) << ", Hessian components "
       << fixed(m.components_mean, 1) << ", median lambda_P " << or_na(m.lambda_p_median)
       << " pN/nm; over the last 500 s: unstable " << fixed(100.0 * m.unstable_fraction_late, 2)
       << "%, mean IPR " << fixed(m.mean_ipr_stable_late, 2) << ", geometric mean "
       << or_na(m.geometric_mean_stable_late) << " pN/nm\n";
}

void print_report(std::ostream& os, const std::string& file, const analysis::EnergyStatistics& e) {
  os << file << ": " << e.cycles << " increments, mean U " << fixed(e.u_mean_kT, 1) << " kT, drift "
     << fixed(1000.0 * e.drift.slope, 0) << " +- " << fixed(1000.0 * e.drift.slope_se, 0) << " kT per 1000 s (over "
     << e.drift.windows << " window means)\n";
  auto tail = [&](const char* name, const analysis::TailReport& t) {
    os << "  " << name << ": n " << t.count << ", mean " << fixed(t.mean, 3) << " kT, eta " << fixed(t.eta, 3) << " ["
       << fixed(t.eta_ci.lo, 3) << ", " << fixed(t.eta_ci.hi, 3) << "], half-normal sigma " << fixed(t.sigma, 3)
       << " kT\n      Weibull (study's LSQ on ln P) k " << fixed(t.lsq.k, 3) << ", lambda " << fixed(t.lsq.lambda, 3)
       << " kT; MLE k " << fixed(t.mle.k, 3) << " [" << fixed(t.k_mle_ci.lo, 3) << ", " << fixed(t.k_mle_ci.hi, 3)
       << "], lambda " << fixed(t.mle.lambda, 3) << " kT; Weibull-plot slope " << fixed(t.weibull_line.slope, 3)
       << "; beyond the threshold " << t.beyond_threshold << "\n";
  };
  tail("releases |dU-|", e.release);
  tail("gains dU+", e.gain);
  os << "  U(t): PSD exponent beta " << fixed(e.psd.exponent, 3) << " (Welch, " << fixed(e.psd.x_min, 4) << " to "
     << fixed(e.psd.x_max, 3) << " Hz), Hausdorff H_a " << fixed(e.hausdorff.exponent, 3) << " (lags "
     << fixed(e.hausdorff.x_min, 0) << " to " << fixed(e.hausdorff.x_max, 0) << " cycles); 2 H_a + 1 = "
     << fixed(2.0 * e.hausdorff.exponent + 1.0, 3) << "\n";
  for (const auto& n : e.notes) os << "  note: " << n << "\n";
}

// One record of the report's /runs table: the JSON report's numbers and the curves.
io::Record report_record(const analysis::EnergyStatistics& e, std::size_t input, const RunMeasures* m) {
  static const io::TrajectorySchema schema = io::stats_report_schema();
  io::RecordBuilder b(schema.table(io::kStatsRunsTable));
  b.i64("input", static_cast<std::int64_t>(input))
      .i64("cycles", static_cast<std::int64_t>(e.cycles))
      .i64("n_release", static_cast<std::int64_t>(e.release.count))
      .i64("n_gain", static_cast<std::int64_t>(e.gain.count))
      .i64("n_release_gt_threshold", static_cast<std::int64_t>(e.release.beyond_threshold))
      .i64("n_accum_gt_threshold", static_cast<std::int64_t>(e.gain.beyond_threshold))
      .f64("beta", e.psd.exponent)
      .f64("H_a", e.hausdorff.exponent)
      .f64("U_mean_kT", e.u_mean_kT)
      .f64("U_drift_kT_per_1000s", 1000.0 * e.drift.slope)
      .f64("U_drift_se_kT_per_1000s", 1000.0 * e.drift.slope_se);
  for (const auto& [sign, t] : {std::pair{"neg", &e.release}, std::pair{"pos", &e.gain}}) {
    const std::string s = sign;
    b.f64("mean_" + s + "_kT", t->mean)
        .f64("eta_" + s, t->eta)
        .f64("eta_" + s + "_lo", t->eta_ci.lo)
        .f64("eta_" + s + "_hi", t->eta_ci.hi)
        .f64("sigma_" + s + "_kT", t->sigma)
        .f64("k_" + s, t->lsq.k)
        .f64("lambda_" + s + "_kT", t->lsq.lambda)
        .f64("k_" + s + "_mle", t->mle.k)
        .f64("k_" + s + "_mle_lo", t->k_mle_ci.lo)
        .f64("k_" + s + "_mle_hi", t->k_mle_ci.hi)
        .f64("lambda_" + s + "_mle_kT", t->mle.lambda)
        .f64("weibull_plot_slope_" + s, t->weibull_line.slope);
    std::vector<double> x, p;
    for (const auto& c : t->ccdf) x.push_back(c.x), p.push_back(c.p);
    b.f64_array("ccdf_" + s + "_x", x).f64_array("ccdf_" + s + "_p", p);
    b.f64_array("weibull_" + s + "_ln_u", t->weibull_ln_u).f64_array("weibull_" + s + "_q", t->weibull_q);
  }
  std::vector<std::int64_t> lags(e.variogram.lag.begin(), e.variogram.lag.end());
  b.f64_array("psd_frequency", e.spectrum.frequency)
      .f64_array("psd_density", e.spectrum.density)
      .i64_array("semivariogram_lag", lags)
      .f64_array("semivariogram_gamma", e.variogram.gamma);
  // The run-file measures; a text series has none (NaN, empty curves).
  static const RunMeasures none;
  const RunMeasures& r = m ? *m : none;
  b.i64("snapshots_analysed", static_cast<std::int64_t>(r.snapshots))
      .f64("Rg_nm", r.rg_mean_nm)
      .f64("Rg_sd_nm", r.rg_sd_nm)
      .f64("filament_length_mean_nm", r.filament_length_mean_nm)
      .f64("filament_length_sd_nm", r.filament_length_sd_nm)
      .f64("bound_linkers", r.linkers_mean)
      .f64("bound_motors", r.motors_mean)
      .f64("largest_cluster_fraction", r.largest_cluster_fraction)
      .f64("spanning_fraction", r.spanning_fraction)
      .f64("tension_entropy_mean", r.tension_entropy_mean)
      .f64("mean_node_connectivity_mean", r.mean_node_connectivity_mean)
      .f64("graph_components_mean", r.graph_components_mean)
      .f64("displacement_mean_nm", r.displacement_mean_nm)
      .f64("minimization_release_mean_kT", r.minimization_release_mean_kT)
      .f64("eta_displacement", r.eta_displacement)
      .f64("eta_filament_median", r.eta_filament_median)
      .i64("stability_records", static_cast<std::int64_t>(r.stability_records))
      .f64("unstable_fraction", r.unstable_fraction)
      .f64("soft_fraction", r.soft_fraction)
      .f64("mean_ipr_stable_mean", r.mean_ipr_stable_mean)
      .f64("geometric_mean_stable_mean", r.geometric_mean_stable_mean)
      .f64("mean_spacing_ratio_mean", r.mean_spacing_ratio_mean)
      .f64("components_mean", r.components_mean)
      .f64("lambda_p_median", r.lambda_p_median)
      .f64("spacing_histogram_max", r.spacing_histogram_max)
      .f64("mean_ipr_stable_late", r.mean_ipr_stable_late)
      .f64("geometric_mean_stable_late", r.geometric_mean_stable_late)
      .f64("unstable_fraction_late", r.unstable_fraction_late)
      .f64_array("u_t", r.u_t)
      .f64_array("u_kT", r.u_kT)
      .f64_array("snapshot_t", r.snapshot_t)
      .f64_array("snapshot_rg_nm", r.snapshot_rg_nm)
      .f64_array("snapshot_length_mean_nm", r.snapshot_length_mean_nm)
      .f64_array("snapshot_largest_cluster", r.snapshot_largest_cluster)
      .f64_array("eta_filament", r.eta_filament);
  for (const char* name : kCorrelateColumns) {
    const auto it = r.correlates.find(name);
    std::vector<double> p;
    std::vector<std::int64_t> cycles;
    for (std::size_t a = 0; a < analysis::kNumCategories; ++a) {
      b.f64_array("corr_" + std::string(name) + "_" + analysis::kCategoryNames[a],
                  it == r.correlates.end() ? std::vector<double>{} : it->second.values[a]);
      if (it == r.correlates.end()) continue;
      cycles.push_back(static_cast<std::int64_t>(it->second.cycles[a]));
      for (std::size_t c = 0; c < analysis::kNumCategories; ++c) p.push_back(it->second.tests[a][c].p);
    }
    b.f64_array("corr_" + std::string(name) + "_p", p).i64_array("corr_" + std::string(name) + "_cycles", cycles);
  }
  for (std::size_t a = 0; a < analysis::kNumCategories; ++a) {
    const std::string k = analysis::kCategoryNames[a];
    b.f64_array("rank_size_" + k + "_mean", r.rank_size[a].mean).f64_array("rank_size_" + k + "_sd", r.rank_size[a].sd);
  }
  const auto& g = r.du_lambda_p_density;
  b.f64_array("stab_t", r.stab_t)
      .f64_array("stab_mean_ipr", r.stab_mean_ipr)
      .f64_array("stab_geometric_mean", r.stab_geometric_mean)
      .f64_array("stab_unstable_fraction", r.stab_unstable_fraction)
      .f64_array("stab_spacing_ratio", r.stab_spacing_ratio)
      .f64_array("stab_components", r.stab_components)
      .f64_array("stab_graph_components", r.stab_graph_components)
      .f64_array("kde_du_kT", g.x)
      .f64_array("kde_log10_lambda_p", g.y)
      .f64_array("kde_density", g.density)
      .f64_array("qss_eigenvalues", r.qss_eigenvalues)
      .f64_array("qss_ipr", r.qss_ipr)
      .f64_array("spacing_histogram_early", r.spacing_histogram_early)
      .f64_array("spacing_histogram_late", r.spacing_histogram_late);
  return b.build();
}

// Writes the report; an output that could not be completed is removed.
void write_report(const std::string& path, bool force, const nlohmann::json& provenance,
                  const std::vector<io::Record>& records) {
  try {
    io::write_complete_trajectory(path, io::stats_report_schema(),
                                  io::Attributes{{"provenance", provenance.dump()},
                                                 {"report_version", io::kStatsReportVersion},
                                                 {"program_version", std::string("cytoquake ") + kVersion}},
                                  {records}, force);
  } catch (const std::exception& e) {
    throw std::runtime_error(std::string(e.what()) + " (no report was written)");
  }
}

struct RunStatistics {
  analysis::EnergyStatistics stats;
  std::optional<RunMeasures> measures;  ///< run files only
  double end_time = kNaN;
};

// stability_file: the run's /stability records from a `modes --out` file (empty: its own).
RunStatistics run_statistics(const std::string& file, const analysis::EnergyStatisticsOptions& opt,
                             const analysis::CorrelateOptions& correlate, const std::string& stability_file = "") {
  io::TrajectoryReader r(file);
  if (!r.has_attribute("config_toml"))
    throw io::FormatError(file + ": not a run file (it has no config_toml attribute; stats reads the files "
                                 "`cytoquake simulate` writes, or a text series with --series)");
  const io::Config cfg = io::read_run_config(r);
  if (!r.has_column(io::kCyclesTable, "dU"))
    throw io::FormatError(file + ": has no /cycles/dU column (not a run file)");
  const auto t = r.column(io::kCyclesTable, "t");
  const auto U = r.column(io::kCyclesTable, "U");
  const auto dU = r.column(io::kCyclesTable, "dU");
  RunStatistics out;
  out.end_time = t.empty() ? 0.0 : t.back();
  out.stats = analysis::energy_statistics(t, U, dU, cfg.mechanics.kT, cfg.run.dt, opt);
  if (out.stats.cycles == 0) {
    std::ostringstream w;
    w << file << ": no cycle ends in the window [" << opt.window.start << ", " << opt.window.until
      << ") s (the run ends at t = " << out.end_time << " s; --qss-start and --until choose the window)";
    throw io::FormatError(w.str());
  }
  std::optional<io::TrajectoryReader> records;
  if (!stability_file.empty()) {
    records.emplace(stability_file);
    if (!records->has_table(io::kStabilityTable) || records->rows(io::kStabilityTable) == 0)
      throw io::FormatError(stability_file + ": has no /stability records (--stability takes the --out file of "
                                             "`cytoquake modes " + file + " --snapshot ...`)");
  }
  out.measures = run_measures(r, cfg, {opt.window, correlate}, records ? &*records : nullptr);
  return out;
}

// A text series of U: the increment of sample i (i >= 1) is U_i - U_(i-1) at t_i; t_i is
// the time column or i dt. The PSD assumes samples every dt.
RunStatistics series_statistics(const StatsOptions& o, const analysis::EnergyStatisticsOptions& opt) {
  const io::TextSeries s = io::read_text_series(
      o.series, static_cast<std::size_t>(o.column),
      o.time_column ? std::optional<std::size_t>(static_cast<std::size_t>(*o.time_column)) : std::nullopt);
  const std::size_t n = s.value.size();
  std::vector<double> t, U, dU;
  for (std::size_t i = 1; i < n; ++i) {
    t.push_back(o.time_column ? s.time[i] : static_cast<double>(i) * o.dt);
    U.push_back(s.value[i]);
    dU.push_back(s.value[i] - s.value[i - 1]);
  }
  for (std::size_t i = 1; i < t.size(); ++i)
    if (t[i] < t[i - 1])
      throw io::FormatError(o.series + ": the time column decreases at data line " + std::to_string(i + 2));
  // The unit: pN nm values are divided by k_B T = 4.1 pN nm; kT values are taken as they are.
  const double kT = o.units == "kT" ? 1.0 : sim::MechanicsParams{}.kT;
  RunStatistics out;
  out.end_time = t.empty() ? 0.0 : t.back();
  out.stats = analysis::energy_statistics(t, U, dU, kT, o.dt, opt);
  if (out.stats.cycles == 0) {
    std::ostringstream w;
    w << o.series << ": no sample lies in the window [" << opt.window.start << ", " << opt.window.until
      << ") s (the series ends at t = " << out.end_time << " s; --qss-start and --until choose the window)";
    throw io::FormatError(w.str());
  }
  return out;
}

// Several runs together: each run's report (an entry that cannot be computed is null with its
// reason, and a run that cannot be analysed is listed with its error), the mean and sample sd
// over the runs of every numeric key (null where no run has a number), and the runs' samples
// pooled and fitted as one (the study's pooled CCDFs). `first_input` numbers the report records.
struct Ensemble {
  json runs = json::array(), mean = json::object(), sd = json::object(), pooled = json::object();
  /// The Hessian measures over time, mean and sample sd over the runs at every record time
  /// (the runs of a setting analyse the same cycles): t, mean IPR and geometric mean of the
  /// stable modes, unstable fraction, and how many runs have a record there.
  json trajectory = json::object();
  std::vector<io::Record> records;
  std::size_t analysed = 0;
  std::vector<double> pooled_release, pooled_gain;
};

Ensemble ensemble(const std::vector<std::string>& files, std::size_t first_input,
                  const analysis::EnergyStatisticsOptions& opt, const analysis::CorrelateOptions& correlate,
                  std::uint64_t seed, bool print, const std::vector<std::string>& stability = {}) {
  Ensemble e;
  std::vector<json> ok;
  std::map<double, std::array<std::vector<double>, 3>> at_time;  // t -> ipr, gm, unstable over runs
  for (std::size_t k = 0; k < files.size(); ++k) {
    const std::string& file = files[k];
    try {
      const RunStatistics r = run_statistics(file, opt, correlate, stability.empty() ? "" : stability[k]);
      for (std::size_t q = 0; q < r.measures->stab_t.size(); ++q) {
        auto& v = at_time[r.measures->stab_t[q]];
        v[0].push_back(r.measures->stab_mean_ipr[q]);
        v[1].push_back(r.measures->stab_geometric_mean[q]);
        v[2].push_back(r.measures->stab_unstable_fraction[q]);
      }
      for (const auto& c : r.stats.release.ccdf) e.pooled_release.push_back(c.x);
      for (const auto& c : r.stats.gain.ccdf) e.pooled_gain.push_back(c.x);
      e.records.push_back(report_record(r.stats, first_input + k, &*r.measures));
      json j = report_json(r.stats);
      add_measures_json(j, *r.measures);
      j["file"] = file;
      e.runs.push_back(j);
      ok.push_back(j);
      if (print) {
        print_report(std::cout, file, r.stats);
        print_measures(std::cout, *r.measures, correlate);
      }
    } catch (const std::exception& err) {
      e.runs.push_back(json{{"file", file}, {"error", err.what()}});
      if (print) std::cout << file << ": not analysed: " << err.what() << "\n";
    }
  }
  e.analysed = ok.size();
  json t = json::array(), count = json::array();
  std::array<json, 3> mean_of, sd_of;
  for (auto& a : mean_of) a = json::array();
  for (auto& a : sd_of) a = json::array();
  for (const auto& [time, v] : at_time) {
    t.push_back(time);
    count.push_back(v[0].size());
    for (std::size_t c = 0; c < 3; ++c) {
      const analysis::MeanSd ms = analysis::mean_sd(v[c]);
      mean_of[c].push_back(ms.mean);
      sd_of[c].push_back(ms.sd);
    }
  }
  e.trajectory = json{{"t", t},
                      {"runs", count},
                      {"mean_ipr_stable", mean_of[0]},
                      {"mean_ipr_stable_sd", sd_of[0]},
                      {"geometric_mean_stable", mean_of[1]},
                      {"geometric_mean_stable_sd", sd_of[1]},
                      {"unstable_fraction", mean_of[2]},
                      {"unstable_fraction_sd", sd_of[2]}};
  if (!ok.empty())
    for (const auto& [key, value] : ok.front().items()) {
      if (!value.is_number()) continue;
      std::vector<double> v;
      for (const auto& j : ok)
        if (j[key].is_number() && std::isfinite(j[key].get<double>())) v.push_back(j[key].get<double>());
      const analysis::MeanSd ms = analysis::mean_sd(v);
      e.mean[key] = ms.mean;
      e.sd[key] = ms.sd;
    }
  std::mt19937_64 rng(seed);
  std::vector<std::string> pooled_notes;
  const analysis::TailReport pr = analysis::tail_report(e.pooled_release, opt, rng, "pooled releases", pooled_notes);
  const analysis::TailReport pg = analysis::tail_report(e.pooled_gain, opt, rng, "pooled gains", pooled_notes);
  for (const auto& [sign, t] : {std::pair{"neg", &pr}, std::pair{"pos", &pg}}) {
    const std::string sg = sign;
    e.pooled["n_" + std::string(sg == "neg" ? "release" : "gain")] = t->count;
    e.pooled["eta_" + sg] = t->eta;
    e.pooled["eta_" + sg + "_ci"] = interval(t->eta_ci);
    e.pooled["sigma_" + sg + "_kT"] = t->sigma;
    e.pooled["k_" + sg] = t->lsq.k;
    e.pooled["lambda_" + sg + "_kT"] = t->lsq.lambda;
    e.pooled["k_" + sg + "_mle"] = t->mle.k;
    e.pooled["k_" + sg + "_mle_ci"] = interval(t->k_mle_ci);
    e.pooled["lambda_" + sg + "_mle_kT"] = t->mle.lambda;
  }
  e.pooled["n_release_gt_threshold"] = pr.beyond_threshold;
  e.pooled["n_accum_gt_threshold"] = pg.beyond_threshold;
  e.pooled["notes"] = pooled_notes;
  return e;
}

void print_ensemble(std::ostream& os, const Ensemble& e) {
  if (e.analysed < 2) return;
  auto num = [](const json& j, const char* key) { return j.contains(key) && j[key].is_number() ? j[key].get<double>() : kNaN; };
  os << "over " << e.analysed << " runs (mean +- sd):";
  for (const char* key : {"eta_neg", "eta_pos", "k_neg", "k_pos", "k_neg_mle", "k_pos_mle", "beta", "H_a"})
    os << " " << key << " " << fixed(num(e.mean, key), 3) << " +- " << fixed(num(e.sd, key), 3) << ";";
  const json& p = e.pooled;
  auto ci = [&](const char* key, int side) {
    return p[key].is_array() && p[key][side].is_number() ? p[key][side].get<double>() : kNaN;
  };
  os << "\npooled (" << p["n_release"] << " releases, " << p["n_gain"] << " gains): eta_neg " << fixed(num(p, "eta_neg"), 3)
     << ", eta_pos " << fixed(num(p, "eta_pos"), 3) << ", k_neg " << fixed(num(p, "k_neg"), 3) << ", k_pos "
     << fixed(num(p, "k_pos"), 3) << ", k_neg_mle " << fixed(num(p, "k_neg_mle"), 3) << " ["
     << fixed(ci("k_neg_mle_ci", 0), 3) << ", " << fixed(ci("k_neg_mle_ci", 1), 3) << "], k_pos_mle "
     << fixed(num(p, "k_pos_mle"), 3) << " [" << fixed(ci("k_pos_mle_ci", 0), 3) << ", "
     << fixed(ci("k_pos_mle_ci", 1), 3) << "]\n";
}

}  // namespace

// `stats --campaign DIR`: the finished runs of every setting of a campaign (a group's
// condition with its swept values: the runs that differ only in their seed) as an ensemble.
int campaign_stats(const StatsOptions& o, analysis::EnergyStatisticsOptions opt,
                   const analysis::CorrelateOptions& correlate, json provenance) {
  const std::string index = o.campaign + "/campaign.json";
  json c;
  try {
    c = json::parse(io::read_file(index));
  } catch (const std::exception& e) {
    throw io::FormatError(index + ": not a campaign folder's summary (" + e.what() + ")");
  }
  struct Setting {
    std::string name;
    json first;
    std::vector<std::string> files;
    json unfinished = json::array();
  };
  std::vector<Setting> settings;
  try {
    for (const auto& r : c.at("runs")) {
      const std::string name = r.at("setting");
      auto it = std::find_if(settings.begin(), settings.end(), [&](const Setting& s) { return s.name == name; });
      if (it == settings.end()) it = settings.insert(settings.end(), Setting{name, r, {}, json::array()});
      if (r.at("state") == "finished")
        it->files.push_back(r.at("file"));
      else
        it->unfinished.push_back(json{{"file", r.at("file")}, {"error", "not finished (" + r.at("state").get<std::string>() + ")"}});
    }
  } catch (const json::exception& e) {
    throw io::FormatError(index + ": " + e.what());
  }
  // The parameters that tell the settings apart (the grid's concentrations, the box sizes, the
  // controls' F_T and dt): every key whose value differs between the settings' run files.
  std::vector<std::map<std::string, double>> values(settings.size());
  for (std::size_t k = 0; k < settings.size(); ++k) {
    std::vector<std::string> files = settings[k].files;
    for (const auto& u : settings[k].unfinished) files.push_back(u["file"]);
    for (const auto& f : files) {
      try {
        io::TrajectoryReader r(f);
        const io::Config cfg = io::read_run_config(r);
        for (const auto& [key, v] : io::numeric_parameters(cfg))
          if (key != "run.seed" && key != "run.duration" && key != "run.flush_interval") values[k][key] = v;
        break;
      } catch (const std::exception&) {
        // a run without a readable file yet: the setting's next run tells
      }
    }
  }
  // Settings without a readable file yet (a campaign in progress) take no part: compared with
  // an empty setting, every key would look varying.
  std::set<std::string> varying;
  const auto known = std::find_if(values.begin(), values.end(), [](const auto& m) { return !m.empty(); });
  if (known != values.end())
    for (const auto& m : values) {
      if (m.empty()) continue;
      for (const auto& [key, v] : m)
        if (!known->count(key) || known->at(key) != v) varying.insert(key);
      for (const auto& [key, v] : *known)
        if (!m.count(key)) varying.insert(key);
    }
  json out = json::array(), inputs = json::array(), setting_inputs = json::array();
  std::vector<io::Record> records;
  bool failures = false;
  for (const Setting& s : settings) {
    analysis::EnergyStatisticsOptions so = opt;
    if (!o.qss_start_given && s.first["qss_start_s"].is_number()) so.window.start = s.first["qss_start_s"].get<double>();
    const std::size_t si = static_cast<std::size_t>(&s - settings.data());
    // The windows' length in time steps; undefined (null) for a setting with no finished run.
    json coarse = so.coarse;
    if (o.coarse_seconds) {
      // The SI's collapse test: increments summed over the same time at every dt.
      if (!values[si].count("run.dt")) {
        if (!s.files.empty())
          throw io::FormatError(o.campaign + ": setting " + s.name + " has no readable run file to take its dt from");
        coarse = nullptr;  // a setting of a campaign in progress without a readable file takes no part
      } else {
        const double dt = values[si].at("run.dt"), m = *o.coarse_seconds / dt;
        if (std::abs(m - std::round(m)) > 1e-9 * m || std::round(m) < 1)
          throw UsageError("--coarse-seconds " + fixed(*o.coarse_seconds, 6) + " is not a whole number of time steps of " +
                           s.name + " (dt = " + fixed(dt, 6) + " s)");
        so.coarse = static_cast<std::size_t>(std::round(m));
        coarse = so.coarse;
      }
    }
    if (!o.as_json) std::cout << "== " << s.name << ": " << s.files.size() << " finished runs, window from "
                              << so.window.start << " s\n";
    const Ensemble e = ensemble(s.files, records.size(), so, correlate, o.seed, false);
    json ids = json::array();
    for (std::size_t k = 0; k < s.files.size(); ++k) ids.push_back(inputs.size() + k);
    for (const auto& f : s.files) inputs.push_back(f);
    records.insert(records.end(), e.records.begin(), e.records.end());
    failures = failures || e.analysed < s.files.size();
    json runs = e.runs;
    for (const auto& u : s.unfinished) runs.push_back(u);
    json parameters = json::object();
    for (const auto& key : varying)
      parameters[key] = values[si].count(key) ? json(values[si].at(key)) : json(nullptr);
    out.push_back(json{{"setting", s.name},
                       {"parameters", parameters},
                       {"group", s.first["group"]},
                       {"condition", s.first["condition"]},
                       {"overrides", s.first["overrides"]},
                       {"window_start_s", so.window.start},
                       {"coarse", coarse},
                       {"runs", runs},
                       {"analysed", e.analysed},
                       {"mean", e.mean},
                       {"sd", e.sd},
                       {"pooled", e.pooled},
                       {"trajectory", e.trajectory}});
    setting_inputs.push_back(json{{"setting", s.name},
                                  {"parameters", parameters},
                                  {"inputs", ids},
                                  {"window_start_s", so.window.start},
                                  {"coarse", coarse}});

    if (!o.as_json) {
      if (e.analysed == 1) std::cout << "one run: its numbers are the report's (stats RUN.h5)\n";
      print_ensemble(std::cout, e);
      for (const auto& r : runs)
        if (r.contains("error")) std::cout << "  " << r["file"].get<std::string>() << ": " << r["error"].get<std::string>() << "\n";
    }
  }
  provenance["inputs"] = inputs;
  provenance["campaign"] = o.campaign;
  provenance["settings"] = setting_inputs;
  provenance["coarse_seconds"] = o.coarse_seconds ? json(*o.coarse_seconds) : json(nullptr);
  if (!o.out.empty()) write_report(o.out, o.force, provenance, records);
  if (o.as_json) std::cout << json{{"campaign", o.campaign}, {"settings", out}, {"provenance", provenance}}.dump() << "\n";
  return failures ? kExitFailure : 0;
}

int cmd_stats(const StatsOptions& o) {
  if (!o.out.empty()) refuse_overwrite(o.out, o.force);
  analysis::EnergyStatisticsOptions opt;
  opt.window.start = o.qss_start;
  if (o.until) {
    if (!(*o.until > o.qss_start))
      throw UsageError("--until " + std::to_string(*o.until) + " must be after --qss-start " +
                       std::to_string(o.qss_start));
    opt.window.until = *o.until;
  }
  opt.threshold_kT = o.threshold;
  opt.coarse = static_cast<std::size_t>(o.coarse);
  opt.bootstrap_resamples = static_cast<int>(o.bootstrap);
  opt.seed = o.seed;
  const analysis::CorrelateOptions correlate{.threshold_kT = o.threshold,
                                             .subsample = static_cast<std::size_t>(o.subsample),
                                             .seed = o.seed};
  json provenance{{"program_version", std::string("cytoquake ") + kVersion},
                        {"inputs", o.series.empty() ? o.runs : std::vector<std::string>{o.series}},
                        {"window_s", json::array({opt.window.start, o.until ? json(*o.until) : json(nullptr)})},
                        {"threshold_kT", opt.threshold_kT},
                        {"coarse", opt.coarse},
                        {"bootstrap", opt.bootstrap_resamples},
                        {"seed", opt.seed},
                        {"subsample", correlate.subsample}};
  if (!o.stability.empty()) provenance["stability_inputs"] = o.stability;
  if (!o.series.empty())
    provenance["series"] = {{"column", o.column},
                            {"time_column", o.time_column ? json(*o.time_column) : json(nullptr)},
                            {"dt_s", o.dt},
                            {"units", o.units}};
  if (!o.campaign.empty()) return campaign_stats(o, opt, correlate, provenance);
  if (o.runs.size() == 1 || !o.series.empty()) {
    // One run or series: every failure is the command's error (exit 1), a tail too small to
    // fit included.
    const std::string file = o.series.empty() ? o.runs[0] : o.series;
    const RunStatistics r = o.series.empty()
                                ? run_statistics(file, opt, correlate, o.stability.empty() ? "" : o.stability[0])
                                : series_statistics(o, opt);
    for (const auto& n : r.stats.notes)
      if (n.find("fewer than") != std::string::npos)
        throw io::FormatError(file + ": " + n + " (a longer window, or --qss-start earlier)");
    const RunMeasures* m = r.measures ? &*r.measures : nullptr;
    if (!o.out.empty()) write_report(o.out, o.force, provenance, {report_record(r.stats, 0, m)});
    if (o.as_json) {
      json j = report_json(r.stats);
      if (m) add_measures_json(j, *m);
      j["file"] = file;
      j["provenance"] = provenance;
      std::cout << j.dump() << "\n";
    } else {
      print_report(std::cout, file, r.stats);
      if (m) print_measures(std::cout, *m, correlate);
    }
    return 0;
  }
  // Several runs.
  const Ensemble e = ensemble(o.runs, 0, opt, correlate, o.seed, !o.as_json, o.stability);
  if (!o.out.empty()) write_report(o.out, o.force, provenance, e.records);
  if (o.as_json)
    std::cout << json{{"runs", e.runs}, {"mean", e.mean}, {"sd", e.sd}, {"pooled", e.pooled}, {"provenance", provenance}}.dump()
              << "\n";
  else
    print_ensemble(std::cout, e);
  return e.analysed == o.runs.size() ? 0 : kExitFailure;
}

}  // namespace cytoquake::app
