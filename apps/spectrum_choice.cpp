#include "apps/usage_error.hpp"
#include "apps/spectrum_choice.hpp"

#include <stdexcept>

namespace cytoquake::app {

std::optional<stability::SpectrumRequest> SpectrumChoice::request() const {
  using stability::SpectrumRequest;
  const int chosen = int(full) + int(nev > 0) + int(!interval.empty());
  if (chosen > 1) throw UsageError("choose one of --full, --nev and --interval");
  if (nev < 0) throw UsageError("--nev " + std::to_string(nev) + ": expected a positive number of modes");
  if (!which.empty() && nev == 0) throw UsageError("--which '" + which + "' needs --nev K");
  if (full) return SpectrumRequest::full();
  if (!interval.empty()) {
    const auto colon = interval.find(':');
    double a = 0.0, b = 0.0;
    try {
      if (colon == std::string::npos) throw std::invalid_argument("no colon");
      std::size_t ia = 0, ib = 0;
      a = std::stod(interval.substr(0, colon), &ia);
      b = std::stod(interval.substr(colon + 1), &ib);
      if (ia != colon || ib != interval.size() - colon - 1) throw std::invalid_argument("trailing characters");
    } catch (const std::exception&) {
      throw UsageError("--interval '" + interval + "': expected A:B with numbers A < B (pN/nm)");
    }
    if (!(a < b)) throw UsageError("--interval '" + interval + "': expected A < B");
    return SpectrumRequest::interval(a, b);
  }
  if (nev > 0) {
    if (which.empty() || which == "smallest") return SpectrumRequest::smallest(nev);
    if (which == "largest") return SpectrumRequest::largest(nev);
    if (which.rfind("target:", 0) == 0) {
      try {
        std::size_t used = 0;
        const double t = std::stod(which.substr(7), &used);
        if (used == which.size() - 7) return SpectrumRequest::nearest(nev, t);
      } catch (const std::exception&) {
      }
    }
    throw UsageError("--which '" + which + "': expected smallest, largest or target:X (X in pN/nm)");
  }
  return std::nullopt;
}

}  // namespace cytoquake::app
