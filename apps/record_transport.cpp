#include "apps/record_transport.hpp"

#include <cmath>
#include <limits>

namespace cytoquake::app {

using nlohmann::json;

json doubles_json(const std::vector<double>& values) {
  json a = json::array();
  for (double v : values) a.push_back(std::isnan(v) ? json(nullptr) : json(v));
  return a;
}

std::vector<double> doubles_from_json(const json& a) {
  std::vector<double> values;
  for (const auto& v : a) values.push_back(v.is_null() ? std::numeric_limits<double>::quiet_NaN() : v.get<double>());
  return values;
}

json record_json(const io::Record& r) {
  json af = json::array();
  for (const auto& a : r.af) af.push_back(doubles_json(a));
  return {{"f", doubles_json(r.f)}, {"i", r.i}, {"af", af}, {"ai", r.ai}};
}

io::Record record_from_json(const json& j) {
  io::Record r;
  r.f = doubles_from_json(j["f"]);
  r.i = j["i"].get<std::vector<std::int64_t>>();
  for (const auto& a : j["af"]) r.af.push_back(doubles_from_json(a));
  r.ai = j["ai"].get<std::vector<std::vector<std::int64_t>>>();
  return r;
}

}  // namespace cytoquake::app
