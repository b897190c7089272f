// The four-step cycle: what observers receive, determinism, checkpoint/resume identity,
// inconsistent parameters.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include "io/format_error.hpp"
#include "io/run_file.hpp"
#include "io/trajectory.hpp"
#include "sim/minimize/energy_minimizer.hpp"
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

namespace {
// Minimises a copy of each cycle's starting positions with other settings (as the minimiser
// benchmarks do) and keeps what it saw.
struct MinimizingProbe : Observer {
  std::vector<std::int64_t> cycles;
  std::vector<double> start_energies;
  std::int64_t converged = 0;
  void on_minimization_start(std::int64_t cycle, const Network& net, ForceField& ff, std::span<const double> x,
                             const PairMemo& memo) override {
    cycles.push_back(cycle);
    EXPECT_EQ(x.size(), 3 * net.num_beads());
    start_energies.push_back(ff.energy(x));
    std::vector<double> y(x.begin(), x.end());
    PairMemo copy = memo;
    MinimizerParams other;
    other.far_pair_distance = 11.0;  // (the defaults are 7, 4 and 4 nm)
    other.far_pair_min_distance = 5.0;
    other.max_initial_displacement = 1.0;
    if (minimize(ff, std::span<double>(y), other, {}, &copy).reason == StopReason::ForceTolerance) ++converged;
  }
};
}  // namespace

TEST(Simulation, MinimizationStartObserversSeeTheChemistrysStateAndChangeNoNumber) {
  Simulation plain(small_run(), 5), probed(small_run(), 5);
  MinimizingProbe probe;
  probed.add_observer(probe);
  for (int k = 0; k < 6; ++k) {
    const CycleRecord a = plain.run_cycle(), b = probed.run_cycle();
    expect_same(a, b);
    EXPECT_EQ(a.minimizer_evaluations, b.minimizer_evaluations);
    EXPECT_EQ(a.energy_before_minimization, b.energy_before_minimization);
    ASSERT_EQ(probe.cycles.size(), static_cast<std::size_t>(k + 1));
    EXPECT_EQ(probe.cycles.back(), a.cycle);
    // The probe saw the configuration the minimisation started from.
    EXPECT_NEAR(probe.start_energies.back(), a.energy_before_minimization,
                1e-9 * std::max(1.0, std::abs(a.energy_before_minimization)));
  }
  EXPECT_EQ(plain.network(), probed.network());
  EXPECT_EQ(probe.converged, 6);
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
