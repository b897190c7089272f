#pragma once
#include <stdexcept>
#include <string>

namespace cytoquake::io {

/// Malformed or out-of-range input. The message starts with the file name and names the
/// offending key, field or element (and, for TOML, its line).
class FormatError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace cytoquake::io
