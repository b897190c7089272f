#pragma once
// Matrix Market coordinate files (https://math.nist.gov/MatrixMarket/formats.html), as
// scipy.io.mmread reads them. Symmetric matrices are written as their lower triangle with
// the `symmetric` qualifier; indices are 1-based in the file, 0-based here.
#include <cstdint>
#include <string>
#include <vector>

namespace cytoquake::io {

struct CoordinateMatrix {
  std::int64_t rows = 0, cols = 0;
  bool symmetric = false;  ///< entries hold the lower triangle only
  std::vector<std::int64_t> row, col;
  std::vector<double> value;
};

/// Atomic write with full double precision. Throws std::runtime_error.
void write_matrix_market(const std::string& path, const CoordinateMatrix& m, const std::string& comment = "");
/// Reads a real coordinate file (general or symmetric). Throws FormatError naming the line.
CoordinateMatrix read_matrix_market(const std::string& path);
/// The same for the text of a file named `path` in errors.
CoordinateMatrix parse_matrix_market(const std::string& text, const std::string& path);

}  // namespace cytoquake::io
