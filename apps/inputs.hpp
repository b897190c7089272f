#pragma once
// The configurations `modes`, `export` and `crosscheck` work on: a network file, or
// snapshots of a trajectory.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sim/core/mechanics_params.hpp"
#include "sim/core/network.hpp"

namespace cytoquake::app {

/// One configuration to analyse or export: from a network file, or a trajectory snapshot.
struct InputConfiguration {
  std::string label;        ///< "FILE" or "FILE#snapshot I"
  sim::Network network;
  sim::MechanicsParams mechanics;
  std::int64_t snapshot = -1;  ///< -1 for a network file
  std::int64_t cycle = -1;     ///< the snapshot's cycle
  double t = 0.0;              ///< s, the snapshot's time
  nlohmann::json meta = nlohmann::json::object();  ///< a network file's `meta` (empty for a snapshot)
};

/// True if the file starts with the HDF5 signature.
bool is_hdf5(const std::string& path);
/// Network JSON (with --config or the defaults) or an HDF5 trajectory with --snapshot SPEC
/// (default: the last snapshot); a trajectory carries its own parameters, so --config is
/// refused for it. Throws io::FormatError naming the file, UsageError for an option that does
/// not apply to the input.
std::vector<InputConfiguration> load_inputs(const std::string& input, const std::string& cfg_path,
                                            const std::string& snapshot_spec);

}  // namespace cytoquake::app
