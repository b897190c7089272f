// cytoquake command line: argument parsing only; each subcommand is apps/*_command.cpp (or
// apps/network_commands.cpp, apps/simulate_command.cpp), the work is done by the sim, io and
// stability libraries.
#include <CLI/CLI.hpp>
#include <iostream>
#include <new>
#include <string>
#include <vector>

#include "apps/allocator.hpp"
#include "apps/commands.hpp"
#include "cytoquake/version.hpp"
#include "io/trajectory.hpp"

using namespace cytoquake;

namespace {

// CLI11's PositiveNumber and NonNegativeNumber say "Value 0 not in range 0.000000 to 1.8e308";
// these say what the value must be. A number that does not parse is left to the option's own
// conversion, which names the expected type.
CLI::Validator number_check(bool allow_zero) {
  return CLI::Validator(
      [allow_zero](std::string& text) -> std::string {
        double v = 0.0;
        try {
          std::size_t used = 0;
          v = std::stod(text, &used);
          if (used != text.size()) return std::string();
        } catch (const std::exception&) {
          return std::string();
        }
        if (allow_zero ? v >= 0.0 : v > 0.0) return std::string();
        return "must be " + std::string(allow_zero ? ">= 0" : "> 0") + " (got " + text + ")";
      },
      allow_zero ? "NONNEGATIVE" : "POSITIVE");
}
const CLI::Validator kPositive = number_check(false);
const CLI::Validator kNonNegative = number_check(true);

}  // namespace

