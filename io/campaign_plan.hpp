#pragma once
// The plan of a campaign (`cytoquake campaign PLAN.toml`, docs/campaigns.md): groups of runs,
// each group the product of its condition files, sweep values and seeds, expanded into named
// runs. A TOML file:
//
//   [[group]]
//   name = "c33"                                   # letters, digits, '-'
//   conditions = ["../conditions/C33.toml"]        # files or globs, relative to the plan
//   seeds = [1, 2, 3]
//   duration = 2000.0                              # s
//   snapshot_every = 20                            # optional
//   simulate_args = ["--stability", "every=20", "--full"]   # optional, passed on as they are
//   sweep = { "minimizer.force_tolerance" = [0.5, 1.0, 2.0] } # optional: one run per value
//   [group.set]                                    # optional fixed overrides
//   "run.dt" = 0.05
//   [group.analysis]                               # optional: the window its aggregates use
//   qss_start = 1000.0
//
// A run is named <group>-<condition file stem>[-<key>=<value>...]-s<seed> (sweep keys in
// alphabetical order; several swept keys give every combination). Every error names the plan
// file, the group and the key.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "io/config_toml.hpp"

namespace cytoquake::io {

struct CampaignRun {
  std::string name;       ///< unique in the plan; the file DIR/runs/<name>.h5
  std::string group;
  std::string condition;  ///< the condition file, absolute
  std::uint64_t seed = 0;
  double duration = 0.0;  ///< s
  std::optional<std::int64_t> snapshot_every;
  std::vector<std::string> overrides;      ///< "section.key=VALUE": the group's set, then its sweep values
  std::vector<std::string> simulate_args;  ///< passed to `simulate` as they are
  std::optional<double> qss_start;         ///< s, the group's [analysis] window start
  /// The run's parameters as they will be: campaign_parameters() of the condition with its
  /// overrides, seed and snapshot interval.
  std::string parameters;

  /// The arguments of `cytoquake simulate` that start this run into `out`.
  std::vector<std::string> simulate_command(const std::string& out) const;
  /// Everything that defines the run's trajectory but its duration, as one canonical text
  /// (the parameters and the simulate arguments): two plan entries with the same identity
  /// continue each other.
  std::string identity() const;
};

struct CampaignPlan {
  std::string path;  ///< as given
  std::string text;  ///< the file's content
  std::vector<CampaignRun> runs;  ///< in plan order: groups, conditions, sweep combinations, seeds
};

/// A run's parameters as plan entries and run files are compared: io::format_config with the
/// duration and the flush interval (which leave the trajectory alone) at fixed values.
std::string campaign_parameters(Config cfg);

/// Reads and expands a plan; every condition file is read with its overrides, so that a wrong
/// key or value is reported before any run starts. Throws FormatError.
CampaignPlan read_campaign_plan(const std::string& path);

}  // namespace cytoquake::io
