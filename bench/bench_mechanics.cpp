// Mechanics benchmarks: one force evaluation and one full minimisation (to F_T = 1 pN) on
// the bundled 50-filament network and on a network ten times larger at the same density
// (500 filaments in a box of 10^(1/3) um per side, generated with a fixed seed).
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>

#include "bench_networks.hpp"
#include "io/network_json.hpp"
#include "sim/mechanics/force_field.hpp"
#include "sim/minimize/energy_minimizer.hpp"

using namespace cytoquake;

namespace {

using cqbench::network;

void BM_ForceEvaluation(benchmark::State& state) {
  const sim::Network& net = network(static_cast<int>(state.range(0)));
  sim::ForceField ff(net, {});
  const auto x = net.positions();
  std::vector<double> f(x.size());
  for (auto _ : state) benchmark::DoNotOptimize(ff.energy_and_forces(x, f));
  const double beads = static_cast<double>(net.num_beads());
  state.counters["beads"] = beads;
  state.counters["ns_per_bead"] = benchmark::Counter(beads * static_cast<double>(state.iterations()) * 1e-9,
                                                     benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

// One term's forces alone (element lists prepared once), to show where the time goes.
void BM_TermForces(benchmark::State& state) {
  const sim::Network& net = network(1);
  sim::ForceField ff(net, {});
  const auto x = net.positions();
  ff.update(x);
  const sim::ForceTerm& term = *ff.terms()[static_cast<std::size_t>(state.range(0))];
  std::vector<double> f(x.size());
  for (auto _ : state) benchmark::DoNotOptimize(term.add_forces(x, f));
  state.SetLabel(std::string(term.name()));
  state.counters["elements"] = static_cast<double>(term.num_elements());
}

void BM_Minimization(benchmark::State& state) {
  const sim::Network& net = network(static_cast<int>(state.range(0)));
  sim::ForceField ff(net, {});
  sim::MinimizeResult res;
  for (auto _ : state) {
    auto x = net.positions();
    res = sim::minimize_cg(sim::EnergyObjective(ff), std::span<double>(x), sim::MinimizerParams{});
    benchmark::DoNotOptimize(x.data());
  }
  const double beads = static_cast<double>(net.num_beads());
  state.counters["beads"] = beads;
  state.counters["iterations"] = static_cast<double>(res.iterations);
  state.counters["evaluations"] = static_cast<double>(res.evaluations);
  state.counters["converged"] = res.reason == sim::StopReason::ForceTolerance ? 1.0 : 0.0;
  state.counters["ns_per_bead"] = benchmark::Counter(beads * static_cast<double>(state.iterations()) * 1e-9,
                                                     benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

}  // namespace

BENCHMARK(BM_ForceEvaluation)->Arg(1)->Arg(10)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_TermForces)->DenseRange(0, 5)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Minimization)->Arg(1)->Arg(10)->Unit(benchmark::kMillisecond)->Iterations(1);

BENCHMARK_MAIN();
