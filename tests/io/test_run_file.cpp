// The simulator's run files: every older format version reads (stored files of each) and
// resumes in its own columns, new files carry the current version, a newer one is refused;
// snapshots rebuild the energy function; snapshot selections.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>

#include "io/format_error.hpp"
#include "io/record_fields.hpp"
#include "io/run_file.hpp"
#include "io/trajectory.hpp"
#include "sim/run/simulation.hpp"
#include "support/simulation.hpp"

using namespace cytoquake;
using namespace cytoquake::sim;
namespace fs = std::filesystem;


namespace {

// The stored run files of every older format version (tests/io/data/run_files/README.md):
// tiny runs of tiny.toml written by the last commit of each version, unpacked into a fresh
// temporary directory.
struct LegacyRun {
  fs::path dir;
  std::string path;
  explicit LegacyRun(int version) {
    dir = fs::temp_directory_path() / ("cq_legacy_" + std::to_string(::getpid()) + "_" + std::to_string(version));
    fs::remove_all(dir);
    fs::create_directories(dir);
    const std::string archive =
        std::string(CYTOQUAKE_TEST_DATA_DIR) + "/run_files/run_v" + std::to_string(version) + ".tar.xz";
    const std::string cmd = "tar -xJf '" + archive + "' -C '" + dir.string() + "'";
    if (std::system(cmd.c_str()) != 0) throw std::runtime_error("cannot unpack " + archive);
    path = (dir / ("run_v" + std::to_string(version) + ".h5")).string();
  }
  ~LegacyRun() { fs::remove_all(dir); }
};

}  // namespace

TEST(RunFile, ReadsEveryOlderVersion) {
  for (int v = 1; v < io::kRunFormatVersion; ++v) {
    SCOPED_TRACE("version " + std::to_string(v));
    const LegacyRun run(v);
    const io::TrajectoryReader r(run.path);
    EXPECT_EQ(r.has_attribute("run_format_version"), v >= 6);
    EXPECT_EQ(io::run_format_version(r), v);
    const io::Config cfg = io::read_run_config(r);
    // The minimiser each version's runs used (its config lacks the later keys).
    const std::int64_t refresh[] = {0, 0, 0, 3, 5, 8, 8, 8};
    EXPECT_EQ(cfg.minimizer.preconditioner_refresh, refresh[v]);
    EXPECT_EQ(cfg.minimizer.far_pair_distance, v <= 3 ? 0.0 : 11.0);
    EXPECT_EQ(cfg.minimizer.preconditioner_cross_links, v <= 4);
    EXPECT_NO_THROW(cfg.minimizer.validate());
    EXPECT_EQ(cfg.run.filaments, 6);
    EXPECT_EQ(r.rows(io::kCyclesTable), 10);
    ASSERT_EQ(r.rows(io::kSnapshotsTable), 5);
    for (std::int64_t i = 0; i < 5; ++i) {
      const Network net = io::read_snapshot(r, i, cfg.mechanics);
      EXPECT_EQ(net.filaments.size(), 6u);
      EXPECT_EQ(io::snapshot_cycle(r, i), 2 * i);
    }
    EXPECT_EQ(r.rows(io::kStabilityTable), 2);
    EXPECT_EQ(r.has_column(io::kStabilityTable, "dos"), v >= 2);
    EXPECT_EQ(r.has_column(io::kCyclesTable, "stability_seconds"), v >= 7);
    EXPECT_FALSE(r.has_column(io::kCyclesTable, "displacement_nm"));
    const auto cp = r.checkpoint();
    ASSERT_TRUE(cp.has_value());
    const SimulationState s = io::parse_checkpoint(*cp, cfg.mechanics, run.path);
    EXPECT_EQ(s.cycle, 10);
    // Every stored file's checkpoint is of version 1 (reaction layout 1): a simulation
    // restores from it, converted, and goes on.
    EXPECT_EQ(s.reaction_layout, 1);
    Simulation sim({cfg.mechanics, cfg.minimizer, cfg.chemistry, cfg.run}, s);
    const CycleRecord rec = sim.run_cycle();
    EXPECT_EQ(rec.cycle, 10);
    EXPECT_EQ(sim.state().reaction_layout, Mechanochemistry::kReactionLayout);
  }
}

