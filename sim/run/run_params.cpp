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
constexpr double kMaxDuration = 1e9;               // s: about 30 years
}  // namespace

std::span<const ParamField<RunParams>> RunParams::fields() {
  using P = RunParams;
  static const std::array<ParamField<P>, 7> table{{
      {"box_size", &P::box_size, Range::above_to(0.0, kMaxBoxSide), "nm",
       "1 mm is beyond any cell; also at most 100 compartments per side"},
      {"filaments", &P::filaments, Range::closed(0.0, kMaxFilaments), "",
       "the run's memory estimate is checked against the limit too"},
      {"dt", &P::dt, Range::closed(kMinDt, kMaxDt), "s",
       "below 1 us a step holds almost no reaction (the run is all minimisations); above 100 s the "
       "force-sensitive rates go stale within a step"},
      {"duration", &P::duration, Range::above_to(0.0, kMaxDuration), "s",
       "about 30 years; also at least half a cycle"},
      {"snapshot_every", &P::snapshot_every, Range::closed(1.0, kMaxFilaments), "cycles", "a count, as filaments"},
      {"flush_interval", &P::flush_interval, Range::above_to(0.0, 86400.0), "s",
       "a day of work at most between checkpoints"},
      {"seed", &P::seed, Range::closed(0.0, kMaxSeed), "", "2^53: exact in a double and in JSON"},
  }};
  return table;
}

}  // namespace cytoquake::sim
