#include "io/campaign_plan.hpp"

#include <glob.h>

#include <toml++/toml.h>

#include <algorithm>
#include <charconv>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>

#include "io/atomic_file.hpp"
#include "io/config_toml.hpp"
#include "io/format_error.hpp"

namespace cytoquake::io {

namespace fs = std::filesystem;

namespace {

constexpr const char* kGroupKeys =
    "name, conditions, seeds, duration, snapshot_every, simulate_args, sweep, set, analysis";
// Options the campaign sets itself for every run.
constexpr const char* kReservedArgs[] = {"--out", "--resume", "--seed", "--duration", "--snapshot-every",
                                         "--set", "--force", "--quiet"};

std::string shortest(double v) {
  char buf[32];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  std::string s(buf, ec == std::errc() ? end : buf);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";  // a TOML float
  return s;
}

struct Value {
  std::string toml;  ///< as a TOML value, for --set
  std::string name;  ///< in a run name
};

class GroupReader {
 public:
  GroupReader(std::string plan, std::size_t index, const toml::table& t) : plan_(std::move(plan)), t_(t) {
    where_ = plan_ + ": group " + std::to_string(index + 1);
  }
  [[noreturn]] void fail(const std::string& what) const { throw FormatError(where_ + ": " + what); }
  void named(const std::string& name) { where_ = plan_ + ": group '" + name + "'"; }
  const toml::node* get(const char* key) const { return t_.get(key); }

  Value scalar(const toml::node& n, const std::string& key) const {
    if (auto b = n.as_boolean()) return {b->get() ? "true" : "false", b->get() ? "true" : "false"};
    if (auto i = n.as_integer()) return {std::to_string(i->get()), std::to_string(i->get())};
    if (auto f = n.as_floating_point()) return {shortest(f->get()), shortest(f->get())};
    if (auto s = n.as_string()) {
      std::ostringstream q;
      q << *s;
      if (s->get().find_first_of("/\\ \t") != std::string::npos)
        fail(key + ": '" + s->get() + "' cannot be part of a run name (no '/', '\\' or blanks)");
      return {q.str(), s->get()};
    }
    fail(key + ": must be a number, a boolean or a string");
  }

