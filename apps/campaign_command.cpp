// `cytoquake campaign PLAN.toml --out DIR`: the runs of a plan (io/campaign_plan.hpp), each
// `cytoquake simulate` in its own process, N at a time; resumable, with each run's state kept
// in DIR/state/<name>.json and summarised in DIR/campaign.json (docs/campaigns.md).
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <cmath>
#include <csignal>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>
#include <utility>

#include "apps/command_support.hpp"
#include "apps/commands.hpp"
#include "apps/stability_spec.hpp"
#include "cytoquake/version.hpp"
#include "io/atomic_file.hpp"
#include "io/campaign_plan.hpp"
#include "io/format_error.hpp"
#include "io/run_file.hpp"
#include "io/trajectory.hpp"
#include "stability/slepc_session.hpp"

extern char** environ;

namespace cytoquake::app {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

volatile std::sig_atomic_t g_stop = 0;
void on_stop(int) { g_stop = 1; }
void stop_on_signals() {
  struct sigaction sa {};
  sa.sa_handler = on_stop;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return buf;
}

struct Layout {
  fs::path dir;
  fs::path run_file(const io::CampaignRun& r) const { return dir / "runs" / (r.name + ".h5"); }
  fs::path state_file(const io::CampaignRun& r) const { return dir / "state" / (r.name + ".json"); }
  fs::path log_file(const io::CampaignRun& r) const { return dir / "logs" / (r.name + ".log"); }
};

// What a run file holds now.
struct Progress {
  bool exists = false;
  bool readable = false;
  bool writing = false;       ///< another process holds its writer lock
  double t = 0.0;             ///< s, the last cycle's end
  double wall = 0.0;          ///< s, the cycles' wall time
  std::int64_t cycles = 0;    ///< rows of /cycles
  /// Measured rates for the ETA (NaN: nothing measured yet): the wall time of a cycle without
  /// its analysis over the last kRateCycles cycles (the cost grows towards the quasi-steady
  /// state), and of one analysis over the last kRateAnalyses analysed cycles, s.
  double cycle_seconds = std::numeric_limits<double>::quiet_NaN();
  double analysis_seconds = std::numeric_limits<double>::quiet_NaN();
  std::string parameters;     ///< io::campaign_parameters of its configuration
  std::string error;
};

// The writer's lock (io/trajectory.hpp: an exclusive flock on RUN.h5.seg/) tells whether a
// process is writing the run now.
bool locked_by_writer(const fs::path& run) {
  const int fd = ::open((run.string() + ".seg").c_str(), O_RDONLY | O_DIRECTORY);
  if (fd < 0) return false;
  const bool busy = ::flock(fd, LOCK_EX | LOCK_NB) != 0;
  if (!busy) ::flock(fd, LOCK_UN);
  ::close(fd);
  return busy;
}

constexpr std::size_t kRateCycles = 2000;   // 100 s at dt = 0.05 s
constexpr std::size_t kRateAnalyses = 200;

// The --stability schedules among a run's simulate arguments.
std::vector<StabilitySpec> schedules_of(const io::CampaignRun& r) {
  std::vector<StabilitySpec> out;
  for (std::size_t k = 0; k + 1 < r.simulate_args.size(); ++k) {
    if (r.simulate_args[k] != "--stability") continue;
    StabilitySpec spec;
    StabilitySpec::parse_schedule(r.simulate_args[k + 1], spec);
    out.push_back(spec);
  }
  return out;
}

bool analysed(const std::vector<StabilitySpec>& schedules, std::int64_t cycle, double t) {
  for (const auto& s : schedules)
    if (s.analyses(cycle, t)) return true;
  return false;
}

// The mean of the values without those beyond kOutlierFactor times their median: a run
// stopped (SIGSTOP, a suspended job) in a cycle books the pause in that cycle's wall time,
// which would otherwise dominate the rate.
constexpr double kOutlierFactor = 20.0;
double robust_mean(std::vector<double> v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  // (the mean does not need the order, so the copy taken by value is reordered in place)
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  const double median = v[v.size() / 2];
  double sum = 0.0;
  std::size_t n = 0;
  for (double x : v)
    if (x <= kOutlierFactor * median) sum += x, ++n;
  return n ? sum / static_cast<double>(n) : median;
}

// Cycle i of /cycles is cycle i of the run; its stability_seconds is the observer's time,
// which is not zero in a cycle without an analysis: the schedule tells the analysed ones.
void measure_rates(const std::vector<double>& t, const std::vector<double>& wall, const std::vector<double>& stab,
                   const std::vector<StabilitySpec>& schedules, Progress& p) {
  std::vector<double> cycles, analyses;
  for (std::size_t i = wall.size(); i-- > 0 && (cycles.size() < kRateCycles || analyses.size() < kRateAnalyses);) {
    const bool with_analysis = analysed(schedules, static_cast<std::int64_t>(i), t[i]);
    if (cycles.size() < kRateCycles) cycles.push_back(wall[i] - (with_analysis ? stab[i] : 0.0));
    if (with_analysis && analyses.size() < kRateAnalyses) analyses.push_back(stab[i]);
  }
  p.cycle_seconds = robust_mean(std::move(cycles));
  p.analysis_seconds = robust_mean(std::move(analyses));
}

// Opening a run file checks its seals, a read of the whole file: a file that has not changed
// since it was last read (same size and time of the master, no writer) is not read again, so
// that campaign.json, rewritten after every run, does not reread every finished run each time.
Progress progress_of(const fs::path& run, const io::CampaignRun& plan_entry) {
  static std::map<std::string, std::pair<std::string, Progress>> cache;  // path -> (stamp, progress)
  Progress p;
  p.exists = fs::exists(run);
  if (!p.exists) return p;
  p.writing = locked_by_writer(run);
  std::error_code ec;
  const auto size = fs::file_size(run, ec);
  const auto time = fs::last_write_time(run, ec).time_since_epoch().count();
  const std::string stamp = std::to_string(size) + ":" + std::to_string(time);
  if (!p.writing && !ec) {
    const auto it = cache.find(run.string());
    if (it != cache.end() && it->second.first == stamp) return it->second.second;
  }
  try {
    io::TrajectoryReader r(run.string());
    p.parameters = io::campaign_parameters(io::read_run_config(r));
    const std::int64_t n = r.rows(io::kCyclesTable);
    p.cycles = n;
    if (n > 0) {
      p.t = r.value(io::kCyclesTable, "t", n - 1);
      const std::vector<double> wall = r.column(io::kCyclesTable, "wall_seconds");
      // Before version 7 the analysis had no column of its own: the ETA then counts it as cycle time.
      const std::vector<double> stab = r.has_column(io::kCyclesTable, "stability_seconds")
                                           ? r.column(io::kCyclesTable, "stability_seconds")
                                           : std::vector<double>(wall.size(), 0.0);
      for (double w : wall) p.wall += w;
      measure_rates(r.column(io::kCyclesTable, "t"), wall, stab, schedules_of(plan_entry), p);
    }
    p.readable = true;
  } catch (const std::exception& e) {
    p.error = e.what();
  }
  if (!p.writing && !ec) cache[run.string()] = {stamp, p};
  return p;
}

bool complete(const Progress& p, const io::CampaignRun& r) {
  // The last cycle ends within half a time step of the duration (the simulator's own stop rule).
  io::Config cfg = io::parse_config(r.parameters, r.name);
  return p.readable && p.t >= r.duration - 0.5 * cfg.run.dt;
}

// The cost model of a run (docs/campaigns.md): a C33 cycle at the quasi-steady state and a
// full spectrum with IPRs of ~1,650 dofs, one core each (docs/performance.md). The ETA uses
// it for what a run has not measured yet; --slurm requests twice it.
constexpr double kModelCycleSeconds = 0.025;
constexpr double kModelAnalysisSeconds = 1.2;

// The work a run has left after its first `cycles_done` cycles: cycle c ends at (c + 1) dt,
// the last one within half a step of the duration (the simulator's stop rule), and is
// analysed when a --stability schedule of its simulate arguments says so.
struct Workload {
  std::int64_t cycles = 0;
  std::int64_t analyses = 0;
  bool analysed = false;  ///< the run has a streaming analysis at all
};
Workload remaining_work(const io::CampaignRun& r, std::int64_t cycles_done) {
  const io::Config cfg = io::parse_config(r.parameters, r.name);
  const auto total = static_cast<std::int64_t>(std::llround(r.duration / cfg.run.dt));
  Workload w;
  w.cycles = std::max<std::int64_t>(0, total - cycles_done);
  const std::vector<StabilitySpec> schedules = schedules_of(r);
  w.analysed = !schedules.empty();
  if (w.analysed)
    for (std::int64_t c = cycles_done; c < total; ++c)
      if (analysed(schedules, c, static_cast<double>(c + 1) * cfg.run.dt)) ++w.analyses;
  return w;
}

// Seconds of wall time a run has left on one core: its measured rates where it has them, the
// cost model where not; `basis` says which ("measured", "model", or "measured+model").
double eta_seconds(const io::CampaignRun& r, const Progress& p, std::string& basis) {
  const Workload w = remaining_work(r, p.readable ? p.cycles : 0);
  const bool cycle_measured = std::isfinite(p.cycle_seconds);
  const bool analysis_measured = std::isfinite(p.analysis_seconds);
  const bool any_model = (w.cycles > 0 && !cycle_measured) || (w.analyses > 0 && !analysis_measured);
  const bool any_measured = (w.cycles > 0 && cycle_measured) || (w.analyses > 0 && analysis_measured);
  basis = any_model ? (any_measured ? "measured+model" : "model") : "measured";
  const double per_cycle = cycle_measured ? p.cycle_seconds : kModelCycleSeconds;
  const double per_analysis = analysis_measured ? p.analysis_seconds : kModelAnalysisSeconds;
  return per_cycle * static_cast<double>(w.cycles) + per_analysis * static_cast<double>(w.analyses);
}

json read_state(const fs::path& f) {
  if (!fs::exists(f)) return nullptr;
  try {
    return json::parse(io::read_file(f.string()));
  } catch (const std::exception&) {
    return nullptr;  // a state file cut short: the run file decides
  }
}

void write_state(const fs::path& f, const json& j) { io::write_file_atomic(f.string(), j.dump(2) + "\n"); }

std::string last_error_line(const fs::path& log) {
  std::ifstream in(log);
  std::string line, last;
  while (std::getline(in, line))
    if (line.find("error") != std::string::npos) last = line;
  return last;
}

// Every run's state, from its state file and its run file, as DIR/campaign.json holds it.
json summary(const io::CampaignPlan& plan, const Layout& L) {
  json runs = json::array();
  for (std::size_t k = 0; k < plan.runs.size(); ++k) {
    const auto& r = plan.runs[k];
    const json st = read_state(L.state_file(r));
    const Progress p = progress_of(L.run_file(r), r);
    std::string state = st.is_object() ? st.value("state", "pending") : "pending";
    if (p.writing) state = "running";
    else if (state == "running") state = "interrupted";  // its process is gone
    if (complete(p, r) && !p.writing && state != "failed") state = "finished";
    else if (state == "finished" && !complete(p, r)) state = "pending";  // the plan's duration grew since
    runs.push_back(json{{"index", k},
                        {"name", r.name},
                        {"setting", r.name.substr(0, r.name.rfind("-s"))},
                        {"qss_start_s", r.qss_start ? json(*r.qss_start) : json(nullptr)},
                        {"group", r.group},
                        {"condition", r.condition},
                        {"seed", r.seed},
                        {"duration_s", r.duration},
                        {"overrides", r.overrides},
                        {"simulate_args", r.simulate_args},
                        {"file", L.run_file(r).string()},
                        {"state", state},
                        {"simulated_s", p.readable ? json(p.t) : json(nullptr)},
                        {"wall_s", p.readable ? json(p.wall) : json(nullptr)},
                        {"eta_s", nullptr},
                        {"eta_basis", nullptr},
                        {"error", st.is_object() ? st.value("error", "") : ""}});
    if (state != "finished" && state != "failed") {
      std::string basis;
      runs.back()["eta_s"] = eta_seconds(r, p, basis);
      runs.back()["eta_basis"] = basis;
    }
  }
  return json{{"program_version", std::string("cytoquake ") + kVersion}, {"plan", plan.path}, {"runs", runs}};
}

// campaign.json under the directory's lock, so that processes of one campaign (Slurm tasks)
// do not interleave their writes.
void write_summary(const io::CampaignPlan& plan, const Layout& L) {
  const int fd = ::open((L.dir / ".lock").c_str(), O_RDWR | O_CREAT, 0644);
  if (fd >= 0) ::flock(fd, LOCK_EX);
  try {
    io::write_file_atomic((L.dir / "campaign.json").string(), summary(plan, L).dump(2) + "\n");
  } catch (...) {
    if (fd >= 0) ::close(fd);
    throw;
  }
  if (fd >= 0) ::close(fd);
}

struct Job {
  std::size_t index;
  std::vector<std::string> args;  ///< of cytoquake
  bool resume;
};

// What to do with run k: nothing (finished), start, resume; or refuse a changed entry.
std::optional<Job> plan_job(const io::CampaignPlan& plan, std::size_t k, const Layout& L, bool force,
                            std::vector<std::string>& refused) {
  const auto& r = plan.runs[k];
  const fs::path file = L.run_file(r);
  const json st = read_state(L.state_file(r));
  Progress p = progress_of(file, r);
  if (p.writing) return std::nullopt;  // another process runs it
  const bool changed = (st.is_object() && st.value("identity", "") != r.identity()) ||
                       (p.readable && p.parameters != r.parameters);
  if (p.exists && changed) {
    if (!force) {
      refused.push_back(r.name + ": its plan entry changed since it was started (parameters or simulate "
                                 "arguments); --force starts it again from the beginning");
      return std::nullopt;
    }
    io::remove_trajectory(file.string());
    p = Progress{};
  }
  if (p.exists && !p.readable) {
    if (!force) {
      refused.push_back(r.name + ": " + p.error + " (--force starts it again)");
      return std::nullopt;
    }
    io::remove_trajectory(file.string());
    p = Progress{};
  }
  if (complete(p, r)) return std::nullopt;
  Job j{k, {}, p.exists};
  if (p.exists) {
    std::ostringstream d;
    d << std::setprecision(17) << r.duration;
    j.args = {"simulate", "--resume", file.string(), "--duration", d.str(), "--quiet"};
  } else {
    j.args = r.simulate_command(file.string());
  }
  return j;
}

std::string self_exe() {
  std::error_code ec;
  const auto p = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw std::runtime_error("campaign: cannot find its own program (/proc/self/exe)");
  return p.string();
}

// The environment of a run: this process's, without what an MPI launcher put there for it
// (a simulate started with mpirun's variables would take itself for one of mpirun's
// processes); OMPI_ALLOW_RUN_AS_ROOT* stay.
std::vector<std::string> child_environment() {
  std::vector<std::string> env;
  for (char** e = environ; *e; ++e) {
    const std::string v(*e);
    const bool launcher = (v.starts_with("OMPI_") && !v.starts_with("OMPI_ALLOW_RUN_AS_ROOT")) ||
                          v.starts_with("PMIX_") || v.starts_with("PMI_") || v.starts_with("HYDRA_") ||
                          (v.starts_with("OPAL_") && !v.starts_with("OPAL_PREFIX="));
    if (!launcher) env.push_back(v);
  }
  return env;
}

// The child gets its own process group: a terminal's Ctrl-C reaches this process alone, which
// passes exactly one SIGINT on (simulate's clean stop), whatever the signal's origin.
pid_t spawn(const std::string& exe, const std::vector<std::string>& args, const fs::path& log) {
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP);
  posix_spawnattr_setpgroup(&attr, 0);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  posix_spawn_file_actions_adddup2(&fa, STDOUT_FILENO, STDERR_FILENO);
  posix_spawn_file_actions_addopen(&fa, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  std::vector<char*> argv;
  argv.push_back(const_cast<char*>(exe.c_str()));
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  static const std::vector<std::string> env = child_environment();
  std::vector<char*> envp;
  for (const auto& e : env) envp.push_back(const_cast<char*>(e.c_str()));
  envp.push_back(nullptr);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, exe.c_str(), &fa, &attr, argv.data(), envp.data());
  posix_spawn_file_actions_destroy(&fa);
  posix_spawnattr_destroy(&attr);
  if (rc != 0) throw std::runtime_error("campaign: cannot start " + exe + ": " + std::strerror(rc));
  return pid;
}

