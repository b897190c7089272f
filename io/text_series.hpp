#pragma once
// Plain text series (energy series of other simulators, say): one value per line, or
// whitespace-separated columns numbered from 1; blank lines and lines whose first non-blank
// character is '#' are skipped. Every other line must hold numbers in every column read.
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace cytoquake::io {

struct TextSeries {
  std::vector<double> value;  ///< the value column, in file order
  std::vector<double> time;   ///< the time column when one was asked for, else empty
};

/// Reads column `value_column` (and `time_column` if given), both numbered from 1. Throws
/// FormatError naming the file and line: a missing column, a field that is no finite number,
/// no data at all.
TextSeries read_text_series(const std::string& path, std::size_t value_column,
                            std::optional<std::size_t> time_column = std::nullopt);
/// The same for the text of a file named `path` in errors.
TextSeries parse_text_series(const std::string& text, const std::string& path, std::size_t value_column,
                             std::optional<std::size_t> time_column = std::nullopt);

}  // namespace cytoquake::io
