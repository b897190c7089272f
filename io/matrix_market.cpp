#include "io/matrix_market.hpp"

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <sstream>

#include "io/atomic_file.hpp"
#include "io/format_error.hpp"

namespace cytoquake::io {

void write_matrix_market(const std::string& path, const CoordinateMatrix& m, const std::string& comment) {
  std::string out =
      std::string("%%MatrixMarket matrix coordinate real ") + (m.symmetric ? "symmetric" : "general") + "\n";
  std::istringstream lines(comment);
  for (std::string l; std::getline(lines, l);) out += "% " + l + "\n";
  out += std::to_string(m.rows) + " " + std::to_string(m.cols) + " " + std::to_string(m.value.size()) + "\n";
  char buf[64];
  for (std::size_t k = 0; k < m.value.size(); ++k) {
    // %.17g round-trips every double.
    const int len = std::snprintf(buf, sizeof buf, "%lld %lld %.17g\n", static_cast<long long>(m.row[k] + 1),
                                  static_cast<long long>(m.col[k] + 1), m.value[k]);
    out.append(buf, static_cast<std::size_t>(len));
  }
  write_file_atomic(path, out);
}

CoordinateMatrix read_matrix_market(const std::string& path) {
  std::string text;
  try {
    text = read_file(path);
  } catch (const std::runtime_error& e) {
    throw FormatError(e.what());
  }
  return parse_matrix_market(text, path);
}

CoordinateMatrix parse_matrix_market(const std::string& text, const std::string& path) {
  std::istringstream in(text);
  std::string line;
  std::size_t lineno = 0;
  auto fail = [&](const std::string& what) { throw FormatError(path + ":" + std::to_string(lineno) + ": " + what); };
  CoordinateMatrix m;
  if (!std::getline(in, line)) fail("empty file");
  ++lineno;
  std::istringstream banner(line);
  std::string mm, object, format, field, symmetry;
  banner >> mm >> object >> format >> field >> symmetry;
  if (mm != "%%MatrixMarket" || object != "matrix" || format != "coordinate" || field != "real")
    fail("expected '%%MatrixMarket matrix coordinate real general|symmetric'");
  if (symmetry != "general" && symmetry != "symmetric") fail("unsupported symmetry '" + symmetry + "'");
  m.symmetric = symmetry == "symmetric";
  std::int64_t nnz = -1;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty() || line[0] == '%') continue;
    std::istringstream ls(line);
    if (nnz < 0) {
      if (!(ls >> m.rows >> m.cols >> nnz) || m.rows < 0 || m.cols < 0 || nnz < 0) fail("bad size line");
      // An entry takes at least 6 characters ("1 1 0\n"): a size line cannot reserve more.
      const auto room = static_cast<std::size_t>(std::min<std::int64_t>(nnz, static_cast<std::int64_t>(text.size() / 6)));
      m.row.reserve(room);
      m.col.reserve(room);
      m.value.reserve(room);
      continue;
    }
    long long r, c;
    double v;
    if (!(ls >> r >> c >> v)) fail("expected 'row col value'");
    if (r < 1 || r > m.rows || c < 1 || c > m.cols) fail("index out of range");
    m.row.push_back(r - 1);
    m.col.push_back(c - 1);
    m.value.push_back(v);
  }
  if (nnz < 0) fail("missing size line");
  if (static_cast<std::int64_t>(m.value.size()) != nnz)
    fail("expected " + std::to_string(nnz) + " entries, found " + std::to_string(m.value.size()));
  return m;
}

}  // namespace cytoquake::io
