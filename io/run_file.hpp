#pragma once
// The simulator's trajectory file: the tables and columns of a run (docs/trajectory-format.md),
// conversions between simulator data and trajectory records, the snapshot that rebuilds a
// network, and the checkpoint stored with every flush.
#include <cstdint>
#include <string>
#include <vector>

#include "io/config_toml.hpp"
#include "io/trajectory.hpp"
#include "sim/core/network.hpp"
#include "sim/run/observer.hpp"
#include "sim/run/simulation.hpp"

namespace cytoquake::io {

inline constexpr const char* kCyclesTable = "cycles";
inline constexpr const char* kSnapshotsTable = "snapshots";
inline constexpr const char* kStabilityTable = "stability";

/// Names of the scalar and array columns of the /stability table, in schema order (float
/// scalars, then int scalars; float arrays). Their meaning: docs/trajectory-format.md.
std::vector<std::string> stability_float_scalars();
std::vector<std::string> stability_int_scalars();
std::vector<std::string> stability_float_arrays();

TrajectorySchema run_schema();

Record cycle_to_record(const sim::CycleRecord& r);
/// A snapshot: everything that rebuilds the energy function (with the run's parameters),
/// the tension of every element, and stable bead ids.
Record snapshot_to_record(const sim::CycleRecord& r, const sim::Network& net, const sim::MechanicsParams& p);

/// Network of snapshot i of a run file; throws FormatError naming the file and the index.
sim::Network read_snapshot(const TrajectoryReader& r, std::int64_t i);
/// The same with the run's mechanics already read (read_run_config), for many snapshots.
sim::Network read_snapshot(const TrajectoryReader& r, std::int64_t i, const sim::MechanicsParams& mechanics);
/// The cycle index of snapshot i.
std::int64_t snapshot_cycle(const TrajectoryReader& r, std::int64_t i);
/// The configuration a run file was written with (its "config_toml" attribute).
Config read_run_config(const TrajectoryReader& r);

/// Checkpoints: the full simulation state as text (JSON; every double round-trips exactly).
std::string format_checkpoint(const sim::SimulationState& s, const sim::MechanicsParams& p);
sim::SimulationState parse_checkpoint(const std::string& text, const sim::MechanicsParams& p,
                                      const std::string& source);

/// Snapshot selections of the command line: "I", "A:B" (half-open) or "all", indices from
/// 0, checked against n. Throws FormatError naming the flag value and the valid range.
std::vector<std::int64_t> parse_snapshot_spec(const std::string& spec, std::int64_t n, const std::string& source);

}  // namespace cytoquake::io
