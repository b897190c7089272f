// Stability benchmarks: Hessian assembly (colored against naive) and the full spectrum
// against a bare LAPACK dsyevd on the same matrix (networks: bench_networks.hpp); and the
// streamed analysis of one quasi-steady-state C33 configuration (data/benchmarks/), whole and
// in its parts, against dsyevd on the same Hessian: the per-cycle cost of forecasting from
// every cycle (docs/performance.md, "Spectra of every cycle").
#include <benchmark/benchmark.h>

#include <map>
#include <string>
#include <vector>

#include "bench_networks.hpp"
#include "io/atomic_file.hpp"
#include "io/config_toml.hpp"
#include "io/run_file.hpp"
#include "stability/analysis.hpp"
#include "sim/mechanics/force_field.hpp"
#include "stability/hessian.hpp"
#include "stability/modes.hpp"
#include "stability/slepc_session.hpp"

using namespace cytoquake;

extern "C" void dsyevd_(const char* jobz, const char* uplo, const int* n, double* a, const int* lda, double* w,
                        double* work, const int* lwork, int* iwork, const int* liwork, int* info);

namespace {

void assembly(benchmark::State& state, stability::HessianMethod method) {
  const sim::Network& net = cqbench::network(static_cast<int>(state.range(0)));
  sim::ForceField ff(net, {});
  const auto x = net.positions();
  stability::BlockHessian h;
  for (auto _ : state) h = stability::assemble_hessian(ff, x, {method});
  state.counters["dofs"] = static_cast<double>(h.dofs());
  state.counters["colors"] = static_cast<double>(h.colors);
  state.counters["us_per_dof"] = benchmark::Counter(static_cast<double>(h.dofs() * state.iterations()) * 1e-6,
                                                    benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
void BM_HessianColored(benchmark::State& s) { assembly(s, stability::HessianMethod::Colored); }
void BM_HessianNaive(benchmark::State& s) { assembly(s, stability::HessianMethod::Naive); }

const stability::BlockHessian& hessian50() {
  static const stability::BlockHessian h = [] {
    const sim::Network& net = cqbench::network(1);
    sim::ForceField ff(net, {});
    return stability::assemble_hessian(ff, net.positions());
  }();
  return h;
}

void BM_FullSpectrumSlepc(benchmark::State& state) {
  const auto& h = hessian50();
  stability::ModeSet m;
  for (auto _ : state) m = stability::full_modes(h);
  state.counters["dofs"] = static_cast<double>(h.dofs());
  state.counters["components"] = static_cast<double>(m.num_components);
}

// dsyevd with vectors on the dense matrix of h, timed without the copy it overwrites.
void bare_dsyevd(benchmark::State& state, const stability::BlockHessian& h) {
  const int n = static_cast<int>(h.dofs());
  std::vector<double> dense(static_cast<std::size_t>(n) * n), a, w(n);
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c) dense[static_cast<std::size_t>(r) * n + c] = h.at(r, c);
  for (auto _ : state) {
    state.PauseTiming();
    a = dense;
    state.ResumeTiming();
    const char jobz = 'V', uplo = 'L';
    int lwork = -1, liwork = -1, info = 0, iw = 0;
    double wq = 0.0;
    dsyevd_(&jobz, &uplo, &n, a.data(), &n, w.data(), &wq, &lwork, &iw, &liwork, &info);
    lwork = static_cast<int>(wq);
    liwork = iw;
    std::vector<double> work(lwork);
    std::vector<int> iwork(liwork);
    dsyevd_(&jobz, &uplo, &n, a.data(), &n, w.data(), work.data(), &lwork, iwork.data(), &liwork, &info);
    benchmark::DoNotOptimize(w.data());
  }
  state.counters["dofs"] = n;
}
void BM_FullSpectrumBareDsyevd(benchmark::State& state) { bare_dsyevd(state, hessian50()); }

// A minimised C33 configuration at the quasi-steady state: the network of a stored checkpoint
// (the checkpoint is taken after the cycle's minimisation).
struct QssState {
  sim::Network network;
  sim::MechanicsParams mechanics;
};
const QssState& qss_state(const std::string& checkpoint) {
  static std::map<std::string, QssState> cache;
  auto it = cache.find(checkpoint);
  if (it != cache.end()) return it->second;
  const std::string dir = std::string(CYTOQUAKE_DATA_DIR) + "/benchmarks/";
  const io::Config cfg = io::read_config(dir + "C33_seed1_config.toml");
  QssState s{io::parse_checkpoint(io::read_file(dir + checkpoint), cfg.mechanics, "bench").network, cfg.mechanics};
  return cache.emplace(checkpoint, std::move(s)).first->second;
}
stability::AnalysisOptions streamed_full_spectrum() {
  stability::AnalysisOptions o;
  o.spectrum = stability::SpectrumRequest::full();
  o.keep_vectors = true;  // as the stream, which projects the motion to the next cycle
  o.local = true;
  return o;
}
// What `simulate --stability every=1 --full` does for one configuration (Hessian, spectrum
// with vectors, IPRs, counts, spacings, density of states), without the record's output.
void BM_QssAnalysis(benchmark::State& state, const char* checkpoint) {
  const QssState& q = qss_state(checkpoint);
  sim::ForceField ff(q.network, q.mechanics);
  const auto x = q.network.positions();
  const auto opt = streamed_full_spectrum();
  double hessian = 0.0, eigen = 0.0;
  std::size_t dofs = 0, components = 0;
  for (auto _ : state) {
    const auto a = stability::analyze_configuration(ff, x, opt);
    hessian += a.hessian.seconds;
    eigen += a.modes.seconds;
    dofs = a.hessian.dofs();
    components = a.modes.num_components;
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["dofs"] = static_cast<double>(dofs);
  state.counters["components"] = static_cast<double>(components);
  state.counters["hessian_ms"] = 1e3 * hessian / n;
  state.counters["eigen_ms"] = 1e3 * eigen / n;
}
void BM_QssBareDsyevd(benchmark::State& state, const char* checkpoint) {
  const QssState& q = qss_state(checkpoint);
  sim::ForceField ff(q.network, q.mechanics);
  const auto h = stability::assemble_hessian(ff, q.network.positions());
  bare_dsyevd(state, h);
}

// The 100 smallest modes (spectrum slicing between inertia-found bounds).
void BM_SmallestModes(benchmark::State& state) {
  const sim::Network& net = cqbench::network(static_cast<int>(state.range(0)));
  sim::ForceField ff(net, {});
  const auto h = stability::assemble_hessian(ff, net.positions());
  stability::ModeSet m;
  for (auto _ : state) m = stability::solve_modes(h, stability::SpectrumRequest::smallest(100));
  state.counters["dofs"] = static_cast<double>(h.dofs());
  state.counters["converged"] = static_cast<double>(m.converged);
  state.counters["components"] = static_cast<double>(m.num_components);
}

}  // namespace

BENCHMARK(BM_SmallestModes)->Arg(10)->Arg(100)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_HessianColored)->Arg(1)->Arg(10)->Arg(100)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_HessianNaive)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_HessianNaive)->Arg(10)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_FullSpectrumSlepc)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_FullSpectrumBareDsyevd)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK_CAPTURE(BM_QssAnalysis, seed3_t1208, "C33_seed3_t1208_checkpoint.json")
    ->Unit(benchmark::kMillisecond)->Iterations(5);
BENCHMARK_CAPTURE(BM_QssBareDsyevd, seed3_t1208, "C33_seed3_t1208_checkpoint.json")
    ->Unit(benchmark::kMillisecond)->Iterations(5);
BENCHMARK_CAPTURE(BM_QssAnalysis, seed11_t2000, "C33_seed11_t2000_checkpoint.json")
    ->Unit(benchmark::kMillisecond)->Iterations(5);
BENCHMARK_CAPTURE(BM_QssBareDsyevd, seed11_t2000, "C33_seed11_t2000_checkpoint.json")
    ->Unit(benchmark::kMillisecond)->Iterations(5);

int main(int argc, char** argv) {
  stability::SlepcSession session;
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
