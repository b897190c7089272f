#include "io/bounded_json.hpp"

#include "io/format_error.hpp"

namespace cytoquake::io {

namespace {
struct TooDeep {};
}  // namespace

nlohmann::json parse_json(const std::string& text, const std::string& source) {
  using nlohmann::json;
  // The callback sees each value's depth as the parser reaches it; stopping there leaves a
  // partial value at most kMaxJsonDepth deep to destroy.
  const json::parser_callback_t bound = [](int depth, json::parse_event_t event, json&) {
    if ((event == json::parse_event_t::object_start || event == json::parse_event_t::array_start) &&
        depth >= kMaxJsonDepth)
      throw TooDeep{};
    return true;
  };
  try {
    return json::parse(text, bound);
  } catch (const TooDeep&) {
    throw FormatError(source + ": JSON nested deeper than " + std::to_string(kMaxJsonDepth) +
                      " levels (arrays and objects); the limit guards the stack");
  } catch (const json::exception& e) {  // syntax errors and number overflow
    throw FormatError(source + ": invalid JSON: " + e.what());
  }
}

}  // namespace cytoquake::io
