#include "analysis/observables_params.hpp"

#include <array>

namespace cytoquake::analysis {

std::span<const sim::ParamField<ObservablesParams>> ObservablesParams::fields() {
  using P = ObservablesParams;
  using sim::Range;
  static const std::array<sim::ParamField<P>, 2> table{{
      {"voxel_nm", &P::voxel_nm, Range::closed(1.0, 1e6), "nm",
       "a voxel below 1 nm holds no element's centre reliably (cylinders are ~100 nm); 1 mm is the largest box"},
      {"edge_threshold", &P::edge_threshold, Range::closed(1.0, 1e6), "linkers",
       "at least one linker makes an edge; a million is beyond any filament pair"},
  }};
  return table;
}

}  // namespace cytoquake::analysis
