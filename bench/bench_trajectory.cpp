// The trajectory writer's memory and time over a whole run: 40,000 cycles of a table shaped
// like the run file's (30 per-cycle columns; a snapshot of 20 arrays, 17,000 values, every
// `snapshot_every` cycles; a flush every 60 cycles, as about every 3 s of a C33 run). The
// peak resident memory of the process (VmHWM) is the figure: run one benchmark per process
// (--benchmark_filter), since the peak never falls.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "io/trajectory.hpp"

namespace {

using namespace cytoquake::io;

double peak_resident_mb() {
  std::ifstream s("/proc/self/status");
  for (std::string line; std::getline(s, line);)
    if (line.rfind("VmHWM:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;
  return 0.0;
}

constexpr int kCycles = 40000;
constexpr int kFlushEvery = 60;
constexpr int kCycleColumns = 30;
constexpr int kSnapshotArrays = 20;

void BM_TrajectoryWriter(benchmark::State& state) {
  const auto snapshot_every = static_cast<int>(state.range(0));
  const auto dir = std::filesystem::temp_directory_path() / ("cq_bench_traj_" + std::to_string(::getpid()));
  TableSchema cycles{"cycles", {}, {}};
  for (int k = 0; k < kCycleColumns; ++k) cycles.scalars.push_back({"c" + std::to_string(k), ColumnType::Float64, ""});
  TableSchema snaps{"snapshots", {{"cycle", ColumnType::Int64, ""}}, {}};
  for (int k = 0; k < kSnapshotArrays; ++k) snaps.arrays.push_back({"a" + std::to_string(k), ColumnType::Float64, ""});
  for (auto _ : state) {
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    TrajectoryWriter w((dir / "run.h5").string(), {{cycles, snaps}}, {});
    for (int c = 0; c < kCycles; ++c) {
      Record r;
      r.f.assign(kCycleColumns, 0.05 * c);
      w.append(0, r);
      if (c % snapshot_every == 0) {
        Record q;
        q.i = {c};
        for (int k = 0; k < kSnapshotArrays; ++k) {
          // three bead-sized arrays (550 beads x 3), the rest element-sized
          std::vector<double> a(k < 3 ? 1650 : 500);
          for (std::size_t j = 0; j < a.size(); ++j) a[j] = c + 1e-3 * static_cast<double>(j * k);
          q.af.push_back(std::move(a));
        }
        w.append(1, q);
      }
      if (c % kFlushEvery == kFlushEvery - 1) w.flush();
    }
    w.flush();
  }
  std::filesystem::remove_all(dir);
  state.counters["peak_resident_MB"] = peak_resident_mb();
}
BENCHMARK(BM_TrajectoryWriter)->ArgName("snapshot_every")->Arg(20)->Arg(1)->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
