// The simulator's run files: run configs of older files resume with the methods they were
// written with, snapshots rebuild the energy function, snapshot selections.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include "io/format_error.hpp"
#include "io/run_file.hpp"
#include "io/trajectory.hpp"
#include "sim/run/simulation.hpp"

using namespace cytoquake;
using namespace cytoquake::sim;
namespace fs = std::filesystem;

namespace {

struct Recorder : Observer {
  std::vector<CycleRecord> cycles;
  std::vector<Network> configurations;
  std::vector<double> field_energies;
  void on_cycle(const CycleRecord& r) override { cycles.push_back(r); }
  void on_configuration(const CycleRecord&, const Network& net, ForceField& ff) override {
    configurations.push_back(net);
    field_energies.push_back(ff.energy(net.positions()));
  }
};

SimulationParams small_run() {
  SimulationParams p;  // C33 defaults: 1 um box, 50 seeds, dt = 0.05 s
  return p;
}

}  // namespace

namespace {
// Writes run files with cfg's config and with `keys` removed from it; returns their configs
// as read back.
std::pair<io::Config, io::Config> run_configs_with_and_without(const io::Config& cfg,
                                                                std::initializer_list<const char*> keys) {
  const auto dir = fs::temp_directory_path() / ("cq_cfg_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::string text = io::format_config(cfg);
  const std::string with = (dir / "with.h5").string(), without = (dir / "without.h5").string();
  { io::TrajectoryWriter w(with, io::run_schema(), {{"config_toml", text}}); }
  for (const char* key : keys) {
    const auto at = text.find(std::string(key) + " ");
    EXPECT_NE(at, std::string::npos) << key;
    if (at != std::string::npos) text.erase(at, text.find('\n', at) - at + 1);
  }
  { io::TrajectoryWriter w(without, io::run_schema(), {{"config_toml", text}}); }
  auto out = std::make_pair(io::read_run_config(io::TrajectoryReader(with)),
                            io::read_run_config(io::TrajectoryReader(without)));
  fs::remove_all(dir);
  return out;
}
}  // namespace

// A run file written before minimizer.preconditioner_refresh existed minimised with plain
// CG; read back, its config must say so (a resume goes on with the same method), while a
// file that stores the key keeps its value.
TEST(Simulation, RunConfigWithoutPreconditionerKeyMeansPlainCG) {
  io::Config cfg;
  cfg.minimizer.preconditioner_refresh = 7;
  const auto [with, without] = run_configs_with_and_without(cfg, {"preconditioner_refresh"});
  EXPECT_EQ(with.minimizer.preconditioner_refresh, 7);
  EXPECT_EQ(without.minimizer.preconditioner_refresh, 0);
}

// Likewise a run file written before minimizer.far_pair_distance existed evaluated every pair
// exactly: it resumes that way.
TEST(Simulation, RunConfigWithoutFarPairKeyMeansEveryPairExact) {
  io::Config cfg;
  cfg.minimizer.far_pair_distance = 25.0;
  const auto [with, without] = run_configs_with_and_without(cfg, {"far_pair_distance", "far_pair_min_distance"});
  EXPECT_EQ(with.minimizer.far_pair_distance, 25.0);
  EXPECT_EQ(without.minimizer.far_pair_distance, 0.0);
  EXPECT_NO_THROW(without.minimizer.validate());
}

// And one written before minimizer.preconditioner_cross_links kept them in the preconditioner.
TEST(Simulation, RunConfigWithoutCrossLinkKeyKeepsCrossLinks) {
  io::Config cfg;
  ASSERT_EQ(cfg.minimizer.preconditioner_cross_links, 0);  // the default
  const auto [with, without] = run_configs_with_and_without(cfg, {"preconditioner_cross_links"});
  EXPECT_EQ(with.minimizer.preconditioner_cross_links, 0);
  EXPECT_EQ(without.minimizer.preconditioner_cross_links, 1);
}

TEST(Simulation, SnapshotRoundTripRebuildsTheEnergy) {
  const auto dir = fs::temp_directory_path() / ("cq_sim_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string path = (dir / "run.h5").string();
  const SimulationParams p = small_run();
  io::Config cfg{p.mechanics, p.minimizer, p.chemistry, p.run};
  Recorder rec;
  {
    io::TrajectoryWriter w(path, io::run_schema(), {{"config_toml", io::format_config(cfg)}});
    Simulation s(p, 5);
    s.add_observer(rec);
    for (int k = 0; k < 6; ++k) {
      const CycleRecord r = s.run_cycle();
      w.append(0, io::cycle_to_record(r));
      w.append(1, io::snapshot_to_record(r, rec.configurations.back(), p.mechanics));
    }
  }
  io::TrajectoryReader r(path);
  ASSERT_EQ(r.rows(io::kSnapshotsTable), 6);
  for (std::int64_t i = 0; i < 6; ++i) {
    const Network net = io::read_snapshot(r, i);
    EXPECT_EQ(net, rec.configurations[static_cast<std::size_t>(i)]);
    ForceField ff(net, io::read_run_config(r).mechanics);
    const double u = ff.energy(net.positions());
    EXPECT_NEAR(u, rec.cycles[static_cast<std::size_t>(i)].energy, 1e-12 * std::abs(u));
    EXPECT_EQ(io::snapshot_cycle(r, i), i);
  }
  const auto t = r.column(io::kCyclesTable, "t");
  ASSERT_EQ(t.size(), 6u);
  EXPECT_EQ(t[5], rec.cycles[5].t);
  EXPECT_THROW(io::read_snapshot(r, 6), io::FormatError);
  EXPECT_THROW(io::read_snapshot(r, -1), io::FormatError);
  fs::remove_all(dir);
}

TEST(Simulation, SnapshotSpecs) {
  EXPECT_EQ(io::parse_snapshot_spec("all", 3, "f"), (std::vector<std::int64_t>{0, 1, 2}));
  EXPECT_EQ(io::parse_snapshot_spec("1:3", 4, "f"), (std::vector<std::int64_t>{1, 2}));
  EXPECT_EQ(io::parse_snapshot_spec("2", 4, "f"), (std::vector<std::int64_t>{2}));
  for (const char* bad : {"4", "-1", "3:2", "0:5", "x", "1:", "1.5"})
    EXPECT_THROW(io::parse_snapshot_spec(bad, 4, "f"), io::FormatError) << bad;
  EXPECT_THROW(io::parse_snapshot_spec("0", 0, "f"), io::FormatError);
}
