// `cytoquake simulate`: the simulation run with its trajectory, checkpoints, progress line and
// optional streaming stability analysis (the stability module as an observer of the
// simulator; stability itself never sees the chemistry).
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <optional>
#include <ctime>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <iomanip>
#include <sstream>

#include "apps/command_support.hpp"
#include "apps/commands.hpp"
#include "analysis/cycle_observables.hpp"
#include "apps/stability_spec.hpp"
#include "apps/stability_stream.hpp"
#include "cytoquake/version.hpp"
#include "io/format_error.hpp"
#include "io/network_json.hpp"
#include "io/record_fields.hpp"
#include "io/run_file.hpp"
#include "sim/run/memory_estimate.hpp"
#include "sim/run/simulation.hpp"
#include "stability/slepc_session.hpp"

namespace cytoquake::app {

namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

constexpr double kProgressRefreshSeconds = 0.25;  // terminal line refresh
constexpr int kProgressPercentStep = 5;           // plain lines without a terminal

std::atomic<bool> g_stop{false};
constexpr double kCancelGraceSeconds = 2.0;
extern "C" void on_signal(int) { g_stop = true; }

double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

std::string clock_text(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "--:--:--";
  const auto s = static_cast<long long>(seconds + 0.5);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%lld:%02lld:%02lld", s / 3600, (s / 60) % 60, s % 60);
  return buf;
}

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return buf;
}

// The per-cycle observables (analysis/cycle_observables.hpp) of every minimised
// configuration, for the trajectory's /cycles rows.
class ObservablesObserver : public sim::Observer {
 public:
  ObservablesObserver(const sim::MechanicsParams& mechanics, const analysis::ObservablesParams& params)
      : tracker_(mechanics, params) {}
  /// The configuration before the first cycle to come (the seed network's, or the one a
  /// checkpoint ended with).
  void prime(const sim::Network& net, double t) { tracker_.prime(net, t); }
  void on_configuration(const sim::CycleRecord& r, const sim::Network& net, sim::ForceField&) override {
    last_ = tracker_.next(net, r.t);
  }
  const analysis::CycleObservables& last() const { return last_; }

 private:
  analysis::CycleObservablesTracker tracker_;
  analysis::CycleObservables last_;
};

// Snapshots and /cycles rows (with the cycle's observables); a cycle's record books the
// stability analysis's time (from `seconds`, the time the analysis spent in the cycle, when
// there is one) in its own column.
class TrajectoryObserver : public sim::Observer {
 public:
  /// `observables` null: a resumed file of a version without their columns.
  TrajectoryObserver(io::RunWriter& w, std::int64_t snapshot_every, const ObservablesObserver* observables)
      : w_(w), every_(snapshot_every), observables_(observables) {}
  void on_configuration(const sim::CycleRecord& r, const sim::Network& net, sim::ForceField& ff) override {
    if (r.cycle % every_ == 0) w_.append(io::kSnapshotsTable, io::snapshot_to_record(r, net, ff.params()));
  }
  void on_cycle(const sim::CycleRecord& r) override {
    static const analysis::CycleObservables none{};
    w_.append(io::kCyclesTable, io::cycle_to_record(r, observables_ ? observables_->last() : none,
                                                    stability_seconds_ ? *stability_seconds_ : 0.0));
  }
  void book_stability_time(const double* seconds) { stability_seconds_ = seconds; }

 private:
  io::RunWriter& w_;
  std::int64_t every_;
  const ObservablesObserver* observables_;
  const double* stability_seconds_ = nullptr;
};

