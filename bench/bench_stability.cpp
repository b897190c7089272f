// Stability benchmarks: Hessian assembly (colored against naive) and the full spectrum
// against a bare LAPACK dsyevd on the same matrix. Networks: bench_networks.hpp.
#include <benchmark/benchmark.h>

#include <vector>

#include "bench_networks.hpp"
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

void BM_FullSpectrumBareDsyevd(benchmark::State& state) {
  const auto& h = hessian50();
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

int main(int argc, char** argv) {
  stability::SlepcSession session;
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
