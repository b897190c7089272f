#include "io/network_json.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include "io/atomic_file.hpp"
#include "io/bounded_json.hpp"
#include "io/format_error.hpp"

namespace cytoquake::io {

using nlohmann::json;

namespace {

class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const std::string& where, const std::string& what) const {
    throw FormatError(source_ + ": " + (where.empty() ? "" : where + ": ") + what);
  }

  void allow_keys(const json& obj, const std::string& where, std::initializer_list<const char*> keys) const {
    for (const auto& [k, v] : obj.items()) {
      bool ok = false;
      for (const char* a : keys) ok = ok || k == a;
      if (!ok) {
        std::string list;
        for (const char* a : keys) list += std::string(list.empty() ? "" : ", ") + a;
        fail(where, "unknown key '" + k + "' (allowed: " + list + ")");
      }
    }
  }
  const json& require(const json& obj, const char* key, const std::string& where) const {
    auto it = obj.find(key);
    if (it == obj.end()) fail(where, std::string("missing required key '") + key + "'");
    return *it;
  }
  const json& object(const json& v, const std::string& where) const {
    if (!v.is_object()) fail(where, std::string("must be an object, found ") + v.type_name());
    return v;
  }
  const json& array(const json& v, const std::string& where) const {
    if (!v.is_array()) fail(where, std::string("must be an array, found ") + v.type_name());
    return v;
  }
  double number(const json& v, const std::string& where) const {
    if (!v.is_number()) fail(where, std::string("must be a number, found ") + v.type_name());
    const double d = v.get<double>();
    if (!std::isfinite(d)) fail(where, "must be finite");
    return d;
  }
  std::int64_t integer(const json& v, const std::string& where, std::int64_t lo) const {
    if (!v.is_number_integer()) fail(where, std::string("must be an integer, found ") + v.type_name());
    const auto i = v.get<std::int64_t>();
    if (i < lo) fail(where, "= " + std::to_string(i) + " must be >= " + std::to_string(lo));
    return i;
  }
  sim::Vec3 vec3(const json& v, const std::string& where) const {
    array(v, where);
    if (v.size() != 3) fail(where, "must have 3 components, found " + std::to_string(v.size()));
    return {number(v[0], where + "[0]"), number(v[1], where + "[1]"), number(v[2], where + "[2]")};
  }
  sim::BindingSite site(const json& v, const std::string& where) const {
    object(v, where);
    allow_keys(v, where, {"filament", "cylinder", "position"});
    sim::BindingSite s;
    s.filament = static_cast<std::size_t>(integer(require(v, "filament", where), where + ".filament", 0));
    s.cylinder = static_cast<std::size_t>(integer(require(v, "cylinder", where), where + ".cylinder", 0));
    s.position = number(require(v, "position", where), where + ".position");
    return s;
  }

 private:
  std::string source_;
};

}  // namespace