class Progress {
 public:
  Progress(std::int64_t first_cycle, std::int64_t total_cycles, double dt, double kT, bool quiet)
      : first_(first_cycle), total_(total_cycles), dt_(dt), kT_(kT), quiet_(quiet), tty_(::isatty(STDERR_FILENO) == 1) {}
  void update(const sim::CycleRecord& r) {
    if (quiet_) return;
    const std::int64_t done = r.cycle + 1;
    const double wall = since(t0_);
    const double rate = static_cast<double>(done - first_) / std::max(wall, 1e-9);
    const double eta = static_cast<double>(total_ - done) / std::max(rate, 1e-12);
    std::ostringstream line;
    line.setf(std::ios::fixed);
    line.precision(2);
    line << "t = " << r.t << " / " << static_cast<double>(total_) * dt_ << " s  " << rate << " cycles/s  ETA "
         << clock_text(eta) << "  U = " << r.energy / kT_ << " kT  linkers " << r.linkers << "  motors " << r.motors;
    if (tty_) {
      if (since(last_) < kProgressRefreshSeconds && done < total_) return;
      last_ = Clock::now();
      std::cerr << "\r\033[K" << line.str() << std::flush;
      if (done == total_) std::cerr << "\n";
    } else {
      const auto percent = static_cast<int>(100 * done / std::max<std::int64_t>(total_, 1));
      if (percent / kProgressPercentStep > reported_ / kProgressPercentStep || done == total_) {
        reported_ = percent;
        std::cerr << "[" << percent << "%] " << line.str() << "\n" << std::flush;
      }
    }
  }
  void end_line() const {
    if (tty_ && !quiet_) std::cerr << "\n";
  }
  double wall() const { return since(t0_); }

 private:
  std::int64_t first_, total_;
  double dt_, kT_;
  bool quiet_, tty_;
  Clock::time_point t0_ = Clock::now(), last_ = Clock::time_point{};
  int reported_ = -1;
};

sim::SimulationParams params_of(const io::Config& c) { return {c.mechanics, c.minimizer, c.chemistry, c.run}; }

double record_value(const io::Record& r, const std::string& name) {
  static const io::TableSchema table = io::run_schema().table(io::kStabilityTable);
  return io::scalar_field(table, r, name);
}

}  // namespace

// ---------------------------------------------------------------------------------------

// ---------------------------------------------------------------------------------------

