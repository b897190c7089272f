// One simulation cycle of condition C33 on its way to the quasi-steady state, split into
// chemistry, minimisation and bookkeeping. The states are checkpoints of C33 runs saved in
// data/benchmarks/; every benchmark iteration restores one and runs the same cycles, so the
// figures are reproducible.
#include <benchmark/benchmark.h>


#include <algorithm>
#include <chrono>
#include <string_view>

#include "analysis/cycle_observables.hpp"
#include "io/atomic_file.hpp"
#include "io/config_toml.hpp"
#include "io/run_file.hpp"
#include "apps/allocator.hpp"
#include "sim/mechanics/force_field.hpp"
#include "sim/chemistry/mechanochemistry.hpp"
#include "sim/run/simulation.hpp"
#include "sim/mechanics/terms/excluded_volume.hpp"
#include "sim/mechanics/pair_memo.hpp"
#include "sim/minimize/energy_minimizer.hpp"
#include "sim/minimize/far_pair_model.hpp"

namespace {

using namespace cytoquake;

const std::string kDir = std::string(CYTOQUAKE_DATA_DIR) + "/benchmarks/";

// All states have the parameters of C33_seed1_config.toml (see BM_C33Cycle).
io::Config bench_config(const io::ConfigOptions& options = {}) {
  return io::read_config(kDir + "C33_seed1_config.toml", options);
}
sim::SimulationState bench_state(const io::Config& cfg, const std::string& checkpoint) {
  return io::parse_checkpoint(io::read_file(kDir + checkpoint), cfg.mechanics, "bench");
}
// Consecutive cycles per iteration: the benchmark's argument (10 for the figures kept since
// the first sessions; 100 averages over the long tail of the per-cycle cost, which ten
// cycles sample by luck).
void BM_C33Cycle(benchmark::State& state, const char* checkpoint) {
  const auto kCycles = static_cast<int>(state.range(0));
  const io::Config cfg = bench_config();
  const sim::SimulationParams p{cfg.mechanics, cfg.minimizer, cfg.chemistry, cfg.run};
  const sim::SimulationState s0 = bench_state(cfg, checkpoint);
  double chem = 0, mini = 0, book = 0, iters = 0, evals = 0, beads = 0, pairs = 0;
  std::int64_t cycles = 0;
  for (auto _ : state) {
    state.PauseTiming();
    sim::Simulation sim(p, s0);
    state.ResumeTiming();
    for (int k = 0; k < kCycles; ++k) {
      const sim::CycleRecord r = sim.run_cycle();
      chem += r.chemistry_seconds;
      mini += r.minimization_seconds;
      book += r.bookkeeping_seconds;
      iters += static_cast<double>(r.minimizer_iterations);
      evals += static_cast<double>(r.minimizer_evaluations);
      beads += static_cast<double>(r.beads);
      pairs += static_cast<double>(r.linkers);
      ++cycles;
    }
  }
  const double n = static_cast<double>(cycles);
  state.counters["ms_per_cycle"] = benchmark::Counter(1e3 * (chem + mini + book) / n);
  state.counters["chemistry_ms"] = benchmark::Counter(1e3 * chem / n);
  state.counters["minimization_ms"] = benchmark::Counter(1e3 * mini / n);
  state.counters["bookkeeping_ms"] = benchmark::Counter(1e3 * book / n);
  state.counters["cg_iterations"] = benchmark::Counter(iters / n);
  state.counters["evaluations"] = benchmark::Counter(evals / n);
  state.counters["beads"] = benchmark::Counter(beads / n);
  state.counters["linkers"] = benchmark::Counter(pairs / n);
  state.SetItemsProcessed(cycles);
}
// The per-cycle observables (analysis/cycle_observables.hpp) as the simulator streams them,
// against the cycle they describe: the same cycles as BM_C33Cycle/<state>/cycles:100, the
// observables timed inside the observer, the cycle without them (the budget: at most
// 10% of a cycle).
class TimedObservables : public sim::Observer {
 public:
  TimedObservables(const sim::MechanicsParams& m, const sim::Network& before, double t)
      : tracker_(m, analysis::ObservablesParams{}) {
    tracker_.prime(before, t);
  }
  void on_configuration(const sim::CycleRecord& r, const sim::Network& net, sim::ForceField&) override {
    const auto t0 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(tracker_.next(net, r.t));
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  double seconds = 0.0;

 private:
  analysis::CycleObservablesTracker tracker_;
};

void BM_C33CycleObservables(benchmark::State& state, const char* checkpoint) {
  const auto kCycles = static_cast<int>(state.range(0));
  const io::Config cfg = bench_config();
  const sim::SimulationParams p{cfg.mechanics, cfg.minimizer, cfg.chemistry, cfg.run};
  const sim::SimulationState s0 = bench_state(cfg, checkpoint);
  double cycle = 0, observables = 0, filaments = 0, linkers = 0;
  std::int64_t cycles = 0;
  for (auto _ : state) {
    sim::Simulation sim(p, s0);
    TimedObservables obs(p.mechanics, sim.last_configuration(), sim.time());
    sim.add_observer(obs);
    for (int k = 0; k < kCycles; ++k) {
      const sim::CycleRecord r = sim.run_cycle();
      cycle += r.chemistry_seconds + r.minimization_seconds + r.bookkeeping_seconds;
      filaments += static_cast<double>(r.filaments);
      linkers += static_cast<double>(r.linkers);
      ++cycles;
    }
    observables += obs.seconds;
  }
  const double n = static_cast<double>(cycles);
  state.counters["cycle_ms"] = benchmark::Counter(1e3 * cycle / n);
  state.counters["observables_ms"] = benchmark::Counter(1e3 * observables / n);
  state.counters["observables_fraction"] = benchmark::Counter(observables / cycle);
  state.counters["filaments"] = benchmark::Counter(filaments / n);
  state.counters["linkers"] = benchmark::Counter(linkers / n);
}

// Minimiser settings compared on the same minimisation problems: the trajectory is the
// default minimiser's (BM_C33Cycle's cycles), and before each of its minimisations a copy of
// the starting positions is minimised with the variant's settings (the same force field and
// pair memo), timed alone. Every variant thus solves the same problems, which trajectories
// of their own could not give: a different stop point sends the next cycles elsewhere, and
// the cost of 100 cycles moves by 10-15% with that luck (docs/performance.md).
// Each variant is a list of minimizer keys with values, "KEY=VALUE,..." (the benchmark's name),
// applied as `simulate --set minimizer.KEY=VALUE` overrides of the bench's config.
constexpr const char* kMinimizerVariants[] = {
    "default",
    "far_pair_distance=11,far_pair_min_distance=5,max_initial_displacement=1",  // the defaults before 6deb2be
};
io::ConfigOptions variant_overrides(std::string_view variant) {
  io::ConfigOptions o;
  if (variant == "default") return o;
  for (std::size_t at = 0; at <= variant.size();) {
    const std::size_t comma = std::min(variant.find(',', at), variant.size());
    o.overrides.push_back("minimizer." + std::string(variant.substr(at, comma - at)));
    at = comma + 1;
  }
  return o;
}

// (not inlined: `valgrind --tool=callgrind --toggle-collect='*minimize_variant*'` counts the
// variant's instructions alone)
[[gnu::noinline]] sim::EnergyMinimizeResult minimize_variant(sim::ForceField& ff, std::vector<double>& x,
                                                             const sim::MinimizerParams& p, sim::PairMemo& memo) {
  return sim::minimize(ff, std::span<double>(x), p, {}, &memo);
}

class VariantMinimizations : public sim::Observer {
 public:
  explicit VariantMinimizations(const sim::MinimizerParams& p) : params_(p) {}
  void on_minimization_start(std::int64_t, const sim::Network&, sim::ForceField& ff, std::span<const double> x,
                             const sim::PairMemo& memo) override {
    std::vector<double> y(x.begin(), x.end());
    sim::PairMemo lookups = memo;  // the variant's last evaluation must not replace the cycle's
    const auto t0 = std::chrono::steady_clock::now();
    const sim::EnergyMinimizeResult r = minimize_variant(ff, y, params_, lookups);
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    iterations += static_cast<double>(r.iterations);
    evaluations += static_cast<double>(r.evaluations);
    if (r.reason != sim::StopReason::ForceTolerance) ++unconverged;
    ++problems;
  }
  double seconds = 0.0, iterations = 0.0, evaluations = 0.0, unconverged = 0.0, problems = 0.0;

