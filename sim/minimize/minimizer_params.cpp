#include "sim/minimize/minimizer_params.hpp"

#include <array>
#include <string>

namespace cytoquake::sim {

namespace {
constexpr double kMaxIterations = 1.0e9;
}  // namespace

std::span<const ParamField<MinimizerParams>> MinimizerParams::fields() {
  using P = MinimizerParams;
  static const std::array<ParamField<P>, 7> table{{
      {"force_tolerance", &P::force_tolerance, Range::above_to(0.0, 1e4), "pN",
       "above the force that breaks a covalent bond (about 2 nN)"},
      {"max_iterations", &P::max_iterations, Range::closed(1.0, kMaxIterations), "",
       "a cap, not a model value; 1e9 line searches take days"},
      {"max_initial_displacement", &P::max_initial_displacement, Range::above_to(0.0, 1e4), "nm",
       "a first trial step of 10 um crosses any box a minimisation can resolve"},
      {"preconditioner_refresh", &P::preconditioner_refresh, Range::closed(0.0, kMaxIterations), "",
       "as max_iterations"},
      {"preconditioner_cross_links", &P::preconditioner_cross_links, Range{}, ""},
      {"far_pair_distance", &P::far_pair_distance, Range::closed(0.0, 1000.0), "nm",
       "as mechanics.excluded_volume_cutoff"},
      {"far_pair_min_distance", &P::far_pair_min_distance, Range::closed(0.0, 1000.0), "nm",
       "as mechanics.excluded_volume_cutoff"},
  }};
  return table;
}

void MinimizerParams::validate() const {
  validate_fields<MinimizerParams>(*this, "minimizer", fields());
  if (far_pair_distance > 0.0 && !(far_pair_min_distance < far_pair_distance))
    throw ParamError("minimizer.far_pair_min_distance",
                     "minimizer.far_pair_min_distance = " + std::to_string(far_pair_min_distance) +
                         " nm must be below minimizer.far_pair_distance = " + std::to_string(far_pair_distance) +
                         " nm (valid range [0, far_pair_distance))");
}

}  // namespace cytoquake::sim