TEST(RunFile, CheckpointVersions) {
  // The current version round trips with its layout; version 1 reads as layout 1; others are
  // refused, naming the source and the valid range.
  const LegacyRun run(1);
  const io::TrajectoryReader r(run.path);
  const io::Config cfg = io::read_run_config(r);
  const SimulationState old = io::parse_checkpoint(*r.checkpoint(), cfg.mechanics, run.path);
  const Simulation sim({cfg.mechanics, cfg.minimizer, cfg.chemistry, cfg.run}, old);
  const std::string text = io::format_checkpoint(sim.state(), cfg.mechanics);
  const SimulationState back = io::parse_checkpoint(text, cfg.mechanics, "current");
  EXPECT_EQ(back.reaction_layout, Mechanochemistry::kReactionLayout);
  EXPECT_EQ(back.reactions.size(), sim.state().reactions.size());
  for (const char* version : {"0", "3"}) {
    std::string bad = text;
    const auto at = bad.find("\"version\":2");
    ASSERT_NE(at, std::string::npos);
    bad.replace(at, 11, std::string("\"version\":") + version);
    try {
      io::parse_checkpoint(bad, cfg.mechanics, "cp.json");
      ADD_FAILURE() << "version " << version << " was read";
    } catch (const io::FormatError& e) {
      EXPECT_NE(std::string(e.what()).find("cp.json: checkpoint version " + std::string(version) +
                                           " is not supported (valid: 1 to 2)"),
                std::string::npos)
          << e.what();
    }
  }
}

namespace {

// A record of the current schema with a different value in every scalar (float k: k + 0.5,
// int k: 100 + k) and [1, 2] in every array.
io::Record distinct_record(const io::TableSchema& t) {
  io::RecordBuilder b(t);
  std::int64_t k = 0;
  for (const auto& c : t.scalars) {
    if (c.type == io::ColumnType::Float64) b.f64(c.name, static_cast<double>(k) + 0.5);
    else b.i64(c.name, 100 + k);
    ++k;
  }
  for (const auto& c : t.arrays) {
    if (c.type == io::ColumnType::Float64) b.f64_array(c.name, {1.0, 2.0});
    else b.i64_array(c.name, {1, 2});
  }
  return b.build();
}

}  // namespace

TEST(RunFile, ResumedOlderVersionsKeepTheirColumns) {
  // A record of the current schema goes into an older file without the columns that
  // version lacks; the file says from then on which version it is.
  const io::TrajectorySchema current = io::run_schema();
  const io::TableSchema& stab_table = current.table(io::kStabilityTable);
  const io::Record stability = distinct_record(stab_table);
  for (const int v : {1, 6}) {
    SCOPED_TRACE("version " + std::to_string(v));
    const LegacyRun run(v);
    {
      io::RunWriter w = io::RunWriter::resume(run.path);
      EXPECT_EQ(w.version(), v);
      w.append(io::kStabilityTable, stability);
      w.flush();
    }
    const io::TrajectoryReader r(run.path);
    EXPECT_EQ(r.int_attribute("run_format_version"), v);
    EXPECT_EQ(io::run_format_version(r), v);
    ASSERT_EQ(r.rows(io::kStabilityTable), 3);
    EXPECT_EQ(r.has_column(io::kStabilityTable, "dos"), v >= 2);
    EXPECT_FALSE(r.has_column(io::kStabilityTable, "n_levels"));
    EXPECT_EQ(r.int_value(io::kStabilityTable, "cycle", 2), io::scalar_field(stab_table, stability, "cycle"));
    EXPECT_EQ(r.value(io::kStabilityTable, "noise_floor", 2), io::scalar_field(stab_table, stability, "noise_floor"));
    EXPECT_EQ(r.array(io::kStabilityTable, "eigenvalues", 2), (std::vector<double>{1.0, 2.0}));
    // Columns whose meaning moved in version 7 get the values of their old meaning.
    for (const auto& [old_name, now] : io::stability_renamed_before_v7()) {
      if (!r.has_column(io::kStabilityTable, old_name)) continue;
      const bool is_array = old_name == "spacing_histogram";
      if (is_array) continue;
      const double stored = old_name.starts_with("n_")
                                ? static_cast<double>(r.int_value(io::kStabilityTable, old_name, 2))
                                : r.value(io::kStabilityTable, old_name, 2);
      EXPECT_EQ(stored, io::scalar_field(stab_table, stability, now)) << old_name << " <- " << now;
      EXPECT_NE(stored, io::scalar_field(stab_table, stability, old_name)) << old_name;
    }
  }
}