 private:
  std::string plan_, where_;
  const toml::table& t_;
};

std::vector<std::string> resolve_conditions(const GroupReader& g, const toml::array& a, const fs::path& base) {
  std::vector<std::string> out;
  for (const auto& n : a) {
    const auto s = n.as_string();
    if (!s) g.fail("conditions: every entry is a file name or a glob (a string)");
    const fs::path p = fs::path(s->get()).is_absolute() ? fs::path(s->get()) : base / s->get();
    if (s->get().find_first_of("*?[") != std::string::npos) {
      glob_t gl{};
      const int rc = glob(p.c_str(), 0, nullptr, &gl);
      std::vector<std::string> matched;
      for (std::size_t k = 0; rc == 0 && k < gl.gl_pathc; ++k) matched.emplace_back(gl.gl_pathv[k]);
      globfree(&gl);
      if (matched.empty()) g.fail("conditions: '" + s->get() + "' matches no file (relative to the plan's folder)");
      std::sort(matched.begin(), matched.end());
      for (const auto& m : matched) out.push_back(fs::absolute(m).lexically_normal().string());
    } else {
      if (!fs::is_regular_file(p)) g.fail("conditions: '" + s->get() + "' is not a file (" + p.string() + ")");
      out.push_back(fs::absolute(p).lexically_normal().string());
    }
  }
  if (out.empty()) g.fail("conditions: at least one condition file");
  return out;
}

}  // namespace

std::string campaign_parameters(Config cfg) {
  // Not part of a run's identity: a longer plan entry extends the run, and how often it is
  // flushed changes no value of it.
  cfg.run.duration = 1.0;
  cfg.run.flush_interval = sim::RunParams{}.flush_interval;
  return format_config(cfg);
}

std::vector<std::string> CampaignRun::simulate_command(const std::string& out) const {
  std::vector<std::string> a{"simulate", condition, "--out", out, "--seed", std::to_string(seed), "--duration",
                             shortest(duration)};
  if (snapshot_every) a.insert(a.end(), {"--snapshot-every", std::to_string(*snapshot_every)});
  for (const auto& o : overrides) a.insert(a.end(), {"--set", o});
  a.insert(a.end(), simulate_args.begin(), simulate_args.end());
  a.emplace_back("--quiet");
  return a;
}

std::string CampaignRun::identity() const {
  std::string s = parameters + "\n# simulate arguments:";
  for (const auto& a : simulate_args) s += " " + a;
  return s;
}

CampaignPlan read_campaign_plan(const std::string& path) {
  CampaignPlan plan;
  plan.path = path;
  try {
    plan.text = read_file(path);
  } catch (const std::runtime_error& e) {
    throw FormatError(e.what());
  }
  toml::table root;
  try {
    root = toml::parse(plan.text, path);
  } catch (const toml::parse_error& e) {
    throw FormatError(path + ":" + std::to_string(e.source().begin.line) + ": invalid TOML: " +
                      std::string(e.description()));
  }
  for (const auto& [key, node] : root)
    if (key.str() != "group")
      throw FormatError(path + ": unknown key '" + std::string(key.str()) + "' (a plan holds [[group]] tables)");
  const toml::array* groups = root["group"].as_array();
  if (!groups || groups->empty()) throw FormatError(path + ": no [[group]] (a plan holds one or more)");
  const fs::path base = fs::absolute(path).parent_path();
  std::map<std::string, std::string> names;  // run name -> its group
  std::set<std::string> group_names;
  for (std::size_t gi = 0; gi < groups->size(); ++gi) {
    const toml::table* t = (*groups)[gi].as_table();
    if (!t) throw FormatError(path + ": group " + std::to_string(gi + 1) + " is not a table");
    GroupReader g(path, gi, *t);
    const auto name = t->get_as<std::string>("name");
    if (!name) g.fail("name: required, a string of letters, digits and '-'");
    const std::string gname = name->get();
    if (gname.empty() || gname.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789-") !=
                             std::string::npos)
      g.fail("name: '" + gname + "' must be letters, digits and '-'");
    g.named(gname);
    if (!group_names.insert(gname).second) g.fail("name: another group has the same name");
    for (const auto& [key, node] : *t) {
      const std::string k(key.str());
      if ((std::string(", ") + kGroupKeys + ", ").find(", " + k + ", ") == std::string::npos)
        g.fail("unknown key '" + k + "' (valid keys: " + kGroupKeys + ")");
    }

    const toml::array* conds = t->get_as<toml::array>("conditions");
    if (!conds) g.fail("conditions: required, an array of condition files or globs");
    const auto conditions = resolve_conditions(g, *conds, base);

    const toml::array* seeds_node = t->get_as<toml::array>("seeds");
    if (!seeds_node || seeds_node->empty()) g.fail("seeds: required, a non-empty array of integers >= 0");
    std::vector<std::uint64_t> seeds;
    for (const auto& n : *seeds_node) {
      const auto i = n.as_integer();
      if (!i || i->get() < 0) g.fail("seeds: every seed is an integer >= 0");
      const auto v = static_cast<std::uint64_t>(i->get());
      if (std::find(seeds.begin(), seeds.end(), v) != seeds.end()) g.fail("seeds: " + std::to_string(v) + " twice");
      seeds.push_back(v);
    }

    double duration = 0.0;
    if (const toml::node* d = g.get("duration"); d && (d->is_floating_point() || d->is_integer()))
      duration = d->is_integer() ? static_cast<double>(d->as_integer()->get()) : d->as_floating_point()->get();
    else
      g.fail("duration: required, a number of seconds > 0");
    if (!(duration > 0.0) || !std::isfinite(duration)) g.fail("duration: must be > 0 s, finite");

    std::optional<std::int64_t> snapshot_every;
    if (const toml::node* n = g.get("snapshot_every")) {
      const auto i = n->as_integer();
      if (!i || i->get() < 1) g.fail("snapshot_every: an integer >= 1 (cycles between snapshots)");
      snapshot_every = i->get();
    }

    std::vector<std::string> simulate_args;
    if (const toml::node* n = g.get("simulate_args")) {
      const toml::array* a = n->as_array();
      if (!a) g.fail("simulate_args: an array of strings");
      for (const auto& e : *a) {
        const auto s = e.as_string();
        if (!s) g.fail("simulate_args: an array of strings");
        const std::string arg = s->get();
        for (const char* r : kReservedArgs)
          if (arg == r || arg.starts_with(std::string(r) + "="))
            g.fail("simulate_args: " + arg + " is set by the campaign (use the group's keys: seeds, duration, "
                   "snapshot_every, set, sweep)");
        simulate_args.push_back(arg);
      }
    }

    std::vector<std::string> fixed;
    std::set<std::string> fixed_keys;
    if (const toml::node* n = g.get("set")) {
      const toml::table* st = n->as_table();
      if (!st) g.fail("set: a table of \"section.key\" = value");
      for (const auto& [key, v] : *st) {
        const std::string k(key.str());
        fixed.push_back(k + "=" + g.scalar(v, "set." + k).toml);
        fixed_keys.insert(k);
      }
    }
    // Swept keys in alphabetical order (toml++ keeps a table sorted), every combination.
    std::vector<std::pair<std::string, std::vector<Value>>> sweep;
    if (const toml::node* n = g.get("sweep")) {
      const toml::table* st = n->as_table();
      if (!st) g.fail("sweep: a table of \"section.key\" = [values]");
      for (const auto& [key, v] : *st) {
        const std::string k(key.str());
        if (fixed_keys.count(k)) g.fail("sweep: " + k + " is also in [group.set]");
        const toml::array* a = v.as_array();
        if (!a || a->empty()) g.fail("sweep." + k + ": a non-empty array of values");
        std::vector<Value> values;
        for (const auto& e : *a) {
          Value val = g.scalar(e, "sweep." + k);
          for (const auto& w : values)
            if (w.toml == val.toml) g.fail("sweep." + k + ": " + val.name + " twice");
          values.push_back(val);
        }
        sweep.emplace_back(k, std::move(values));
      }
    }

    std::optional<double> qss_start;
    if (const toml::node* n = g.get("analysis")) {
      const toml::table* at = n->as_table();
      if (!at) g.fail("analysis: a table ([group.analysis])");
      for (const auto& [key, v] : *at) {
        if (key.str() != "qss_start") g.fail("analysis: unknown key '" + std::string(key.str()) + "' (valid: qss_start)");
        const double q = v.is_integer() ? static_cast<double>(v.as_integer()->get())
                                        : v.is_floating_point() ? v.as_floating_point()->get() : -1.0;
        if (!(q >= 0.0)) g.fail("analysis.qss_start: a number of seconds >= 0");
        qss_start = q;
      }
    }

    std::size_t combinations = 1;
    for (const auto& [k, v] : sweep) combinations *= v.size();
    for (const std::string& condition : conditions) {
      const std::string stem = fs::path(condition).stem().string();
      for (std::size_t c = 0; c < combinations; ++c) {
        std::vector<std::string> overrides = fixed;
        std::string suffix;
        std::size_t rest = c;
        // The last key varies fastest.
        std::vector<std::size_t> pick(sweep.size());
        for (std::size_t k = sweep.size(); k-- > 0;) {
          pick[k] = rest % sweep[k].second.size();
          rest /= sweep[k].second.size();
        }
        for (std::size_t k = 0; k < sweep.size(); ++k) {
          const Value& v = sweep[k].second[pick[k]];
          overrides.push_back(sweep[k].first + "=" + v.toml);
          suffix += "-" + sweep[k].first + "=" + v.name;
        }
        Config cfg;
        try {
          cfg = read_config(condition, {.overrides = overrides});
        } catch (const FormatError& e) {
          g.fail(e.what());
        }
        for (std::uint64_t seed : seeds) {
          CampaignRun r;
          r.name = gname + "-" + stem + suffix + "-s" + std::to_string(seed);
          r.group = gname;
          r.condition = condition;
          r.seed = seed;
          r.duration = duration;
          r.snapshot_every = snapshot_every;
          r.overrides = overrides;
          r.simulate_args = simulate_args;
          r.qss_start = qss_start;
          Config rc = cfg;
          rc.run.seed = static_cast<std::int64_t>(seed);
          if (snapshot_every) rc.run.snapshot_every = *snapshot_every;
          r.parameters = campaign_parameters(rc);
          const auto [it, fresh] = names.emplace(r.name, gname);
          if (!fresh)
            g.fail("run '" + r.name + "' is also a run of group '" + it->second +
                   "' (condition files with the same name in one group, or groups that repeat a run)");
          plan.runs.push_back(std::move(r));
        }
      }
    }
  }
  return plan;
}

}  // namespace cytoquake::io
