#pragma once
// Declarative description of a params struct: each field's config key, its unit and its
// valid range. validate(), the TOML reader (io/) and the writers all iterate the same
// table, so a key, a range and its error message are written down exactly once.
#include <cstdint>
#include <limits>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <variant>

namespace cytoquake::sim {

/// An interval of admissible values, open or closed at each end.
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;
  bool hi_open = false;

  static Range at_least(double v) { return {v, std::numeric_limits<double>::infinity(), false, true}; }
  static Range above(double v) { return {v, std::numeric_limits<double>::infinity(), true, true}; }
  static Range closed(double a, double b) { return {a, b, false, false}; }
  /// (a, b]
  static Range above_to(double a, double b) { return {a, b, true, false}; }

  bool contains(double v) const;
  /// The same for an integer, compared exactly (bounds are integers or infinite).
  bool contains_integer(std::int64_t v) const;
  /// e.g. "[0, inf)" or "(0, 1]"
  std::string describe() const;
};

/// Thrown for a value outside its documented range; `key()` is the config key.
class ParamError : public std::invalid_argument {
 public:
  ParamError(std::string key, const std::string& what) : std::invalid_argument(what), key_(std::move(key)) {}
  const std::string& key() const { return key_; }

 private:
  std::string key_;
};

template <class P>
struct ParamField {
  std::string_view key;
  std::variant<double P::*, std::int64_t P::*, bool P::*> member;
  Range range;            ///< not used for a boolean
  std::string_view unit;  ///< "" for dimensionless
  /// Why the range ends where it does (docs/parameters.md prints it, `cytoquake params --bounds`).
  std::string_view bound_reason = {};
};

/// v with 6 significant digits (1e-300 stays 1e-300, where std::to_string gives 0.000000).
std::string shortest(double v);

/// Checks every field of `p` against its range; throws ParamError naming section.key.
template <class P>
void validate_fields(const P& p, std::string_view section, std::span<const ParamField<P>> fields) {
  for (const auto& f : fields) {
    double v = 0.0;
    bool integral = false;
    bool inside = true;
    std::int64_t iv = 0;
    if (std::holds_alternative<bool P::*>(f.member)) continue;  // every value is valid
    if (auto* m = std::get_if<double P::*>(&f.member)) {
      v = p.**m;
      inside = f.range.contains(v);
    } else {
      iv = p.*std::get<std::int64_t P::*>(f.member);
      v = static_cast<double>(iv);
      integral = true;
      // Compared as integers: 2^53 + 1 rounds to 2^53 as a double.
      inside = f.range.contains_integer(iv);
    }
    if (!inside) {
      std::string msg = std::string(section) + "." + std::string(f.key) + " = " +
                        (integral ? std::to_string(iv) : shortest(v)) +
                        " is outside its valid range " + f.range.describe();
      if (!f.unit.empty()) msg += " " + std::string(f.unit);
      throw ParamError(std::string(f.key), msg);
    }
  }
}

}  // namespace cytoquake::sim
