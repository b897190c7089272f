// `cytoquake stats`: the statistics of the energy increments of one or several runs (section 1
// of the reference study's "Statistics of dU"; analysis/energy_statistics.hpp), as a readable
// report or one JSON object.
#include <cmath>
#include <iomanip>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "analysis/energy_statistics.hpp"
#include "apps/command_support.hpp"
#include "apps/commands.hpp"
#include "apps/usage_error.hpp"
#include "cytoquake/version.hpp"
#include "io/format_error.hpp"
#include "io/record_fields.hpp"
#include "io/run_file.hpp"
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
              {"n_release_gt_threshold", e.release.beyond_threshold},
              {"n_accum_gt_threshold", e.gain.beyond_threshold},
              {"beta", e.psd.exponent},
              {"beta_fit_hz", json::array({e.psd.x_min, e.psd.x_max})},
              {"H_a", e.hausdorff.exponent},
              {"H_a_fit_lags", json::array({e.hausdorff.x_min, e.hausdorff.x_max})},
              {"notes", e.notes}};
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
io::Record report_record(const analysis::EnergyStatistics& e, std::size_t input) {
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
  return b.build();
}

// Writes the report; an output that could not be completed is removed.
void write_report(const std::string& path, bool force, const nlohmann::json& provenance,
                  const std::vector<io::Record>& records) {
  std::optional<io::TrajectoryWriter> w;
  try {
    w.emplace(path, io::stats_report_schema(),
              io::Attributes{{"provenance", provenance.dump()},
                             {"report_version", io::kStatsReportVersion},
                             {"program_version", std::string("cytoquake ") + kVersion}},
              force);
    for (const auto& r : records) w->append(0, r);
    w->flush();
  } catch (const std::exception& e) {
    if (w) {
      w->discard_pending();
      w.reset();
      io::remove_trajectory(path);
    }
    throw std::runtime_error(std::string(e.what()) + " (no report was written)");
  }
}

struct RunStatistics {
  analysis::EnergyStatistics stats;
  double end_time = kNaN;
};

RunStatistics run_statistics(const std::string& file, const analysis::EnergyStatisticsOptions& opt) {
  io::TrajectoryReader r(file);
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

}  // namespace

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
  json provenance{{"program_version", std::string("cytoquake ") + kVersion},
                        {"inputs", o.series.empty() ? o.runs : std::vector<std::string>{o.series}},
                        {"window_s", json::array({opt.window.start, o.until ? json(*o.until) : json(nullptr)})},
                        {"threshold_kT", opt.threshold_kT},
                        {"coarse", opt.coarse},
                        {"bootstrap", opt.bootstrap_resamples},
                        {"seed", opt.seed}};
  if (!o.series.empty())
    provenance["series"] = {{"column", o.column},
                            {"time_column", o.time_column ? json(*o.time_column) : json(nullptr)},
                            {"dt_s", o.dt},
                            {"units", o.units}};
  if (o.runs.size() == 1 || !o.series.empty()) {
    // One run or series: every failure is the command's error (exit 1), a tail too small to
    // fit included.
    const std::string file = o.series.empty() ? o.runs[0] : o.series;
    const RunStatistics r = o.series.empty() ? run_statistics(file, opt) : series_statistics(o, opt);
    for (const auto& n : r.stats.notes)
      if (n.find("fewer than") != std::string::npos)
        throw io::FormatError(file + ": " + n + " (a longer window, or --qss-start earlier)");
    if (!o.out.empty()) write_report(o.out, o.force, provenance, {report_record(r.stats, 0)});
    if (o.as_json) {
      json j = report_json(r.stats);
      j["file"] = file;
      j["provenance"] = provenance;
      std::cout << j.dump() << "\n";
    } else {
      print_report(std::cout, file, r.stats);
    }
    return 0;
  }
  // Several runs: an entry that cannot be computed is null with its reason; the rest proceeds.
  json runs = json::array();
  std::vector<json> ok;
  std::vector<io::Record> records;
  for (std::size_t k = 0; k < o.runs.size(); ++k) {
    const std::string& file = o.runs[k];
    try {
      const RunStatistics r = run_statistics(file, opt);
      records.push_back(report_record(r.stats, k));
      json j = report_json(r.stats);
      j["file"] = file;
      runs.push_back(j);
      ok.push_back(j);
      if (!o.as_json) print_report(std::cout, file, r.stats);
    } catch (const std::exception& e) {
      runs.push_back(json{{"file", file}, {"error", e.what()}});
      if (!o.as_json) std::cout << file << ": not analysed: " << e.what() << "\n";
    }
  }
  // Mean and sample sd over the runs of every numeric key (null where no run has a number).
  json mean = json::object(), sd = json::object();
  if (!ok.empty())
    for (const auto& [key, value] : ok.front().items()) {
      if (!value.is_number()) continue;
      std::vector<double> v;
      for (const auto& j : ok)
        if (j[key].is_number() && std::isfinite(j[key].get<double>())) v.push_back(j[key].get<double>());
      double m = 0.0, s2 = 0.0;
      for (double x : v) m += x;
      m = v.empty() ? kNaN : m / static_cast<double>(v.size());
      for (double x : v) s2 += (x - m) * (x - m);
      mean[key] = m;
      sd[key] = v.size() > 1 ? std::sqrt(s2 / static_cast<double>(v.size() - 1)) : kNaN;
    }
  if (!o.out.empty()) write_report(o.out, o.force, provenance, records);
  if (o.as_json) {
    std::cout << json{{"runs", runs}, {"mean", mean}, {"sd", sd}, {"provenance", provenance}}.dump() << "\n";
  } else if (ok.size() > 1) {
    auto num = [](const json& j, const char* key) { return j.contains(key) ? j[key].get<double>() : kNaN; };
    std::cout << "over " << ok.size() << " runs (mean +- sd):";
    for (const char* key : {"eta_neg", "eta_pos", "k_neg", "k_pos", "k_neg_mle", "k_pos_mle", "beta", "H_a"})
      std::cout << " " << key << " " << fixed(num(mean, key), 3) << " +- " << fixed(num(sd, key), 3) << ";";
    std::cout << "\n";
  }
  return ok.size() == o.runs.size() ? 0 : kExitFailure;
}

}  // namespace cytoquake::app
