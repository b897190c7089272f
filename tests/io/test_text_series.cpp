// Plain text series: comments and blank lines, column choice, and errors naming file and line.
#include <gtest/gtest.h>

#include <string>

#include "io/format_error.hpp"
#include "io/text_series.hpp"

using namespace cytoquake::io;

namespace {
std::string error_of(const std::string& text, std::size_t column, std::optional<std::size_t> time = std::nullopt) {
  try {
    parse_text_series(text, "u.txt", column, time);
  } catch (const FormatError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(TextSeries, ColumnsCommentsAndBlankLines) {
  const std::string text = "# t U\n\n0.05  -3.5e2\t7\n   # aside\n0.10 +12 8\n";
  const auto one = parse_text_series(text, "u.txt", 2, 1);
  EXPECT_EQ(one.value, (std::vector<double>{-350.0, 12.0}));
  EXPECT_EQ(one.time, (std::vector<double>{0.05, 0.10}));
  EXPECT_EQ(parse_text_series(text, "u.txt", 3).value, (std::vector<double>{7.0, 8.0}));
  EXPECT_TRUE(parse_text_series(text, "u.txt", 3).time.empty());
}

TEST(TextSeries, ErrorsNameFileLineAndColumn) {
  EXPECT_EQ(error_of("1\n2\nx3\n", 1), "u.txt:3: column 1 is 'x3', not a finite number");
  EXPECT_EQ(error_of("1 2\n3\n", 2), "u.txt:2: has 1 column, column 2 is asked for");
  EXPECT_EQ(error_of("1\ninf\n", 1), "u.txt:2: column 1 is 'inf', not a finite number");
  EXPECT_EQ(error_of("# only a comment\n", 1), "u.txt: holds no data line");
  EXPECT_EQ(error_of("1\n", 0), "u.txt: columns are numbered from 1");
  EXPECT_THROW(read_text_series("/nonexistent/u.txt", 1), FormatError);
}
