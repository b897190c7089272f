#pragma once
// The spectrum a user asks for on the command line of `modes` and `simulate --stability`:
// --full, --nev K --which smallest|largest|target:X, --interval A:B, or nothing (the
// stability module's default for the matrix size).
#include <cstdint>
#include <optional>
#include <string>

#include "stability/symmetric_eigen.hpp"

namespace cytoquake::app {

struct SpectrumChoice {
  bool full = false;
  std::int64_t nev = 0;
  std::string which;      ///< with nev: smallest (the default when empty), largest, target:X
  std::string interval;  ///< "A:B" in pN/nm, or empty

  /// The request, or none when nothing was asked for (stability::default_spectrum applies).
  /// Throws std::invalid_argument for a malformed or contradictory choice, naming the flag
  /// and the valid values.
  std::optional<stability::SpectrumRequest> request() const;
};

}  // namespace cytoquake::app
