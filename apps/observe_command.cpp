// `cytoquake observe`: the per-cycle observables (analysis/cycle_observables.hpp) computed
// offline from a run's snapshots, for runs without the /cycles columns (written before run
// format 8) or with other observable parameters (the voxel edge, the edge threshold). The
// same tracker as the simulator's observer, so a run written with --snapshot-every 1 gives
// its /cycles values bit for bit.
#include <cmath>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <vector>

#include "analysis/cycle_observables.hpp"
#include "analysis/sample_moments.hpp"
#include "apps/command_support.hpp"
#include "apps/commands.hpp"
#include "apps/usage_error.hpp"
#include "cytoquake/version.hpp"
#include "io/format_error.hpp"
#include "io/observables_file.hpp"
#include "io/run_file.hpp"
#include "io/trajectory.hpp"

namespace cytoquake::app {

int cmd_observe(const ObserveOptions& o) {
  if (o.out.empty()) throw UsageError("observe needs --out OBS.h5");
  refuse_overwrite(o.out, o.force);
  io::TrajectoryReader r(o.run);
  const io::Config cfg = io::read_run_config(r);
  analysis::ObservablesParams params = cfg.observables;
  if (o.voxel_nm) params.voxel_nm = *o.voxel_nm;
  if (o.edge_threshold) params.edge_threshold = *o.edge_threshold;
  try {
    params.validate();
  } catch (const sim::ParamError& e) {
    throw UsageError(std::string(e.what()) + " (--voxel-nm, --edge-threshold)");
  }
  const std::int64_t n = r.rows(io::kSnapshotsTable);
  if (n == 0) throw io::FormatError(o.run + ": has no snapshots (observe reads the configurations of /snapshots)");
  const nlohmann::json provenance{{"program_version", std::string("cytoquake ") + kVersion},
                                  {"input", o.run},
                                  {"voxel_nm", params.voxel_nm},
                                  {"edge_threshold", params.edge_threshold}};
  analysis::CycleObservablesTracker tracker(cfg.mechanics, params);
  std::optional<io::TrajectoryWriter> w;
  std::int64_t unit_steps = 0;
  std::vector<double> entropy, connectivity;
  try {
    w.emplace(o.out, io::observables_file_schema(),
              io::Attributes{{"provenance", provenance.dump()},
                             {"observables_version", io::kObservablesFileVersion},
                             {"program_version", std::string("cytoquake ") + kVersion},
                             {"units", io::kUnitsAttribute}},
              o.force);
    std::int64_t previous_cycle = -1;
    for (std::int64_t i = 0; i < n; ++i) {
      const sim::Network net = io::read_snapshot(r, i, cfg.mechanics);
      const std::int64_t cycle = io::snapshot_cycle(r, i);
      const double t = r.value(io::kSnapshotsTable, "t", i);
      const analysis::CycleObservables obs = tracker.next(net, t);
      const std::int64_t spanned = i == 0 ? 0 : cycle - previous_cycle;
      if (spanned == 1) ++unit_steps;
      entropy.push_back(obs.tension_entropy);
      connectivity.push_back(obs.mean_node_connectivity);
      w->append(0, io::observables_record(cycle, t, spanned, obs));
      previous_cycle = cycle;
    }
    w->flush();
  } catch (...) {
    if (w) {
      w->discard_pending();
      w.reset();
      io::remove_trajectory(o.out);
    }
    throw;
  }
  std::cout << o.out << ": observables of " << n << " snapshots of " << o.run << " (" << unit_steps
            << " one cycle after the previous; voxel " << params.voxel_nm << " nm, edge threshold "
            << params.edge_threshold << "); mean tension entropy " << or_na(analysis::mean_sd(entropy).mean)
            << " nats, mean node connectivity " << or_na(analysis::mean_sd(connectivity).mean) << "\n";
  return 0;
}

}  // namespace cytoquake::app
