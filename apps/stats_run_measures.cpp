#include "apps/stats_run_measures.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <iomanip>
#include <optional>
#include <sstream>

#include "analysis/network_structure.hpp"
#include "analysis/sample_moments.hpp"
#include "analysis/tail_statistics.hpp"
#include "io/format_error.hpp"
#include "io/run_file.hpp"

namespace cytoquake::app {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double mean_of(const std::vector<double>& v) { return analysis::mean_sd(v).mean; }
double sd_of(const std::vector<double>& v) { return analysis::mean_sd(v).sd; }

bool in_window(double t, const analysis::TimeWindow& w) { return t >= w.start && t < w.until; }

std::vector<double> as_double(const std::vector<std::int64_t>& v) { return {v.begin(), v.end()}; }

void structure(const io::TrajectoryReader& r, const io::Config& cfg, const analysis::TimeWindow& w, RunMeasures& m) {
  const std::int64_t n = r.rows(io::kSnapshotsTable);
  const auto st = n ? r.column(io::kSnapshotsTable, "t") : std::vector<double>{};
  double length_sum = 0.0, length_sq = 0.0, lengths = 0.0, spanning = 0.0;
  std::vector<double> linkers, motors, cluster_fraction;
  for (std::int64_t i = 0; i < n; ++i) {
    if (!in_window(st[static_cast<std::size_t>(i)], w)) continue;
    const sim::Network net = io::read_snapshot(r, i, cfg.mechanics);
    const analysis::NetworkStructure s = analysis::network_structure(net, cfg.mechanics);
    m.snapshot_t.push_back(st[static_cast<std::size_t>(i)]);
    m.snapshot_rg_nm.push_back(s.radius_of_gyration_nm);
    m.snapshot_length_mean_nm.push_back(s.filament_length_mean_nm);
    m.snapshot_largest_cluster.push_back(static_cast<double>(s.largest_cluster));
    for (double l : s.filament_lengths_nm) length_sum += l, length_sq += l * l, lengths += 1.0;
    linkers.push_back(static_cast<double>(s.linkers));
    motors.push_back(static_cast<double>(s.motors));
    cluster_fraction.push_back(s.filaments ? static_cast<double>(s.largest_cluster) / static_cast<double>(s.filaments)
                                           : kNaN);
    spanning += s.largest_cluster_spans ? 1.0 : 0.0;
  }
  m.snapshots = m.snapshot_t.size();
  m.rg_mean_nm = mean_of(m.snapshot_rg_nm);
  m.rg_sd_nm = sd_of(m.snapshot_rg_nm);
  m.filament_length_mean_nm = lengths > 0 ? length_sum / lengths : kNaN;
  m.filament_length_sd_nm =
      lengths > 0 ? std::sqrt(std::max(0.0, length_sq / lengths - m.filament_length_mean_nm * m.filament_length_mean_nm))
                  : kNaN;
  m.linkers_mean = mean_of(linkers);
  m.motors_mean = mean_of(motors);
  m.largest_cluster_fraction = mean_of(cluster_fraction);
  m.spanning_fraction = m.snapshots ? spanning / static_cast<double>(m.snapshots) : kNaN;
  if (m.snapshots == 0) m.notes.push_back("no snapshot in the window: the structure measures are n/a");
}

}  // namespace