 private:
  sim::MinimizerParams params_;
};

void BM_C33MinimizerVariant(benchmark::State& state, const char* checkpoint, const char* variant) {
  const auto kCycles = static_cast<int>(state.range(0));
  const io::Config cfg = bench_config();
  const sim::SimulationParams p{cfg.mechanics, cfg.minimizer, cfg.chemistry, cfg.run};
  const sim::SimulationState s0 = bench_state(cfg, checkpoint);
  double reference_evaluations = 0.0;
  VariantMinimizations v(bench_config(variant_overrides(variant)).minimizer);
  for (auto _ : state) {
    sim::Simulation sim(p, s0);
    sim.add_observer(v);
    for (int k = 0; k < kCycles; ++k) reference_evaluations += static_cast<double>(sim.run_cycle().minimizer_evaluations);
  }
  state.counters["variant_ms"] = benchmark::Counter(1e3 * v.seconds / v.problems);
  state.counters["variant_cg_iterations"] = benchmark::Counter(v.iterations / v.problems);
  state.counters["variant_evaluations"] = benchmark::Counter(v.evaluations / v.problems);
  state.counters["default_evaluations"] = benchmark::Counter(reference_evaluations / v.problems);
  state.counters["unconverged"] = benchmark::Counter(v.unconverged);
}

// The excluded-volume forces alone on a stored state (pair list prepared once): the largest
// part of a cycle's exact evaluations. `update` measures the per-evaluation refresh of the
// pair set (no list rebuild: the positions do not move). Registered in main() for the
// t = 1208 s and t = 2000 s states.
void BM_C33ExcludedVolume(benchmark::State& state, const char* checkpoint) {
  const io::Config cfg = bench_config();
  const sim::SimulationState s0 = bench_state(cfg, checkpoint);
  sim::ExcludedVolume ev(s0.network, cfg.mechanics);
  const auto x = s0.network.positions();
  ev.update(x);
  std::vector<double> f(x.size());
  const bool refresh = state.range(0) != 0;
  for (auto _ : state) {
    if (refresh)
      ev.update(x);
    else
      benchmark::DoNotOptimize(ev.add_forces(x, f));
  }
  state.counters["pairs"] = static_cast<double>(ev.num_elements());
  state.counters["candidates"] = static_cast<double>(ev.neighbor_list().num_candidates());
  state.counters["ns_per_pair"] =
      benchmark::Counter(static_cast<double>(ev.num_elements()) * static_cast<double>(state.iterations()) * 1e-9,
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

// seed 1 at t = 214.8 s (contracting), seed 3 at t = 426.9 s (contracted, about 2,400
// excluded-volume pairs against 1,500) and at t = 1208.4 s (filaments near their final
// length, about 3,700 pairs); all runs have the parameters of C33_seed1_config.toml (the seed
// is not used: the engine's state comes from the checkpoint).
// Registered in main(): each state with 10 cycles (three iterations) and 100 cycles (one), and
// with every minimiser variant (100 cycles).
void register_cycle_benchmarks() {
  const std::pair<const char*, const char*> states[] = {{"seed1_t214", "C33_seed1_checkpoint.json"},
                                                        {"seed3_t427", "C33_seed3_checkpoint.json"},
                                                        {"seed3_t1208", "C33_seed3_t1208_checkpoint.json"},
                                                        {"seed11_t2000", "C33_seed11_t2000_checkpoint.json"}};
  for (const auto& [name, file] : states)
    benchmark::RegisterBenchmark((std::string("BM_C33CycleObservables/") + name).c_str(), BM_C33CycleObservables, file)
        ->ArgName("cycles")
        ->Arg(100)
        ->Unit(benchmark::kMillisecond)
        ->Iterations(1);
  for (const auto& [name, file] : states)
    for (const char* v : kMinimizerVariants)
      benchmark::RegisterBenchmark((std::string("BM_C33MinimizerVariant/") + name + "/" + v).c_str(),
                                   BM_C33MinimizerVariant, file, v)
          ->ArgName("cycles")
          ->Arg(100)
          ->Unit(benchmark::kMillisecond)
          ->Iterations(1);
  for (const auto& [name, file] : states)
    if (std::string_view(name) == "seed3_t1208" || std::string_view(name) == "seed11_t2000")
      benchmark::RegisterBenchmark((std::string("BM_C33ExcludedVolume/") + name).c_str(), BM_C33ExcludedVolume, file)
          ->ArgName("update")
          ->Arg(0)
          ->Arg(1)
          ->Unit(benchmark::kMicrosecond);
  for (const int cycles : {10, 100})
    for (const auto& [name, file] : states)
      benchmark::RegisterBenchmark((std::string("BM_C33Cycle/") + name).c_str(), BM_C33Cycle, file)
          ->ArgName("cycles")
          ->Arg(cycles)
          ->Unit(benchmark::kMillisecond)
          ->Iterations(cycles == 10 ? 3 : 1);
}



// Step (4) of a cycle alone on the contracting t = 214.8 s state, with one minifilament made
// free so that the NMIIA site pairs are rebuilt: tensions, force-sensitive rates, end loads
// and the linker and motor site-pair lists.
void BM_C33RateUpdate(benchmark::State& state) {
  const io::Config cfg = bench_config();
  const sim::SimulationState s0 = bench_state(cfg, "C33_seed1_checkpoint.json");
  sim::Network net = s0.network;
  std::mt19937_64 rng(1);
  sim::ChemistryState chem = s0.chemistry;
  chem.copies[static_cast<std::size_t>(sim::Species::Motor)][0] += 1;  // a free minifilament
  sim::Mechanochemistry mc(net, cfg.mechanics, cfg.chemistry, rng, chem);
  sim::ForceField ff(net, cfg.mechanics);
  // As in a cycle, the end loads read the pairs of the minimiser's last exact evaluation.
  sim::PairMemo memo;
  sim::FarPairModel(ff, net.positions(), cfg.minimizer.far_pair_distance, cfg.minimizer.far_pair_min_distance)
      .store(memo);
  for (auto _ : state) mc.update_mechanics(ff, &memo);
  state.counters["linker_pairs"] = static_cast<double>(mc.free_pairs(sim::Species::Linker));
  state.counters["motor_pairs"] = static_cast<double>(mc.free_pairs(sim::Species::Motor));
  // The candidates binding draws from (valid / candidates: the share of draws that bind).
  double linker_candidates = 0.0, motor_candidates = 0.0;
  for (std::size_t c = 0; c < mc.grid().size(); ++c) {
    linker_candidates += mc.candidate_pairs(sim::Species::Linker, c);
    motor_candidates += mc.candidate_pairs(sim::Species::Motor, c);
  }
  state.counters["linker_candidates"] = linker_candidates;
  state.counters["motor_candidates"] = motor_candidates;
}
BENCHMARK(BM_C33RateUpdate)->Unit(benchmark::kMillisecond);

}  // namespace

// As in the cytoquake program (apps/allocator.hpp).
int main(int argc, char** argv) {
  cytoquake::app::configure_allocator();
  register_cycle_benchmarks();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
