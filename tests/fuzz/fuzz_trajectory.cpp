// libFuzzer target: the trajectory reader (io/trajectory.hpp) opening a master and its
// segments. A small real trajectory is written once at start-up; each input replaces its
// master (the same name, so its virtual datasets find the real segments) and everything is
// read: every column of every table, every ragged array, the attributes and the checkpoint.
// Each input must read or throw FormatError; a crash (in our code or in HDF5, reached past
// the seal) is a finding.
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "io/file_seal.hpp"
#include "io/format_error.hpp"
#include "io/trajectory.hpp"

namespace fs = std::filesystem;
using namespace cytoquake::io;

namespace {

std::string g_master;

TrajectorySchema schema() {
  TableSchema cycles{"cycles", {{"t", ColumnType::Float64, "s"}, {"n", ColumnType::Int64, ""}}, {}};
  TableSchema snaps{"snapshots", {{"cycle", ColumnType::Int64, ""}}, {{"x", ColumnType::Float64, "nm"}}};
  return {{cycles, snaps}};
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int* argc, char*** argv) {
  hdf5_no_cleanup_at_exit();
  const fs::path dir = fs::temp_directory_path() / ("cq_fuzz_traj_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  g_master = (dir / "run.h5").string();
  TrajectoryWriter w(g_master, schema(), {{"condition", "fuzz"}});
  for (int c = 0; c < 40; ++c) {
    w.append(0, {{0.05 * c}, {c}, {}, {}});
    if (c % 4 == 0) w.append(1, {{}, {c}, {std::vector<double>(3 + c % 5, c)}, {}});
    if (c % 10 == 9) w.flush("checkpoint " + std::to_string(c));
  }
  // The master's seals name this process's segments (HDF5 stores creation times in them), so
  // the seed input is this master, put into the first corpus directory on the command line
  // (where libFuzzer also writes its new inputs).
  for (int k = 1; k < *argc; ++k)
    if ((*argv)[k][0] != '-' && fs::is_directory((*argv)[k])) {
      fs::copy_file(g_master, fs::path((*argv)[k]) / "seed_master.h5", fs::copy_options::overwrite_existing);
      break;
    }
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // A file that starts with the HDF5 signature has no seal: a trajectory of format_version 1,
  // trusted as it was before seals and handed to the HDF5 library unchecked. Its parser is
  // not ours to harden (docs/reliability.md, "What is not covered"); every other input must
  // pass our checks or be refused by them.
  if (size >= 8 && std::memcmp(data, kHdf5Signature, 8) == 0) return 0;
  {
    std::ofstream f(g_master, std::ios::binary | std::ios::trunc);
    f.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    TrajectoryReader r(g_master);
    for (const char* t : {"cycles", "snapshots"}) {
      const auto n = r.rows(t);
      if (r.has_column(t, "t")) (void)r.column(t, "t");
      if (r.has_column(t, "n")) (void)r.int_column(t, "n");
      if (r.has_column(t, "cycle")) (void)r.int_column(t, "cycle");
      if (r.has_column(t, "x"))
        for (std::int64_t k = 0; k < n && k < 64; ++k) (void)r.array(t, "x", k);
    }
    (void)r.checkpoint();
    if (r.has_attribute("condition")) (void)r.attribute("condition");
  } catch (const FormatError&) {
  }
  return 0;
}
