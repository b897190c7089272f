// Trajectory files: round trip over several flushes and segment merges, the empty
// trajectory, checkpoints, reopening, and the errors of writer and reader.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>

#include "io/file_seal.hpp"
#include "io/format_error.hpp"
#include "io/trajectory.hpp"

using namespace cytoquake::io;
namespace fs = std::filesystem;

namespace {

TrajectorySchema schema() {
  TableSchema cycles{"cycles",
                     {{"t", ColumnType::Float64, "s"}, {"U", ColumnType::Float64, "pN nm"}, {"beads", ColumnType::Int64, ""}},
                     {}};
  TableSchema snaps{"snapshots",
                    {{"cycle", ColumnType::Int64, ""}},
                    {{"positions", ColumnType::Float64, "nm"}, {"bead_ids", ColumnType::Int64, ""}}};
  return {{cycles, snaps}};
}

std::string temp_dir() {
  const auto d = fs::temp_directory_path() / ("cq_traj_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d.string();
}

Record cycle_record(int c) { return {{0.05 * c, std::sin(c) * 1e3}, {500 + c}, {}, {}}; }

Record snapshot_record(int c) {
  std::vector<double> pos(3 * (10 + c / 40));
  for (std::size_t k = 0; k < pos.size(); ++k) pos[k] = c + 0.001 * static_cast<double>(k);
  std::vector<std::int64_t> ids(pos.size() / 3);
  for (std::size_t k = 0; k < ids.size(); ++k) ids[k] = 1000 * c + static_cast<std::int64_t>(k);
  return {{}, {c}, {pos}, {ids}};
}

// Writes cycles [from, to) with a snapshot every 40 cycles and a flush every `flush_every`.
void write_cycles(TrajectoryWriter& w, int from, int to, int flush_every) {
  for (int c = from; c < to; ++c) {
    w.append(0, cycle_record(c));
    if (c % 40 == 0) w.append(1, snapshot_record(c));
    if (c % flush_every == flush_every - 1) w.flush("checkpoint after cycle " + std::to_string(c));
  }
}

void expect_cycles(const TrajectoryReader& r, int n) {
  ASSERT_EQ(r.rows("cycles"), n);
  const auto t = r.column("cycles", "t"), U = r.column("cycles", "U");
  const auto beads = r.int_column("cycles", "beads");
  ASSERT_EQ(t.size(), static_cast<std::size_t>(n));
  for (int c = 0; c < n; ++c) {
    ASSERT_EQ(t[c], 0.05 * c);
    ASSERT_EQ(U[c], std::sin(c) * 1e3);
    ASSERT_EQ(beads[c], 500 + c);
  }
  const int ns = (n + 39) / 40;
  ASSERT_EQ(r.rows("snapshots"), ns);
  for (int s = 0; s < ns; ++s) {
    const Record want = snapshot_record(40 * s);
    ASSERT_EQ(r.int_column("snapshots", "cycle")[s], 40 * s);
    ASSERT_EQ(r.array("snapshots", "positions", s), want.af[0]);
    ASSERT_EQ(r.int_array("snapshots", "bead_ids", s), want.ai[0]);
  }
}

}  // namespace

TEST(Trajectory, RoundTripOverSeveralFlushes) {
  const std::string dir = temp_dir(), path = dir + "/run.h5";
  {
    TrajectoryWriter w(path, schema(), {{"condition", "C33"}, {"seed", "7"}});
    write_cycles(w, 0, 250, 60);
  }  // the destructor flushes the rest
  TrajectoryReader r(path);
  expect_cycles(r, 250);
  EXPECT_EQ(r.attribute("condition"), "C33");
  EXPECT_EQ(r.attribute("format"), "cytoquake-trajectory");
  EXPECT_EQ(r.checkpoint().value(), "checkpoint after cycle 239");
  EXPECT_THROW(r.array("snapshots", "positions", 7), FormatError);
  // Many records' arrays at once equal the records read one by one (over segment boundaries).
  const std::int64_t snaps = r.rows("snapshots");
  ASSERT_GT(snaps, 3);
  const auto all = r.arrays("snapshots", "positions", 1, snaps);
  ASSERT_EQ(all.size(), static_cast<std::size_t>(snaps - 1));
  for (std::int64_t k = 1; k < snaps; ++k) EXPECT_EQ(all[static_cast<std::size_t>(k - 1)], r.array("snapshots", "positions", k));
  EXPECT_TRUE(r.arrays("snapshots", "positions", 2, 2).empty());
  EXPECT_THROW(r.arrays("snapshots", "positions", 0, snaps + 1), FormatError);
  EXPECT_THROW(r.column("cycles", "nope"), FormatError);
  EXPECT_THROW(r.attribute("nope"), FormatError);
  fs::remove_all(dir);
}

TEST(Trajectory, ARenamedTrajectoryIsRefusedNamingItsOriginalName) {
  // The virtual datasets name the segments by the file's original name: renamed (with its
  // segment directory), it would read fill values, or another file's segments from the
  // working directory. Readers and writers refuse it and say which names to restore.
  const std::string dir = temp_dir(), path = dir + "/run.h5", moved = dir + "/other.h5";
  {
    TrajectoryWriter w(path, schema(), {{"condition", "C33"}});
    write_cycles(w, 0, 40, 20);
  }
  fs::rename(path, moved);
  fs::rename(path + ".seg", moved + ".seg");
  try {
    TrajectoryReader r(moved);
    FAIL() << "a renamed trajectory was opened";
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("named for a file called 'run.h5'"), std::string::npos) << e.what();
  }
  EXPECT_THROW(TrajectoryWriter::reopen(moved, schema()), FormatError);
  fs::rename(moved, path);
  fs::rename(moved + ".seg", path + ".seg");
  TrajectoryReader r(path);
  expect_cycles(r, 40);
  fs::remove_all(dir);
}