NetworkDocument parse_network(const std::string& text, const sim::MechanicsParams& params, const std::string& source) {
  const Reader r(source);
  const json j = parse_json(text, source);
  r.object(j, "top level");
  r.allow_keys(j, "top level", {"box_nm", "filaments", "linkers", "motors", "next_bead_id", "meta"});

  NetworkDocument doc;
  sim::Network& net = doc.network;
  const json& box = r.require(j, "box_nm", "top level");
  const sim::Vec3 b = r.vec3(box, "box_nm");
  net.box = {b.x, b.y, b.z};

  const json& fils = r.array(r.require(j, "filaments", "top level"), "filaments");
  std::size_t with_ids = 0;
  for (std::size_t fi = 0; fi < fils.size(); ++fi) {
    const std::string where = "filaments[" + std::to_string(fi) + "]";
    const json& fj = r.object(fils[fi], where);
    r.allow_keys(fj, where, {"beads_nm", "cylinder_monomers", "bead_ids"});
    sim::Filament fil;
    const json& beads = r.array(r.require(fj, "beads_nm", where), where + ".beads_nm");
    for (std::size_t k = 0; k < beads.size(); ++k)
      fil.beads.push_back(r.vec3(beads[k], where + ".beads_nm[" + std::to_string(k) + "]"));
    if (auto it = fj.find("cylinder_monomers"); it != fj.end()) {
      r.array(*it, where + ".cylinder_monomers");
      for (std::size_t c = 0; c < it->size(); ++c)
        fil.cylinder_monomers.push_back(
            r.integer((*it)[c], where + ".cylinder_monomers[" + std::to_string(c) + "]", 1));
    } else {
      for (std::size_t c = 0; c + 1 < fil.beads.size(); ++c) {
        const double l = sim::norm(fil.beads[c + 1] - fil.beads[c]);
        const auto m = static_cast<std::int64_t>(std::llround(l / params.monomer_length));
        if (m < 1 || m > params.cylinder_monomers)
          r.fail(where, "cylinder " + std::to_string(c) + " is " + std::to_string(l) + " nm long, " +
                            std::to_string(m) +
                            " monomers when rounded; without cylinder_monomers that must lie in [1, " +
                            std::to_string(params.cylinder_monomers) + "]");
        fil.cylinder_monomers.push_back(m);
      }
    }
    if (auto it = fj.find("bead_ids"); it != fj.end()) {
      r.array(*it, where + ".bead_ids");
      for (std::size_t b = 0; b < it->size(); ++b)
        fil.bead_ids.push_back(
            static_cast<std::uint64_t>(r.integer((*it)[b], where + ".bead_ids[" + std::to_string(b) + "]", 0)));
      ++with_ids;
    }
    net.filaments.push_back(std::move(fil));
  }
  // Bead ids: on every filament or on none (then 0, 1, ... in file order).
  if (with_ids == 0) {
    net.assign_bead_ids();
  } else if (with_ids != net.filaments.size()) {
    std::size_t first_without = 0;
    while (!net.filaments[first_without].bead_ids.empty()) ++first_without;
    r.fail("filaments", "bead_ids are given for " + std::to_string(with_ids) + " of " +
                            std::to_string(net.filaments.size()) + " filaments (filaments[" +
                            std::to_string(first_without) + "] has none); give them for all or none");
  } else {
    std::uint64_t next = 0;
    for (const auto& f : net.filaments)
      for (auto id : f.bead_ids) next = std::max(next, id + 1);
    net.next_bead_id = next;
  }
  if (auto it = j.find("next_bead_id"); it != j.end())
    net.next_bead_id = static_cast<std::uint64_t>(r.integer(*it, "next_bead_id", 0));

  if (auto it = j.find("linkers"); it != j.end()) {
    r.array(*it, "linkers");
    for (std::size_t i = 0; i < it->size(); ++i) {
      const std::string where = "linkers[" + std::to_string(i) + "]";
      const json& lj = r.object((*it)[i], where);
      r.allow_keys(lj, where, {"a", "b", "rest_length_nm"});
      sim::Linker l;
      l.a = r.site(r.require(lj, "a", where), where + ".a");
      l.b = r.site(r.require(lj, "b", where), where + ".b");
      l.rest_length = r.number(r.require(lj, "rest_length_nm", where), where + ".rest_length_nm");
      net.linkers.push_back(l);
    }
  }
  if (auto it = j.find("motors"); it != j.end()) {
    r.array(*it, "motors");
    for (std::size_t i = 0; i < it->size(); ++i) {
      const std::string where = "motors[" + std::to_string(i) + "]";
      const json& mj = r.object((*it)[i], where);
      r.allow_keys(mj, where, {"a", "b", "rest_length_nm", "heads_total", "heads_bound"});
      sim::Motor m;
      m.a = r.site(r.require(mj, "a", where), where + ".a");
      m.b = r.site(r.require(mj, "b", where), where + ".b");
      m.rest_length = r.number(r.require(mj, "rest_length_nm", where), where + ".rest_length_nm");
      m.heads_total = r.integer(r.require(mj, "heads_total", where), where + ".heads_total", 1);
      m.heads_bound = r.number(r.require(mj, "heads_bound", where), where + ".heads_bound");
      net.motors.push_back(m);
    }
  }
  if (auto it = j.find("meta"); it != j.end()) {
    // An object, so that commands can add their own key beside the user's (minimize, export).
    if (!it->is_object()) r.fail("meta", std::string("must be a JSON object, not ") + it->type_name());
    doc.meta = *it;
  }

  try {
    net.validate(params);
  } catch (const sim::NetworkError& e) {
    r.fail("", e.what());
  }
  return doc;
}

NetworkDocument read_network(const std::string& path, const sim::MechanicsParams& params) {
  std::string text;
  try {
    text = read_file(path);
  } catch (const std::runtime_error& e) {
    throw FormatError(e.what());
  }
  return parse_network(text, params, path);
}

namespace {
json site_json(const sim::BindingSite& s) {
  return {{"filament", s.filament}, {"cylinder", s.cylinder}, {"position", s.position}};
}
}  // namespace

std::string format_network(const NetworkDocument& doc) {
  const sim::Network& net = doc.network;
  json j;
  j["box_nm"] = {net.box[0], net.box[1], net.box[2]};
  json fils = json::array();
  for (const auto& f : net.filaments) {
    json beads = json::array();
    for (const auto& b : f.beads) beads.push_back({b.x, b.y, b.z});
    fils.push_back({{"beads_nm", beads}, {"cylinder_monomers", f.cylinder_monomers}, {"bead_ids", f.bead_ids}});
  }
  j["filaments"] = fils;
  json links = json::array();
  for (const auto& l : net.linkers)
    links.push_back({{"a", site_json(l.a)}, {"b", site_json(l.b)}, {"rest_length_nm", l.rest_length}});
  j["linkers"] = links;
  json motors = json::array();
  for (const auto& m : net.motors)
    motors.push_back({{"a", site_json(m.a)},
                      {"b", site_json(m.b)},
                      {"rest_length_nm", m.rest_length},
                      {"heads_total", m.heads_total},
                      {"heads_bound", m.heads_bound}});
  j["motors"] = motors;
  j["next_bead_id"] = net.next_bead_id;
  if (!doc.meta.empty()) j["meta"] = doc.meta;
  // nlohmann's serialiser prints the shortest decimal that parses back to the same double.
  return j.dump(1) + "\n";
}

void write_network(const std::string& path, const NetworkDocument& doc) {
  write_file_atomic(path, format_network(doc));
}

}  // namespace cytoquake::io
