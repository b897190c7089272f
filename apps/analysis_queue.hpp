#pragma once
// Which process analyses the next configuration of a streamed run (`mpirun -n P cytoquake
// simulate ... --stability`): the analysis processes 1..P-1 in turn, each holding at most
// `capacity` configurations (one being analysed, the others waiting), and process 0 itself when
// every one is full: the simulation is then ahead of the analysis, and waiting would idle a core.
// The choice depends on when results come back, so which process analyses a cycle varies from
// run to run; the records do not (each configuration is solved whole on one process).
#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

namespace cytoquake::app {

class AnalysisQueue {
 public:
  /// processes: P (>= 1); capacity: configurations in flight per analysis process (>= 1).
  AnalysisQueue(int processes, int capacity)
      : in_flight_(processes > 0 ? static_cast<std::size_t>(processes) : 0, 0), capacity_(capacity) {
    if (processes < 1) throw std::invalid_argument("AnalysisQueue: processes must be >= 1");
    if (capacity < 1) throw std::invalid_argument("AnalysisQueue: capacity must be >= 1");
  }

  /// The process for the next configuration (0: this one), booked as in flight there.
  int dispatch() {
    const int workers = static_cast<int>(in_flight_.size()) - 1;
    for (int k = 0; k < workers; ++k) {
      const int candidate = 1 + (next_ + k) % workers;
      if (in_flight_[static_cast<std::size_t>(candidate)] < capacity_) {
        ++in_flight_[static_cast<std::size_t>(candidate)];
        next_ = candidate % workers;  // the one after it next time
        return candidate;
      }
    }
    return 0;
  }
  /// A result came back from `process` (>= 1).
  void returned(int process) {
    if (process < 1 || process >= static_cast<int>(in_flight_.size()) || in_flight_[static_cast<std::size_t>(process)] == 0)
      throw std::logic_error("AnalysisQueue: a result from process " + std::to_string(process) + " with nothing in flight");
    --in_flight_[static_cast<std::size_t>(process)];
  }
  int in_flight(int process) const { return in_flight_.at(static_cast<std::size_t>(process)); }

 private:
  std::vector<int> in_flight_;  // by process; [0] unused
  int capacity_;
  int next_ = 0;  // round robin offset: process 1 first
};

}  // namespace cytoquake::app