TEST(Trajectory, MergesSegmentsAndKeepsEveryRecord) {
  const std::string dir = temp_dir(), path = dir + "/run.h5";
  TrajectoryWriter w(path, schema(), {});
  write_cycles(w, 0, 2000, 3);  // 666 flushes
  w.flush();
  // Level sizes in base kMergeFanIn: at most kMergeFanIn - 1 segments per level.
  EXPECT_LE(w.segments(), 4 * (kMergeFanIn - 1));
  TrajectoryReader r(path);
  expect_cycles(r, 2000);
  fs::remove_all(dir);
}

TEST(Trajectory, MergesLargeArraysInBlocks) {
  // A merge copies column by column in blocks of 2^18 values; records of 2^18 + 3 values,
  // one per flush, make every input of the first merge (8 segments) take two blocks.
  const std::string dir = temp_dir(), path = dir + "/run.h5";
  auto big = [](int c) {
    std::vector<double> pos((std::size_t{1} << 18) + 3);
    for (std::size_t k = 0; k < pos.size(); ++k) pos[k] = c * 1e6 + static_cast<double>(k);
    std::vector<std::int64_t> ids(7, c);
    return Record{{}, {c}, {pos}, {ids}};
  };
  {
    TrajectoryWriter w(path, schema(), {});
    for (int c = 0; c < 9; ++c) {
      w.append(0, cycle_record(c));
      w.append(1, big(c));
      w.flush();
    }
    EXPECT_EQ(w.segments(), 2u);  // one merged segment of 8, then the ninth
  }
  TrajectoryReader r(path);
  ASSERT_EQ(r.rows("snapshots"), 9);
  for (int c = 0; c < 9; ++c) {
    ASSERT_EQ(r.array("snapshots", "positions", c), big(c).af[0]) << c;
    ASSERT_EQ(r.int_array("snapshots", "bead_ids", c), big(c).ai[0]) << c;
    ASSERT_EQ(r.column("cycles", "t")[c], 0.05 * c);
  }
  fs::remove_all(dir);
}

TEST(Trajectory, ReopenContinuesFromTheLastFlush) {
  const std::string dir = temp_dir(), path = dir + "/run.h5";
  // A child process writes 100 cycles in flushes of 10, appends 5 more without flushing and
  // dies without running any destructor, as after a kill.
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    TrajectoryWriter w(path, schema(), {{"seed", "3"}});
    write_cycles(w, 0, 105, 10);
    ::_exit(0);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  {
    TrajectoryReader r(path);
    expect_cycles(r, 100);
    EXPECT_EQ(r.checkpoint().value(), "checkpoint after cycle 99");
  }
  {
    TrajectoryWriter w = TrajectoryWriter::reopen(path, schema());
    EXPECT_EQ(w.rows_written(0), 100);
    EXPECT_EQ(std::get<std::string>(w.attributes().at("seed")), "3");
    write_cycles(w, 100, 300, 10);
  }
  TrajectoryReader r(path);
  expect_cycles(r, 300);
  EXPECT_EQ(r.attribute("seed"), "3");
  fs::remove_all(dir);
}