TEST(RunFile, ResumedOlderVersionsBookTheStabilityTimeAsBefore) {
  // Before version 7, /cycles had no stability_seconds: the analysis was bookkeeping.
  const io::TableSchema cycles = io::run_schema().table(io::kCyclesTable);
  const io::Record r7 = distinct_record(cycles);
  const double book = io::scalar_field(cycles, r7, "bookkeeping_seconds");
  const double stab = io::scalar_field(cycles, r7, "stability_seconds");
  const LegacyRun run(6);
  {
    io::RunWriter w = io::RunWriter::resume(run.path);
    w.append(io::kCyclesTable, r7);
    w.flush();
  }
  const io::TrajectoryReader r(run.path);
  EXPECT_FALSE(r.has_column(io::kCyclesTable, "stability_seconds"));
  ASSERT_EQ(r.rows(io::kCyclesTable), 11);
  EXPECT_EQ(r.value(io::kCyclesTable, "bookkeeping_seconds", 10), book + stab);
  EXPECT_EQ(r.value(io::kCyclesTable, "wall_seconds", 10), io::scalar_field(cycles, r7, "wall_seconds"));
}

TEST(RunFile, ResumedVersion7KeepsItsCyclesColumns) {
  // Version 8 added the per-cycle observables; a resumed version-7 file goes on without them.
  const io::TableSchema cycles = io::run_schema().table(io::kCyclesTable);
  const io::Record rec = distinct_record(cycles);
  const LegacyRun run(7);
  {
    io::RunWriter w = io::RunWriter::resume(run.path);
    EXPECT_EQ(w.version(), 7);
    w.append(io::kCyclesTable, rec);
    w.flush();
  }
  const io::TrajectoryReader r(run.path);
  ASSERT_EQ(r.rows(io::kCyclesTable), 11);
  for (const char* c : {"U_before_minimization", "displacement_nm", "tension_entropy", "dH", "mean_node_connectivity",
                        "graph_components", "filament_displacement_nm"})
    EXPECT_FALSE(r.has_column(io::kCyclesTable, c)) << c;
  EXPECT_EQ(r.value(io::kCyclesTable, "stability_seconds", 10), io::scalar_field(cycles, rec, "stability_seconds"));
  EXPECT_EQ(r.int_value(io::kCyclesTable, "free_actin", 10), io::scalar_field(cycles, rec, "free_actin"));
}

TEST(RunFile, CycleRecordsBookTheObserversAsBookkeepingButTheStabilityAnalysis) {
  CycleRecord c;
  c.wall_seconds = 10.0;
  c.bookkeeping_seconds = 1.0;
  c.observer_seconds = 4.0;
  const io::TableSchema cycles = io::run_schema().table(io::kCyclesTable);
  const io::Record r = io::cycle_to_record(c, {}, 3.0);
  EXPECT_EQ(io::scalar_field(cycles, r, "stability_seconds"), 3.0);
  EXPECT_EQ(io::scalar_field(cycles, r, "bookkeeping_seconds"), 2.0);
  EXPECT_EQ(io::scalar_field(cycles, r, "wall_seconds"), 10.0);
}

