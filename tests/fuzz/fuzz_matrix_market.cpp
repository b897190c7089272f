// libFuzzer target: the Matrix Market reader (io/matrix_market.hpp). Every input must either
// give a matrix whose entries lie inside its dimensions or throw FormatError.
#include <cstdint>
#include <cstdlib>
#include <string>

#include "io/format_error.hpp"
#include "io/matrix_market.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const auto m = cytoquake::io::parse_matrix_market(text, "fuzz.mtx");
    for (std::size_t k = 0; k < m.value.size(); ++k)
      if (m.row[k] < 0 || m.row[k] >= m.rows || m.col[k] < 0 || m.col[k] >= m.cols) std::abort();
  } catch (const cytoquake::io::FormatError&) {
  }
  return 0;
}
