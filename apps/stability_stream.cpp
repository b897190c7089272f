#include "apps/stability_stream.hpp"

#include <chrono>
#include <deque>
#include <map>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "apps/analysis_queue.hpp"
#include "apps/record_transport.hpp"
#include "io/network_json.hpp"
#include "io/record_fields.hpp"
#include "sim/mechanics/force_field.hpp"

namespace cytoquake::app {

namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// Message kinds, process 0 to an analysis process (the item is the cycle).
constexpr char kSetup = 'P', kConfiguration = 'C', kNext = 'N', kNoNext = 'E', kStop = 'S';
// Configurations in flight per analysis process: one analysed, one waiting.
constexpr int kInFlight = 2;

// One analysed configuration waiting for its successor.
struct Analysed {
  std::int64_t cycle;
  double t;
  std::vector<std::uint64_t> ids;
  std::vector<double> x;
  stability::ConfigurationAnalysis a;
};

Analysed analyse(const sim::Network& net, const sim::MechanicsParams& p, std::int64_t cycle, double t,
                 const stability::AnalysisOptions& options) {
  // A fresh force field, exactly as an offline analysis of the same snapshot builds it.
  sim::ForceField ff(net, p);
  const auto x = net.positions();
  return Analysed{cycle, t, net.bead_id_list(), x, stability::analyze_configuration(ff, x, options)};
}

io::Record finished_record(const Analysed& a, const std::vector<std::uint64_t>* next_ids,
                           const std::vector<double>* next_x, const stability::AnalysisOptions& options,
                           bool store_full) {
  stability::MotionProjection p;
  const bool moved = next_ids && stability::project_to_next(a.a, a.ids, a.x, *next_ids, *next_x, options, p);
  return stability_record(a.a, a.cycle, a.t, moved ? &p : nullptr, store_full);
}

stability::AnalysisOptions stream_options(const StabilitySpec& spec) {
  stability::AnalysisOptions o = spec.analysis_options();
  o.keep_vectors = true;  // the projection needs the modes
  return o;
}

class SerialStability : public StreamingStability {
 public:
  SerialStability(io::RunWriter& w, const StabilitySpec& spec)
      : StreamingStability(w), spec_(spec), options_(stream_options(spec)) {}
  void on_configuration(const sim::CycleRecord& r, const sim::Network& net, sim::ForceField& ff) override {
    const auto t0 = Clock::now();
    if (pending_) {
      const auto ids = net.bead_id_list();
      const auto x = net.positions();
      const bool next = pending_->cycle + 1 == r.cycle;
      write(finished_record(*pending_, next ? &ids : nullptr, next ? &x : nullptr, options_, spec_.store_full));
      pending_.reset();
    }
    if (spec_.analyses(r.cycle, r.t)) start(net, ff.params(), r.cycle, r.t);
    seconds_ = since(t0);
  }
  void resume(const sim::Network& net, const sim::MechanicsParams& p, std::int64_t cycle, double t) override {
    if (cycle >= 0 && spec_.analyses(cycle, t)) start(net, p, cycle, t);
  }
  void finish() override {
    if (pending_) write(finished_record(*pending_, nullptr, nullptr, options_, spec_.store_full));
    pending_.reset();
  }