TEST(RunFile, NewFilesCarryTheCurrentVersion) {
  const auto dir = fs::temp_directory_path() / ("cq_runv_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string path = (dir / "run.h5").string();
  {
    io::RunWriter w = io::RunWriter::create(path, {{"config_toml", io::format_config({})}, {"seed", std::int64_t{4}}},
                                            false);
    EXPECT_EQ(w.version(), io::kRunFormatVersion);
  }
  {
    const io::TrajectoryReader r(path);
    EXPECT_EQ(r.int_attribute("run_format_version"), io::kRunFormatVersion);
    EXPECT_EQ(io::run_format_version(r), io::kRunFormatVersion);
    EXPECT_EQ(r.int_attribute("seed"), 4);
    EXPECT_EQ(r.attribute("seed"), "4");
    // The current version stores every key: none is filled in from the version.
    EXPECT_EQ(io::read_run_config(r).minimizer.preconditioner_cross_links, false);
    EXPECT_EQ(io::read_run_config(r).minimizer.far_pair_distance, MinimizerParams{}.far_pair_distance);
  }
  fs::remove_all(dir);
}

TEST(RunFile, RefusesANewerOrUnknownVersion) {
  const auto dir = fs::temp_directory_path() / ("cq_runnew_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  for (const std::int64_t v : {io::kRunFormatVersion + 1, std::int64_t{0}}) {
    const std::string path = (dir / ("run" + std::to_string(v) + ".h5")).string();
    { io::TrajectoryWriter w(path, io::run_schema(), {{"config_toml", io::format_config({})}, {"run_format_version", v}}); }
    const io::TrajectoryReader r(path);
    try {
      io::read_run_config(r);
      ADD_FAILURE() << "version " << v << " accepted";
    } catch (const io::FormatError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find(path), std::string::npos) << m;
      EXPECT_NE(m.find("version " + std::to_string(v)), std::string::npos) << m;
      EXPECT_NE(m.find(v > 0 ? "newer" : "does not exist"), std::string::npos) << m;
    }
    EXPECT_THROW(io::RunWriter::resume(path), io::FormatError);
  }
  fs::remove_all(dir);
}

TEST(RunFile, SnapshotRoundTripRebuildsTheEnergy) {
  const auto dir = fs::temp_directory_path() / ("cq_sim_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string path = (dir / "run.h5").string();
  const SimulationParams p;  // C33 defaults: 1 um box, 50 seeds, dt = 0.05 s
  io::Config cfg{p.mechanics, p.minimizer, p.chemistry, p.run, {}};
  cqtest::Recorder rec;
  {
    io::TrajectoryWriter w(path, io::run_schema(), {{"config_toml", io::format_config(cfg)}});
    Simulation s(p, 5);
    s.add_observer(rec);
    for (int k = 0; k < 6; ++k) {
      const CycleRecord r = s.run_cycle();
      w.append(0, io::cycle_to_record(r, {}));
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

TEST(RunFile, SnapshotSpecs) {
  EXPECT_EQ(io::parse_snapshot_spec("all", 3, "f"), (std::vector<std::int64_t>{0, 1, 2}));
  EXPECT_EQ(io::parse_snapshot_spec("1:3", 4, "f"), (std::vector<std::int64_t>{1, 2}));
  EXPECT_EQ(io::parse_snapshot_spec("2", 4, "f"), (std::vector<std::int64_t>{2}));
  // Negative indices count from the end.
  EXPECT_EQ(io::parse_snapshot_spec("-1", 4, "f"), (std::vector<std::int64_t>{3}));
  EXPECT_EQ(io::parse_snapshot_spec("-4", 4, "f"), (std::vector<std::int64_t>{0}));
  EXPECT_EQ(io::parse_snapshot_spec("-2:4", 4, "f"), (std::vector<std::int64_t>{2, 3}));
  EXPECT_EQ(io::parse_snapshot_spec("0:-1", 4, "f"), (std::vector<std::int64_t>{0, 1, 2}));
  for (const char* bad : {"4", "-5", "3:2", "0:5", "x", "1:", "1.5", "-1:-2"})
    EXPECT_THROW(io::parse_snapshot_spec(bad, 4, "f"), io::FormatError) << bad;
  EXPECT_THROW(io::parse_snapshot_spec("0", 0, "f"), io::FormatError);
}