int cmd_simulate(const SimulateOptions& o, const std::vector<std::string>& petsc_args) {
  // Under mpirun, process 0 simulates and the others analyse the configurations it streams
  // to them (apps/stability_stream.hpp). They start MPI before anything else and wait for
  // process 0, which tells them to stop however the run ends.
  std::optional<stability::SlepcSession> session;
  if (launched_on_several_processes()) {
    session.emplace(petsc_args);
    if (session->rank() != 0) {
      struct sigaction ignore {};
      ignore.sa_handler = SIG_IGN;  // process 0 decides when the run stops
      sigaction(SIGINT, &ignore, nullptr);
      sigaction(SIGTERM, &ignore, nullptr);
      stability_worker(*session);
      return 0;
    }
  }
  struct StopWorkers {
    std::optional<stability::SlepcSession>& s;
    ~StopWorkers() {
      if (s && s->size() > 1) stop_stability_workers(*s);
    }
  } stop_workers{session};
  const bool resuming = !o.resume.empty();
  if (resuming == !o.condition.empty())
    throw UsageError("give either a condition file or --resume RUN.h5");
  if (resuming && (!o.out.empty() || o.seed || o.snapshot_every || o.stability.every > 0))
    throw UsageError("--resume continues a run with its own output, seed, snapshots and stability "
                     "settings; only --duration, --flush-interval, --memory-limit and --cycle-time-limit may be given");
  io::Config cfg;
  std::uint64_t seed = 0;
  std::optional<sim::SimulationState> state;
  StabilitySpec stab = o.stability;
  std::string out = o.out, condition = o.condition;
  bool last_stability_written = false;
  if (resuming) {
    out = o.resume;
    io::TrajectoryReader r(out);
    cfg = io::read_run_config(r);
    seed = std::stoull(r.attribute("seed"));
    condition = r.attribute("condition");
    const auto cp = r.checkpoint();
    if (!cp) throw io::FormatError(out + ": no checkpoint (the run never completed a flush)");
    state = io::parse_checkpoint(*cp, cfg.mechanics, out);
    if (r.has_attribute("stability")) stab = StabilitySpec::from_description(r.attribute("stability"), out);
    if (stab.every > 0 && r.rows(io::kStabilityTable) > 0) {
      const auto cycles = r.int_column(io::kStabilityTable, "cycle");
      last_stability_written = cycles.back() == state->cycle - 1;
    }
  } else {
    if (out.empty()) throw UsageError("--out RUN.h5 is required for a new run");
    cfg = io::read_config(condition, {.overrides = o.set});
    seed = o.seed ? *o.seed : static_cast<std::uint64_t>(cfg.run.seed);
    cfg.run.seed = static_cast<std::int64_t>(seed);
    if (o.snapshot_every) cfg.run.snapshot_every = *o.snapshot_every;
  }
  if (o.duration) cfg.run.duration = *o.duration;
  if (o.flush_interval) cfg.run.flush_interval = *o.flush_interval;
  // Every check before any output exists.
  sim::SimulationParams params = params_of(cfg);
  try {
    params.validate();
    cfg.observables.validate();
  } catch (const sim::ParamError& e) {
    throw io::FormatError((resuming ? out : condition) + ": " + e.what());
  }
  const std::string input = resuming ? out : condition;
  if (stab.every > 0) (void)stab.analysis_options();  // a malformed spectrum choice fails here
  if (session && stab.every == 0)
    throw UsageError("under mpirun, simulate streams its configurations to the other processes for the stability "
                     "analysis: give --stability every=N (a run without it needs one process)");
  const sim::MemoryEstimate memory = sim::estimate_memory(params);
  const double memory_limit = o.memory_limit_gib ? *o.memory_limit_gib * 1024.0 * 1024.0 * 1024.0
                                                 : sim::available_memory_bytes();
  if (memory_limit > 0.0 && !(memory.bytes <= memory_limit))
    throw io::FormatError(input + ": the run needs an estimated " + sim::format_bytes(memory.bytes) + " (" +
                          memory.breakdown() + "), above the memory limit of " + sim::format_bytes(memory_limit) +
                          (o.memory_limit_gib ? " (--memory-limit)" : " (this machine's memory; --memory-limit GIB)") +
                          "; a smaller run.box_size, lower concentrations or a larger chemistry.compartment_size need less");
  const auto total_cycles = static_cast<std::int64_t>(std::llround(cfg.run.duration / cfg.run.dt));
  if (!state && total_cycles < 1)
    throw io::FormatError(condition + ": run.duration = " + std::to_string(cfg.run.duration) +
                          " s is shorter than half a cycle (run.dt = " + std::to_string(cfg.run.dt) +
                          " s): the run would have no cycle");
  if (state && state->cycle >= total_cycles) {
    std::cout << out << ": already holds " << state->cycle << " cycles (" << state->time
              << " s); give a longer --duration to extend it\n";
    return 0;
  }
  g_stop = false;
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  // A signal lets the current cycle finish (it is saved with the checkpoint) unless its
  // chemistry step or minimisation is still running kCancelGraceSeconds later: then the cycle
  // is abandoned. A cycle that outlasts --cycle-time-limit is abandoned too.
  std::optional<Clock::time_point> stop_seen;
  auto cycle_start = Clock::now();
  bool over_time = false;
  auto cancelled = [&] {
    if (since(cycle_start) > o.cycle_time_limit) {
      over_time = true;
      return true;
    }
    if (!g_stop) return false;
    if (!stop_seen) stop_seen = Clock::now();
    return since(*stop_seen) > kCancelGraceSeconds;
  };
  auto abandoned = [&](const sim::CycleCancelled& e, bool file) {
    std::cerr << "cytoquake: " << (over_time ? "error" : "interrupted") << ": " << e.what();
    if (over_time)
      std::cerr << ", beyond the wall-time limit of " << o.cycle_time_limit
                << " s per cycle (--cycle-time-limit; docs/parameters.md lists what makes a cycle slow)";
    if (file) std::cerr << "; " << out << " keeps the run as of its last flush (--resume continues from there)";
    else std::cerr << "; nothing was written";
    std::cerr << "\n";
    return over_time ? kExitFailure : kExitInterrupted;
  };

  // The simulation is built (and its seed network minimised) before any output exists, so
  // that a failure there leaves nothing behind.
  std::unique_ptr<sim::Simulation> simulation;
  try {
    simulation = state ? std::make_unique<sim::Simulation>(params, *state)
                       : std::make_unique<sim::Simulation>(params, seed, cancelled);
  } catch (const sim::CycleCancelled& e) {
    return abandoned(e, false);
  } catch (const std::bad_alloc&) {
    throw;
  } catch (const std::exception& e) {
    // e.g. more seed filaments than the box holds (run.filaments)
    throw io::FormatError(input + ": " + e.what());
  }
  simulation->set_cancel_check(cancelled);

  std::optional<io::RunWriter> writer;
  if (resuming) {
    writer.emplace(io::RunWriter::resume(out));
  } else {
    io::Attributes attrs{{"config_toml", io::format_config(cfg)},
                         {"condition", condition},
                         {"seed", static_cast<std::int64_t>(seed)},
                         {"program_version", std::string("cytoquake ") + kVersion},
                         {"units", io::kUnitsAttribute},
                         {"created", utc_now()}};
    if (stab.every > 0) attrs["stability"] = stab.describe();
    if (!o.set.empty()) attrs["overrides"] = nlohmann::json(o.set).dump();
    writer.emplace(io::RunWriter::create(out, std::move(attrs), o.force));
  }
  if (stab.every > 0 && !session) session.emplace(petsc_args);

  // Files of run format 8 on have the per-cycle observables' columns.
  std::optional<ObservablesObserver> observables;
  if (writer->version() >= 8) {
    observables.emplace(params.mechanics, cfg.observables);
    observables->prime(simulation->last_configuration(), simulation->time());
    simulation->add_observer(*observables);
  }
  TrajectoryObserver traj(*writer, cfg.run.snapshot_every, observables ? &*observables : nullptr);
  simulation->add_observer(traj);
  std::unique_ptr<StreamingStability> stab_obs;
  if (stab.every > 0) {
    stab_obs = session->size() > 1 ? distributed_stability(*writer, stab, *session, cfg) : serial_stability(*writer, stab);
    simulation->add_observer(*stab_obs);
    traj.book_stability_time(stab_obs->seconds());
    if (state && !last_stability_written)
      stab_obs->resume(simulation->last_configuration(), params.mechanics, state->cycle - 1, state->time);
  }
  auto checkpoint = [&] { return io::format_checkpoint(simulation->state(), params.mechanics); };
  if (!state) writer->flush(checkpoint());  // a resumable file from the first moment

  const std::int64_t first = simulation->cycles();
  Progress progress(first, total_cycles, cfg.run.dt, cfg.mechanics.kT, o.quiet);
  auto last_flush = Clock::now();
  std::array<std::int64_t, sim::kNumReactionKinds> events{};
  std::int64_t not_converged = 0;
  sim::CycleRecord last;
  try {
    while (simulation->cycles() < total_cycles && !g_stop) {
      cycle_start = Clock::now();
      last = simulation->run_cycle();
      for (std::size_t k = 0; k < events.size(); ++k) events[k] += last.events[k];
      if (last.stop_reason != sim::StopReason::ForceTolerance) ++not_converged;
      progress.update(last);
      if (since(last_flush) >= cfg.run.flush_interval) {
        if (stab_obs) stab_obs->drain();
        writer->flush(checkpoint());
        last_flush = Clock::now();
      }
    }
  } catch (const sim::CycleCancelled& e) {
    // A signal inside a long cycle, or a cycle beyond its time limit: it cannot be finished
    // or saved; the file keeps its last checkpoint, which --resume continues.
    writer->discard_pending();
    progress.end_line();
    return abandoned(e, true);
  } catch (...) {
    // The file keeps what the last checkpoint covers: records after it would not match the
    // state a --resume starts from.
    writer->discard_pending();
    progress.end_line();
    throw;
  }
  const bool interrupted = g_stop && simulation->cycles() < total_cycles;
  if (stab_obs) {
    if (interrupted) stab_obs->drain();  // the record waiting for the next cycle is redone by --resume
    else stab_obs->finish();
  }
  writer->flush(checkpoint());
  if (interrupted) progress.end_line();

  const std::int64_t ran = simulation->cycles() - first;
  const double wall = progress.wall();
  const sim::Network& net = simulation->network();
  double filament_length = 0.0;
  for (const auto& f : net.filaments)
    for (std::size_t c = 0; c < f.num_cylinders(); ++c) filament_length += sim::cylinder_rest_length(f, c, cfg.mechanics);
  std::cout.setf(std::ios::fixed);
  std::cout.precision(2);
  std::cout << (interrupted ? "interrupted" : "finished") << ": " << out << "\n"
            << "  cycles " << simulation->cycles() << " (" << ran << " in this session), t = " << simulation->time()
            << " s, wall " << wall << " s (" << static_cast<double>(ran) / std::max(wall, 1e-9) << " cycles/s)\n";
  if (ran > 0) {
    std::cout << "  U = " << last.energy << " pN nm = " << last.energy / cfg.mechanics.kT << " kT; bound linkers "
              << last.linkers << ", motors " << last.motors << "; " << net.filaments.size()
              << " filaments, mean length "
              << (net.filaments.empty() ? std::string("n/a")
                                        : fixed(filament_length / static_cast<double>(net.filaments.size()) / 1000.0, 2))
              << " um\n  events:";
    for (std::size_t k = 0; k < events.size(); ++k)
      if (static_cast<sim::ReactionKind>(k) != sim::ReactionKind::Diffusion)
        std::cout << " " << sim::to_string(static_cast<sim::ReactionKind>(k)) << " " << events[k];
    std::cout << "\n  minimisations short of the force tolerance: " << not_converged << " of " << ran << "\n";
  }
  if (stab_obs) {
    std::cout << "  stability: " << stab_obs->analyzed() << " configurations analysed in this session";
    if (session && session->size() > 1)
      std::cout << " (" << stab_obs->analyzed_here() << " by process 0, the rest by the " << session->size() - 1
                << " others)";
    if (const auto& r = stab_obs->last_record()) {
      std::cout.precision(4);
      std::cout << "; last (cycle " << static_cast<std::int64_t>(record_value(*r, "cycle")) << ", "
                << static_cast<std::int64_t>(record_value(*r, "dofs")) << " dofs): unstable "
                << static_cast<std::int64_t>(record_value(*r, "n_unstable")) << ", soft "
                << static_cast<std::int64_t>(record_value(*r, "n_soft")) << ", stiff "
                << static_cast<std::int64_t>(record_value(*r, "n_stiff")) << ", mean IPR of stable modes "
                << or_na(record_value(*r, "mean_ipr_stable")) << ", noise floor " << std::scientific << std::setprecision(2)
                << record_value(*r, "noise_floor") << " pN/nm" << std::fixed << std::setprecision(4);
    }
    if (const auto& r = stab_obs->last_projected())
      std::cout << "\n  lambda_P of the last projected cycle (" << static_cast<std::int64_t>(record_value(*r, "cycle"))
                << " -> next): " << or_na(record_value(*r, "lambda_p")) << " pN/nm (d^T H d " << record_value(*r, "dHd")
                << ", captured weight " << record_value(*r, "captured_weight") << ")";
    std::cout << "\n";
  }
  return interrupted ? kExitInterrupted : 0;
}

}  // namespace cytoquake::app
