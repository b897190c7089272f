#include "sim/minimize/energy_minimizer.hpp"

#include <cstdint>
#include <limits>
#include <memory>
#include <string>

#include "sim/core/vec3.hpp"
#include "sim/minimize/curvature_preconditioner.hpp"
#include "sim/minimize/far_pair_model.hpp"
#include "sim/mechanics/pair_memo.hpp"

namespace cytoquake::sim {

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

// Fractions of a far pair's room (FarPairModel::room_exceeded): an accepted step after which
// some pair has used more than kInterruptAt ends the minimisation of the model, and every pair
// beyond kRelinearizeAbove is then linearised afresh (so that the next step has room).
constexpr double kInterruptAt = 0.5;
constexpr double kRelinearizeAbove = 0.25;

// Minimisations of FarPairModel, re-linearised when a far pair runs out of room, each
// converged one checked by an exact evaluation (a fresh model, which the next minimisation
// uses if needed), until the exact forces meet the tolerance (docs/model.md, Minimiser). The
// reason, energy, largest force and the terms' energies are the exact ones at x.
EnergyMinimizeResult minimize_with_far_pairs_linearized(ForceField& ff, std::span<double> x,
                                                        const MinimizerParams& params, const MinimizerHooks& hooks,
                                                        PairMemo* memo, BlockCholesky* factor) {
  auto exact_model = [&](const PairMemo* lookup = nullptr) {
    return std::make_unique<FarPairModel>(ff, std::span<const double>(x), params.far_pair_distance,
                                          params.far_pair_min_distance, lookup);
  };
  // Only the first exact evaluation can find pairs of an earlier call (the minimisation moves
  // every bead), and only the last one's are worth keeping.
  auto model = exact_model(memo);
  EnergyMinimizeResult res;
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
                                                  params.preconditioner_cross_links, factor);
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
    inner_hooks.interrupt = [&](std::span<const double> xi) { return mod.room_exceeded(xi, kInterruptAt); };
    const MinimizeResult r = m ? minimize_pcg(mod, x, inner, *m, inner_hooks, &carry)
                               : minimize_cg(mod, x, inner, inner_hooks, &carry);
    res.iterations += r.iterations;
    res.evaluations += r.evaluations;
    if (r.reason == StopReason::Interrupted) {
      model->relinearize(std::span<const double>(x), kRelinearizeAbove, &carry.value, carry.gradient);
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
  const auto energies = model->term_energies0();
  for (std::size_t i = 0; i < energies.size(); ++i) res.terms.push_back({std::string(ff.terms()[i]->name()), energies[i]});
  return res;
}

}  // namespace

EnergyMinimizeResult minimize(ForceField& ff, std::span<double> x, const MinimizerParams& params,
                              const MinimizerHooks& hooks, PairMemo* memo, BlockCholesky* factor) {
  params.validate();
  if (params.far_pair_distance > 0.0) return minimize_with_far_pairs_linearized(ff, x, params, hooks, memo, factor);
  EnergyMinimizeResult res;
  if (params.preconditioner_refresh == 0) {
    static_cast<MinimizeResult&>(res) = minimize_cg(EnergyObjective(ff), x, params, hooks);
  } else {
    // The curvature terms' element lists are fixed for a ForceField, so one preconditioner
    // (one symbolic factorisation) serves the whole minimisation.
    CurvaturePreconditioner m(ff, x, params.preconditioner_refresh, params.preconditioner_cross_links, factor);
    static_cast<MinimizeResult&>(res) = minimize_pcg(EnergyObjective(ff), x, params, m, hooks);
  }
  res.terms = ff.energy_by_term(x);
  return res;
}

}  // namespace cytoquake::sim