RunMeasures run_measures(const io::TrajectoryReader& r, const io::Config& cfg, const RunMeasureOptions& o,
                         const io::TrajectoryReader* stability) {
  RunMeasures m;
  const double kT = cfg.mechanics.kT;
  const auto& w = o.window;
  structure(r, cfg, w, m);

  const auto t = r.column(io::kCyclesTable, "t");
  const auto U = r.column(io::kCyclesTable, "U");
  const auto dU = r.column(io::kCyclesTable, "dU");
  std::vector<std::size_t> rows;
  for (std::size_t i = 0; i < t.size(); ++i)
    if (in_window(t[i], w)) rows.push_back(i);
  std::vector<double> du_kT;
  for (std::size_t i : rows) {
    du_kT.push_back(dU[i] / kT);
    m.u_t.push_back(t[i]);
    m.u_kT.push_back(U[i] / kT);
  }
  auto window_values = [&](const std::vector<double>& column) {
    std::vector<double> v;
    for (std::size_t i : rows) v.push_back(column[i]);
    return v;
  };
  auto column = [&](const char* name) -> std::optional<std::vector<double>> {
    if (!r.has_column(io::kCyclesTable, name)) return std::nullopt;
    const bool integer = std::string(name).starts_with("n_") || std::string(name) == "graph_components";
    return integer ? as_double(r.int_column(io::kCyclesTable, name)) : r.column(io::kCyclesTable, name);
  };

  // Per-cycle observables.
  const bool observables = r.has_column(io::kCyclesTable, "displacement_nm");
  if (observables) {
    m.tension_entropy_mean = mean_of(window_values(*column("tension_entropy")));
    m.mean_node_connectivity_mean = mean_of(window_values(*column("mean_node_connectivity")));
    m.graph_components_mean = mean_of(window_values(*column("graph_components")));
    const auto disp = window_values(*column("displacement_nm"));
    m.displacement_mean_nm = mean_of(disp);
    std::vector<double> defined;
    for (double d : disp)
      if (!std::isnan(d)) defined.push_back(d);
    m.eta_displacement = analysis::non_gaussian_parameter(defined);
    const auto before = window_values(*column("U_before_minimization"));
    std::vector<double> release;
    for (std::size_t k = 0; k < rows.size(); ++k) release.push_back((before[k] - U[rows[k]]) / kT);
    m.minimization_release_mean_kT = mean_of(release);
    // Per-filament displacements: filaments are never removed or reordered by the simulator,
    // so a filament's index is its identity over the run.
    std::vector<std::vector<double>> per_row;
    std::vector<std::vector<double>> per_filament;
    if (!rows.empty())  // the window's rows are contiguous
      per_row = r.arrays(io::kCyclesTable, "filament_displacement_nm", static_cast<std::int64_t>(rows.front()),
                         static_cast<std::int64_t>(rows.back()) + 1);
    for (const auto& v : per_row) {
      if (per_filament.size() < v.size()) per_filament.resize(v.size());
      for (std::size_t f = 0; f < v.size(); ++f)
        if (!std::isnan(v[f])) per_filament[f].push_back(v[f]);
    }
    for (const auto& v : per_filament) m.eta_filament.push_back(analysis::non_gaussian_parameter(v));
    std::vector<double> sorted;
    for (double e : m.eta_filament)
      if (!std::isnan(e)) sorted.push_back(e);
    std::sort(sorted.begin(), sorted.end());
    m.eta_filament_median = analysis::summarize(sorted).median;
    std::array<std::vector<std::vector<double>>, analysis::kNumCategories> by_category;
    for (std::size_t k = 0; k < rows.size(); ++k)
      by_category[analysis::du_category(du_kT[k], o.correlate.threshold_kT)].push_back(per_row[k]);
    for (std::size_t c = 0; c < analysis::kNumCategories; ++c) m.rank_size[c] = analysis::rank_size(by_category[c]);
  } else {
    m.notes.push_back("the run has no per-cycle observables (run format < 8): displacement, tension entropy, dH, "
                      "connectivity and their correlates are n/a; `cytoquake observe` computes them from snapshots");
  }

  // Correlates of the /cycles columns.
  for (const char* name : kCorrelateColumns) {
    if (std::string(name) == "lambda_p" || std::string(name) == "soft_stiff_ratio") continue;
    if (const auto c = column(name)) m.correlates[name] = analysis::correlate(du_kT, window_values(*c), o.correlate);
  }

  // /stability: records of the window. A record of cycle c projects the motion from c to
  // c + 1 onto c's modes: it describes the interval of row c + 1 and pairs with its dU.
  const io::TrajectoryReader& sr = stability ? *stability : r;
  const std::int64_t ns = sr.has_table(io::kStabilityTable) ? sr.rows(io::kStabilityTable) : 0;
  if (ns > 0) {
    const auto st = sr.column(io::kStabilityTable, "t");
    const auto cycle = sr.int_column(io::kStabilityTable, "cycle");
    const auto ipr = sr.column(io::kStabilityTable, "mean_ipr_stable");
    const auto gm = sr.column(io::kStabilityTable, "geometric_mean_stable");
    const auto ratio = sr.column(io::kStabilityTable, "mean_spacing_ratio");
    const auto comps = as_double(sr.int_column(io::kStabilityTable, "components"));
    const auto lambda_p = sr.column(io::kStabilityTable, "lambda_p");
    const auto soft_stiff = sr.column(io::kStabilityTable, "soft_stiff_ratio");
    const auto graph = column("graph_components");
    const auto dofs = as_double(sr.int_column(io::kStabilityTable, "dofs"));
    const auto unstable = as_double(sr.int_column(io::kStabilityTable, "n_unstable"));
    const auto soft = as_double(sr.int_column(io::kStabilityTable, "n_soft"));
    const auto converged = as_double(sr.int_column(io::kStabilityTable, "n_converged"));
    // Only records from elsewhere are checked against the run (its bead counts, below).
    const auto beads = stability ? column("beads") : std::nullopt;
    if (stability && !beads)
      throw io::FormatError(r.path() + ": has no /cycles/beads column to check the --stability records against");
    std::size_t partial = 0;
    std::vector<double> unstable_fraction, soft_fraction, projected;
    std::vector<double> pair_du, pair_lp, pair_ss, kde_du, kde_lp;
    std::int64_t first = -1, last = -1;
    for (std::int64_t k = 0; k < ns; ++k) {
      const auto kk = static_cast<std::size_t>(k);
      if (stability) {
        // A record of this run is of one of its cycles: that cycle's end time, bit for bit, and
        // three dofs per bead of the network then (runs of one dt share their times).
        const bool known = cycle[kk] >= 0 && static_cast<std::size_t>(cycle[kk]) < t.size();
        const auto c = known ? static_cast<std::size_t>(cycle[kk]) : 0;
        if (!known || t[c] != st[kk] || dofs[kk] != 3.0 * (*beads)[c]) {
          std::ostringstream e;
          e << std::setprecision(17) << stability->path() << ": /stability record " << k << " (cycle " << cycle[kk]
            << ", t = " << st[kk] << " s, " << dofs[kk] << " dofs) is not of " << r.path() << " (";
          if (known) e << "its cycle " << cycle[kk] << " ends at t = " << t[c] << " s with " << (*beads)[c] << " beads";
          else e << "it has " << t.size() << " cycles";
          e << "); --stability takes the records `cytoquake modes` wrote for that run";
          throw io::FormatError(e.str());
        }
      }
      if (!in_window(st[kk], w)) continue;
      if (first < 0) first = k;
      last = k;
      m.stab_t.push_back(st[kk]);
      // A partial spectrum (--nev, --interval): its means over the computed pairs are not the
      // whole spectrum's, which these measures are; its mode counts are (by inertia).
      const bool whole = converged[kk] >= dofs[kk];
      if (!whole) ++partial;
      m.stab_mean_ipr.push_back(whole ? ipr[kk] : kNaN);
      m.stab_geometric_mean.push_back(whole ? gm[kk] : kNaN);
      m.stab_spacing_ratio.push_back(whole ? ratio[kk] : kNaN);
      m.stab_components.push_back(comps[kk]);
      unstable_fraction.push_back(dofs[kk] > 0 ? unstable[kk] / dofs[kk] : kNaN);
      m.stab_unstable_fraction.push_back(unstable_fraction.back());
      soft_fraction.push_back(dofs[kk] > 0 ? soft[kk] / dofs[kk] : kNaN);
      if (whole && !std::isnan(lambda_p[kk])) projected.push_back(lambda_p[kk]);
      const auto c = static_cast<std::size_t>(cycle[kk]);
      m.stab_graph_components.push_back(graph && c < graph->size() ? (*graph)[c] : kNaN);
      if (c + 1 < t.size() && in_window(t[c + 1], w)) {
        pair_du.push_back(dU[c + 1] / kT);
        pair_lp.push_back(whole ? lambda_p[kk] : kNaN);
        pair_ss.push_back(whole ? soft_stiff[kk] : kNaN);
        if (whole && lambda_p[kk] > 0.0 && std::isfinite(lambda_p[kk])) {
          kde_du.push_back(dU[c + 1] / kT);
          kde_lp.push_back(std::log10(lambda_p[kk]));
        }
      }
    }
    m.stability_records = m.stab_t.size();
    if (partial > 0)
      m.notes.push_back(std::to_string(partial) + " of the window's " + std::to_string(m.stability_records) +
                        " /stability records hold a partial spectrum: their mean IPR, geometric mean, spacing ratio, "
                        "lambda_p and soft_stiff_ratio are left out (n/a where no record has the whole spectrum); "
                        "their mode counts are the whole spectrum's");
    if (m.stability_records > 0) {
      m.unstable_fraction = mean_of(unstable_fraction);
      m.soft_fraction = mean_of(soft_fraction);
      m.mean_ipr_stable_mean = mean_of(m.stab_mean_ipr);
      m.geometric_mean_stable_mean = mean_of(m.stab_geometric_mean);
      m.mean_spacing_ratio_mean = mean_of(m.stab_spacing_ratio);
      m.components_mean = mean_of(m.stab_components);
      std::vector<double> late_ipr, late_gm, late_unstable;
      for (std::size_t k = 0; k < m.stab_t.size(); ++k)
        if (m.stab_t[k] >= m.stab_t.back() - o.late_window_s) {
          late_ipr.push_back(m.stab_mean_ipr[k]);
          late_gm.push_back(m.stab_geometric_mean[k]);
          late_unstable.push_back(m.stab_unstable_fraction[k]);
        }
      m.mean_ipr_stable_late = mean_of(late_ipr);
      m.geometric_mean_stable_late = mean_of(late_gm);
      m.unstable_fraction_late = mean_of(late_unstable);
      std::sort(projected.begin(), projected.end());
      m.lambda_p_median = analysis::summarize(projected).median;
      m.correlates["lambda_p"] = analysis::correlate(pair_du, pair_lp, o.correlate);
      m.correlates["soft_stiff_ratio"] = analysis::correlate(pair_du, pair_ss, o.correlate);
      m.du_lambda_p_density = analysis::gaussian_kde_2d(kde_du, kde_lp);
      m.qss_eigenvalues = sr.array(io::kStabilityTable, "eigenvalues", last);
      m.qss_ipr = sr.array(io::kStabilityTable, "ipr", last);
      if (sr.has_column(io::kStabilityTable, "spacing_histogram")) {
        m.spacing_histogram_early = sr.array(io::kStabilityTable, "spacing_histogram", first);
        m.spacing_histogram_late = sr.array(io::kStabilityTable, "spacing_histogram", last);
        m.spacing_histogram_max = sr.value(io::kStabilityTable, "spacing_histogram_max", last);
      }
    }
  }
  if (m.stability_records == 0)
    m.notes.push_back("no /stability record in the window (simulate --stability, or cytoquake modes): lambda_p, "
                      "soft_stiff_ratio and the Hessian measures are n/a");
  return m;
}

}  // namespace cytoquake::app
