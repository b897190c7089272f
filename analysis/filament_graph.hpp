#pragma once
// The filament graph of a network: a node per filament, an edge between two filaments joined
// by at least `edge_threshold` elements (alpha-actinin linkers, and motors when asked). The
// reference study's connectivity paragraph uses linkers only with a threshold of 1; the
// largest cross-linked cluster (network_structure.hpp) counts motors too (both couple
// filaments mechanically). Graph algorithms are igraph's but for the unit-capacity flows of the
// mean node connectivity (unit_capacity_flow.hpp).
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "sim/core/network.hpp"

namespace cytoquake::analysis {

struct FilamentGraphOptions {
  std::size_t edge_threshold = 1;  ///< elements joining two filaments for an edge (>= 1)
  bool count_motors = false;       ///< motors join filaments too (linkers always do)
};

/// A simple undirected graph on the network's filaments (node k = filament k), with every
/// filament pair joined by at least `edge_threshold` counted elements as one edge (a < b).
/// Elements with both ends on one filament join nothing. Throws std::invalid_argument for
/// edge_threshold 0.
struct FilamentGraph {
  std::size_t nodes = 0;
  std::vector<std::pair<std::size_t, std::size_t>> edges;  ///< sorted, a < b
};

FilamentGraph filament_graph(const sim::Network& net, const FilamentGraphOptions& options = {});

/// Connected components: the component index of every node (0, 1, ... in the order of each
/// component's lowest node) and their number (igraph_connected_components).
struct Components {
  std::vector<std::size_t> membership;
  std::size_t count = 0;
  std::size_t largest = 0;        ///< nodes of the largest component (0 for an empty graph)
  std::size_t largest_index = 0;  ///< its index (the lowest among equally large ones)
};

Components connected_components(const FilamentGraph& g);

/// The study's mean node connectivity: the average over all unordered node pairs of their
/// local edge connectivity (the least number of edges whose removal disconnects the pair;
/// unit-capacity max-flow), pairs in different components counting 0. Nodes outside a
/// component's 2-core have connectivity 1 to every other node of their component; the pairs
/// of each core come from Gusfield's equivalent flow tree (k - 1 unit-capacity max-flows for k
/// core nodes, unit_capacity_flow.hpp; a pair's connectivity is the least flow on its tree
/// path). NaN for fewer than 2 nodes.
double mean_node_connectivity(const FilamentGraph& g);
/// The same with the graph's components already computed (connected_components(g)).
double mean_node_connectivity(const FilamentGraph& g, const Components& components);

}  // namespace cytoquake::analysis
