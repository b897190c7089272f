#pragma once
// The file `cytoquake observe RUN.h5 --out OBS.h5` writes (docs/trajectory-format.md,
// "Observables files"): a trajectory-format file (sealed, crash-safe) with one table,
// /observables, a record per snapshot of the run: its cycle and time, the cycles since the
// previous snapshot, and the per-cycle observables of analysis/cycle_observables.hpp with the
// names and units of the run file's /cycles columns. Changes (displacements, dH) are over the
// interval since the previous snapshot (NaN for the first); for a run written with
// --snapshot-every 1 they are the /cycles values of the same cycles, bit for bit. Root
// attributes: `provenance` (JSON: program version, input, parameters), `observables_version`.
#include "analysis/cycle_observables.hpp"
#include "io/trajectory.hpp"

namespace cytoquake::io {

inline constexpr const char* kObservablesTable = "observables";
inline constexpr std::int64_t kObservablesFileVersion = 1;

TrajectorySchema observables_file_schema();

/// A record of /observables.
Record observables_record(std::int64_t cycle, double t, std::int64_t cycles_spanned,
                          const analysis::CycleObservables& o);

}  // namespace cytoquake::io
