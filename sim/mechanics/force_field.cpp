#include "sim/mechanics/force_field.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <sstream>

#include "sim/minimize/curvature_preconditioner.hpp"
#include "sim/minimize/far_pair_model.hpp"
#include "sim/minimize/pair_memo.hpp"
#include "sim/mechanics/terms/boundary_repulsion.hpp"
#include "sim/mechanics/terms/excluded_volume.hpp"
#include "sim/mechanics/terms/filament_bending.hpp"
#include "sim/mechanics/terms/filament_stretching.hpp"
#include "sim/mechanics/terms/linker_stretching.hpp"
#include "sim/mechanics/terms/motor_stretching.hpp"

namespace cytoquake::sim {

ForceField::ForceField(const Network& net, const MechanicsParams& params)
    : params_(params), num_beads_(net.num_beads()) {
  params_.validate();
  bead_filament_.reserve(num_beads_);
  for (std::size_t f = 0; f < net.filaments.size(); ++f)
    bead_filament_.insert(bead_filament_.end(), net.filaments[f].beads.size(), static_cast<std::uint32_t>(f));
  terms_.push_back(std::make_unique<FilamentStretching>(net, params_));
  terms_.push_back(std::make_unique<FilamentBending>(net, params_));
  terms_.push_back(std::make_unique<LinkerStretching>(net, params_));
  terms_.push_back(std::make_unique<MotorStretching>(net, params_));
  terms_.push_back(std::make_unique<ExcludedVolume>(net, params_));
  terms_.push_back(std::make_unique<BoundaryRepulsion>(net, params_));
}

void ForceField::check_size(std::span<const double> x) const {
  if (x.size() != num_dofs())
    throw std::invalid_argument("ForceField: expected " + std::to_string(num_dofs()) + " coordinates, got " +
                                std::to_string(x.size()));
}

void ForceField::update(std::span<const double> x) {
  check_size(x);
  for (auto& t : terms_) t->update(x);
}

bool ForceField::adopt_neighbour_lists(const ForceField& other) {
  bool any = false;
  for (std::size_t i = 0; i < terms_.size() && i < other.terms_.size(); ++i) {
    auto* mine = dynamic_cast<ExcludedVolume*>(terms_[i].get());
    const auto* theirs = dynamic_cast<const ExcludedVolume*>(other.terms_[i].get());
    if (mine != nullptr && theirs != nullptr) any = mine->adopt_candidates(*theirs) || any;
  }
  return any;
}

void ForceField::report_non_finite(const ForceTerm& t, std::span<const double> x) const {
  for (std::size_t e = 0; e < t.num_elements(); ++e) {
    const double u = t.element_energy(x, e);
    if (!std::isfinite(u)) {
      std::ostringstream os;
      os << "non-finite energy (" << u << ") in term '" << t.name() << "', element " << e << " ("
         << t.describe_element(e) << ")";
      throw NonFiniteEnergy(os.str());
    }
  }
  throw NonFiniteEnergy("non-finite energy in term '" + std::string(t.name()) + "' (forces)");
}

double ForceField::energy(std::span<const double> x) {
  update(x);
  double u = 0.0;
  for (const auto& t : terms_) {
    const double ut = t->energy(x);
    if (!std::isfinite(ut)) report_non_finite(*t, x);
    u += ut;
  }
  return u;
}

double ForceField::energy_and_forces(std::span<const double> x, std::span<double> f) {
  update(x);
  check_size(f);
  std::fill(f.begin(), f.end(), 0.0);
  double u = 0.0;
  last_x_.clear();
  last_terms_.clear();
  for (const auto& t : terms_) {
    const double ut = t->add_forces(x, f);
    if (!std::isfinite(ut)) report_non_finite(*t, x);
    u += ut;
    last_terms_.push_back(ut);
  }
  for (double v : f)
    if (!std::isfinite(v)) {
      // Finite energy with non-finite forces: find the element responsible.
      std::vector<double> g(f.size(), 0.0);
      for (const auto& t : terms_)
        for (std::size_t e = 0; e < t->num_elements(); ++e) {
          t->add_element_forces(x, e, g);
          bool bad = false;
          const ElementBeads eb = t->element_beads(e);
          for (auto b : eb.beads())
            for (int d = 0; d < 3; ++d) {
              bad = bad || !std::isfinite(g[3 * b + d]);
              g[3 * b + d] = 0.0;
            }
          if (bad)
            throw NonFiniteEnergy("non-finite force in term '" + std::string(t->name()) + "', element " +
                                  std::to_string(e) + " (" + t->describe_element(e) + ")");
        }
      throw NonFiniteEnergy("non-finite force");
    }
  last_x_.assign(x.begin(), x.end());
  return u;
}

std::vector<TermEnergy> ForceField::energy_by_term(std::span<const double> x) {
  update(x);
  std::vector<TermEnergy> out;
  if (!x.empty() && last_x_.size() == x.size() &&
      std::memcmp(last_x_.data(), x.data(), x.size() * sizeof(double)) == 0) {
    for (std::size_t i = 0; i < terms_.size(); ++i) out.push_back({std::string(terms_[i]->name()), last_terms_[i]});
    return out;
  }
  for (const auto& t : terms_) {
    const double ut = t->energy(x);
    if (!std::isfinite(ut)) report_non_finite(*t, x);
    out.push_back({std::string(t->name()), ut});
  }
  return out;
}

double EnergyObjective::operator()(std::span<const double> x, std::span<double> grad) const {
  if (!started_) {
    started_ = true;
    const double u = ff_->energy_and_forces(x, grad);
    for (double& v : grad) v = -v;
    return u;
  }
  try {
    const double u = ff_->energy_and_forces(x, grad);
    for (double& v : grad) v = -v;
    return u;
  } catch (const NonFiniteEnergy&) {
    return std::numeric_limits<double>::infinity();
  }
}

namespace {

// Fractions of a far pair's room (FarPairModel::margin_used): an accepted step after which
// some pair has used more than kInterruptAt ends the minimisation of the model, and every pair
// beyond kRelineariseAbove is then linearised afresh (so that the next step has room).
constexpr double kInterruptAt = 0.5;
constexpr double kRelineariseAbove = 0.25;

// Minimisations of FarPairModel, re-linearised when a far pair runs out of room, each
// converged one checked by an exact evaluation (a fresh model, which the next minimisation
// uses if needed), until the exact forces meet the tolerance (docs/model.md, Minimiser). The
// reason, energy and largest force are the exact ones at x; `terms` gets the terms' energies
// there.
MinimizeResult minimize_with_far_pairs_linearised(ForceField& ff, std::span<double> x, const MinimizerParams& params,
                                                  const MinimizerHooks& hooks, PairMemo* memo,
                                                  std::vector<double>& terms) {
  auto exact_model = [&](const PairMemo* lookup = nullptr) {
    return std::make_unique<FarPairModel>(ff, std::span<const double>(x), params.far_pair_distance,
                                          params.far_pair_min_distance, lookup);
  };
  // Only the first exact evaluation can find pairs of an earlier call (the minimisation moves
  // every bead), and only the last one's are worth keeping.
  auto model = exact_model(memo);
  MinimizeResult res;
  res.evaluations = 1;
  res.initial_value = model->energy0();
  bool exact = true;  // the model was built (not re-linearised) at x: its energy0 and forces0 hold there
  // The model's value and gradient at x as far as known (from the exact evaluation or the
  // last run, adjusted by re-linearisations), and the last step's first-order change.
  MinimizeCarry carry;
  auto carry_exact = [&] {
    carry.value = model->energy0();
    carry.gradient.resize(x.size());
    const auto f0 = model->forces0();
    for (std::size_t i = 0; i < x.size(); ++i) carry.gradient[i] = -f0[i];
  };
  carry_exact();
  std::unique_ptr<CurvaturePreconditioner> m;
  if (params.preconditioner_refresh > 0)
    m = std::make_unique<CurvaturePreconditioner>(ff, std::span<const double>(x), params.preconditioner_refresh,
                                                  params.preconditioner_cross_links != 0);
  for (;;) {
    if (exact && max_bead_norm(model->forces0()) <= params.force_tolerance) {
      res.reason = StopReason::ForceTolerance;
      break;
    }
    if (res.iterations >= params.max_iterations) {
      res.reason = StopReason::MaxIterations;
      break;
    }
    MinimizerParams inner = params;
    inner.max_iterations = params.max_iterations - res.iterations;
    MinimizerHooks inner_hooks;
    const std::int64_t done = res.iterations;
    if (hooks.on_iteration)
      inner_hooks.on_iteration = [&](std::int64_t it, double v, double fm) { hooks.on_iteration(done + it, v, fm); };
    const FarPairModel& mod = *model;
    inner_hooks.interrupt = [&](std::span<const double> xi) { return mod.margin_used(xi) > kInterruptAt; };
    const MinimizeResult r = m ? minimize_pcg(mod, x, inner, *m, inner_hooks, &carry)
                               : minimize_cg(mod, x, inner, inner_hooks, &carry);
    res.iterations += r.iterations;
    res.evaluations += r.evaluations;
    if (r.reason == StopReason::Interrupted) {
      model->relinearise(std::span<const double>(x), kRelineariseAbove, &carry.value, carry.gradient);
      exact = false;
      continue;
    }
    // Converged on the model, out of iterations, or no further decrease: decide exactly.
    const bool was_exact = exact;
    model = exact_model();
    ++res.evaluations;
    carry_exact();
    exact = true;
    if (max_bead_norm(model->forces0()) <= params.force_tolerance) continue;  // -> ForceTolerance
    if (r.reason == StopReason::MaxIterations) continue;                      // -> MaxIterations
    if (r.iterations == 0 && was_exact) {
      // No step from a model that equals the exact energy and gradient at x (to rounding).
      res.reason = StopReason::LineSearchFailed;
      break;
    }
  }
  if (!exact) {
    model = exact_model();
    ++res.evaluations;
    if (max_bead_norm(model->forces0()) <= params.force_tolerance) res.reason = StopReason::ForceTolerance;
  }
  if (memo != nullptr) model->store(*memo);
  res.final_value = model->energy0();
  res.max_force = max_bead_norm(model->forces0());
  terms.assign(model->term_energies0().begin(), model->term_energies0().end());
  return res;
}

}  // namespace

MinimizeResult minimize(ForceField& ff, std::span<double> x, const MinimizerParams& params,
                        const MinimizerHooks& hooks, PairMemo* memo) {
  params.validate();
  if (params.far_pair_distance > 0.0) {
    std::vector<double> terms;
    const MinimizeResult r = minimize_with_far_pairs_linearised(ff, x, params, hooks, memo, terms);
    // The last exact evaluation was at x: energy_by_term(x) reuses its energies.
    ff.last_x_.assign(x.begin(), x.end());
    ff.last_terms_ = std::move(terms);
    return r;
  }
  if (params.preconditioner_refresh == 0) return minimize_cg(EnergyObjective(ff), x, params, hooks);
  // The curvature terms' element lists are fixed for a ForceField, so one preconditioner
  // (one symbolic factorisation) serves the whole minimisation.
  CurvaturePreconditioner m(ff, x, params.preconditioner_refresh, params.preconditioner_cross_links != 0);
  return minimize_pcg(EnergyObjective(ff), x, params, m, hooks);
}

double max_bead_norm(std::span<const double> f) {
  double m = 0.0;
  for (std::size_t i = 0; i + 2 < f.size(); i += 3)
    m = std::max(m, std::sqrt(f[i] * f[i] + f[i + 1] * f[i + 1] + f[i + 2] * f[i + 2]));
  return m;
}

}  // namespace cytoquake::sim