 private:
  void start(const sim::Network& net, const sim::MechanicsParams& p, std::int64_t cycle, double t) {
    pending_ = analyse(net, p, cycle, t, options_);
    ++analyzed_;
    ++analyzed_here_;
  }
  StabilitySpec spec_;
  stability::AnalysisOptions options_;
  std::optional<Analysed> pending_;
};

class DistributedStability : public StreamingStability {
 public:
  DistributedStability(io::RunWriter& w, const StabilitySpec& spec, stability::SlepcSession& session,
                       const io::Config& cfg)
      : StreamingStability(w), spec_(spec), options_(stream_options(spec)), session_(session),
        queue_(session.size(), kInFlight) {
    options_.local = true;  // its own analyses on this process alone, like the others' 
    const std::string setup = kSetup + json{{"config_toml", io::format_config(cfg)}, {"stability", spec.describe()}}.dump();
    for (int p = 1; p < session.size(); ++p) session.send_work(p, 0, setup);
  }
  ~DistributedStability() override {
    // Results still in flight are taken (and dropped) so that no analysis process waits on a
    // send when the processes finish.
    try {
      if (pending_) {
        session_.send_work(pending_->worker, static_cast<std::uint64_t>(pending_->cycle), std::string(1, kNoNext));
        pending_.reset();
      }
    } catch (...) {
    }
    while (!worker_of_.empty()) {
      try {
        take(true);
      } catch (...) {  // an analysis that failed there: its message is taken all the same
      }
    }
  }
  void on_configuration(const sim::CycleRecord& r, const sim::Network& net, sim::ForceField& ff) override {
    const auto t0 = Clock::now();
    if (own_) {  // analysed here: finished here
      const auto ids = net.bead_id_list();
      const auto x = net.positions();
      const bool next = own_->cycle + 1 == r.cycle;
      results_.emplace(own_->cycle,
                       finished_record(*own_, next ? &ids : nullptr, next ? &x : nullptr, options_, spec_.store_full));
      own_.reset();
    }
    if (pending_) {
      const auto item = static_cast<std::uint64_t>(pending_->cycle);
      if (pending_->cycle + 1 == r.cycle)
        session_.send_work(pending_->worker, item,
                           kNext + json{{"ids", net.bead_id_list()}, {"x", net.positions()}}.dump());
      else
        session_.send_work(pending_->worker, item, std::string(1, kNoNext));
      pending_.reset();
    }
    while (take(false)) {
    }
    if (spec_.analyses(r.cycle, r.t)) dispatch(net, ff.params(), r.cycle, r.t);
    write_ready();
    seconds_ = since(t0);
  }
  void resume(const sim::Network& net, const sim::MechanicsParams& p, std::int64_t cycle, double t) override {
    if (cycle >= 0 && spec_.analyses(cycle, t)) dispatch(net, p, cycle, t);
  }
  void drain() override {
    // Every record but the one waiting for the next configuration (on another process, or
    // here).
    auto waiting = [&](std::int64_t c) { return (pending_ && c == pending_->cycle) || (own_ && c == own_->cycle); };
    write_ready();
    while (!order_.empty() && !waiting(order_.front())) {
      take(true);
      write_ready();
    }
  }
  void finish() override {
    if (pending_) {
      session_.send_work(pending_->worker, static_cast<std::uint64_t>(pending_->cycle), std::string(1, kNoNext));
      pending_.reset();
    }
    if (own_) {
      results_.emplace(own_->cycle, finished_record(*own_, nullptr, nullptr, options_, spec_.store_full));
      own_.reset();
    }
    drain();
  }

 private:
  struct Dispatched {
    std::int64_t cycle;
    int worker;
  };
  // To the next process with room; when every one is full, this process analyses it itself
  // (apps/analysis_queue.hpp).
  void dispatch(const sim::Network& net, const sim::MechanicsParams& p, std::int64_t cycle, double t) {
    const int w = queue_.dispatch();
    order_.push_back(cycle);
    ++analyzed_;
    if (w == 0) {
      own_ = analyse(net, p, cycle, t, options_);
      ++analyzed_here_;
      return;
    }
    // The time on the first line, then the network document as format_network writes it.
    session_.send_work(w, static_cast<std::uint64_t>(cycle),
                       kConfiguration + json(t).dump() + "\n" + io::format_network({net, json::object()}));
    worker_of_[cycle] = w;
    pending_ = Dispatched{cycle, w};
  }
  // Takes one result (waiting for it when `wait`); false when none had arrived.
  bool take(bool wait) {
    std::uint64_t item = 0;
    std::string text;
    if (wait) session_.receive(item, text);
    else if (!session_.poll(item, text)) return false;
    const auto cycle = static_cast<std::int64_t>(item);
    const json j = json::parse(text);
    const auto from = worker_of_.find(cycle);
    if (from == worker_of_.end()) {  // not a configuration's result: the setup failed there
      if (j.contains("error"))
        throw std::runtime_error("an analysis process could not start: " + j["error"].get<std::string>());
      return true;
    }
    queue_.returned(from->second);
    worker_of_.erase(from);
    if (j.contains("error"))
      throw std::runtime_error("the stability analysis of cycle " + std::to_string(cycle) + " failed on another process: " +
                               j["error"].get<std::string>());
    results_.emplace(cycle, record_from_json(j["record"]));
    return true;
  }
  void write_ready() {
    for (auto it = order_.empty() ? results_.end() : results_.find(order_.front()); it != results_.end();
         it = order_.empty() ? results_.end() : results_.find(order_.front())) {
      write(it->second);
      results_.erase(it);
      order_.pop_front();
    }
  }
  StabilitySpec spec_;
  stability::AnalysisOptions options_;         // of this process's own analyses
  stability::SlepcSession& session_;
  std::optional<Analysed> own_;                // analysed here, waiting for the next configuration
  AnalysisQueue queue_;                        // who analyses the next configuration
  std::map<std::int64_t, int> worker_of_;      // cycle -> process, while in flight
  std::deque<std::int64_t> order_;             // dispatched cycles not yet written, in order
  std::map<std::int64_t, io::Record> results_; // arrived, not yet written
  std::optional<Dispatched> pending_;          // waits for the next configuration
};

}  // namespace

