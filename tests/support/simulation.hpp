#pragma once
// What the simulation tests share: an observer that records what a run streams.
#include <vector>

#include "sim/run/simulation.hpp"

namespace cqtest {

/// Keeps every cycle record, every minimised configuration and the energy its force field
/// gives there.
struct Recorder : cytoquake::sim::Observer {
  std::vector<cytoquake::sim::CycleRecord> cycles;
  std::vector<cytoquake::sim::Network> configurations;
  std::vector<double> field_energies;
  void on_cycle(const cytoquake::sim::CycleRecord& r) override { cycles.push_back(r); }
  void on_configuration(const cytoquake::sim::CycleRecord&, const cytoquake::sim::Network& net,
                        cytoquake::sim::ForceField& ff) override {
    configurations.push_back(net);
    field_energies.push_back(ff.energy(net.positions()));
  }
};

}  // namespace cqtest
