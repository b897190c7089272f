#pragma once
// The simulator's trajectory file: the tables and columns of a run (docs/trajectory-format.md),
// conversions between simulator data and trajectory records, the snapshot that rebuilds a
// network, and the checkpoint stored with every flush.
//
// Run files are versioned (the root attribute run_format_version; docs/trajectory-format.md,
// "Versions"). This code reads and resumes every version from kOldestRunFormatVersion on: a
// resumed file keeps its version (records go in with the columns it has), and a config of an
// older version is read with the minimiser its run started with. A newer version is refused
// with a message.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "analysis/cycle_observables.hpp"
#include "io/config_toml.hpp"
#include "io/trajectory.hpp"
#include "sim/core/network.hpp"
#include "sim/run/observer.hpp"
#include "sim/run/simulation.hpp"

namespace cytoquake::io {

inline constexpr const char* kCyclesTable = "cycles";
inline constexpr const char* kSnapshotsTable = "snapshots";
inline constexpr const char* kStabilityTable = "stability";

/// The "units" root attribute of run files and modes --out files.
inline constexpr const char* kUnitsAttribute = "length nm, force pN, time s, energy pN nm, stiffness pN/nm";

/// The run-file format this code writes, and the oldest it reads and resumes.
inline constexpr std::int64_t kRunFormatVersion = 8;
inline constexpr std::int64_t kOldestRunFormatVersion = 1;

/// The tables and columns of a run file of the given version (docs/trajectory-format.md,
/// "Versions", says what each version added).
TrajectorySchema run_schema(std::int64_t version = kRunFormatVersion);

/// The /stability columns whose meaning moved in version 7: for each name as a file of
/// version <= 6 has it, the version-7 column that carries that meaning now.
const std::map<std::string, std::string>& stability_renamed_before_v7();

/// The version of a run file: its run_format_version attribute, or for files written before
/// the attribute existed (versions 1 to 5) the version their config and tables show. Throws
/// FormatError naming the file for a version newer than kRunFormatVersion.
std::int64_t run_format_version(const TrajectoryReader& r);

/// A run file being written: a new one in the current version, or a resumed one in the
/// version it was written with. Records are given in the current schema.
class RunWriter {
 public:
  /// A new run file (TrajectoryWriter's rules for existing paths); `attributes` plus
  /// run_format_version.
  static RunWriter create(const std::string& path, Attributes attributes, bool overwrite);
  /// Continues the run file at `path` as of its last flush; FormatError naming the file if
  /// its version is not one this code resumes.
  static RunWriter resume(const std::string& path);

  void append(const std::string& table, const Record& record);
  void flush(const std::optional<std::string>& checkpoint = std::nullopt) { writer_.flush(checkpoint); }
  void discard_pending() { writer_.discard_pending(); }
  std::int64_t version() const { return version_; }

 private:
  RunWriter(TrajectoryWriter w, std::int64_t version);
  TrajectoryWriter writer_;
  std::int64_t version_;
  TrajectorySchema current_, stored_;
};

/// A /cycles record: the simulator's record and the cycle's observables
/// (analysis/cycle_observables.hpp); stability_seconds is the streaming analysis's share of
/// the record's observer time (0 when nothing was analysed).
Record cycle_to_record(const sim::CycleRecord& r, const analysis::CycleObservables& observables,
                       double stability_seconds = 0.0);
/// A snapshot: everything that rebuilds the energy function (with the run's parameters),
/// the tension of every element, and stable bead ids.
Record snapshot_to_record(const sim::CycleRecord& r, const sim::Network& net, const sim::MechanicsParams& p);

/// Network of snapshot i of a run file; throws FormatError naming the file and the index.
sim::Network read_snapshot(const TrajectoryReader& r, std::int64_t i);
/// The same with the run's mechanics already read (read_run_config), for many snapshots.
sim::Network read_snapshot(const TrajectoryReader& r, std::int64_t i, const sim::MechanicsParams& mechanics);
/// The cycle index of snapshot i.
std::int64_t snapshot_cycle(const TrajectoryReader& r, std::int64_t i);
/// The configuration a run file was written with (its "config_toml" attribute), with the
/// minimiser of its version where its config lacks a key (version <= 2: plain CG; <= 3:
/// every excluded-volume pair exact; <= 4: cross-links in the preconditioner).
Config read_run_config(const TrajectoryReader& r);

/// Checkpoints: the full simulation state as text (JSON; every double round-trips exactly).
std::string format_checkpoint(const sim::SimulationState& s, const sim::MechanicsParams& p);
sim::SimulationState parse_checkpoint(const std::string& text, const sim::MechanicsParams& p,
                                      const std::string& source);

/// Snapshot selections of the command line: "I", "A:B" (half-open) or "all", indices from
/// 0, a negative one counted from the end (-1 the last), checked against n. Throws
/// FormatError naming the flag value and the valid range.
std::vector<std::int64_t> parse_snapshot_spec(const std::string& spec, std::int64_t n, const std::string& source);

}  // namespace cytoquake::io