int main(int argc, char** argv) {
  cytoquake::io::hdf5_no_cleanup_at_exit();
  app::configure_allocator();
  // Everything after a bare `--` goes to the PETSc/SLEPc options database.
  std::vector<std::string> petsc_args;
  for (int i = 1; i < argc; ++i)
    if (std::string(argv[i]) == "--") {
      petsc_args.assign(argv + i + 1, argv + argc);
      argc = i;
      break;
    }

  CLI::App app{"cytoquake: mechanical stability analysis of active cytoskeletal networks"};
  app.set_version_flag("--version", std::string("cytoquake ") + kVersion);
  app.require_subcommand(1);

  auto* params = app.add_subcommand("params", "Print every parameter key at its default, with units and valid values");
  bool params_bounds = false;
  params->add_flag("--bounds", params_bounds, "print each key's valid range and why it ends there (Markdown table)");

  app::EnergyOptions eno;
  auto* energy = app.add_subcommand("energy", "Energy of a network, per term, and its largest bead force");
  energy->add_option("network", eno.network, "network JSON file")->required();
  energy->add_option("--config", eno.config, "parameter file (TOML)");
  energy->add_flag("--json", eno.as_json, "print one JSON object");

  app::MinimizeOptions mno;
  auto* minimize = app.add_subcommand("minimize", "Minimise the mechanical energy and write the minimised network");
  minimize->add_option("network", mno.network, "network JSON file")->required();
  minimize->add_option("--out", mno.out, "output network JSON file")->required();
  minimize->add_option("--config", mno.config, "parameter file (TOML)");
  minimize->add_option("--ftol", mno.ftol, "force tolerance F_T in pN (overrides the config)")
      ->check(kPositive);
  minimize->add_option("--max-iterations", mno.max_iterations, "iteration cap (overrides the config)")
      ->check(kPositive);
  minimize->add_flag("--force", mno.force, "overwrite an existing output file");
  minimize->add_flag("--json", mno.as_json, "print one JSON object");

  app::GenerateOptions go;
  sim::RandomNetworkSpec& spec = go.spec;
  double box_side = 1000.0;
  auto* generate = app.add_subcommand("generate", "Write a reproducible random network");
  generate->add_option("--out", go.out, "output network JSON file")->required();
  generate->add_option("--seed", go.seed, "RNG seed")->capture_default_str();
  generate->add_option("--box", box_side, "cubic box side, nm")->capture_default_str()->check(kPositive);
  generate->add_option("--filaments", spec.filaments, "number of filaments")->capture_default_str();
  generate->add_option("--cylinders", spec.cylinders_per_filament, "full cylinders per filament")
      ->capture_default_str()
      ->check(kPositive);
  generate->add_option("--linkers", spec.linkers, "bound alpha-actinin linkers")->capture_default_str();
  generate->add_option("--motors", spec.motors, "bound NMIIA minifilaments")->capture_default_str();
  generate->add_option("--hinge-sd", spec.hinge_angle_sd, "hinge deflection standard deviation, rad")
      ->capture_default_str()
      ->check(kNonNegative);
  generate->add_option("--config", go.config, "parameter file (TOML)");
  generate->add_flag("--force", go.force, "overwrite an existing output file");

  app::ModesOptions mo;
  auto* modes = app.add_subcommand("modes", "Hessian spectrum and mode measures of a network (-- PETSc options)");
  modes->add_option("input", mo.input, "network JSON file or HDF5 trajectory")->required();
  modes->add_option("--snapshot", mo.snapshot, "trajectory snapshots: I, A:B (half-open) or all (default: the last)");
  modes->add_option("--out", mo.out, "write the results as an HDF5 /stability table");
  modes->add_option("--store", mo.store, "--out records: full (default) or minimal (no residuals, DOS, histograms)")
      ->check(CLI::IsMember({"full", "minimal"}));
  modes->add_option("--config", mo.cfg_path, "parameter file (TOML)");
  modes->add_flag("--full", mo.spectrum.full, "full spectrum (the default up to 6000 dofs, else the 100 smallest)");
  modes->add_option("--nev", mo.spectrum.nev, "number of eigenpairs of a partial spectrum")->check(kPositive);
  modes->add_option("--which", mo.spectrum.which, "with --nev: smallest (the default), largest or target:X");
  modes->add_option("--interval", mo.spectrum.interval, "every eigenpair in A:B (pN/nm), by spectrum slicing");
  modes->add_option("--hessian", mo.hessian, "assembly: colored (default) or naive")
      ->check(CLI::IsMember({"colored", "naive"}));
  modes->add_option("--step", mo.step, "finite-difference step, nm")->capture_default_str()->check(kPositive);
  modes->add_option("--lambda-t", mo.lambda_t, "soft/stiff threshold, pN/nm")
      ->capture_default_str()
      ->check(kPositive);
  modes->add_option("--spacing-lambda-max", mo.spacing.lambda_max, "level spacings: modes below this, pN/nm")
      ->capture_default_str();
  modes->add_option("--spacing-ipr-min", mo.spacing.ipr_min, "level spacings: modes with IPR above this")
      ->capture_default_str();
  modes->add_option("--spacing-floppy-fraction", mo.component_spacing.floppy_fraction,
                    "level spacings per component: modes below this fraction of lambda_T are floppy, left out")
      ->capture_default_str()
      ->check(kNonNegative);
  modes->add_option("--spacing-window", mo.component_spacing.unfolding_window,
                    "level spacings per component: spacings in the local mean that unfolds each")
      ->capture_default_str()
      ->check(kPositive);
  modes->add_option("--spacing-min-levels", mo.component_spacing.min_levels,
                    "level spacings per component: components with fewer levels are not pooled")
      ->capture_default_str()
      ->check(CLI::Range(3, 1000000));
  modes->add_option("--dos-bins", mo.dos_bins, "density-of-states bins")
      ->capture_default_str()
      ->check(kPositive);
  auto* distributed_opt =
      modes->add_option("--distributed-dofs", mo.distributed_dofs,
                        "under mpirun: components from this many dofs on are solved by all processes together "
                        "(default 4000 for partial spectra, 20000 for dense ones)")
          ->check(kPositive);
  modes->add_option("--export-hessian", mo.export_hessian, "write the symmetrised Hessian (Matrix Market)");
  modes->add_flag("--force", mo.force, "overwrite an existing --export-hessian or --out file");
  modes->add_flag("--json", mo.as_json, "print one JSON object");

  app::CrosscheckOptions co;
  auto* cross = app.add_subcommand("crosscheck", "Compare eigensolvers on one Hessian (-- PETSc options)");
  cross->add_option("input", co.input, "network JSON file or HDF5 trajectory")->required();
  cross->add_option("--snapshot", co.snapshot, "trajectory snapshot I (default: the last)");
  cross->add_option("--config", co.config, "parameter file (TOML)");
  cross->add_option("--nev", co.nev, "number of smallest eigenpairs")->capture_default_str()->check(kPositive);
  cross->add_option("--solvers", co.solvers,
                    "comma-separated: lapack, slicing, krylovschur, lanczos, arnoldi, lobpcg, rqcg, gd, jd")
      ->capture_default_str();
  cross->add_flag("--json", co.as_json, "print one JSON object");
  cross->add_flag("--quiet", co.quiet, "no progress lines");

  app::ExportOptions eo;
  auto* exporter = app.add_subcommand("export", "Write a network as VTK (ParaView) or JSON, optionally with a mode");
  exporter->add_option("input", eo.input, "network JSON file or HDF5 trajectory")->required();
  exporter->add_option("--snapshot", eo.snapshot, "trajectory snapshots: I, or A:B for a VTK series (default: the last)");
  exporter->add_option("--out", eo.out, "output file (numbered with --animate)")->required();
  exporter->add_option("--format", eo.format, "vtk or json (default: from the extension of --out)")
      ->check(CLI::IsMember({"vtk", "json"}));
  exporter->add_option("--mode", eo.mode, "add mode K (0 = lowest eigenvalue) as point vectors");
  exporter->add_option("--animate", eo.animate, "write N frames oscillating along the mode")
      ->check(kPositive);
  exporter->add_option("--amplitude", eo.amplitude, "largest bead displacement of the animation, nm")
      ->capture_default_str()
      ->check(kPositive);
  exporter->add_option("--config", eo.cfg_path, "parameter file (TOML)");
  exporter->add_flag("--force", eo.force, "overwrite existing output files");

  app::ObserveOptions obo;
  double obo_voxel = 0.0;
  std::int64_t obo_edge = 0;
  auto* observe = app.add_subcommand("observe", "Per-cycle observables (displacements, tension entropy, connectivity) from a run's snapshots");
  observe->add_option("run", obo.run, "run file (HDF5)")->required();
  observe->add_option("--out", obo.out, "OBS.h5 to write (docs/trajectory-format.md, 'Observables files')");
  observe->add_flag("--force", obo.force, "overwrite an existing --out file");
  auto* voxel_opt = observe->add_option("--voxel-nm", obo_voxel, "voxel edge of the tension entropy, nm (default: the run's)");
  auto* edge_opt = observe->add_option("--edge-threshold", obo_edge, "linkers for an edge of the filament graph (default: the run's)");
  app::StatsOptions sto;
  auto* stats = app.add_subcommand("stats", "Statistics of the energy increments of runs (tails, Weibull fits, PSD, semivariogram)");
  stats->add_option("runs", sto.runs, "run files (HDF5)");
  stats->add_option("--series", sto.series, "a plain text series of U instead of runs (one value a line, or columns)");
  stats->add_option("--stability", sto.stability,
                    "each run's /stability records from `modes RUN.h5 --snapshot ... --out R.h5` (one per run, in order)");
  stats->add_option("--column", sto.column, "the series' value column, from 1 (default 1)")->check(kPositive);
  std::int64_t sto_time_column = 0;
  auto* time_col_opt = stats->add_option("--time-column", sto_time_column, "the series' time column (s), from 1")
                           ->check(kPositive);
  stats->add_option("--dt", sto.dt, "s between the series' samples (default 0.05)")->check(kPositive);
  stats->add_option("--units", sto.units, "the series' energy unit (default pN_nm)")
      ->check(CLI::IsMember({"pN_nm", "kT"}));
  auto* sto_qss_opt = stats->add_option("--qss-start", sto.qss_start, "window start, s (default 1000; a campaign: its groups')")
                          ->check(kNonNegative);
  stats->add_option("--campaign", sto.campaign, "a campaign folder: every setting's runs together (docs/campaigns.md)");
  double sto_until = 0.0;
  auto* until_opt = stats->add_option("--until", sto_until, "window end, s (exclusive; default: the end of the run)")
                        ->check(kPositive);
  stats->add_option("--threshold", sto.threshold, "event threshold on |dU|, k_B T (default 100)")
      ->check(kPositive);
  stats->add_option("--coarse", sto.coarse, "sum dU over windows of M cycles (default 1)")->check(kPositive);
  double sto_coarse_s = 0.0;
  auto* coarse_s_opt = stats->add_option("--coarse-seconds", sto_coarse_s,
                                         "a campaign: sum dU over windows of S seconds (M = S / dt of each setting)")
                           ->check(kPositive);
  stats->add_option("--bootstrap", sto.bootstrap, "bootstrap resamples of the intervals (default 1000)")
      ->check(CLI::Range(std::int64_t{2}, std::int64_t{1000000}));
  stats->add_option("--subsample", sto.subsample,
                    "cycles the two middle categories are drawn down to for the rank-sum tests (default 300; 0: all)")
      ->check(kNonNegative);
  stats->add_option("--seed", sto.seed, "seed of the bootstrap and the subsample (default 1)");
  stats->add_flag("--json", sto.as_json, "print one JSON object");
  stats->add_option("--out", sto.out, "also write every number and curve to REPORT.h5 (docs/statistics.md)");
  stats->add_flag("--force", sto.force, "overwrite an existing --out file");

  app::ForecastOptions fco;
  auto* forecast = app.add_subcommand("forecast", "Forecast cytoquakes from the Hessian spectrum and U (the study's classifier)");
  forecast->add_option("runs", fco.runs, "run files (HDF5) of one condition")->required();
  forecast->add_option("--qss-start", fco.qss_start, "window start, s (default 1000)")->check(kNonNegative);
  double fco_until = 0.0;
  auto* fco_until_opt = forecast->add_option("--until", fco_until, "window end, s (exclusive; default: the end)")
                            ->check(kPositive);
  forecast->add_option("--inputs", fco.inputs, "lambda, ipr (with lambda), soft, stiff, lambda_min, U joined by + (default lambda)");
  forecast->add_option("--target", fco.target, "release (dU <= -T, default) or accumulation (dU >= +T)")
      ->check(CLI::IsMember({"release", "accumulation"}));
  forecast->add_option("--threshold", fco.threshold, "event threshold T, k_B T (default 100)")->check(kPositive);
  forecast->add_option("--window", fco.window, "cycles before an event labelled too (default 3)")
      ->check(CLI::Range(std::int64_t{0}, std::int64_t{100000}));
  forecast->add_option("--pca", fco.pca, "principal components per run (default 30; 0: none)")
      ->check(CLI::Range(std::int64_t{0}, std::int64_t{100000}));
  forecast->add_option("--repeats", fco.repeats, "train/test splits (default 5)")->check(CLI::Range(std::int64_t{1}, std::int64_t{10000}));
  forecast->add_option("--realisations", fco.realisations, "trainings per split (default 5)")
      ->check(CLI::Range(std::int64_t{1}, std::int64_t{10000}));
  forecast->add_option("--seed", fco.seed, "seed of the splits, subsets and trainings (default 1)");
  forecast->add_flag("--shuffle-labels", fco.shuffle_labels, "control: train on permuted labels (AUC near 0.5)");
  forecast->add_option("--split", fco.split, "random (the study's 2/3 - 1/3, default) or blocked (contiguous thirds)")
      ->check(CLI::IsMember({"random", "blocked"}));
  forecast->add_option("--fit", fco.fit, "standardisation and PCA fitted on all samples (the study's, default) or train")
      ->check(CLI::IsMember({"all", "train"}));
  forecast->add_option("--model", fco.model, "auto (default: logistic for U and lambda_min), network or logistic")
      ->check(CLI::IsMember({"auto", "network", "logistic"}));
  std::string fco_hidden;
  std::int64_t fco_epochs = 0, fco_batch = 0;
  double fco_l2 = 0.0;
  auto* fco_hidden_opt = forecast->add_option("--hidden", fco_hidden, "network: units per hidden layer, e.g. 30,30,30");
  auto* fco_epochs_opt = forecast->add_option("--epochs", fco_epochs, "network: epochs (default 400, several runs 200)")
                             ->check(CLI::Range(std::int64_t{1}, std::int64_t{1000000}));
  auto* fco_batch_opt = forecast->add_option("--batch", fco_batch, "network: samples per batch (default 1000, several runs 10000)")
                            ->check(CLI::Range(std::int64_t{1}, std::int64_t{100000000}));
  auto* fco_l2_opt = forecast->add_option("--l2", fco_l2, "network: penalty L2 * sum w^2 on the weight matrices (default 0.05, the study's)")
                         ->check(kNonNegative);
  forecast->add_option("--out", fco.out, "write the evaluations, ROC and PR curves and scores to FORECAST.h5");
  forecast->add_flag("--force", fco.force, "overwrite an existing --out file");
  forecast->add_flag("--json", fco.as_json, "print one JSON object");
  forecast->add_flag("--quiet", fco.quiet, "no progress line");

  app::CampaignOptions cao;
  auto* campaign = app.add_subcommand("campaign", "Run the runs of a plan (groups of conditions, seeds, sweeps): resumable, N at a time");
  campaign->add_option("plan", cao.plan, "plan file (TOML, docs/campaigns.md)")->required();
  campaign->add_option("--out", cao.out, "campaign folder (runs/, state/, logs/, campaign.json)")->required();
  campaign->add_option("-j,--jobs", cao.jobs, "runs at a time (default: the number of cores; under mpirun 1 on process 0)")
      ->check(CLI::Range(std::int64_t{1}, std::int64_t{100000}));
  std::int64_t cao_only = 0;
  auto* cao_only_opt = campaign->add_option("--only", cao_only, "run only run K of the plan (from 0; a Slurm array task)")
                           ->check(kNonNegative);
  campaign->add_option("--slurm", cao.slurm, "write an sbatch array script (one task per run) and exit");
  auto* cao_status_opt = campaign->add_flag("--status", cao.status, "print every run's state, simulated time, wall time and ETA, and exit");
  campaign->add_flag("--json", cao.json, "with --status: the same as JSON (campaign.json's content, as of now)")->needs(cao_status_opt);
  campaign->add_flag("--dry-run", cao.dry_run, "print the runs and their commands, and exit");
  campaign->add_flag("--force", cao.force, "start runs whose plan entry changed (or whose file is damaged) again");

  app::SimulateOptions so;
  std::string stability_every, so_hessian = "colored";
  std::uint64_t so_seed = 0;
  double so_duration = 0.0, so_flush = 0.0;
  std::int64_t so_snap = 0;
  auto* simulate = app.add_subcommand("simulate", "Run the mechanochemical simulation into an HDF5 trajectory");
  simulate->add_option("condition", so.condition, "condition file (TOML: [mechanics] [minimizer] [chemistry] [run])");
  simulate->add_option("--out", so.out, "output trajectory (HDF5)");
  simulate->add_option("--resume", so.resume, "continue the run in this trajectory from its last checkpoint");
  auto* seed_opt = simulate->add_option("--seed", so_seed, "RNG seed (overrides run.seed)");
  auto* dur_opt = simulate->add_option("--duration", so_duration, "total simulated time, s (overrides run.duration)")
                      ->check(kPositive);
  simulate->add_option("--set", so.set, "override a condition key: section.key=VALUE (repeatable)")->allow_extra_args(false);
  auto* snap_opt = simulate->add_option("--snapshot-every", so_snap, "cycles between snapshots (1: every cycle)")
                       ->check(kPositive);
  auto* flush_opt = simulate->add_option("--flush-interval", so_flush, "wall seconds between flushes")
                        ->check(kPositive);
  simulate->add_option("--stability", stability_every,
                       "streaming stability analysis: every=N[,from=S][,until=S][,store=full|minimal]");
  simulate->add_flag("--full", so.stability.spectrum.full, "stability: full spectrum");
  simulate->add_option("--nev", so.stability.spectrum.nev, "stability: eigenpairs of a partial spectrum")
      ->check(kPositive);
  simulate->add_option("--which", so.stability.spectrum.which, "stability: smallest, largest or target:X");
  simulate->add_option("--interval", so.stability.spectrum.interval, "stability: eigenpairs in A:B (pN/nm)");
  simulate->add_option("--hessian", so_hessian, "stability: colored (default) or naive")
      ->check(CLI::IsMember({"colored", "naive"}));
  simulate->add_option("--step", so.stability.options.hessian.step, "stability: finite-difference step, nm")
      ->check(kPositive);
  simulate->add_option("--lambda-t", so.stability.options.lambda_t, "stability: soft/stiff threshold, pN/nm")
      ->check(kPositive);
  double so_memory = 0.0;
  auto* memory_opt = simulate->add_option("--memory-limit", so_memory,
                                          "GiB the run's memory estimate may reach (default: the machine's memory)")
                         ->check(kPositive);
  simulate->add_option("--cycle-time-limit", so.cycle_time_limit,
                       "wall seconds one cycle's chemistry and minimisation may take (default 3600)")
      ->check(kPositive);
  simulate->add_flag("--force", so.force, "overwrite an existing output trajectory");
  simulate->add_flag("--quiet", so.quiet, "no progress line");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version print and succeed; every other parse error is a usage error.
    const int rc = app.exit(e);
    return rc == 0 ? 0 : app::kExitUsage;
  }
  try {
    if (*params) return app::cmd_params(params_bounds);
    if (*stats) {
      if (*until_opt) sto.until = sto_until;
      if (*time_col_opt) sto.time_column = sto_time_column;
      sto.qss_start_given = sto_qss_opt->count() > 0;
      if (*coarse_s_opt) {
        if (sto.campaign.empty()) throw app::UsageError("--coarse-seconds applies to --campaign (a run takes --coarse M)");
        if (stats->count("--coarse") > 0) throw app::UsageError("--coarse-seconds and --coarse exclude each other");
        sto.coarse_seconds = sto_coarse_s;
      }
      if ((!sto.runs.empty()) + (!sto.series.empty()) + (!sto.campaign.empty()) != 1)
        throw app::UsageError("stats takes run files, --series FILE or --campaign DIR (one of the three)");
      if (!sto.stability.empty() && sto.stability.size() != sto.runs.size())
        throw app::UsageError("--stability: one records file per run, in the runs' order (" +
                              std::to_string(sto.runs.size()) + " runs, " + std::to_string(sto.stability.size()) +
                              " files)");
      for (const char* name : {"--column", "--time-column", "--dt", "--units"})
        if (stats->count(name) > 0 && sto.series.empty())
          throw app::UsageError(std::string(name) + " applies to --series only");
      return app::cmd_stats(sto);
    }
    if (*campaign) {
      if (*cao_only_opt) cao.only = cao_only;
      return app::cmd_campaign(cao);
    }
    if (*forecast) {
      if (*fco_until_opt) fco.until = fco_until;
      if (*fco_hidden_opt) fco.hidden = fco_hidden;
      if (*fco_epochs_opt) fco.epochs = fco_epochs;
      if (*fco_batch_opt) fco.batch = fco_batch;
      if (*fco_l2_opt) fco.l2 = fco_l2;
      return app::cmd_forecast(fco);
    }
    if (*observe) {
      if (*voxel_opt) obo.voxel_nm = obo_voxel;
      if (*edge_opt) obo.edge_threshold = obo_edge;
      return app::cmd_observe(obo);
    }
    if (*energy) return app::cmd_energy(eno);
    if (*minimize) return app::cmd_minimize(mno);
    if (*modes) {
      mo.distributed_dofs_given = distributed_opt->count() > 0;
      if (modes->count("--store") > 0 && mo.out.empty() && !mo.as_json)
        throw app::UsageError("--store applies to the records of --out and --json");
      return app::cmd_modes(mo, petsc_args);
    }
    if (*simulate) {
      if (*seed_opt) so.seed = so_seed;
      if (*dur_opt) so.duration = so_duration;
      if (*snap_opt) so.snapshot_every = so_snap;
      if (*flush_opt) so.flush_interval = so_flush;
      if (*memory_opt) so.memory_limit_gib = so_memory;
      if (!so.set.empty() && !so.resume.empty())
        throw app::UsageError("--set applies to a new run; --resume continues a run with its own parameters");
      if (!stability_every.empty()) app::StabilitySpec::parse_schedule(stability_every, so.stability);
      // The analysis options mean nothing without the analysis: no option is silently ignored.
      for (const char* name : {"--full", "--nev", "--which", "--interval", "--hessian", "--step", "--lambda-t"})
        if (simulate->count(name) > 0 && stability_every.empty())
          throw app::UsageError(std::string(name) + (so.resume.empty()
                                                         ? " sets up the streaming stability analysis: give --stability every=N too"
                                                         : ": --resume continues a run with its own stability settings"));
      so.stability.options.hessian.method = stability::hessian_method_from_string(so_hessian);
      return app::cmd_simulate(so, petsc_args);
    }
    if (*exporter) return app::cmd_export(eo, petsc_args);
    if (*cross) return app::cmd_crosscheck(co, petsc_args);
    if (*generate) {
      spec.box = {box_side, box_side, box_side};
      return app::cmd_generate(go);
    }
  } catch (const app::UsageError& e) {
    std::cerr << "cytoquake: usage error: " << e.what() << "\n";
    return app::kExitUsage;
  } catch (const std::bad_alloc&) {
    std::cerr << "cytoquake: error: out of memory (an allocation failed); outputs already written are complete "
                 "as of their last flush\n";
    return app::kExitFailure;
  } catch (const std::exception& e) {
    std::cerr << "cytoquake: error: " << e.what() << "\n";
    return app::kExitFailure;
  }
  return app::kExitFailure;
}