TEST(Trajectory, EmptyTrajectoryIsReadable) {
  const std::string dir = temp_dir(), path = dir + "/empty.h5";
  TrajectoryWriter w(path, schema(), {});
  TrajectoryReader r(path);  // readable while the writer is open
  EXPECT_EQ(r.rows("cycles"), 0);
  EXPECT_TRUE(r.column("cycles", "t").empty());
  EXPECT_FALSE(r.checkpoint().has_value());
  fs::remove_all(dir);
}

TEST(Trajectory, RefusesToOverwriteAndRejectsBadFiles) {
  const std::string dir = temp_dir(), path = dir + "/run.h5";
  { TrajectoryWriter w(path, schema(), {}); }
  EXPECT_THROW(TrajectoryWriter(path, schema(), {}), std::runtime_error);
  EXPECT_NO_THROW(TrajectoryWriter(path, schema(), {}, true));
  EXPECT_THROW(TrajectoryReader(dir + "/missing.h5"), FormatError);
  {
    std::FILE* f = std::fopen((dir + "/junk.h5").c_str(), "w");
    std::fputs("not hdf5", f);
    std::fclose(f);
  }
  EXPECT_THROW(TrajectoryReader(dir + "/junk.h5"), FormatError);
  EXPECT_THROW(TrajectoryWriter::reopen(dir + "/junk.h5", schema()), FormatError);
  EXPECT_THROW(TrajectoryWriter(dir + "/no/such/dir/run.h5", schema(), {}), std::runtime_error);
  EXPECT_THROW(TrajectoryWriter(dir + "/y.h5", schema(), {{"format", "x"}}), std::invalid_argument);
  TrajectoryWriter w(dir + "/x.h5", schema(), {});
  EXPECT_THROW(w.append(0, {{1.0}, {}, {}, {}}), std::invalid_argument);
  // One writer per trajectory, even with overwrite.
  try {
    TrajectoryWriter second(dir + "/x.h5", schema(), {}, true);
    ADD_FAILURE() << "a second writer was allowed";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("another process"), std::string::npos) << e.what();
  }
  EXPECT_THROW(TrajectoryWriter::reopen(dir + "/x.h5", schema()), std::runtime_error);
  // A schema with another table layout cannot continue the file.
  TrajectorySchema other = schema();
  other.tables.push_back({"stability", {{"n", ColumnType::Int64, ""}}, {}});
  { TrajectoryWriter v(dir + "/z.h5", schema(), {}); write_cycles(v, 0, 10, 5); }
  EXPECT_THROW(TrajectoryWriter::reopen(dir + "/z.h5", other), FormatError);
  fs::remove_all(dir);
}

TEST(Trajectory, DiscardedRecordsAreNeverWritten) {
  const std::string dir = temp_dir(), path = dir + "/run.h5";
  {
    TrajectoryWriter w(path, schema(), {});
    write_cycles(w, 0, 20, 10);
    w.append(0, cycle_record(20));
    w.discard_pending();
    EXPECT_EQ(w.rows_pending(0), 0);
  }  // the destructor has nothing left to flush
  TrajectoryReader r(path);
  expect_cycles(r, 20);
  fs::remove_all(dir);
}

namespace {

// Flips one bit of the byte at `offset` of the file (from the end when negative).
void flip_byte(const std::string& path, std::int64_t offset) {
  std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
  f.seekg(0, std::ios::end);
  const std::int64_t size = f.tellg();
  const std::int64_t at = offset < 0 ? size + offset : offset;
  f.seekg(at);
  char c = 0;
  f.get(c);
  f.seekp(at);
  f.put(static_cast<char>(c ^ 0x10));
}

std::string error_of(const std::function<void()>& fn) {
  try {
    fn();
  } catch (const FormatError& e) {
    return e.what();
  }
  return "";
}

std::vector<std::string> segment_files(const std::string& path) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(path + ".seg")) out.push_back(e.path().string());
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

TEST(Trajectory, EveryFileCarriesASealThatReadersCheck) {
  const std::string dir = temp_dir(), path = dir + "/run.h5";
  { TrajectoryWriter w(path, schema(), {}); write_cycles(w, 0, 50, 10); }
  for (const auto& file : segment_files(path)) {
    const int fd = ::open(file.c_str(), O_RDONLY);
    EXPECT_TRUE(read_seal(fd, file).has_value()) << file;
    EXPECT_EQ(read_seal(fd, file), compute_seal(fd, file)) << file;
    ::close(fd);
  }
  // One flipped byte anywhere in the master after its seal: a named error, never a crash.
  const std::string copy = dir + "/copy.h5";
  for (std::int64_t at : {std::int64_t{600}, std::int64_t{2000}, std::int64_t{-1}, std::int64_t{-100}}) {
    fs::copy_file(path, copy, fs::copy_options::overwrite_existing);
    fs::remove_all(copy + ".seg");
    fs::copy(path + ".seg", copy + ".seg");
    flip_byte(copy, at);
    const std::string msg = error_of([&] { TrajectoryReader r(copy); });
    EXPECT_NE(msg.find(copy + ": its contents do not match its checksum"), std::string::npos) << at << ": " << msg;
    EXPECT_NE(error_of([&] { TrajectoryWriter::reopen(copy, schema()); }).find("damaged"), std::string::npos);
  }
  fs::remove_all(dir);
}

