#include "apps/usage_error.hpp"
#include "apps/stability_spec.hpp"

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "io/format_error.hpp"

namespace cytoquake::app {

using nlohmann::json;

std::int64_t StabilitySpec::parse_every(const std::string& s) {
  const std::string key = "every=";
  try {
    if (s.rfind(key, 0) != 0) throw std::invalid_argument("");
    std::size_t used = 0;
    const long long n = std::stoll(s.substr(key.size()), &used);
    if (used != s.size() - key.size() || n < 1) throw std::invalid_argument("");
    return n;
  } catch (const std::exception&) {
    throw UsageError("--stability '" + s + "': expected every=N with N >= 1 (analyse every N-th cycle)");
  }
}

stability::AnalysisOptions StabilitySpec::analysis_options() const {
  stability::AnalysisOptions o = options;
  o.spectrum = spectrum.request();
  return o;
}

std::string StabilitySpec::describe() const {
  const auto& o = options;
  return json{{"every", every},
              {"hessian", std::string(stability::to_string(o.hessian.method))},
              {"step_nm", o.hessian.step},
              {"full", spectrum.full},
              {"nev", spectrum.nev},
              {"which", spectrum.which.empty() ? std::string("smallest") : spectrum.which},
              {"interval", spectrum.interval},
              {"lambda_T", o.lambda_t},
              {"spacing_lambda_max", o.spacing.lambda_max},
              {"spacing_ipr_min", o.spacing.ipr_min},
              {"dos_bins", o.dos_bins}}
      .dump();
}

StabilitySpec StabilitySpec::from_description(const std::string& text, const std::string& source) {
  try {
    const json j = json::parse(text);
    StabilitySpec s;
    s.every = j.at("every").get<std::int64_t>();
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
    return s;
  } catch (const std::exception& e) {
    throw io::FormatError(source + ": malformed 'stability' attribute: " + e.what());
  }
}

io::Record stability_record(const stability::ConfigurationAnalysis& a, std::int64_t cycle, double t,
                            const stability::MotionProjection* p) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  io::Record r;
  r.f = {t,
         a.noise_floor,
         a.hessian.asymmetry,
         a.hessian.antisymmetric_norm,
         a.max_abs_eigenvalue,
         a.counts.mean_ipr_stable,
         a.counts.geometric_mean_stable,
         p ? p->lambda_p : nan,
         p ? p->dHd : nan,
         p ? p->captured_weight : nan,
         p ? p->n_soft : nan,
         p ? p->n_stiff : nan,
         p ? p->soft_stiff_ratio : nan,
         a.spacing.ks_poisson,
         a.spacing.ks_wigner,
         a.spacing.mean_ratio,
         a.hessian.seconds,
         a.modes.seconds,
         a.max_residual,
         a.dos_lo,
         a.dos_hi,
         a.spacing.histogram_max};
  r.i = {cycle,
         static_cast<std::int64_t>(a.hessian.dofs()),
         static_cast<std::int64_t>(a.modes.num_components),
         a.modes.requested,
         a.modes.converged,
         static_cast<std::int64_t>(a.counts.unstable),
         static_cast<std::int64_t>(a.counts.soft),
         static_cast<std::int64_t>(a.counts.stiff),
         static_cast<std::int64_t>(a.spacing.levels),
         p ? 1 : 0};
  r.af = {a.modes.eigenvalues, a.modes.ipr, a.modes.residuals, a.dos, a.spacing.histogram};
  return r;
}

}  // namespace cytoquake::app
