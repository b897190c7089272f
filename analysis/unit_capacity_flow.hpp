#pragma once
// Maximum flow between two nodes of an undirected simple graph whose edges all have capacity 1
// (the local edge connectivity of the two nodes, by Menger's theorem), with the source side of
// a minimum cut. Made for Gusfield's flow tree (filament_graph.cpp), which asks for n - 1
// flows on one small graph: the graph is laid out once and each flow costs a few breadth-first
// searches over its arcs (one per unit of flow, plus the last, which finds the cut), where
// igraph's general max-flow set up its own structures again for every call (docs/performance.md,
// "The per-cycle observables").
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace cytoquake::analysis {

class UnitCapacityFlow {
 public:
  /// nodes 0 .. n-1; edges as unordered pairs of distinct nodes, each at most once. Throws
  /// std::invalid_argument for a node out of range or a loop.
  UnitCapacityFlow(std::size_t n, const std::vector<std::pair<std::size_t, std::size_t>>& edges);

  /// The flow value from s to t (s != t), and in source_side (resized to n) 1 for the nodes on
  /// s's side of a minimum cut: those reachable from s in the residual graph of the maximum flow.
  std::size_t max_flow(std::size_t s, std::size_t t, std::vector<char>& source_side);

 private:
  // Arcs in CSR order by tail; each edge gives two arcs, arc k's reverse is reverse_[k].
  std::vector<std::uint32_t> first_, head_, reverse_;
  std::vector<std::uint8_t> residual_;  // 0, 1 or 2 (an edge carries at most one unit either way)
  std::vector<std::int64_t> via_;       // BFS: the arc that reached each node, -1 if none
  std::vector<std::uint32_t> queue_;
};

}  // namespace cytoquake::analysis
