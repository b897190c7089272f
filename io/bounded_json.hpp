#pragma once
// JSON from files: nesting bounded before anything deep is built. nlohmann's parser is
// iterative, but copying, printing and destroying a value recurse once per level, so a file
// nested some 10^5 levels deep would overflow the stack after parsing.
#include <nlohmann/json.hpp>
#include <string>

namespace cytoquake::io {

/// Deepest nesting of arrays and objects a file may have (the bundled formats need 4).
inline constexpr int kMaxJsonDepth = 256;

/// Parses `text`; throws FormatError naming `source` for invalid JSON or nesting deeper than
/// kMaxJsonDepth (with the limit).
nlohmann::json parse_json(const std::string& text, const std::string& source);

}  // namespace cytoquake::io
