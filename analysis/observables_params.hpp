#pragma once
// Parameters of the per-cycle observables ([observables] section of a condition file; field
// names equal the config keys). Units: nm.
#include <cstdint>
#include <span>

#include "sim/core/param_spec.hpp"

namespace cytoquake::analysis {

struct ObservablesParams {
  double voxel_nm = 100.0;          ///< nm, voxel edge of the tension entropy (the study's 100 nm)
  std::int64_t edge_threshold = 1;  ///< alpha-actinin linkers joining two filaments for an edge of the filament graph

  static std::span<const sim::ParamField<ObservablesParams>> fields();
  void validate() const { sim::validate_fields<ObservablesParams>(*this, "observables", fields()); }
};

}  // namespace cytoquake::analysis
