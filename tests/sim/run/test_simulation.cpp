// The four-step cycle: what observers receive, determinism, checkpoint/resume identity,
// inconsistent parameters.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include "io/format_error.hpp"
#include "io/run_file.hpp"
#include "io/trajectory.hpp"
#include "sim/run/simulation.hpp"
#include "support/simulation.hpp"

using namespace cytoquake;
using namespace cytoquake::sim;
namespace fs = std::filesystem;

namespace {

SimulationParams small_run() {
  SimulationParams p;  // C33 defaults: 1 um box, 50 seeds, dt = 0.05 s
  return p;
}

// Everything of a record that a seed determines (wall-clock times excluded).
void expect_same(const CycleRecord& a, const CycleRecord& b) {
  EXPECT_EQ(a.cycle, b.cycle);
  EXPECT_EQ(a.t, b.t);
  EXPECT_EQ(a.energy, b.energy);
  EXPECT_EQ(a.energy_change, b.energy_change);
  EXPECT_EQ(a.events, b.events);
  EXPECT_EQ(a.minimizer_iterations, b.minimizer_iterations);
  EXPECT_EQ(a.max_force, b.max_force);
  EXPECT_EQ(a.beads, b.beads);
  EXPECT_EQ(a.linkers, b.linkers);
  EXPECT_EQ(a.motors, b.motors);
  EXPECT_EQ(a.free_actin, b.free_actin);
}

}  // namespace

TEST(Simulation, ObserversSeeEveryMinimizedCycle) {
  Simulation s(small_run(), 7);
  cqtest::Recorder rec;
  s.add_observer(rec);
  double previous = s.energy();
  for (int c = 0; c < 8; ++c) s.run_cycle();
  ASSERT_EQ(rec.cycles.size(), 8u);
  ASSERT_EQ(rec.configurations.size(), 8u);
  for (std::size_t c = 0; c < 8; ++c) {
    const CycleRecord& r = rec.cycles[c];
    EXPECT_EQ(r.cycle, static_cast<std::int64_t>(c));
    EXPECT_DOUBLE_EQ(r.t, 0.05 * static_cast<double>(c + 1));
    // The configuration handed out is the minimised one, with the energy recorded.
    EXPECT_NEAR(rec.field_energies[c], r.energy, 1e-9 * std::max(1.0, std::abs(r.energy)));
    EXPECT_NEAR(r.energy_change, r.energy - previous, 1e-9 * std::max(1.0, std::abs(r.energy)));
    previous = r.energy;
    if (r.stop_reason == StopReason::ForceTolerance) {
      EXPECT_LE(r.max_force, small_run().minimizer.force_tolerance);
    }
    EXPECT_EQ(r.beads, static_cast<std::int64_t>(rec.configurations[c].num_beads()));
    double sum = 0.0;
    for (const auto& t : r.terms) sum += t.energy;
    EXPECT_NEAR(sum, r.energy, 1e-12 * std::max(1.0, std::abs(r.energy)));
  }
  // Filaments grew: polymerisation dominates at 13.3 uM G-actin.
  EXPECT_GT(rec.cycles.back().events[static_cast<std::size_t>(ReactionKind::PolymerizationPlus)], 0);
  EXPECT_GT(rec.cycles.back().beads, 100);
}

TEST(Simulation, SameSeedSameTrajectory) {
  Simulation a(small_run(), 3), b(small_run(), 3), c(small_run(), 4);
  for (int k = 0; k < 5; ++k) {
    const CycleRecord ra = a.run_cycle(), rb = b.run_cycle(), rc = c.run_cycle();
    expect_same(ra, rb);
    if (k == 4) {
      EXPECT_NE(ra.energy, rc.energy);
    }
  }
  EXPECT_EQ(a.network(), b.network());
}

TEST(Simulation, ResumeFromACheckpointContinuesExactly) {
  const SimulationParams p = small_run();
  Simulation a(p, 9);
  for (int k = 0; k < 4; ++k) a.run_cycle();
  // Through the checkpoint text, as a resumed run reads it.
  const std::string text = io::format_checkpoint(a.state(), p.mechanics);
  Simulation b(p, io::parse_checkpoint(text, p.mechanics, "test"));
  EXPECT_EQ(b.cycles(), 4);
  EXPECT_EQ(b.network(), a.network());
  for (int k = 0; k < 4; ++k) expect_same(a.run_cycle(), b.run_cycle());
  EXPECT_EQ(a.network(), b.network());
  EXPECT_THROW(io::parse_checkpoint("{}", p.mechanics, "cp"), io::FormatError);
}

TEST(Simulation, RejectsInconsistentParameters) {
  SimulationParams p = small_run();
  p.run.box_size = 1200.0;  // not a whole number of 500 nm compartments
  try {
    Simulation s(p, 1);
    FAIL() << "no error";
  } catch (const ParamError& e) {
    EXPECT_EQ(e.key(), "run.box_size");
    EXPECT_NE(std::string(e.what()).find("compartment"), std::string::npos);
  }
  p = small_run();
  p.run.dt = -1.0;
  EXPECT_THROW(Simulation(p, 1), ParamError);
}