std::string command_line(const std::vector<std::string>& args) {
  std::string s = "cytoquake";
  for (const auto& a : args) s += " " + a;
  return s;
}

void print_status(const io::CampaignPlan& plan, const Layout& L, bool as_json, std::ostream& os) {
  const json s = summary(plan, L);
  if (as_json) {
    os << s.dump(2) << "\n";
    return;
  }
  std::map<std::string, int> counts;
  double remaining = 0.0;
  bool modelled = false;
  os << std::left << std::setw(4) << "#" << std::setw(44) << "run" << std::setw(12) << "state" << std::right
     << std::setw(20) << "simulated (s)" << std::setw(12) << "wall (s)" << std::setw(12) << "ETA (s)" << "\n";
  for (const auto& r : s["runs"]) {
    const std::string state = r["state"];
    ++counts[state];
    const double dur = r["duration_s"];
    std::ostringstream sim, wall, eta;
    if (r["simulated_s"].is_number()) {
      sim << std::fixed << std::setprecision(1) << r["simulated_s"].get<double>() << " / " << dur;
      wall << std::fixed << std::setprecision(0) << r["wall_s"].get<double>();
    } else {
      sim << "0 / " << dur;
      wall << "n/a";
    }
    if (r["eta_s"].is_number()) {
      const bool model = r["eta_basis"] != "measured";
      eta << std::fixed << std::setprecision(0) << r["eta_s"].get<double>() << (model ? "*" : " ");
      remaining += r["eta_s"].get<double>();
      modelled = modelled || model;
    } else {
      eta << "n/a ";
    }
    os << std::left << std::setw(4) << r["index"].get<int>() << std::setw(44) << r["name"].get<std::string>()
       << std::setw(12) << state << std::right << std::setw(20) << sim.str() << std::setw(12) << wall.str()
       << std::setw(12) << eta.str() << "\n";
    if (!r["error"].get<std::string>().empty()) os << "      " << r["error"].get<std::string>() << "\n";
  }
  os << plan.runs.size() << " runs:";
  for (const auto& [k, v] : counts) os << " " << v << " " << k;
  os << "; " << std::fixed << std::setprecision(0) << remaining << " s of one core's time left\n";
  os << "ETA: each run's measured seconds per cycle (its last " << kRateCycles << " cycles) and per analysis (its last "
     << kRateAnalyses << ") times what it has left";
  if (modelled)
    os << "; * in part from the cost model (" << std::defaultfloat << std::setprecision(3) << kModelCycleSeconds << " s per cycle, "
       << kModelAnalysisSeconds << " s per analysis) where nothing is measured yet";
  os << "\n";
}