void StreamingStability::write(const io::Record& rec) {
  w_.append(io::kStabilityTable, rec);
  last_ = rec;
  static const io::TableSchema table = io::run_schema().table(io::kStabilityTable);
  if (io::scalar_field(table, rec, "has_projection") != 0.0) last_projected_ = rec;
}

std::unique_ptr<StreamingStability> serial_stability(io::RunWriter& w, const StabilitySpec& spec) {
  return std::make_unique<SerialStability>(w, spec);
}

std::unique_ptr<StreamingStability> distributed_stability(io::RunWriter& w, const StabilitySpec& spec,
                                                          stability::SlepcSession& session, const io::Config& cfg) {
  return std::make_unique<DistributedStability>(w, spec, session, cfg);
}

void stability_worker(stability::SlepcSession& session) {
  sim::MechanicsParams mechanics;
  StabilitySpec spec;
  stability::AnalysisOptions options;
  std::map<std::int64_t, Analysed> analysed;
  for (;;) {
    std::uint64_t item = 0;
    std::string text;
    session.receive_work(item, text);
    if (text.empty() || text[0] == kStop) break;
    const auto cycle = static_cast<std::int64_t>(item);
    const char kind = text[0];
    try {
      if (kind == kSetup) {
        const json j = json::parse(text.substr(1));
        mechanics = io::parse_config(j["config_toml"].get<std::string>(), "(the run's parameters from process 0)").mechanics;
        spec = StabilitySpec::from_description(j["stability"].get<std::string>(), "(process 0)");
        options = stream_options(spec);
        options.local = true;  // each configuration whole on this process
      } else if (kind == kConfiguration) {
        const std::size_t eol = text.find('\n');
        if (eol == std::string::npos) throw std::runtime_error("a configuration message without its network");
        const double t = json::parse(text.substr(1, eol - 1)).get<double>();
        const sim::Network net =
            io::parse_network(text.substr(eol + 1), mechanics, "(configuration of cycle " + std::to_string(cycle) + ")")
                .network;
        analysed.insert_or_assign(cycle, analyse(net, mechanics, cycle, t, options));
      } else if (kind == kNext || kind == kNoNext) {
        const auto it = analysed.find(cycle);
        if (it == analysed.end()) continue;  // its analysis failed and was reported
        io::Record rec;
        if (kind == kNext) {
          const json j = json::parse(text.substr(1));
          const auto ids = j["ids"].get<std::vector<std::uint64_t>>();
          const auto x = j["x"].get<std::vector<double>>();
          rec = finished_record(it->second, &ids, &x, options, spec.store_full);
        } else {
          rec = finished_record(it->second, nullptr, nullptr, options, spec.store_full);
        }
        analysed.erase(it);
        session.send(item, json{{"record", record_json(rec)}}.dump());
      }
    } catch (const std::exception& e) {
      analysed.erase(cycle);
      session.send(item, json{{"error", e.what()}}.dump());
    }
  }
  session.finish_sends();
}

void stop_stability_workers(stability::SlepcSession& session) {
  for (int p = 1; p < session.size(); ++p) session.send_work(p, 0, std::string(1, kStop));
  session.finish_sends();
}

}  // namespace cytoquake::app
