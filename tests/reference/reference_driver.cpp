// Prints the numbers the stored references guard (tests/reference/README.md), as JSON whose
// doubles round-trip exactly:
//
//   reference_driver terms NETWORK.json
//     every term's energy, forces and largest bead force at the file's positions, and the
//     force field's total, forces and largest bead force (default parameters);
//   reference_driver cycles CONFIG.toml CHECKPOINT.json N
//     N simulation cycles from a checkpoint: per cycle the minimiser's iterations,
//     evaluations and stop reason, the energy by term, dU, the largest force, the event counts
//     and the element counts.
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "io/atomic_file.hpp"
#include "io/config_toml.hpp"
#include "io/network_json.hpp"
#include "io/run_file.hpp"
#include "sim/mechanics/force_field.hpp"
#include "sim/run/simulation.hpp"

namespace {

using namespace cytoquake;
using nlohmann::json;

json terms(const std::string& path) {
  const sim::MechanicsParams mech;
  const io::NetworkDocument doc = io::read_network(path, mech);
  sim::ForceField ff(doc.network, mech);
  const std::vector<double> x = doc.network.positions();
  ff.update(x);
  json out = json::object();
  json by_term = json::object();
  for (const auto& t : ff.terms()) {
    std::vector<double> f(x.size(), 0.0);
    const double u = t->add_forces(x, f);
    by_term[std::string(t->name())] = {{"energy", u}, {"forces", f}, {"max_force", sim::max_bead_norm(f)}};
  }
  std::vector<double> f(x.size());
  const double total = ff.energy_and_forces(x, f);
  out["terms"] = by_term;
  out["total"] = total;
  out["forces"] = f;
  out["max_force"] = sim::max_bead_norm(f);
  return out;
}

json cycles(const std::string& config, const std::string& checkpoint, long n) {
  const io::Config cfg = io::read_config(config);
  const sim::SimulationParams p{cfg.mechanics, cfg.minimizer, cfg.chemistry, cfg.run};
  const sim::SimulationState s0 = io::parse_checkpoint(io::read_file(checkpoint), cfg.mechanics, checkpoint);
  sim::Simulation simulation(p, s0);
  json rows = json::array();
  for (long k = 0; k < n; ++k) {
    const sim::CycleRecord r = simulation.run_cycle();
    json t = json::object();
    for (const auto& te : r.terms) t[te.name] = te.energy;
    json events = json::object();
    for (std::size_t e = 0; e < sim::kNumReactionKinds; ++e)
      events[std::string(sim::to_string(static_cast<sim::ReactionKind>(e)))] = r.events[e];
    rows.push_back({{"cycle", r.cycle},
                    {"t", r.t},
                    {"energy", r.energy},
                    {"terms", t},
                    {"dU", r.energy_change},
                    {"iterations", r.minimizer_iterations},
                    {"evaluations", r.minimizer_evaluations},
                    {"stop_reason", std::string(sim::to_string(r.stop_reason))},
                    {"max_force", r.max_force},
                    {"events", events},
                    {"beads", r.beads},
                    {"cylinders", r.cylinders},
                    {"filaments", r.filaments},
                    {"linkers", r.linkers},
                    {"motors", r.motors},
                    {"free_actin", r.free_actin}});
  }
  return {{"cycles", rows}};
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> a(argv + 1, argv + argc);
  try {
    if (a.size() == 2 && a[0] == "terms") {
      std::cout << terms(a[1]).dump() << "\n";
      return 0;
    }
    if (a.size() == 4 && a[0] == "cycles") {
      std::cout << cycles(a[1], a[2], std::stol(a[3])).dump() << "\n";
      return 0;
    }
  } catch (const std::exception& e) {
    std::cerr << "reference_driver: " << e.what() << "\n";
    return 1;
  }
  std::cerr << "usage: reference_driver terms NETWORK.json | cycles CONFIG.toml CHECKPOINT.json N\n";
  return 2;
}
