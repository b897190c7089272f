// The filament graph against graphs with known answers: components, and the mean node
// connectivity (all-pairs local edge connectivity through a Gomory-Hu tree) of a path, a
// cycle, a complete graph, two cliques joined by one edge and a disconnected graph, checked
// against the closed forms, a brute-force minimum cut and igraph's own Gomory-Hu tree of the
// whole graph.
#include <gtest/gtest.h>
#include <igraph.h>

#include <cmath>
#include <random>

#include "analysis/filament_graph.hpp"
#include "support/networks.hpp"

using namespace cytoquake::analysis;
using cytoquake::sim::Linker;
using cytoquake::sim::Motor;

namespace {

FilamentGraph graph(std::size_t n, std::vector<std::pair<std::size_t, std::size_t>> e) { return {n, std::move(e)}; }

FilamentGraph complete(std::size_t n) {
  FilamentGraph g{n, {}};
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = a + 1; b < n; ++b) g.edges.push_back({a, b});
  return g;
}

// Local edge connectivity by brute force: the least number of edges whose removal separates
// a and b, over every subset of edges (small graphs only).
std::size_t brute_connectivity(const FilamentGraph& g, std::size_t a, std::size_t b) {
  const std::size_t m = g.edges.size();
  std::size_t best = m;
  for (std::uint64_t mask = 0; mask < (std::uint64_t{1} << m); ++mask) {
    const auto removed = static_cast<std::size_t>(__builtin_popcountll(mask));
    if (removed >= best) continue;
    std::vector<std::size_t> parent(g.nodes);
    for (std::size_t i = 0; i < g.nodes; ++i) parent[i] = i;
    auto find = [&](std::size_t x) {
      while (parent[x] != x) x = parent[x];
      return x;
    };
    for (std::size_t e = 0; e < m; ++e)
      if (!(mask >> e & 1)) parent[find(g.edges[e].first)] = find(g.edges[e].second);
    if (find(a) != find(b)) best = removed;
  }
  return best;
}

}  // namespace

TEST(FilamentGraph, EdgesNeedTheThresholdOfLinkersAndMotorsOnlyWhenAsked) {
  cytoquake::sim::Network net = cqtest::cubic_box(1000.0);
  for (int f = 0; f < 4; ++f)
    net.filaments.push_back(cqtest::straight_filament({100.0 + 50.0 * f, 100, 100}, {0, 1, 0}, 2));
  net.linkers.push_back(Linker{{0, 0, 0.5}, {1, 0, 0.5}, 35.0});
  net.linkers.push_back(Linker{{1, 1, 0.5}, {0, 1, 0.5}, 35.0});  // a second 0-1 linker
  net.linkers.push_back(Linker{{1, 0, 0.2}, {2, 0, 0.5}, 35.0});
  net.linkers.push_back(Linker{{3, 0, 0.2}, {3, 1, 0.5}, 35.0});  // both ends on filament 3
  net.motors.push_back(Motor{{2, 0, 0.5}, {3, 1, 0.5}, 200.0, 20, 3.0});
  EXPECT_EQ(filament_graph(net).edges, (std::vector<std::pair<std::size_t, std::size_t>>{{0, 1}, {1, 2}}));
  EXPECT_EQ(filament_graph(net, {.edge_threshold = 2}).edges, (std::vector<std::pair<std::size_t, std::size_t>>{{0, 1}}));
  EXPECT_EQ(filament_graph(net, {.edge_threshold = 1, .count_motors = true}).edges,
            (std::vector<std::pair<std::size_t, std::size_t>>{{0, 1}, {1, 2}, {2, 3}}));
  EXPECT_THROW(filament_graph(net, {.edge_threshold = 0}), std::invalid_argument);
  const Components c = connected_components(filament_graph(net));
  EXPECT_EQ(c.count, 2u);
  EXPECT_EQ(c.largest, 3u);
  EXPECT_EQ(c.membership, (std::vector<std::size_t>{0, 0, 0, 1}));
  EXPECT_EQ(connected_components(FilamentGraph{}).count, 0u);
}

