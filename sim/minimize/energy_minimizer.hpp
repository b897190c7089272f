#pragma once
// Minimisation of a force field's energy: the mechanical equilibrium of a network.
//
// minimize() chooses the method the parameters select and always reports what an exact
// evaluation at the returned x gives (reason, energy, largest bead force, energy by term):
//   - minimizer.preconditioner_refresh = 0: plain Polak-Ribiere+ CG (minimize_cg);
//     otherwise CG preconditioned by the terms' curvatures (CurvaturePreconditioner,
//     rebuilt every preconditioner_refresh iterations);
//   - minimizer.far_pair_distance > 0 (the default): the distant excluded-volume pairs are
//     linearised between exact evaluations (FarPairModel), and the model is re-linearised
//     until the exact forces meet the tolerance (docs/model.md, "Minimiser").
// Units: nm, pN, pN nm.
#include <span>
#include <vector>

#include "sim/mechanics/force_field.hpp"
#include "sim/minimize/minimizer.hpp"
#include "sim/minimize/minimizer_params.hpp"

namespace cytoquake::sim {

class BlockCholesky;
class PairMemo;

/// The force field as a minimiser objective: value = energy, gradient = -forces. The first
/// evaluation (the starting configuration) throws NonFiniteEnergy naming the element; a
/// later trial configuration with a non-finite energy (cylinders driven through each other
/// by a long trial step) is reported as +inf, so that the line search backs off instead of
/// aborting.
class EnergyObjective {
 public:
  explicit EnergyObjective(ForceField& ff) : ff_(&ff) {}
  double operator()(std::span<const double> x, std::span<double> grad) const;

 private:
  ForceField* ff_;
  mutable bool started_ = false;
};

struct EnergyMinimizeResult : MinimizeResult {
  /// Each term's energy at the returned x, in the order of ForceField::terms(), pN nm
  /// (final_value is their sum).
  std::vector<TermEnergy> terms;
};

/// Minimises ff's energy from x (overwritten with the result). A starting point with a
/// non-finite energy throws NonFiniteEnergy naming the element. A memo carries
/// excluded-volume pair results from one call to the next (one simulation cycle to the
/// next), and a factor the preconditioner's ordering and symbolic factorisation while the
/// block pattern stays the same (CurvaturePreconditioner); neither changes a number.
EnergyMinimizeResult minimize(ForceField& ff, std::span<double> x, const MinimizerParams& params,
                              const MinimizerHooks& hooks = {}, PairMemo* memo = nullptr,
                              BlockCholesky* factor = nullptr);

}  // namespace cytoquake::sim
