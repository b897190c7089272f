#include "sim/run/run_params.hpp"

#include <array>

namespace cytoquake::sim {

namespace {
constexpr double kMaxFilaments = 1e7;
// 1 mm: beyond any cell; the compartment grid and the cell lists scale with the box.
constexpr double kMaxBoxSide = 1e6;
// Below a microsecond a chemistry step holds almost no event and the run is all
// minimisations; above 100 s the force-sensitive rates go stale within a step.
constexpr double kMinDt = 1e-6, kMaxDt = 100.0;
constexpr double kMaxSeed = 9007199254740992.0;  // 2^53: exact in a double, fits int64
}  // namespace

std::span<const ParamField<RunParams>> RunParams::fields() {
  using P = RunParams;
  static const std::array<ParamField<P>, 7> table{{
      {"box_size", &P::box_size, Range{0.0, kMaxBoxSide, true, false}, "nm"},
      {"filaments", &P::filaments, Range::closed(0.0, kMaxFilaments), ""},
      {"dt", &P::dt, Range::closed(kMinDt, kMaxDt), "s"},
      {"duration", &P::duration, Range::above(0.0), "s"},
      {"snapshot_every", &P::snapshot_every, Range::closed(1.0, kMaxFilaments), "cycles"},
      {"flush_interval", &P::flush_interval, Range::above(0.0), "s"},
      {"seed", &P::seed, Range::closed(0.0, kMaxSeed), ""},
  }};
  return table;
}

}  // namespace cytoquake::sim
