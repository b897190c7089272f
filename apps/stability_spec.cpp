#include "apps/stability_spec.hpp"

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <vector>

#include "apps/usage_error.hpp"
#include "io/format_error.hpp"
#include "io/record_fields.hpp"
#include "io/run_file.hpp"

namespace cytoquake::app {

using nlohmann::json;

void StabilitySpec::parse_schedule(const std::string& s, StabilitySpec& spec) {
  const std::string usage = "expected every=N[,from=S][,until=S][,store=full|minimal] with N >= 1 (analyse every "
                            "N-th cycle ending in [from, until) s)";
  bool every_given = false;
  std::size_t at = 0;
  while (at <= s.size()) {
    const std::size_t comma = std::min(s.find(',', at), s.size());
    const std::string part = s.substr(at, comma - at);
    const std::size_t eq = part.find('=');
    const std::string key = part.substr(0, eq), value = eq == std::string::npos ? "" : part.substr(eq + 1);
    auto bad = [&](const std::string& why) {
      return UsageError("--stability '" + s + "': " + (part.empty() ? "an empty part" : "'" + part + "'") + " " +
                        why + "; " + usage);
    };
    try {
      std::size_t used = 0;
      if (key == "every") {
        const long long n = std::stoll(value, &used);
        if (used != value.size() || n < 1) throw bad("is not a count >= 1");
        spec.every = n;
        every_given = true;
      } else if (key == "from" || key == "until") {
        const double v = std::stod(value, &used);
        if (used != value.size() || !std::isfinite(v) || v < 0.0) throw bad("is not a time >= 0 s");
        (key == "from" ? spec.from : spec.until) = v;
      } else if (key == "store") {
        if (value != "full" && value != "minimal") throw bad("is not full or minimal");
        spec.store_full = value == "full";
      } else {
        throw bad("is not every, from, until or store");
      }
    } catch (const UsageError&) {
      throw;
    } catch (const std::exception&) {
      throw bad("is not a number");
    }
    at = comma + 1;
  }
  if (!every_given) throw UsageError("--stability '" + s + "': every=N is missing; " + usage);
  if (!(spec.until > spec.from))
    throw UsageError("--stability '" + s + "': until must be after from; " + usage);
}

stability::AnalysisOptions StabilitySpec::analysis_options() const {
  stability::AnalysisOptions o = options;
  o.spectrum = spectrum.request();
  return o;
}

std::string StabilitySpec::describe() const {
  const auto& o = options;
  return json{{"every", every},
              {"from_s", from},
              {"until_s", std::isfinite(until) ? json(until) : json(nullptr)},
              {"store", store_full ? "full" : "minimal"},
              {"hessian", std::string(stability::to_string(o.hessian.method))},
              {"step_nm", o.hessian.step},
              {"full", spectrum.full},
              {"nev", spectrum.nev},
              {"which", spectrum.which.empty() ? std::string("smallest") : spectrum.which},
              {"interval", spectrum.interval},
              {"lambda_T", o.lambda_t},
              {"spacing_lambda_max", o.spacing.lambda_max},
              {"spacing_ipr_min", o.spacing.ipr_min},
              {"spacing_floppy_fraction", o.component_spacing.floppy_fraction},
              {"spacing_window", o.component_spacing.unfolding_window},
              {"spacing_min_levels", o.component_spacing.min_levels},
              {"dos_bins", o.dos_bins}}
      .dump();
}

StabilitySpec StabilitySpec::from_description(const std::string& text, const std::string& source) {
  try {
    const json j = json::parse(text);
    StabilitySpec s;
    s.every = j.at("every").get<std::int64_t>();
    // Absent before the window and the store existed: every cycle of the run, every field.
    s.from = j.value("from_s", 0.0);
    if (j.contains("until_s") && !j.at("until_s").is_null()) s.until = j.at("until_s").get<double>();
    s.store_full = j.value("store", std::string("full")) == "full";
    s.options.hessian.method = stability::hessian_method_from_string(j.at("hessian").get<std::string>());
    s.options.hessian.step = j.at("step_nm").get<double>();
    s.spectrum.full = j.at("full").get<bool>();
    s.spectrum.nev = j.at("nev").get<std::int64_t>();
    s.spectrum.which = j.at("which").get<std::string>();
    if (s.spectrum.nev == 0) s.spectrum.which.clear();  // stored as the default it was
    s.spectrum.interval = j.at("interval").get<std::string>();
    s.options.lambda_t = j.at("lambda_T").get<double>();
    s.options.spacing.lambda_max = j.at("spacing_lambda_max").get<double>();
    s.options.spacing.ipr_min = j.at("spacing_ipr_min").get<double>();
    s.options.dos_bins = j.at("dos_bins").get<std::size_t>();
    // Absent before run-file version 7 (which had no per-component spacings): the defaults.
    auto& cs = s.options.component_spacing;
    cs.floppy_fraction = j.value("spacing_floppy_fraction", cs.floppy_fraction);
    cs.unfolding_window = j.value("spacing_window", cs.unfolding_window);
    cs.min_levels = j.value("spacing_min_levels", cs.min_levels);
    return s;
  } catch (const std::exception& e) {
    throw io::FormatError(source + ": malformed 'stability' attribute: " + e.what());
  }
}

io::Record stability_record(const stability::ConfigurationAnalysis& a, std::int64_t cycle, double t,
                            const stability::MotionProjection* p, bool store_full) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  static const io::TableSchema table = io::run_schema().table(io::kStabilityTable);
  auto count = [](std::size_t n) { return static_cast<std::int64_t>(n); };
  const auto& pooled = a.spacing.pooled;
  const auto& largest = a.spacing.largest;
  const auto& study = a.study_spacing;
  io::RecordBuilder b(table);
  b.f64("t", t)
      .f64("noise_floor", a.noise_floor)
      .f64("asymmetry", a.hessian.asymmetry)
      .f64("antisymmetric_norm", a.hessian.antisymmetric_norm)
      .f64("max_abs_eigenvalue", a.max_abs_eigenvalue)
      .f64("mean_ipr_stable", a.counts.mean_ipr_stable)
      .f64("geometric_mean_stable", a.counts.geometric_mean_stable)
      .f64("lambda_p", p ? p->lambda_p : nan)
      .f64("dHd", p ? p->dHd : nan)
      .f64("captured_weight", p ? p->captured_weight : nan)
      .f64("n_soft_projection", p ? p->n_soft : nan)
      .f64("n_stiff_projection", p ? p->n_stiff : nan)
      .f64("soft_stiff_ratio", p ? p->soft_stiff_ratio : nan)
      .f64("ks_poisson", pooled.ks_poisson)
      .f64("ks_wigner", pooled.ks_wigner)
      .f64("mean_spacing_ratio", pooled.mean_ratio)
      .f64("spacing_floor", a.spacing.lambda_floor)
      .f64("largest_ks_poisson", largest.ks_poisson)
      .f64("largest_ks_wigner", largest.ks_wigner)
      .f64("largest_mean_spacing_ratio", largest.mean_ratio)
      .f64("study_ks_poisson", study.ks_poisson)
      .f64("study_ks_wigner", study.ks_wigner)
      .f64("study_mean_spacing_ratio", study.mean_ratio)
      .f64("hessian_seconds", a.hessian.seconds)
      .f64("eigen_seconds", a.modes.seconds)
      .f64("max_residual", a.max_residual)
      .f64("dos_lo", a.dos_lo)
      .f64("dos_hi", a.dos_hi)
      .f64("spacing_histogram_max", pooled.histogram_max)
      .i64("cycle", cycle)
      .i64("dofs", count(a.hessian.dofs()))
      .i64("components", count(a.modes.num_components))
      .i64("n_requested", a.modes.requested)
      .i64("n_converged", a.modes.converged)
      .i64("n_unstable", count(a.counts.unstable))
      .i64("n_soft", count(a.counts.soft))
      .i64("n_stiff", count(a.counts.stiff))
      .i64("n_unstable_computed", count(a.counts.computed_unstable))
      .i64("n_soft_computed", count(a.counts.computed_soft))
      .i64("n_stiff_computed", count(a.counts.computed_stiff))
      .i64("n_levels", count(pooled.levels))
      .i64("n_spacings", count(pooled.spacings.size()))
      .i64("spacing_components", count(a.spacing.pooled_components))
      .i64("largest_n_levels", count(largest.levels))
      .i64("largest_n_spacings", count(largest.spacings.size()))
      .i64("study_n_levels", count(study.levels))
      .i64("study_n_spacings", count(study.spacings.size()))
      .i64("has_projection", p ? 1 : 0)
      .f64_array("eigenvalues", a.modes.eigenvalues)
      .f64_array("ipr", a.modes.ipr)
      .f64_array("residuals", store_full ? a.modes.residuals : std::vector<double>{})
      .f64_array("dos", store_full ? a.dos : std::vector<double>{})
      .f64_array("spacing_histogram", store_full ? pooled.histogram : std::vector<double>{})
      .f64_array("study_spacing_histogram", store_full ? study.histogram : std::vector<double>{});
  return b.build();
}

}  // namespace cytoquake::app
