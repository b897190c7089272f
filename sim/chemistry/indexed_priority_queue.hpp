#pragma once
// A binary min-heap of (time, id) with an index from id to heap position, so that the time
// of any entry can be changed in O(log n) (Gibson & Bruck's indexed priority queue).
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

namespace cytoquake::sim {

class IndexedPriorityQueue {
 public:
  static constexpr double kNever = std::numeric_limits<double>::infinity();

  /// Grows or shrinks to ids 0..n-1; new entries have time kNever.
  void resize(std::size_t n);
  std::size_t size() const { return time_.size(); }
  void set(std::size_t id, double t);
  double time(std::size_t id) const { return time_[id]; }
  /// The id with the smallest time (ties broken by heap order, deterministically).
  std::size_t top() const { return heap_.front(); }
  double top_time() const { return heap_.empty() ? kNever : time_[heap_.front()]; }

 private:
  void sift_up(std::size_t pos);
  void sift_down(std::size_t pos);
  void swap_nodes(std::size_t a, std::size_t b);
  std::vector<double> time_;
  std::vector<std::size_t> heap_;  // heap position -> id
  std::vector<std::size_t> pos_;   // id -> heap position
};

}  // namespace cytoquake::sim
