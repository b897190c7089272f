// Atomic file writes: a write replaces the whole file, a failed one leaves no partial file.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>

#include "io/atomic_file.hpp"

using namespace cytoquake;
using namespace cytoquake::io;
namespace fs = std::filesystem;

namespace {

std::string temp_dir() {
  auto d = fs::temp_directory_path() /
           ("cq_json_" + std::to_string(::getpid()) + "_" + std::to_string(std::random_device{}()));
  fs::create_directories(d);
  return d.string();
}

}  // namespace

TEST(AtomicFile, WriteReplacesWholeAndFailureLeavesNoPartialFile) {
  const std::string dir = temp_dir();
  const std::string path = dir + "/out.json";
  write_file_atomic(path, "first");
  EXPECT_EQ(read_file(path), "first");
  write_file_atomic(path, "second, longer content");
  EXPECT_EQ(read_file(path), "second, longer content");
  // The destination is a non-empty directory: rename fails, nothing else is touched.
  const std::string blocked = dir + "/blocked";
  fs::create_directories(blocked + "/inner");
  EXPECT_THROW(write_file_atomic(blocked, "x"), std::runtime_error);
  EXPECT_TRUE(fs::is_directory(blocked + "/inner"));
  // No temporary files are left behind.
  std::size_t entries = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    (void)e;
    ++entries;
  }
  EXPECT_EQ(entries, 2u);  // out.json and blocked/
  EXPECT_THROW(write_file_atomic(dir + "/no/such/dir/file", "x"), std::runtime_error);
  fs::remove_all(dir);
}
