#include "sim/run/simulation.hpp"

#include <chrono>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

#include "sim/core/network_builder.hpp"
#include "sim/mechanics/force_field.hpp"
#include "sim/minimize/energy_minimizer.hpp"

namespace cytoquake::sim {

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Seeds: one full cylinder each, no linkers or motors, kept off the walls and each other.
constexpr double kSeedWallMargin = 20.0;    // nm
constexpr double kSeedMinSeparation = 10.0;  // nm

Network seed_network(const SimulationParams& p, std::mt19937_64& rng) {
  RandomNetworkSpec spec;
  spec.box = {p.run.box_size, p.run.box_size, p.run.box_size};
  spec.filaments = static_cast<std::size_t>(p.run.filaments);
  spec.cylinders_per_filament = 1;
  spec.wall_margin = kSeedWallMargin;
  spec.min_separation = kSeedMinSeparation;
  spec.linkers = 0;
  spec.motors = 0;
  return random_network(spec, p.mechanics, rng);
}

}  // namespace

void SimulationParams::validate() const {
  constexpr double kMaxCompartmentsPerSide = 100.0;
  mechanics.validate();
  minimizer.validate();
  chemistry.validate();
  run.validate();
  // A binding site sits on a monomer.
  for (const auto& [key, sites] : {std::pair{"linker_sites_per_cylinder", chemistry.linker_sites_per_cylinder},
                                   std::pair{"motor_sites_per_cylinder", chemistry.motor_sites_per_cylinder}})
    if (sites > mechanics.cylinder_monomers)
      throw ParamError(std::string("chemistry.") + key,
                       std::string("chemistry.") + key + " = " + std::to_string(sites) +
                           " exceeds mechanics.cylinder_monomers = " + std::to_string(mechanics.cylinder_monomers) +
                           " (at most one binding site per monomer; valid range [1, cylinder_monomers])");
  const double n = run.box_size / chemistry.compartment_size;
  // Checked before anything is allocated: each compartment holds its copy numbers and
  // reactions, so the grid's size bounds the memory.
  if (!(n <= kMaxCompartmentsPerSide))
    throw ParamError("run.box_size", "run.box_size / chemistry.compartment_size = " + std::to_string(n) +
                                         " compartments per side is above " +
                                         std::to_string(static_cast<int>(kMaxCompartmentsPerSide)) +
                                         " (the compartment grid would not fit in memory)");
  if (std::abs(n - std::round(n)) > 1e-9 * n)
    throw ParamError("run.box_size", "run.box_size = " + std::to_string(run.box_size) +
                                         " nm is not a whole number of compartments of chemistry.compartment_size = " +
                                         std::to_string(chemistry.compartment_size) + " nm");
}

MinimizerHooks Simulation::cancel_hooks(const std::string& what) const {
  MinimizerHooks hooks;
  if (cancelled_)
    hooks.on_iteration = [this, what](std::int64_t it, double, double) {
      if (cancelled_())
        throw CycleCancelled("cancelled during the minimisation of " + what + " after " + std::to_string(it + 1) +
                             " line searches");
    };
  return hooks;
}

Simulation::Simulation(const SimulationParams& p, std::uint64_t seed, std::function<bool()> cancelled)
    : p_(p), rng_(seed), cancelled_(std::move(cancelled)) {
  p_.validate();
  net_ = std::make_unique<Network>(seed_network(p_, rng_));
  chem_ = std::make_unique<Mechanochemistry>(*net_, p_.mechanics, p_.chemistry, rng_);
  // The seeds are placed apart but not at a minimum (walls, excluded volume): minimise once
  // so that the first cycle starts from a mechanical equilibrium.
  ForceField ff(*net_, p_.mechanics);
  std::vector<double> x = net_->positions();
  minimize(ff, std::span<double>(x), p_.minimizer, cancel_hooks("the seed network"));
  net_->set_positions(x);
  energy_ = ff.energy(x);
  for (const auto& m : net_->motors) configuration_heads_bound_.push_back(m.heads_bound);
  chem_->update_mechanics(ff);
  nrm_ = std::make_unique<NextReactionMethod>(*chem_, rng_, 0.0);
}

Simulation::Simulation(const SimulationParams& p, const SimulationState& s) : p_(p) {
  p_.validate();
  std::istringstream in(s.rng);
  in >> rng_;
  if (!in) throw std::invalid_argument("checkpoint: unreadable RNG state");
  net_ = std::make_unique<Network>(s.network);
  net_->validate(p_.mechanics);
  chem_ = std::make_unique<Mechanochemistry>(*net_, p_.mechanics, p_.chemistry, rng_, s.chemistry);
  if (s.reaction_layout == 1) {
    nrm_ = std::make_unique<NextReactionMethod>(*chem_, rng_, chem_->reactions_from_layout_1(s.reactions, s.time),
                                                s.time);
  } else if (s.reaction_layout == Mechanochemistry::kReactionLayout) {
    nrm_ = std::make_unique<NextReactionMethod>(*chem_, rng_, s.reactions, s.time);
  } else {
    throw std::invalid_argument("checkpoint: reaction layout " + std::to_string(s.reaction_layout) +
                                " is not one of 1 and " + std::to_string(Mechanochemistry::kReactionLayout));
  }
  cycle_ = s.cycle;
  energy_ = s.energy;
  configuration_heads_bound_ = s.configuration_heads_bound;
  if (configuration_heads_bound_.size() != net_->motors.size())
    throw std::invalid_argument("checkpoint: configuration_heads_bound does not match the motors");
}

