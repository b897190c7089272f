// Test driver for the crash-safety test (tests/trajectory_crash_test.py): writes a trajectory
// as fast as it can, flushing every 20 cycles and announcing "flushed N" on stdout after each
// flush, until it is killed.
#include <cmath>
#include <cstdio>
#include <string>

#include "io/trajectory.hpp"

using namespace cytoquake::io;

int main(int argc, char** argv) {
  if (argc < 2) return 2;
  TrajectorySchema schema{{{"cycles", {{"t", ColumnType::Float64, "s"}, {"U", ColumnType::Float64, "pN nm"}}, {}},
                           {"snapshots", {{"cycle", ColumnType::Int64, ""}}, {{"positions", ColumnType::Float64, "nm"}}}}};
  TrajectoryWriter w(argv[1], schema, {{"purpose", "crash test"}}, true);
  for (long c = 0;; ++c) {
    const double x = static_cast<double>(c);
    w.append(0, {{0.05 * x, std::sin(x)}, {}, {}, {}});
    if (c % 10 == 0) w.append(1, {{}, {c}, {std::vector<double>(3000, x)}, {}});
    if (c % 20 == 19) {
      w.flush("cycle " + std::to_string(c));
      std::printf("flushed %lld\n", static_cast<long long>(w.rows_written(0)));
      std::fflush(stdout);
    }
  }
}
