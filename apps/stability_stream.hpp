#pragma once
// The streaming stability analysis of `simulate --stability`: an observer of the simulation
// that analyses the configurations its schedule picks and writes their /stability records in
// cycle order. The analysis of cycle c waits for the configuration of cycle c + 1, whose
// motion it projects onto c's modes.
//
// On one process the observer analyses each configuration itself. Under mpirun, process 0
// simulates and streams the configurations to the other processes (a work queue: at most two
// configurations in flight per process; when every one is full, process 0 analyses the next
// configuration itself instead of waiting), which analyse each whole, on their own, with the
// same solvers as the serial stream, and send the records back; process 0 writes them in
// cycle order. The records are the serial stream's, bit for bit (tests/apps/mpi_test.py).
#include <cstdint>
#include <memory>
#include <optional>

#include "apps/stability_spec.hpp"
#include "io/config_toml.hpp"
#include "io/run_file.hpp"
#include "sim/run/observer.hpp"
#include "stability/slepc_session.hpp"

namespace cytoquake::app {

class StreamingStability : public sim::Observer {
 public:
  /// Wall time of the last on_configuration, s (the cycle's stability_seconds).
  const double* seconds() const { return &seconds_; }
  /// The configuration of the cycle a checkpoint ended with, when its record is still due.
  virtual void resume(const sim::Network& net, const sim::MechanicsParams& p, std::int64_t cycle, double t) = 0;
  /// Before a flush: every record but the one that waits for the next configuration is written.
  virtual void drain() {}
  /// The last analysed configuration has no successor: its record goes out without projection.
  virtual void finish() = 0;
  std::int64_t analyzed() const { return analyzed_; }
  /// Of those, the ones analysed on this process (all of them on one process).
  std::int64_t analyzed_here() const { return analyzed_here_; }
  const std::optional<io::Record>& last_record() const { return last_; }
  const std::optional<io::Record>& last_projected() const { return last_projected_; }

 protected:
  explicit StreamingStability(io::RunWriter& w) : w_(w) {}
  void write(const io::Record& rec);
  io::RunWriter& w_;
  double seconds_ = 0.0;
  std::int64_t analyzed_ = 0, analyzed_here_ = 0;

 private:
  std::optional<io::Record> last_, last_projected_;
};

/// The analysis on this process.
std::unique_ptr<StreamingStability> serial_stability(io::RunWriter& w, const StabilitySpec& spec);
/// Process 0 of an MPI run: the analysis on the session's other processes, which run
/// stability_worker(); `cfg` gives them the run's parameters.
std::unique_ptr<StreamingStability> distributed_stability(io::RunWriter& w, const StabilitySpec& spec,
                                                          stability::SlepcSession& session, const io::Config& cfg);

/// The loop of an analysis process (rank > 0): takes configurations from process 0 until it
/// says stop.
void stability_worker(stability::SlepcSession& session);
/// Tells every analysis process to stop (process 0, once, when the run ends whatever way).
void stop_stability_workers(stability::SlepcSession& session);

}  // namespace cytoquake::app
