#include "sim/chemistry/indexed_priority_queue.hpp"

#include <stdexcept>
#include <utility>

namespace cytoquake::sim {

void IndexedPriorityQueue::resize(std::size_t n) {
  if (n < time_.size()) {
    // Remove the highest ids: give them the largest time, sift to the bottom, then drop.
    for (std::size_t id = n; id < time_.size(); ++id) set(id, kNever);
    std::vector<double> t(time_.begin(), time_.begin() + static_cast<std::ptrdiff_t>(n));
    time_.clear();
    heap_.clear();
    pos_.clear();
    for (std::size_t id = 0; id < t.size(); ++id) {
      time_.push_back(kNever);
      heap_.push_back(id);
      pos_.push_back(id);
    }
    for (std::size_t id = 0; id < t.size(); ++id) set(id, t[id]);
    return;
  }
  for (std::size_t id = time_.size(); id < n; ++id) {
    time_.push_back(kNever);
    pos_.push_back(heap_.size());
    heap_.push_back(id);  // kNever at the end of the heap keeps the heap property
  }
}

void IndexedPriorityQueue::set(std::size_t id, double t) {
  if (id >= time_.size()) throw std::out_of_range("IndexedPriorityQueue::set: id out of range");
  const double old = time_[id];
  time_[id] = t;
  if (t < old)
    sift_up(pos_[id]);
  else if (t > old)
    sift_down(pos_[id]);
}

void IndexedPriorityQueue::swap_nodes(std::size_t a, std::size_t b) {
  std::swap(heap_[a], heap_[b]);
  pos_[heap_[a]] = a;
  pos_[heap_[b]] = b;
}

void IndexedPriorityQueue::sift_up(std::size_t p) {
  while (p > 0) {
    const std::size_t parent = (p - 1) / 2;
    if (!(time_[heap_[p]] < time_[heap_[parent]])) break;
    swap_nodes(p, parent);
    p = parent;
  }
}

void IndexedPriorityQueue::sift_down(std::size_t p) {
  const std::size_t n = heap_.size();
  for (;;) {
    const std::size_t l = 2 * p + 1, r = l + 1;
    std::size_t m = p;
    if (l < n && time_[heap_[l]] < time_[heap_[m]]) m = l;
    if (r < n && time_[heap_[r]] < time_[heap_[m]]) m = r;
    if (m == p) break;
    swap_nodes(p, m);
    p = m;
  }
}

}  // namespace cytoquake::sim