Network Simulation::last_configuration() const {
  Network n = *net_;
  for (std::size_t i = 0; i < n.motors.size(); ++i) n.motors[i].heads_bound = configuration_heads_bound_[i];
  return n;
}

SimulationState Simulation::state() const {
  std::ostringstream rng;
  rng << rng_;
  return {*net_, chem_->state(), nrm_->state(), nrm_->time(), cycle_, energy_, rng.str(), configuration_heads_bound_};
}

void Simulation::refresh_rates() {
  const auto [first, last] = chem_->refresh_range();
  for (std::size_t r = first; r < last; ++r) nrm_->refresh(r);
}

CycleRecord Simulation::run_cycle() {
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  CycleRecord rec;
  rec.cycle = cycle_;
  // (1)-(2) chemistry for dt; every event changes the network at once.
  // The end time is a multiple of dt from 0, so that resumed runs hit the same times.
  const double t_end = static_cast<double>(cycle_ + 1) * p_.run.dt;
  std::size_t fired = 0;
  nrm_->run_until(t_end, [&](std::size_t, double) {
    if (++fired % kCancelPollEvents == 0 && cancelled_ && cancelled_())
      throw CycleCancelled("cancelled during the chemistry of cycle " + std::to_string(cycle_) + " after " +
                           std::to_string(fired) + " events");
  });
  rec.events = chem_->take_counts();
  rec.chemistry_seconds = seconds_since(t0);
  // (3) minimisation of the new mechanical state.
  const auto t1 = clock::now();
  auto ffp = std::make_unique<ForceField>(*net_, p_.mechanics);
  ForceField& ff = *ffp;
  if (last_ff_) ff.adopt_neighbor_lists(*last_ff_);
  std::vector<double> x = net_->positions();
  // (observers' time here is theirs, not the minimisation's)
  const auto t_probe = clock::now();
  for (Observer* o : observers_) o->on_minimization_start(cycle_, *net_, ff, x, pair_memo_);
  const double probe_seconds = seconds_since(t_probe);
  // (a non-finite state from the chemistry throws a named error at the first evaluation)
  EnergyMinimizeResult m =
      minimize(ff, std::span<double>(x), p_.minimizer, cancel_hooks("cycle " + std::to_string(cycle_)), &pair_memo_,
               &factor_memory_);
  net_->set_positions(x);
  rec.minimization_seconds = seconds_since(t1) - probe_seconds;
  const auto t2 = clock::now();
  rec.t = t_end;
  rec.terms = std::move(m.terms);
  rec.energy = 0.0;
  for (const auto& te : rec.terms) rec.energy += te.energy;
  rec.energy_change = rec.energy - energy_;
  rec.energy_before_minimization = m.initial_value;
  rec.minimizer_iterations = m.iterations;
  rec.minimizer_evaluations = m.evaluations;
  rec.stop_reason = m.reason;
  rec.max_force = m.max_force;
  rec.beads = static_cast<std::int64_t>(net_->num_beads());
  rec.cylinders = static_cast<std::int64_t>(net_->num_cylinders());
  rec.filaments = static_cast<std::int64_t>(net_->filaments.size());
  rec.linkers = static_cast<std::int64_t>(net_->linkers.size());
  rec.motors = static_cast<std::int64_t>(net_->motors.size());
  rec.free_actin = chem_->free_total(Species::Actin);
  energy_ = rec.energy;
  ++cycle_;
  rec.wall_seconds = seconds_since(t0);
  const auto t_observers = clock::now();
  for (Observer* o : observers_) o->on_configuration(rec, *net_, ff);
  const double configuration_seconds = seconds_since(t_observers);
  rec.observer_seconds = probe_seconds + configuration_seconds;
  // (4) force-sensitive rates from the new tensions and loads.
  configuration_heads_bound_.clear();
  for (const auto& mo : net_->motors) configuration_heads_bound_.push_back(mo.heads_bound);
  chem_->update_mechanics(ff, &pair_memo_);
  refresh_rates();
  last_ff_ = std::move(ffp);
  rec.bookkeeping_seconds = seconds_since(t2) - configuration_seconds;
  rec.wall_seconds = seconds_since(t0);
  for (Observer* o : observers_) o->on_cycle(rec);
  return rec;
}

}  // namespace cytoquake::sim
