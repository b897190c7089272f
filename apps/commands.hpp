#pragma once
// Commands of the cytoquake command line that live outside main.cpp, and the helpers they
// share with it.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "io/config_toml.hpp"
#include "io/trajectory.hpp"
#include "sim/core/network.hpp"
#include "stability/analysis.hpp"

namespace cytoquake::app {

// Exit statuses: 0 success, 1 bad input or failure, 2 usage error (CLI11), 3 a minimiser or
// eigensolver stopped without reaching its tolerance (its output is still written), 130 a
// run stopped by SIGINT/SIGTERM after a final flush.
inline constexpr int kExitFailure = 1;
inline constexpr int kExitNotConverged = 3;
inline constexpr int kExitInterrupted = 130;

/// One configuration to analyse or export: from a network file, or a trajectory snapshot.
struct InputConfiguration {
  std::string label;        ///< "FILE" or "FILE#snapshot I"
  sim::Network network;
  sim::MechanicsParams mechanics;
  std::int64_t snapshot = -1;  ///< -1 for a network file
  std::int64_t cycle = -1;     ///< the snapshot's cycle
  double t = 0.0;              ///< s, the snapshot's time
};

/// True if the file starts with the HDF5 signature.
bool is_hdf5(const std::string& path);
/// Network JSON (with --config or the defaults) or an HDF5 trajectory with --snapshot SPEC
/// (default: the last snapshot); a trajectory carries its own parameters, so --config is
/// refused for it.
std::vector<InputConfiguration> load_inputs(const std::string& input, const std::string& cfg_path,
                                            const std::string& snapshot_spec);

struct StabilitySpec {
  std::int64_t every = 0;  ///< analyse every N-th cycle (0: off)
  stability::AnalysisOptions options;
  /// "every=N" from the command line.
  static std::int64_t parse_every(const std::string& s);
  std::string describe() const;  ///< stored as the run's "stability" attribute (JSON)
  static StabilitySpec from_description(const std::string& json, const std::string& source);
};

/// The /stability record of one analysed configuration (with the projection of the motion
/// to the next cycle, if any).
io::Record stability_record(const stability::ConfigurationAnalysis& a, std::int64_t cycle, double t,
                            const stability::MotionProjection* p);

struct SimulateOptions {
  std::string condition, out, resume;
  std::optional<std::uint64_t> seed;
  std::optional<double> duration;
  std::optional<std::int64_t> snapshot_every;
  std::optional<double> flush_interval;
  bool force = false;
  bool quiet = false;
  StabilitySpec stability;
};

int cmd_simulate(const SimulateOptions& o, const std::vector<std::string>& petsc_args);

}  // namespace cytoquake::app