TEST(FilamentGraph, MeanNodeConnectivityOfKnownGraphs) {
  // A path: every pair 1. A cycle: every pair 2. K_n: every pair n - 1.
  EXPECT_DOUBLE_EQ(mean_node_connectivity(graph(5, {{0, 1}, {1, 2}, {2, 3}, {3, 4}})), 1.0);
  EXPECT_DOUBLE_EQ(mean_node_connectivity(graph(6, {{0, 1}, {1, 2}, {2, 3}, {3, 4}, {4, 5}, {0, 5}})), 2.0);
  EXPECT_DOUBLE_EQ(mean_node_connectivity(complete(7)), 6.0);
  // Two K_4 joined by one edge: pairs within a clique 3 (12 pairs), across 1 (16 pairs).
  FilamentGraph two{8, {}};
  for (std::size_t off : {0u, 4u})
    for (std::size_t a = 0; a < 4; ++a)
      for (std::size_t b = a + 1; b < 4; ++b) two.edges.push_back({off + a, off + b});
  two.edges.push_back({3, 4});
  EXPECT_DOUBLE_EQ(mean_node_connectivity(two), (12.0 * 3.0 + 16.0 * 1.0) / 28.0);
  // Disconnected: a triangle and an isolated pair; cross pairs count 0: (3 * 2 + 1 * 1) / 10.
  EXPECT_DOUBLE_EQ(mean_node_connectivity(graph(5, {{0, 1}, {1, 2}, {0, 2}, {3, 4}})), 7.0 / 10.0);
  EXPECT_DOUBLE_EQ(mean_node_connectivity(graph(3, {})), 0.0);
  EXPECT_TRUE(std::isnan(mean_node_connectivity(graph(1, {}))));
  EXPECT_TRUE(std::isnan(mean_node_connectivity(graph(0, {}))));
}

TEST(FilamentGraph, MeanNodeConnectivityEqualsBruteForceOnRandomGraphs) {
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 6; ++trial) {
    SCOPED_TRACE(trial);
    FilamentGraph g{7, {}};
    std::bernoulli_distribution keep(0.45);
    for (std::size_t a = 0; a < g.nodes; ++a)
      for (std::size_t b = a + 1; b < g.nodes; ++b)
        if (keep(rng) && g.edges.size() < 14) g.edges.push_back({a, b});
    double sum = 0.0;
    for (std::size_t a = 0; a < g.nodes; ++a)
      for (std::size_t b = a + 1; b < g.nodes; ++b) sum += static_cast<double>(brute_connectivity(g, a, b));
    EXPECT_NEAR(mean_node_connectivity(g), sum / 21.0, 1e-12);
  }
}

TEST(FilamentGraph, MeanNodeConnectivityEqualsIgraphsGomoryHuTreeOfTheWholeGraph) {
  // Graphs like the simulator's linker graphs: 60 nodes, components, pendant trees, cores.
  std::mt19937_64 rng(5);
  for (const double p : {0.02, 0.04, 0.08, 0.2}) {
    SCOPED_TRACE(p);
    FilamentGraph g{60, {}};
    std::bernoulli_distribution keep(p);
    for (std::size_t a = 0; a < g.nodes; ++a)
      for (std::size_t b = a + 1; b < g.nodes; ++b)
        if (keep(rng)) g.edges.push_back({a, b});
    igraph_vector_int_t e;
    igraph_vector_int_init(&e, static_cast<igraph_integer_t>(2 * g.edges.size()));
    for (std::size_t i = 0; i < g.edges.size(); ++i) {
      VECTOR(e)[2 * i] = static_cast<igraph_integer_t>(g.edges[i].first);
      VECTOR(e)[2 * i + 1] = static_cast<igraph_integer_t>(g.edges[i].second);
    }
    igraph_t ig, tree;
    igraph_create(&ig, &e, 60, IGRAPH_UNDIRECTED);
    igraph_vector_t flows;
    igraph_vector_init(&flows, 0);
    ASSERT_EQ(igraph_gomory_hu_tree(&ig, &tree, &flows, nullptr), IGRAPH_SUCCESS);
    // All pairs from the tree by a search from every node (the least flow on each path).
    std::vector<std::vector<std::pair<std::size_t, double>>> adj(60);
    for (igraph_integer_t i = 0; i < igraph_ecount(&tree); ++i) {
      igraph_integer_t a, b;
      igraph_edge(&tree, i, &a, &b);
      adj[static_cast<std::size_t>(a)].push_back({static_cast<std::size_t>(b), VECTOR(flows)[i]});
      adj[static_cast<std::size_t>(b)].push_back({static_cast<std::size_t>(a), VECTOR(flows)[i]});
    }
    double sum = 0.0;
    for (std::size_t s = 0; s < 60; ++s) {
      std::vector<double> least(60, -1.0);
      std::vector<std::size_t> stack{s};
      least[s] = 1e300;
      while (!stack.empty()) {
        const std::size_t v = stack.back();
        stack.pop_back();
        for (const auto& [w, f] : adj[v])
          if (least[w] < 0) least[w] = std::min(least[v], f), stack.push_back(w);
      }
      for (std::size_t t = s + 1; t < 60; ++t) sum += least[t];
    }
    igraph_vector_destroy(&flows);
    igraph_destroy(&tree);
    igraph_destroy(&ig);
    igraph_vector_int_destroy(&e);
    EXPECT_NEAR(mean_node_connectivity(g), sum / (60.0 * 59.0 / 2.0), 1e-12);
  }
}