// The wall time and memory to request for one run (docs/campaigns.md, "Clusters"): twice the
// cost model's time for the whole run; 512 MB, or 1 GB with the streaming analysis (a C33 run
// with a full spectrum at every cycle peaks at 214 MB). Slurm applies one request to every
// task of an array: the largest.
struct Request {
  double seconds = 0.0;
  std::int64_t megabytes = 512;
};
Request request_of(const io::CampaignRun& r) {
  const Workload w = remaining_work(r, 0);
  return {2.0 * (kModelCycleSeconds * static_cast<double>(w.cycles) +
                 kModelAnalysisSeconds * static_cast<double>(w.analyses)),
          w.analysed ? std::int64_t{1024} : std::int64_t{512}};
}

void write_slurm(const io::CampaignPlan& plan, const CampaignOptions& o) {
  Request worst;
  for (const auto& r : plan.runs) {
    const Request q = request_of(r);
    worst.seconds = std::max(worst.seconds, q.seconds);
    worst.megabytes = std::max(worst.megabytes, q.megabytes);
  }
  const auto minutes = static_cast<std::int64_t>(std::ceil(std::max(600.0, worst.seconds) / 60.0));
  std::ostringstream time;
  time << minutes / (24 * 60) << "-" << std::setw(2) << std::setfill('0') << (minutes / 60) % 24 << ":"
       << std::setw(2) << minutes % 60 << ":00";
  const std::string exe = self_exe(), plan_path = fs::absolute(o.plan).string(), dir = fs::absolute(o.out).string();
  std::ostringstream s;
  s << "#!/bin/bash\n"
    << "# Written by `cytoquake campaign " << o.plan << " --out " << o.out << " --slurm " << o.slurm << "`:\n"
    << "# one array task per run of the plan; a task that is cut off (its time limit, a node failure)\n"
    << "# resumes where its run stopped when the same task is submitted again. Every task runs one\n"
    << "# `simulate` on one core. Requests: docs/campaigns.md, \"Clusters\".\n"
    << "#SBATCH --job-name=cytoquake-" << fs::path(o.plan).stem().string() << "\n"
    << "#SBATCH --array=0-" << plan.runs.size() - 1 << "\n"
    << "#SBATCH --ntasks=1\n"
    << "#SBATCH --cpus-per-task=1\n"
    << "#SBATCH --time=" << time.str() << "\n"
    << "#SBATCH --mem=" << worst.megabytes << "M\n"
    << "#SBATCH --output=" << dir << "/logs/slurm-%A_%a.out\n"
    << "export OPENBLAS_NUM_THREADS=1\n"
    << "exec " << exe << " campaign " << plan_path << " --out " << dir << " --only \"${SLURM_ARRAY_TASK_ID}\" -j 1\n";
  fs::create_directories(fs::absolute(o.out) / "logs");
  io::write_file_atomic(o.slurm, s.str());
  fs::permissions(o.slurm, fs::perms::owner_exec | fs::perms::group_exec, fs::perm_options::add);
  std::cout << o.slurm << ": " << plan.runs.size() << " array tasks, --time=" << time.str() << " --mem="
            << worst.megabytes << "M; submit with `sbatch " << o.slurm << "`\n";
}

