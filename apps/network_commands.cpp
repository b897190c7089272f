// `cytoquake energy`, `minimize` and `generate`: one network file in, its energy, its
// minimised configuration, or a new random network out.
#include <iostream>
#include <nlohmann/json.hpp>
#include <random>
#include <span>
#include <vector>

#include "apps/command_support.hpp"
#include "apps/commands.hpp"
#include "cytoquake/version.hpp"
#include "io/network_json.hpp"
#include "sim/mechanics/force_field.hpp"
#include "sim/minimize/energy_minimizer.hpp"

namespace cytoquake::app {

namespace {

using nlohmann::json;

struct EnergyReport {
  double total = 0.0;
  std::vector<sim::TermEnergy> terms;
  double max_force = 0.0;
};

EnergyReport evaluate(sim::ForceField& ff, std::span<const double> x) {
  EnergyReport r;
  r.terms = ff.energy_by_term(x);
  std::vector<double> f(x.size());
  r.total = ff.energy_and_forces(x, f);
  r.max_force = sim::max_bead_norm(f);
  return r;
}

json terms_json(const EnergyReport& r) {
  json t = json::object();
  for (const auto& e : r.terms) t[e.name] = e.energy;
  return t;
}

void print_energy_table(const EnergyReport& r, double kT, std::ostream& os) {
  os << "  total            " << fixed(r.total) << " pN nm  (" << fixed(r.total / kT, 3) << " kT)\n";
  for (const auto& e : r.terms) {
    std::string name = e.name;
    name.resize(16, ' ');
    os << "    " << name << " " << fixed(e.energy) << " pN nm\n";
  }
  os << "  max bead force   " << fixed(r.max_force) << " pN\n";
}

}  // namespace

int cmd_energy(const EnergyOptions& o) {
  const std::string& net_path = o.network;
  const bool as_json = o.as_json;
  const io::Config cfg = load_config(o.config);
  const io::NetworkDocument doc = io::read_network(net_path, cfg.mechanics);
  sim::ForceField ff(doc.network, cfg.mechanics);
  const auto x = doc.network.positions();
  const EnergyReport r = naming_input(net_path, [&] { return evaluate(ff, x); });
  if (as_json) {
    std::cout << json{{"total_pN_nm", r.total}, {"terms", terms_json(r)}, {"max_force_pN", r.max_force}}.dump() << "\n";
  } else {
    const auto& n = doc.network;
    std::cout << net_path << ": " << n.filaments.size() << " filaments, " << n.num_beads() << " beads, "
              << n.linkers.size() << " linkers, " << n.motors.size() << " motors\n";
    print_energy_table(r, cfg.mechanics.kT, std::cout);
  }
  return 0;
}

int cmd_minimize(const MinimizeOptions& o) {
  const std::string& net_path = o.network;
  const std::string& out = o.out;
  const bool as_json = o.as_json;
  io::Config cfg = load_config(o.config);
  if (o.ftol > 0.0) cfg.minimizer.force_tolerance = o.ftol;
  if (o.max_iterations > 0) cfg.minimizer.max_iterations = o.max_iterations;
  cfg.minimizer.validate();
  refuse_overwrite(out, o.force);
  io::NetworkDocument doc = io::read_network(net_path, cfg.mechanics);
  sim::ForceField ff(doc.network, cfg.mechanics);
  auto x = doc.network.positions();
  const EnergyReport before = naming_input(net_path, [&] { return evaluate(ff, x); });
  const sim::MinimizeResult res = naming_input(net_path, [&] { return sim::minimize(ff, x, cfg.minimizer); });
  const EnergyReport after = evaluate(ff, x);
  doc.network.set_positions(x);
  doc.meta["minimize"] = {{"stop_reason", std::string(sim::to_string(res.reason))},
                          {"iterations", res.iterations},
                          {"force_tolerance_pN", cfg.minimizer.force_tolerance},
                          {"max_force_pN", after.max_force},
                          {"cytoquake_version", kVersion}};
  io::write_network(out, doc);
  if (as_json) {
    std::cout << json{{"stop_reason", std::string(sim::to_string(res.reason))},
                      {"iterations", res.iterations},
                      {"evaluations", res.evaluations},
                      {"energy_before_pN_nm", before.total},
                      {"energy_after_pN_nm", after.total},
                      {"terms_before", terms_json(before)},
                      {"terms_after", terms_json(after)},
                      {"max_force_pN", after.max_force}}
                     .dump()
              << "\n";
  } else {
    std::cout << net_path << ": " << doc.network.num_beads() << " beads\n";
    std::cout << "before minimisation:\n";
    print_energy_table(before, cfg.mechanics.kT, std::cout);
    std::cout << "after minimisation (" << sim::to_string(res.reason) << ", " << res.iterations << " iterations, "
              << res.evaluations << " evaluations, F_T = " << cfg.minimizer.force_tolerance << " pN):\n";
    print_energy_table(after, cfg.mechanics.kT, std::cout);
    std::cout << "wrote " << out << "\n";
  }
  return res.reason == sim::StopReason::ForceTolerance ? 0 : kExitNotConverged;
}

int cmd_generate(const GenerateOptions& o) {
  const sim::RandomNetworkSpec& spec = o.spec;
  const std::uint64_t seed = o.seed;
  const std::string& out = o.out;
  const io::Config cfg = load_config(o.config);
  refuse_overwrite(out, o.force);
  std::mt19937_64 rng(seed);
  io::NetworkDocument doc;
  doc.network = sim::random_network(spec, cfg.mechanics, rng);
  doc.meta["generator"] = {{"command", "cytoquake generate"},
                           {"seed", seed},
                           {"filaments", spec.filaments},
                           {"cylinders_per_filament", spec.cylinders_per_filament},
                           {"linkers", spec.linkers},
                           {"motors", spec.motors},
                           {"hinge_angle_sd_rad", spec.hinge_angle_sd},
                           {"cytoquake_version", kVersion}};
  io::write_network(out, doc);
  std::cout << "wrote " << out << ": " << doc.network.filaments.size() << " filaments, " << doc.network.num_beads()
            << " beads, " << doc.network.linkers.size() << " linkers, " << doc.network.motors.size() << " motors\n";
  return 0;
}

}  // namespace cytoquake::app