TEST(Trajectory, DamagedOrReplacedSegmentsAreRefusedByName) {
  const std::string dir = temp_dir(), path = dir + "/run.h5";
  { TrajectoryWriter w(path, schema(), {}); write_cycles(w, 0, 50, 10); }
  const auto segs = segment_files(path);
  ASSERT_GE(segs.size(), 2u);
  // Truncated by one byte: once resumed with exit 0 and 40 of 50 values NaN.
  fs::resize_file(segs[1], fs::file_size(segs[1]) - 1);
  for (const auto& msg : {error_of([&] { TrajectoryReader r(path); }),
                          error_of([&] { TrajectoryWriter::reopen(path, schema()); })}) {
    EXPECT_NE(msg.find(segs[1]), std::string::npos) << msg;
    EXPECT_NE(msg.find("truncated"), std::string::npos) << msg;
  }
  // A flipped byte inside a segment.
  { TrajectoryWriter w(path, schema(), {}, true); write_cycles(w, 0, 50, 10); }
  const auto fresh = segment_files(path);
  flip_byte(fresh[0], -10);
  EXPECT_NE(error_of([&] { TrajectoryReader r(path); }).find("do not match its checksum"), std::string::npos);
  // A valid segment of another run in its place.
  { TrajectoryWriter w(path, schema(), {}, true); write_cycles(w, 0, 50, 10); }
  const std::string other = dir + "/other.h5";
  { TrajectoryWriter w(other, schema(), {}); write_cycles(w, 100, 150, 10); }
  fs::copy_file(segment_files(other)[0], segment_files(path)[0], fs::copy_options::overwrite_existing);
  EXPECT_NE(error_of([&] { TrajectoryReader r(path); }).find("is not the file its master recorded"), std::string::npos);
  // A missing segment.
  { TrajectoryWriter w(path, schema(), {}, true); write_cycles(w, 0, 50, 10); }
  fs::remove(segment_files(path)[2]);
  EXPECT_NE(error_of([&] { TrajectoryReader r(path); }).find("is missing"), std::string::npos);
  fs::remove_all(dir);
}

TEST(Trajectory, ASegmentChangedUnderTheWriterStopsTheMerge) {
  const std::string dir = temp_dir(), path = dir + "/run.h5";
  TrajectoryWriter w(path, schema(), {});
  write_cycles(w, 0, 30, 5);  // 6 segments: the 8th flush merges them
  flip_byte(segment_files(path)[0], -10);
  const std::string msg = error_of([&] { write_cycles(w, 30, 40, 5); });
  EXPECT_NE(msg.find("do not match its checksum"), std::string::npos) << msg;
  // The same for a resumed writer: reopen checks every segment, and the merges after it
  // check their inputs again.
  const std::string resumed = dir + "/resumed.h5";
  { TrajectoryWriter v(resumed, schema(), {}); write_cycles(v, 0, 30, 5); }
  TrajectoryWriter v = TrajectoryWriter::reopen(resumed, schema());
  flip_byte(segment_files(resumed)[1], -10);
  const std::string again = error_of([&] { write_cycles(v, 30, 40, 5); });
  EXPECT_NE(again.find(segment_files(resumed)[1]), std::string::npos) << again;
  EXPECT_NE(again.find("do not match its checksum"), std::string::npos) << again;
  fs::remove_all(dir);
}

TEST(Trajectory, AFileWithNeitherSealNorHdf5SignatureIsRefusedBeforeHdf5) {
  // A damaged seal header once made the master look like an unsealed file, which went to the
  // HDF5 library unchecked (the fuzz target found an allocation of 1.4e19 bytes inside it).
  const std::string dir = temp_dir(), path = dir + "/run.h5";
  { TrajectoryWriter w(path, schema(), {}); write_cycles(w, 0, 20, 10); }
  flip_byte(path, 3);  // inside "cytoquake-seal"
  const std::string msg = error_of([&] { TrajectoryReader r(path); });
  EXPECT_NE(msg.find("checksum header is damaged"), std::string::npos) << msg;
  fs::remove_all(dir);
}
