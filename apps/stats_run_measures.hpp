#pragma once
// What `cytoquake stats` measures on a run file beyond the statistics of dU (those are
// analysis/energy_statistics.hpp): the network's structure over the snapshots of the window,
// the per-cycle observables over the window, the cytoquake categories and their correlates,
// the rank-size curves and local statistics of filament displacements, and the Hessian
// measures of /stability. Reads the run (io/), computes with analysis/, returns numbers and
// curves; an input that lacks something gets NaN / empty curves and a note naming what is
// missing (older runs have no per-cycle observables, runs without --stability no /stability).
#include <array>
#include <cstddef>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "analysis/correlates.hpp"
#include "analysis/increments.hpp"
#include "analysis/kde.hpp"
#include "io/config_toml.hpp"
#include "io/stats_report.hpp"
#include "io/trajectory.hpp"

namespace cytoquake::app {

/// The observables the categories are paired with (io::kStatsCorrelateColumns).
inline constexpr const auto& kCorrelateColumns = io::kStatsCorrelateColumns;

inline constexpr double kUndefined = std::numeric_limits<double>::quiet_NaN();

/// Every number is NaN (undefined) until measured; a text series has none of them.
struct RunMeasures {
  // Structure over the snapshots whose time lies in the window.
  std::size_t snapshots = 0;
  double rg_mean_nm = kUndefined, rg_sd_nm = kUndefined;                 ///< radius of gyration: mean, sample sd over snapshots
  /// over every filament of every snapshot (sd ddof 0)
  double filament_length_mean_nm = kUndefined, filament_length_sd_nm = kUndefined;
  double linkers_mean = kUndefined, motors_mean = kUndefined;            ///< bound elements, mean over snapshots
  double largest_cluster_fraction = kUndefined;             ///< mean over snapshots of largest cluster / filaments
  double spanning_fraction = kUndefined;                    ///< snapshots whose largest cluster spans the box
  std::vector<double> snapshot_t, snapshot_rg_nm, snapshot_length_mean_nm, snapshot_largest_cluster;

  // Per-cycle observables over the window (NaN without the columns).
  double tension_entropy_mean = kUndefined, mean_node_connectivity_mean = kUndefined;
  double graph_components_mean = kUndefined, displacement_mean_nm = kUndefined;
  double minimization_release_mean_kT = kUndefined;       ///< mean of U_before_minimization - U
  double eta_displacement = kUndefined;                     ///< eta of the total displacement (the "global" one)
  std::vector<double> eta_filament;            ///< eta_f of each filament's displacements
  double eta_filament_median = kUndefined;

  // Categories and correlates.
  std::map<std::string, analysis::CorrelateReport> correlates;  ///< by kCorrelateColumns name (present ones)
  std::array<analysis::RankSize, analysis::kNumCategories> rank_size;  ///< of filament displacements

  // /stability over the window.
  std::size_t stability_records = 0;
  double unstable_fraction = kUndefined, soft_fraction = kUndefined;       ///< mean over the records of n_unstable / dofs, n_soft / dofs
  double mean_ipr_stable_mean = kUndefined, geometric_mean_stable_mean = kUndefined;
  double mean_spacing_ratio_mean = kUndefined, components_mean = kUndefined;
  double lambda_p_median = kUndefined;                        ///< pN/nm, over the records with a projection
  /// The same means over the records of the window's last `late_window_s` (the study's "last
  /// 500 s" of the grid): mean IPR and geometric mean of the stable modes, n_unstable / dofs.
  double mean_ipr_stable_late = kUndefined, geometric_mean_stable_late = kUndefined;
  double unstable_fraction_late = kUndefined;
  std::vector<double> stab_t, stab_mean_ipr, stab_geometric_mean, stab_spacing_ratio, stab_components,
      stab_graph_components, stab_unstable_fraction;
  analysis::DensityGrid du_lambda_p_density;   ///< KDE of (dU kT, log10 lambda_P pN/nm)
  std::vector<double> qss_eigenvalues, qss_ipr;  ///< of the last record of the window
  std::vector<double> spacing_histogram_early, spacing_histogram_late;  ///< first and last record
  double spacing_histogram_max = kUndefined;

  std::vector<double> u_t, u_kT;               ///< U(t) over the window (the study's trajectory panel)
  std::vector<std::string> notes;
};

struct RunMeasureOptions {
  analysis::TimeWindow window;
  analysis::CorrelateOptions correlate;
  double late_window_s = 500.0;  ///< s, the late Hessian means (the study's last 500 s)
};

/// `stability`: the /stability records to use instead of the run's own (a `modes --out` file
/// of this run; null: the run's). Throws io::FormatError when a record is not of one of the
/// run's cycles (its cycle's end time differs), naming both files.
RunMeasures run_measures(const io::TrajectoryReader& r, const io::Config& cfg, const RunMeasureOptions& options,
                         const io::TrajectoryReader* stability = nullptr);

}  // namespace cytoquake::app