// How a run's process ended.
struct ChildEnd {
  int code = 0;    ///< exit status (0 with a signal)
  int signal = 0;  ///< the signal that ended it, or 0
  std::string error;  ///< why it could not start (empty: it ran)
  bool interrupted() const {
    return code == kExitInterrupted || signal == SIGINT || signal == SIGTERM;
  }
  // A minimisation or eigensolver short of its tolerance still writes its run (exit 3).
  bool succeeded() const { return signal == 0 && (code == 0 || code == kExitNotConverged); }
};

std::optional<ChildEnd> reap(pid_t pid, bool wait) {
  int status = 0;
  for (;;) {
    const pid_t r = ::waitpid(pid, &status, wait ? 0 : WNOHANG);
    if (r == 0) return std::nullopt;
    if (r < 0 && errno == EINTR) continue;
    if (r < 0) throw std::runtime_error(std::string("campaign: waitpid: ") + std::strerror(errno));
    break;
  }
  if (WIFSIGNALED(status)) return ChildEnd{0, WTERMSIG(status), ""};
  return ChildEnd{WEXITSTATUS(status), 0, ""};
}

// A process other than 0 under mpirun: runs the runs process 0 hands it, one at a time, each
// as its own simulate process on this node, and reports how each ended.
void campaign_worker(stability::SlepcSession& session, const std::string& exe) {
  for (;;) {
    std::uint64_t item = 0;
    std::string text;
    session.receive_work(item, text);
    if (text.empty()) break;
    json result{{"process", session.rank()}, {"code", 0}, {"signal", 0}};
    try {
      const json m = json::parse(text);
      const pid_t pid = spawn(exe, m.at("args").get<std::vector<std::string>>(), m.at("log").get<std::string>());
      bool forwarded = false;
      std::optional<ChildEnd> end;
      while (!(end = reap(pid, false))) {
        if (g_stop && !forwarded) ::kill(pid, SIGINT), forwarded = true;
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      }
      result["code"] = end->code;
      result["signal"] = end->signal;
    } catch (const std::exception& e) {
      // Process 0 waits for every run it handed out: a run that could not start is reported.
      result["code"] = kExitFailure;
      result["error"] = std::string("process ") + std::to_string(session.rank()) + ": " + e.what();
    }
    session.send(item, result.dump());
  }
  session.finish_sends();
}

}  // namespace

