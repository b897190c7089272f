#pragma once
// The subcommands of the cytoquake command line: their options (filled by main.cpp's parser)
// and entry points. Each returns the exit status; errors are thrown, and main prints them.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "apps/spectrum_choice.hpp"
#include "apps/stability_spec.hpp"
#include "apps/usage_error.hpp"
#include "sim/core/network_builder.hpp"
#include "stability/analysis.hpp"

namespace cytoquake::app {

// Exit statuses: 0 success, 1 bad input or failure, 2 usage error, 3 a minimiser or
// eigensolver stopped without reaching its tolerance (its output is still written), 130 a
// run stopped by SIGINT/SIGTERM after a final flush.
inline constexpr int kExitFailure = 1;
inline constexpr int kExitUsage = 2;

inline constexpr int kExitNotConverged = 3;
inline constexpr int kExitInterrupted = 130;

/// Prints every parameter key at its default with unit and valid values (a condition file).
int cmd_params(bool bounds);

struct EnergyOptions {
  std::string network, config;
  bool as_json = false;
};
int cmd_energy(const EnergyOptions& o);

struct MinimizeOptions {
  std::string network, out, config;
  double ftol = 0.0;               ///< pN; 0: the config's
  std::int64_t max_iterations = 0;  ///< 0: the config's
  bool force = false, as_json = false;
};
int cmd_minimize(const MinimizeOptions& o);

struct GenerateOptions {
  sim::RandomNetworkSpec spec;
  std::uint64_t seed = 1;
  std::string out, config;
  bool force = false;
};
int cmd_generate(const GenerateOptions& o);

struct ModesOptions {
  std::string input, cfg_path, export_hessian, out, snapshot, hessian = "colored";
  std::string store = "full";  ///< --out records: full, or minimal (as simulate --stability ...,store=minimal)
  double step = stability::kDefaultHessianStep;
  double lambda_t = stability::kDefaultStiffThreshold;
  stability::SpacingSelection spacing;
  stability::ComponentSpacingOptions component_spacing;
  std::size_t dos_bins = stability::kDosBins;
  SpectrumChoice spectrum;
  std::int64_t distributed_dofs = 0;  ///< 0: the defaults (stability/symmetric_eigen.hpp)
  bool distributed_dofs_given = false;
  bool as_json = false, force = false;
};
int cmd_modes(const ModesOptions& o, const std::vector<std::string>& petsc_args);

struct CrosscheckOptions {
  /// lobpcg is not in the default set: without a preconditioner it does not converge on the
  /// soft-mode cluster of a network (docs/stability.md).
  std::string input, config, snapshot, solvers = "slicing,krylovschur,lapack";
  std::int64_t nev = 20;
  bool as_json = false;
  bool quiet = false;
};
int cmd_crosscheck(const CrosscheckOptions& o, const std::vector<std::string>& petsc_args);

struct ExportOptions {
  std::string input, out, cfg_path, snapshot;
  std::string format;  ///< vtk or json; empty: from the extension of `out`
  std::int64_t mode = -1;    ///< mode index in ascending order of eigenvalue, or -1
  std::int64_t animate = 0;  ///< frames of the oscillation along the mode
  double amplitude = 10.0;   ///< nm, largest bead displacement of the animation
  bool force = false;
};
int cmd_export(const ExportOptions& o, const std::vector<std::string>& petsc_args);

struct StatsOptions {
  std::vector<std::string> runs;
  /// /stability records of each run from elsewhere (`modes RUN.h5 --snapshot ... --out R.h5`),
  /// one per run in the same order; empty: the runs' own
  std::vector<std::string> stability;
  std::string series;                       ///< a plain text series of U instead of runs
  std::string campaign;                     ///< a campaign folder instead of runs (docs/campaigns.md)
  std::int64_t column = 1;                  ///< its value column, from 1
  std::optional<std::int64_t> time_column;  ///< its time column (s), from 1; default index x dt
  double dt = 0.05;                         ///< s between samples of the series
  std::string units = "pN_nm";              ///< of the series: pN_nm or kT
  std::string out;                          ///< REPORT.h5, or empty
  bool force = false;
  double qss_start = 1000.0;  ///< s
  bool qss_start_given = false;  ///< a campaign's groups have their own start unless --qss-start is given
  std::optional<double> coarse_seconds;  ///< a campaign: sum dU over windows of this many seconds (M = S / dt per setting)
  std::optional<double> until;
  double threshold = 100.0;   ///< k_B T
  std::int64_t coarse = 1;
  std::int64_t bootstrap = 1000;
  std::int64_t subsample = 300;  ///< the middle categories drawn down to this many cycles (0: all)
  std::uint64_t seed = 1;        ///< of the bootstrap and the subsample
  bool as_json = false;
};
int cmd_stats(const StatsOptions& o);

struct ObserveOptions {
  std::string run, out;
  bool force = false;
  std::optional<double> voxel_nm;              ///< default: the run's observables.voxel_nm
  std::optional<std::int64_t> edge_threshold;  ///< default: the run's observables.edge_threshold
};
int cmd_observe(const ObserveOptions& o);

struct ForecastOptions {
  std::vector<std::string> runs;
  double qss_start = 1000.0;  ///< s
  std::optional<double> until;
  std::string inputs = "lambda";     ///< analysis/forecast/input_spec.hpp
  std::string target = "release";    ///< release or accumulation
  double threshold = 100.0;          ///< k_B T
  std::int64_t window = 3;           ///< cycles before an event that are labelled too
  std::int64_t pca = 30;             ///< principal components per run (0: none)
  std::int64_t repeats = 5, realisations = 5;
  std::uint64_t seed = 1;
  bool shuffle_labels = false;
  std::string split = "random";      ///< random or blocked
  std::string fit = "all";           ///< standardisation and PCA over all samples, or train
  std::string model = "auto";        ///< auto, network or logistic
  std::optional<std::string> hidden;  ///< units per layer, "30,30,30" (default: the study's)
  std::optional<std::int64_t> epochs, batch;
  std::optional<double> l2;  ///< network: penalty on the weight matrices (default: the study's 0.05)
  std::string out;
  bool force = false, as_json = false, quiet = false;
};
int cmd_forecast(const ForecastOptions& o);

struct CampaignOptions {
  std::string plan, out;
  std::int64_t jobs = 0;             ///< runs at a time (0: the number of cores)
  std::optional<std::int64_t> only;  ///< run this one run of the plan (index from 0)
  std::string slurm;                 ///< write an sbatch array script here instead of running
  bool status = false, dry_run = false, force = false;
  bool json = false;  ///< --status as JSON
};
int cmd_campaign(const CampaignOptions& o);

struct SimulateOptions {
  std::string condition, out, resume;
  std::optional<std::uint64_t> seed;
  std::optional<double> duration;
  std::optional<std::int64_t> snapshot_every;
  std::optional<double> flush_interval;
  std::optional<double> memory_limit_gib;  ///< default: the machine's memory
  double cycle_time_limit = 3600.0;        ///< wall seconds of one cycle's chemistry and minimisation
  std::vector<std::string> set;            ///< "section.key=VALUE" overrides of the condition's keys
  bool force = false;
  bool quiet = false;
  StabilitySpec stability;
};
int cmd_simulate(const SimulateOptions& o, const std::vector<std::string>& petsc_args);

}  // namespace cytoquake::app
