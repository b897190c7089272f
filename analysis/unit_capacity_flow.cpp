#include "analysis/unit_capacity_flow.hpp"

#include <stdexcept>
#include <string>

namespace cytoquake::analysis {

UnitCapacityFlow::UnitCapacityFlow(std::size_t n, const std::vector<std::pair<std::size_t, std::size_t>>& edges)
    : first_(n + 1, 0), via_(n, -1) {
  for (const auto& [a, b] : edges) {
    if (a >= n || b >= n || a == b)
      throw std::invalid_argument("UnitCapacityFlow: edge (" + std::to_string(a) + ", " + std::to_string(b) +
                                  ") is a loop or has a node outside 0.." + std::to_string(n) + "-1");
    ++first_[a + 1], ++first_[b + 1];
  }
  for (std::size_t v = 0; v < n; ++v) first_[v + 1] += first_[v];
  head_.resize(first_[n]);
  reverse_.resize(first_[n]);
  std::vector<std::uint32_t> next(first_.begin(), first_.end() - 1);
  for (const auto& [a, b] : edges) {
    const std::uint32_t ab = next[a]++, ba = next[b]++;
    head_[ab] = static_cast<std::uint32_t>(b), head_[ba] = static_cast<std::uint32_t>(a);
    reverse_[ab] = ba, reverse_[ba] = ab;
  }
  queue_.reserve(n);
}

std::size_t UnitCapacityFlow::max_flow(std::size_t s, std::size_t t, std::vector<char>& source_side) {
  const std::size_t n = via_.size();
  if (s >= n || t >= n || s == t)
    throw std::invalid_argument("UnitCapacityFlow::max_flow: need two distinct nodes of 0.." + std::to_string(n) + "-1");
  residual_.assign(head_.size(), 1);
  std::size_t flow = 0;
  for (;;) {
    std::fill(via_.begin(), via_.end(), -1);
    via_[s] = static_cast<std::int64_t>(head_.size());  // reached, by no arc
    queue_.assign(1, static_cast<std::uint32_t>(s));
    bool found = false;
    for (std::size_t q = 0; q < queue_.size() && !found; ++q) {
      const std::uint32_t v = queue_[q];
      for (std::uint32_t k = first_[v]; k < first_[v + 1]; ++k) {
        const std::uint32_t w = head_[k];
        if (residual_[k] == 0 || via_[w] >= 0) continue;
        via_[w] = k;
        if (w == t) {
          found = true;
          break;
        }
        queue_.push_back(w);
      }
    }
    if (!found) break;
    for (std::size_t w = t; w != s;) {  // one unit along the path found
      const auto k = static_cast<std::uint32_t>(via_[w]);
      --residual_[k];
      ++residual_[reverse_[k]];
      w = head_[reverse_[k]];
    }
    ++flow;
  }
  source_side.assign(n, 0);
  for (const std::uint32_t v : queue_) source_side[v] = 1;  // the last search reached exactly these
  return flow;
}

}  // namespace cytoquake::analysis
