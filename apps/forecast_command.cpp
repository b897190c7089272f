// `cytoquake forecast`: the reference study's forecast of cytoquakes from the Hessian spectrum
// (SI, "Machine learning model") on run files: reads each run's /cycles and /stability over
// the window, labels the samples, builds the inputs, and hands them to
// analysis/forecast/experiment (standardisation, PCA, splits, trainings, areas).
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "analysis/forecast/experiment.hpp"
#include "analysis/forecast/input_spec.hpp"
#include "analysis/forecast/labels.hpp"
#include "analysis/forecast/spectrum_features.hpp"
#include "apps/command_support.hpp"
#include "apps/commands.hpp"
#include "apps/forecast_plugin.hpp"
#include "apps/stability_spec.hpp"
#include "cytoquake/version.hpp"
#include "io/campaign_plan.hpp"
#include "io/forecast_report.hpp"
#include "io/format_error.hpp"
#include "io/record_fields.hpp"
#include "io/run_file.hpp"

namespace cytoquake::app {

namespace {

using nlohmann::json;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct Window {
  double start = 0.0, until = std::numeric_limits<double>::infinity();
  bool holds(double t) const { return t >= start && t < until; }
  std::string text() const {
    std::ostringstream s;
    s << "[" << start << ", " << (std::isinf(until) ? std::string("end") : std::to_string(until)) << ")";
    return s.str();
  }
};

struct LoadedRun {
  analysis::ForecastRun run;
  std::vector<std::int64_t> cycles;
  std::vector<double> t;
  std::string parameters;  ///< the run's parameters with seed and duration cleared (for pooling)
  double lambda_t = kNaN;  ///< pN/nm, of its /stability (NaN without)
};

// The parameters that must agree between pooled runs: all but the seed, the duration and the flush interval.
std::string pooled_parameters(io::Config cfg) {
  cfg.run.seed = 0;
  return io::campaign_parameters(cfg);  // duration and flush interval left out as for a campaign
}

std::string first_difference(const std::string& a, const std::string& b) {
  std::istringstream sa(a), sb(b);
  std::string la, lb;
  while (true) {
    const bool ga = static_cast<bool>(std::getline(sa, la)), gb = static_cast<bool>(std::getline(sb, lb));
    if (!ga && !gb) return "";
    if (!ga) la.clear();
    if (!gb) lb.clear();
    if (la != lb) return "'" + la + "' against '" + lb + "'";
  }
}

LoadedRun load_run(const std::string& file, const ForecastOptions& o, const analysis::ForecastInputs& inputs,
                   const Window& w) {
  io::TrajectoryReader r(file);
  if (!r.has_attribute("config_toml") || !r.has_column(io::kCyclesTable, "dU"))
    throw io::FormatError(file + ": not a run file (forecast reads the files `cytoquake simulate` writes)");
  const io::Config cfg = io::read_run_config(r);
  const double kT = cfg.mechanics.kT;
  LoadedRun out;
  out.run.name = file;
  out.parameters = pooled_parameters(cfg);
  const auto t = r.column(io::kCyclesTable, "t");
  const auto U = r.column(io::kCyclesTable, "U");
  const auto dU = r.column(io::kCyclesTable, "dU");
  const std::size_t rows = t.size();
  std::vector<double> next(rows, kNaN);
  for (std::size_t i = 0; i + 1 < rows; ++i) next[i] = dU[i + 1] / kT;
  const auto window = static_cast<std::size_t>(o.window);
  const auto labels = analysis::forecast_labels(
      next, o.threshold, window,
      o.target == "accumulation" ? analysis::ForecastTarget::Accumulation : analysis::ForecastTarget::Release);
  // A sample needs its whole horizon, dU_(i+1) .. dU_(i+1+window), in the file.
  auto usable = [&](std::int64_t c) {
    return c >= 0 && static_cast<std::size_t>(c) + window + 2 <= rows && w.holds(t[static_cast<std::size_t>(c)]);
  };

  if (inputs.spectral.empty()) {
    for (std::size_t i = 0; i < rows; ++i)
      if (usable(static_cast<std::int64_t>(i))) out.cycles.push_back(static_cast<std::int64_t>(i));
    if (out.cycles.empty())
      throw io::FormatError(file + ": no cycle in the window " + w.text() + " s with the " + std::to_string(window + 1) +
                            " following cycles in the file (the run ends at t = " +
                            (rows ? std::to_string(t.back()) : std::string("0")) + " s; --qss-start, --until)");
  } else {
    const std::int64_t ns = r.has_table(io::kStabilityTable) ? r.rows(io::kStabilityTable) : 0;
    if (ns == 0)
      throw io::FormatError(file + ": has no /stability records; the spectral inputs " + inputs.name() +
                            " need them (simulate --stability every=1,from=S --full; `--inputs U` needs none)");
    out.lambda_t = StabilitySpec::from_description(r.attribute("stability"), file).options.lambda_t;
    const auto st = r.column(io::kStabilityTable, "t");
    const auto cycle = r.int_column(io::kStabilityTable, "cycle");
    std::int64_t first = -1, last = -1;
    for (std::int64_t k = 0; k < ns; ++k)
      if (usable(cycle[static_cast<std::size_t>(k)]) && w.holds(st[static_cast<std::size_t>(k)])) {
        if (first < 0) first = k;
        last = k;
      }
    if (first < 0)
      throw io::FormatError(file + ": no /stability record in the window " + w.text() + " s (its " +
                            std::to_string(ns) + " records lie in [" + std::to_string(st.front()) + ", " +
                            std::to_string(st.back()) + "] s; --qss-start, --until)");
    const auto dofs = r.int_column(io::kStabilityTable, "dofs");
    const auto converged = r.int_column(io::kStabilityTable, "n_converged");
    const auto eig = r.arrays(io::kStabilityTable, "eigenvalues", first, last + 1);
    const bool need_ipr = std::find(inputs.spectral.begin(), inputs.spectral.end(),
                                    analysis::SpectralInput::LambdaIpr) != inputs.spectral.end();
    std::vector<std::vector<double>> ipr;
    if (need_ipr) ipr = r.arrays(io::kStabilityTable, "ipr", first, last + 1);
    std::vector<analysis::SampleSpectrum> spectra;
    for (std::int64_t k = first; k <= last; ++k) {
      const auto kk = static_cast<std::size_t>(k);
      const std::int64_t c = cycle[kk];
      if (!usable(c) || !w.holds(st[kk])) continue;
      // A resumed run may hold a configuration twice (the boundary record): the first one counts.
      if (!out.cycles.empty() && c <= out.cycles.back()) continue;
      if (converged[kk] != dofs[kk])
        throw io::FormatError(file + ": /stability record " + std::to_string(k) + " (cycle " + std::to_string(c) +
                              ") holds " + std::to_string(converged[kk]) + " of " + std::to_string(dofs[kk]) +
                              " eigenpairs; the spectral inputs need full spectra (simulate --stability ... --full)");
      analysis::SampleSpectrum s;
      s.eigenvalues = eig[static_cast<std::size_t>(k - first)];
      if (need_ipr) s.ipr = ipr[static_cast<std::size_t>(k - first)];
      spectra.push_back(std::move(s));
      out.cycles.push_back(c);
    }
    // The blocks side by side, sample by sample.
    std::vector<analysis::FeatureMatrix> blocks;
    for (analysis::SpectralInput b : inputs.spectral) {
      try {
        blocks.push_back(analysis::spectral_features(spectra, b, out.lambda_t));
      } catch (const std::invalid_argument& e) {
        throw io::FormatError(file + ": " + e.what());
      }
    }
    spectra.clear();
    analysis::FeatureMatrix& m = out.run.spectral;
    if (blocks.size() == 1) {
      m = std::move(blocks.front());  // 20,000 spectra with IPRs are about 0.5 GB: no second copy
    } else {
      m.rows = out.cycles.size();
      for (const auto& b : blocks) m.cols += b.cols;
      m.values.reserve(m.rows * m.cols);
      for (std::size_t i = 0; i < m.rows; ++i)
        for (const auto& b : blocks)
          m.values.insert(m.values.end(), b.values.begin() + static_cast<std::ptrdiff_t>(i * b.cols),
                          b.values.begin() + static_cast<std::ptrdiff_t>((i + 1) * b.cols));
    }
    blocks.clear();
    for (std::size_t i = 0; i < m.values.size(); ++i)
      if (!std::isfinite(m.values[i]))
        throw io::FormatError(file + ": the spectral inputs of cycle " +
                              std::to_string(out.cycles[i / m.cols]) +
                              " are not finite (lambda_min of a spectrum without a positive eigenvalue)");
  }
  for (std::int64_t c : out.cycles) {
    const auto cc = static_cast<std::size_t>(c);
    out.t.push_back(t[cc]);
    out.run.labels.push_back(labels[cc]);
    if (inputs.energy) out.run.energy.push_back(U[cc] / kT);
  }
  return out;
}

std::vector<std::int64_t> parse_hidden(const std::string& s) {
  std::vector<std::int64_t> out;
  std::stringstream ss(s);
  for (std::string part; std::getline(ss, part, ',');) {
    std::size_t used = 0;
    long long v = 0;
    try {
      v = std::stoll(part, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != part.size() || part.empty() || v < 1 || v > 100000)
      throw UsageError("--hidden '" + s + "': units per layer, comma-separated integers in [1, 100000]");
    out.push_back(v);
  }
  if (out.empty()) throw UsageError("--hidden '" + s + "': at least one layer");
  return out;
}

std::string model_name(const analysis::ModelOptions& m) {
  if (m.kind == analysis::ModelKind::Logistic) return "logistic";
  std::string s = "network ";
  for (std::size_t k = 0; k < m.hidden.size(); ++k) s += (k ? "x" : "") + std::to_string(m.hidden[k]);
  return s;
}

void write_forecast_file(const ForecastOptions& o, const json& provenance, const json& result,
                         const std::vector<LoadedRun>& runs, const analysis::ExperimentResult& res) {
  const io::TrajectorySchema schema = io::forecast_report_schema();
  std::vector<std::vector<io::Record>> records(2);
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const auto& rr = res.runs[k];
    std::vector<std::int64_t> labels(runs[k].run.labels.begin(), runs[k].run.labels.end());
    records[0].push_back(io::RecordBuilder(schema.table(io::kForecastRunsTable))
                             .i64("input", static_cast<std::int64_t>(k))
                             .i64("samples", static_cast<std::int64_t>(rr.samples))
                             .i64("events", static_cast<std::int64_t>(rr.events))
                             .i64("spectral_columns", static_cast<std::int64_t>(rr.spectral_columns))
                             .i64("varying_columns", static_cast<std::int64_t>(rr.varying_columns))
                             .f64("explained_variance_total", rr.explained_total)
                             .f64_array("explained_variance", rr.explained_variance)
                             .i64_array("sample_cycle", runs[k].cycles)
                             .f64_array("sample_t", runs[k].t)
                             .i64_array("label", labels)
                             .build());
  }
  for (const auto& e : res.evaluations)
    records[1].push_back(io::RecordBuilder(schema.table(io::kForecastEvaluationsTable))
                             .i64("repeat", static_cast<std::int64_t>(e.repeat))
                             .i64("realisation", static_cast<std::int64_t>(e.realisation))
                             .i64("train_samples", static_cast<std::int64_t>(e.train_samples))
                             .i64("test_samples", static_cast<std::int64_t>(e.test_samples))
                             .i64("test_events", static_cast<std::int64_t>(e.test_events))
                             .i64("balanced_samples", static_cast<std::int64_t>(e.balanced_samples))
                             .f64("roc_auc", e.roc_auc)
                             .f64("pr_auc_star", e.pr_auc_star)
                             .f64_array("roc_fpr", e.roc.x)
                             .f64_array("roc_tpr", e.roc.y)
                             .f64_array("roc_thresholds", e.roc.thresholds)
                             .f64_array("pr_recall", e.pr.x)
                             .f64_array("pr_precision", e.pr.y)
                             .f64_array("pr_thresholds", e.pr.thresholds)
                             .i64_array("test_sample", std::vector<std::int64_t>(e.test.begin(), e.test.end()))
                             .f64_array("test_score", e.scores)
                             .build());
  try {
    io::write_complete_trajectory(o.out, schema,
                                  io::Attributes{{"provenance", provenance.dump()},
                                                 {"result", result.dump()},
                                                 {"forecast_version", io::kForecastFileVersion},
                                                 {"program_version", std::string("cytoquake ") + kVersion}},
                                  records, o.force);
  } catch (const std::exception& e) {
    throw std::runtime_error(std::string(e.what()) + " (no forecast file was written)");
  }
}

}  // namespace

int cmd_forecast(const ForecastOptions& o) {
  if (!o.out.empty()) refuse_overwrite(o.out, o.force);
  analysis::ForecastInputs inputs;
  try {
    inputs = analysis::parse_forecast_inputs(o.inputs);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--inputs: ") + e.what());
  }
  Window w;
  w.start = o.qss_start;
  if (o.until) {
    if (!(*o.until > o.qss_start))
      throw UsageError("--until " + std::to_string(*o.until) + " must be after --qss-start " + std::to_string(o.qss_start));
    w.until = *o.until;
  }
  const bool several = o.runs.size() > 1;
  analysis::ExperimentOptions eo;
  eo.pca_components = static_cast<std::size_t>(o.pca);
  eo.split = o.split == "blocked" ? analysis::SplitKind::Blocked : analysis::SplitKind::Random;
  eo.fit = o.fit == "train" ? analysis::FitScope::TrainingSamples : analysis::FitScope::AllSamples;
  eo.repeats = static_cast<std::size_t>(o.repeats);
  eo.realisations = static_cast<std::size_t>(o.realisations);
  eo.shuffle_labels = o.shuffle_labels;
  eo.seed = o.seed;
  analysis::ModelOptions& mo = eo.model;
  const bool logistic = o.model == "logistic" || (o.model == "auto" && inputs.logistic_by_default());
  mo.kind = logistic ? analysis::ModelKind::Logistic : analysis::ModelKind::FeedForward;
  // The study's sizes: one run 3 x 30 units, 400 epochs, batches of 1,000; several runs 3 x
  // 100, 200 epochs, batches of 10,000.
  mo.hidden = o.hidden ? parse_hidden(*o.hidden) : std::vector<std::int64_t>(3, several ? 100 : 30);
  mo.epochs = o.epochs ? *o.epochs : (several ? 200 : 400);
  mo.batch = o.batch ? *o.batch : (several ? 10000 : 1000);
  if (o.l2) mo.l2 = *o.l2;
  eo.bias_column = !logistic;  // the logistic regression has its own (unpenalised) intercept
  if (logistic) {
    const char* flag = o.hidden ? "--hidden" : o.epochs ? "--epochs" : o.batch ? "--batch" : o.l2 ? "--l2" : nullptr;
    if (flag)
      throw UsageError(std::string(flag) + " applies to the network; the inputs " + inputs.name() +
                       " are fitted by the logistic regression (--model network for the network)");
  }

  std::vector<LoadedRun> runs;
  for (const std::string& file : o.runs) {
    runs.push_back(load_run(file, o, inputs, w));
    const LoadedRun& a = runs.front();
    const LoadedRun& b = runs.back();
    if (runs.size() > 1 && a.parameters != b.parameters)
      throw io::FormatError(file + ": its parameters differ from those of " + a.run.name + " (" +
                            first_difference(b.parameters, a.parameters) +
                            "); forecast pools runs of one condition that differ only in seed and duration");
    if (runs.size() > 1 && !inputs.spectral.empty() && a.lambda_t != b.lambda_t)
      throw io::FormatError(file + ": its /stability has lambda_T = " + std::to_string(b.lambda_t) + " pN/nm, " +
                            a.run.name + " " + std::to_string(a.lambda_t) + " pN/nm");
  }
  const bool progress = !o.quiet && !o.as_json && isatty(STDERR_FILENO);
  if (progress)
    eo.progress = [](std::size_t done, std::size_t total) {
      std::fprintf(stderr, "\rforecast: training %zu of %zu", done, total);
      if (done == total) std::fprintf(stderr, "\n");
      std::fflush(stderr);
    };
  std::vector<analysis::ForecastRun> data;
  for (auto& r : runs) data.push_back(std::move(r.run));
  analysis::ExperimentResult res;
  res = run_forecast_experiment_plugin(data, eo);
  for (std::size_t k = 0; k < runs.size(); ++k) runs[k].run = std::move(data[k]);

  const std::string target = o.target == "accumulation" ? "accumulation" : "release";
  const json provenance{{"program_version", std::string("cytoquake ") + kVersion},
                        {"inputs_files", o.runs},
                        {"window_s", json::array({w.start, o.until ? json(*o.until) : json(nullptr)})},
                        {"threshold_kT", o.threshold},
                        {"window", o.window},
                        {"pca", o.pca},
                        {"split", o.split},
                        {"fit", o.fit},
                        {"repeats", o.repeats},
                        {"realisations", o.realisations},
                        {"seed", o.seed},
                        {"shuffle_labels", o.shuffle_labels},
                        {"hidden", mo.kind == analysis::ModelKind::Logistic ? json(nullptr) : json(mo.hidden)},
                        {"epochs", mo.kind == analysis::ModelKind::Logistic ? json(nullptr) : json(mo.epochs)},
                        {"batch", mo.kind == analysis::ModelKind::Logistic ? json(nullptr) : json(mo.batch)},
                        {"l2", mo.kind == analysis::ModelKind::Logistic ? json(nullptr) : json(mo.l2)}};
  json explained = json::array(), per_run = json::array();
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const auto& rr = res.runs[k];
    explained.push_back(rr.explained_variance.empty() ? json(nullptr) : json(rr.explained_total));
    per_run.push_back(json{{"file", o.runs[k]},
                           {"samples", rr.samples},
                           {"events", rr.events},
                           {"spectral_columns", rr.spectral_columns},
                           {"varying_columns", rr.varying_columns},
                           {"explained_variance", rr.explained_variance.empty() ? json(nullptr) : json(rr.explained_total)}});
  }
  json evaluations = json::array();
  for (const auto& e : res.evaluations)
    evaluations.push_back(json{{"repeat", e.repeat},
                               {"realisation", e.realisation},
                               {"test_samples", e.test_samples},
                               {"test_events", e.test_events},
                               {"roc_auc", e.roc_auc},
                               {"pr_auc_star", e.pr_auc_star}});
  const json result{{"samples", res.samples},
                    {"events", res.events},
                    {"base_rate", res.base_rate},
                    {"explained_variance", explained},
                    {"roc_auc", res.roc_auc},
                    {"roc_auc_sd", res.roc_auc_sd},
                    {"pr_auc_star", res.pr_auc_star},
                    {"pr_auc_star_sd", res.pr_auc_star_sd},
                    {"inputs", inputs.name()},
                    {"target", target},
                    {"model", model_name(mo)},
                    {"model_inputs", res.inputs},
                    {"runs", per_run},
                    {"evaluations", evaluations}};
  if (!o.out.empty()) write_forecast_file(o, provenance, result, runs, res);
  if (o.as_json) {
    json j = result;
    j["provenance"] = provenance;
    std::cout << j.dump() << "\n";
    return 0;
  }
  auto& os = std::cout;
  os << "forecast of " << (target == "release" ? "releases (dU <= -" : "accumulations (dU >= +") << o.threshold
     << " kT within " << o.window + 1 << " cycles) from " << inputs.name() << "; " << model_name(mo);
  if (mo.kind == analysis::ModelKind::FeedForward)
    os << ", " << mo.epochs << " epochs, batches of " << mo.batch << ", L2 " << mo.l2;
  os << "\n";
  os << "samples " << res.samples << ", events " << res.events << " (base rate " << fixed(res.base_rate, 3) << "), "
     << res.inputs << " model inputs\n";
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const auto& rr = res.runs[k];
    os << "  " << o.runs[k] << ": " << rr.samples << " samples, " << rr.events << " events";
    if (rr.spectral_columns > 0)
      os << ", " << rr.spectral_columns << " spectral columns (" << rr.varying_columns << " varying)";
    if (!rr.explained_variance.empty())
      os << ", " << rr.explained_variance.size() << " principal components explain " << fixed(rr.explained_total, 3);
    os << "\n";
  }
  os << "splits: " << (eo.split == analysis::SplitKind::Random ? "random 2/3 - 1/3" : "time-blocked thirds") << " x "
     << o.repeats << ", " << o.realisations << " trainings each; standardisation"
     << (inputs.spectral.empty() ? "" : " and PCA") << " fitted on "
     << (eo.fit == analysis::FitScope::AllSamples ? "all samples" : "the training samples")
     << (o.shuffle_labels ? "; training labels shuffled (control)" : "") << "\n";
  os << "ROC AUC (balanced test set)  " << fixed(res.roc_auc, 3) << " +- " << fixed(res.roc_auc_sd, 3) << "\n";
  os << "PR AUC* (minus base rate)    " << fixed(res.pr_auc_star, 3) << " +- " << fixed(res.pr_auc_star_sd, 3) << "\n";
  if (!o.out.empty()) os << "curves and scores: " << o.out << "\n";
  return 0;
}

}  // namespace cytoquake::app
