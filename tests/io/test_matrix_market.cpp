// Matrix Market export: the coordinate format read back exactly.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>

#include "io/format_error.hpp"
#include "io/matrix_market.hpp"

using namespace cytoquake::io;
namespace fs = std::filesystem;

namespace {
std::string temp_path(const std::string& name) {
  const auto d = fs::temp_directory_path() / ("cq_mm_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return (d / name).string();
}
}  // namespace

TEST(MatrixMarket, RoundTripIsExact) {
  CoordinateMatrix m;
  m.rows = m.cols = 50;
  m.symmetric = true;
  std::mt19937_64 rng(1);
  std::normal_distribution<double> g(0.0, 1.0);
  for (int r = 0; r < 50; ++r)
    for (int c = 0; c <= r; c += 3) {
      m.row.push_back(r);
      m.col.push_back(c);
      m.value.push_back(g(rng) * std::pow(10.0, g(rng) * 5));
    }
  const std::string p = temp_path("a.mtx");
  write_matrix_market(p, m, "test matrix\nsecond comment line");
  const CoordinateMatrix back = read_matrix_market(p);
  EXPECT_EQ(back.rows, 50);
  EXPECT_TRUE(back.symmetric);
  EXPECT_EQ(back.row, m.row);
  EXPECT_EQ(back.col, m.col);
  EXPECT_EQ(back.value, m.value);
  fs::remove_all(fs::path(p).parent_path());
}

TEST(MatrixMarket, MalformedFilesNameTheLine) {
  const std::string p = temp_path("bad.mtx");
  auto write = [&](const std::string& s) { std::ofstream(p) << s; };
  write("%%MatrixMarket matrix array real general\n2 2\n1\n2\n3\n4\n");
  EXPECT_THROW(read_matrix_market(p), FormatError);
  write("%%MatrixMarket matrix coordinate real general\n2 2 1\n3 1 1.0\n");
  try {
    read_matrix_market(p);
    FAIL();
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find(":3: index out of range"), std::string::npos) << e.what();
  }
  write("%%MatrixMarket matrix coordinate real general\n2 2 2\n1 1 1.0\n");
  EXPECT_THROW(read_matrix_market(p), FormatError);
  fs::remove_all(fs::path(p).parent_path());
}

TEST(MatrixMarket, ASizeLineCannotReserveMoreThanTheTextHolds) {
  // A size line of 10^18 entries once reserved them before reading any (std::length_error).
  try {
    parse_matrix_market("%%MatrixMarket matrix coordinate real general\n3 3 1000000000000000000\n1 1 2.0\n", "big.mtx");
    FAIL() << "expected FormatError";
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("big.mtx:3: expected 1000000000000000000 entries, found 1"), std::string::npos)
        << e.what();
  }
}
