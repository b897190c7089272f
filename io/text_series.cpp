#include "io/text_series.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "io/atomic_file.hpp"
#include "io/format_error.hpp"

namespace cytoquake::io {

TextSeries read_text_series(const std::string& path, std::size_t value_column, std::optional<std::size_t> time_column) {
  std::string text;
  try {
    text = read_file(path);
  } catch (const std::runtime_error& e) {
    throw FormatError(e.what());
  }
  return parse_text_series(text, path, value_column, time_column);
}

TextSeries parse_text_series(const std::string& text, const std::string& path, std::size_t value_column,
                             std::optional<std::size_t> time_column) {
  if (value_column < 1 || (time_column && *time_column < 1))
    throw FormatError(path + ": columns are numbered from 1");
  TextSeries s;
  std::istringstream in(text);
  std::string line;
  std::size_t lineno = 0;
  const std::size_t needed = std::max(value_column, time_column.value_or(0));
  while (std::getline(in, line)) {
    ++lineno;
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    std::istringstream fields(line);
    std::vector<std::string> f;
    for (std::string w; fields >> w;) f.push_back(w);
    const std::string where = path + ":" + std::to_string(lineno) + ": ";
    if (f.size() < needed)
      throw FormatError(where + "has " + std::to_string(f.size()) + " column" + (f.size() == 1 ? "" : "s") +
                        ", column " + std::to_string(needed) + " is asked for");
    auto number = [&](std::size_t column) {
      const std::string& w = f[column - 1];
      // from_chars takes no leading '+', which other programs write ("+1.5e+02")
      const char* begin = w.data() + (w.size() > 1 && w[0] == '+' ? 1 : 0);
      double v = 0.0;
      const auto [end, ec] = std::from_chars(begin, w.data() + w.size(), v);
      if (ec != std::errc() || end != w.data() + w.size() || !std::isfinite(v))
        throw FormatError(where + "column " + std::to_string(column) + " is '" + w + "', not a finite number");
      return v;
    };
    s.value.push_back(number(value_column));
    if (time_column) s.time.push_back(number(*time_column));
  }
  if (s.value.empty()) throw FormatError(path + ": holds no data line");
  return s;
}

}  // namespace cytoquake::io