int cmd_campaign(const CampaignOptions& o) {
  // Under mpirun, process 0 hands the runs out and the others run them (each on its node, as
  // its own simulate process); every process reads the plan from the shared filesystem.
  std::optional<stability::SlepcSession> session;
  if (launched_on_several_processes()) {
    session.emplace();
    if (session->rank() != 0) {
      stop_on_signals();
      campaign_worker(*session, self_exe());
      return 0;
    }
  }
  // However process 0 ends (an error included), the others are told to stop, once.
  struct StopWorkers {
    std::optional<stability::SlepcSession>& s;
    ~StopWorkers() {
      if (s)
        for (int p = 1; p < s->size(); ++p) s->send_work(p, 0, "");
    }
  } stop_workers{session};
  if (session && (o.status || o.dry_run || !o.slurm.empty() || o.only))
    throw UsageError("--status, --dry-run, --slurm and --only run on one process (without mpirun)");
  const io::CampaignPlan plan = io::read_campaign_plan(o.plan);
  Layout L{fs::path(o.out)};
  if (o.only && *o.only >= static_cast<std::int64_t>(plan.runs.size()))
    throw UsageError("--only " + std::to_string(*o.only) + ": the plan has runs 0 to " +
                     std::to_string(plan.runs.size() - 1));
  if (!o.slurm.empty()) {
    if (o.only || o.status || o.dry_run) throw UsageError("--slurm writes the script for every run; it takes no --only, --status or --dry-run");
    write_slurm(plan, o);
    return 0;
  }
  if (o.dry_run) {
    for (std::size_t k = 0; k < plan.runs.size(); ++k) {
      if (o.only && static_cast<std::int64_t>(k) != *o.only) continue;
      std::cout << k << " " << plan.runs[k].name << ": "
                << command_line(plan.runs[k].simulate_command(L.run_file(plan.runs[k]).string())) << "\n";
    }
    return 0;
  }
  if (o.status) {
    if (!fs::exists(L.dir / "plan.toml"))
      throw io::FormatError(o.out + ": not a campaign folder (no plan.toml; start the campaign first)");
    print_status(plan, L, o.json, std::cout);
    return 0;
  }
  for (const char* sub : {"runs", "state", "logs"}) fs::create_directories(L.dir / sub);
  io::write_file_atomic((L.dir / "plan.toml").string(), plan.text);

  std::vector<Job> jobs;
  std::vector<std::string> refused;
  for (std::size_t k = 0; k < plan.runs.size(); ++k) {
    if (o.only && static_cast<std::int64_t>(k) != *o.only) continue;
    if (auto j = plan_job(plan, k, L, o.force, refused)) jobs.push_back(std::move(*j));
  }
  for (const auto& r : refused) std::cerr << "cytoquake: campaign: refused: " << r << "\n";

  stop_on_signals();
  const std::string exe = self_exe();
  const int workers = session ? session->size() - 1 : 0;
  const auto slots = static_cast<std::size_t>(
      o.jobs > 0 ? o.jobs : (session ? 1 : std::max(1u, std::thread::hardware_concurrency())));
  std::map<pid_t, std::size_t> local;   // pid -> job
  std::map<int, std::size_t> remote;    // process -> job
  std::vector<int> idle;
  for (int p = workers; p >= 1; --p) idle.push_back(p);
  std::size_t next = 0, failed = 0, finished = 0, interrupted = 0;
  bool forwarded = false;
  std::cout << o.out << ": " << plan.runs.size() << " runs, " << jobs.size() << " to run (" << slots
            << " at a time here" << (workers ? ", 1 on each of " + std::to_string(workers) + " other processes" : "")
            << ")" << (refused.empty() ? "" : ", " + std::to_string(refused.size()) + " refused") << "\n";
  std::cout.flush();

  auto starting = [&](const Job& j) {
    const auto& r = plan.runs[j.index];
    std::ofstream(L.log_file(r), std::ios::app) << "# " << utc_now() << " " << command_line(j.args) << "\n";
    write_state(L.state_file(r), json{{"name", r.name},
                                      {"identity", r.identity()},
                                      {"state", "running"},
                                      {"started", utc_now()},
                                      {"command", command_line(j.args)},
                                      {"error", ""}});
    std::cout << "started " << r.name << (j.resume ? " (resumed)" : "") << "\n";
    std::cout.flush();
  };
  auto ended = [&](const Job& j, const ChildEnd& end) {
    const auto& r = plan.runs[j.index];
    std::string state = "finished", error;
    if (end.interrupted()) {
      state = "interrupted";
      ++interrupted;
    } else if (!end.succeeded()) {
      state = "failed";
      error = !end.error.empty() ? end.error
              : end.signal ? "killed by signal " + std::to_string(end.signal)
                           : last_error_line(L.log_file(r));
      if (error.empty()) error = "exit status " + std::to_string(end.code);
      error += " (log: " + L.log_file(r).string() + ")";
      ++failed;
    } else {
      ++finished;
    }
    write_state(L.state_file(r), json{{"name", r.name},
                                      {"identity", r.identity()},
                                      {"state", state},
                                      {"exit_status", end.code},
                                      {"signal", end.signal},
                                      {"ended", utc_now()},
                                      {"command", command_line(j.args)},
                                      {"error", error}});
    write_summary(plan, L);
    std::cout << state << " " << r.name << (error.empty() ? "" : ": " + error) << "\n";
    std::cout.flush();
  };

  while (next < jobs.size() || !local.empty() || !remote.empty()) {
    bool busy = false;
    while (!g_stop && next < jobs.size() && (local.size() < slots || !idle.empty())) {
      const Job& j = jobs[next];
      starting(j);
      if (!idle.empty()) {
        const int p = idle.back();
        idle.pop_back();
        session->send_work(p, next, json{{"args", j.args}, {"log", L.log_file(plan.runs[j.index]).string()}}.dump());
        remote[p] = next;
      } else {
        local[spawn(exe, j.args, L.log_file(plan.runs[j.index]))] = next;
      }
      ++next;
      busy = true;
    }
    if (g_stop && !forwarded) {
      for (const auto& [pid, k] : local) ::kill(pid, SIGINT);
      forwarded = true;
    }
    for (auto it = local.begin(); it != local.end();) {
      if (const auto end = reap(it->first, false)) {
        ended(jobs[it->second], *end);
        it = local.erase(it);
        busy = true;
      } else {
        ++it;
      }
    }
    std::uint64_t item = 0;
    std::string text;
    while (session && session->poll(item, text)) {
      const json m = json::parse(text);
      const int p = m.at("process").get<int>();
      ended(jobs[static_cast<std::size_t>(item)],
            ChildEnd{m.at("code").get<int>(), m.at("signal").get<int>(), m.value("error", "")});
      remote.erase(p);
      idle.push_back(p);
      busy = true;
    }
    if (!busy) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  write_summary(plan, L);
  std::cout << o.out << ": " << finished << " finished, " << failed << " failed, " << interrupted
            << " interrupted, " << (jobs.size() - next) << " not started; campaign.json holds every run's state\n";
  if (g_stop) return kExitInterrupted;
  return failed > 0 || !refused.empty() ? kExitFailure : 0;
}

}  // namespace cytoquake::app
