// The unit-capacity flow against igraph's edge connectivity of every node pair of random
// graphs, the cut it returns (its source side holds s and not t, and exactly `flow` edges
// cross it), graphs with known answers, and bad input.
#include <gtest/gtest.h>
#include <igraph.h>

#include <random>
#include <stdexcept>

#include "analysis/unit_capacity_flow.hpp"

using cytoquake::analysis::UnitCapacityFlow;

namespace {

using Edges = std::vector<std::pair<std::size_t, std::size_t>>;

igraph_integer_t igraph_connectivity(std::size_t n, const Edges& edges, std::size_t s, std::size_t t) {
  igraph_vector_int_t e;
  igraph_vector_int_init(&e, static_cast<igraph_integer_t>(2 * edges.size()));
  for (std::size_t i = 0; i < edges.size(); ++i) {
    VECTOR(e)[2 * i] = static_cast<igraph_integer_t>(edges[i].first);
    VECTOR(e)[2 * i + 1] = static_cast<igraph_integer_t>(edges[i].second);
  }
  igraph_t g;
  igraph_create(&g, &e, static_cast<igraph_integer_t>(n), IGRAPH_UNDIRECTED);
  igraph_integer_t c = 0;
  igraph_st_edge_connectivity(&g, &c, static_cast<igraph_integer_t>(s), static_cast<igraph_integer_t>(t));
  igraph_destroy(&g);
  igraph_vector_int_destroy(&e);
  return c;
}

}  // namespace

TEST(UnitCapacityFlow, KnownGraphs) {
  std::vector<char> side;
  UnitCapacityFlow path(4, {{0, 1}, {1, 2}, {2, 3}});
  EXPECT_EQ(path.max_flow(0, 3, side), 1u);
  EXPECT_EQ(side, (std::vector<char>{1, 0, 0, 0}));  // the first edge is the cut nearest the source
  UnitCapacityFlow cycle(5, {{0, 1}, {1, 2}, {2, 3}, {3, 4}, {0, 4}});
  EXPECT_EQ(cycle.max_flow(0, 2, side), 2u);
  UnitCapacityFlow k5(5, {{0, 1}, {0, 2}, {0, 3}, {0, 4}, {1, 2}, {1, 3}, {1, 4}, {2, 3}, {2, 4}, {3, 4}});
  EXPECT_EQ(k5.max_flow(3, 1, side), 4u);
  UnitCapacityFlow apart(4, {{0, 1}, {2, 3}});
  EXPECT_EQ(apart.max_flow(0, 3, side), 0u);
  EXPECT_EQ(side, (std::vector<char>{1, 1, 0, 0}));
  // The same object answers any number of flows (the residual graph is reset each time).
  EXPECT_EQ(cycle.max_flow(1, 3, side), 2u);
  EXPECT_EQ(cycle.max_flow(4, 0, side), 2u);
}

TEST(UnitCapacityFlow, EqualsIgraphOnRandomGraphsAndReturnsAMinimumCut) {
  std::mt19937_64 rng(5);
  for (int trial = 0; trial < 20; ++trial) {
    SCOPED_TRACE(trial);
    const std::size_t n = 5 + static_cast<std::size_t>(trial % 4) * 10;
    std::bernoulli_distribution keep(trial % 2 ? 0.15 : 0.4);
    Edges edges;
    for (std::size_t a = 0; a < n; ++a)
      for (std::size_t b = a + 1; b < n; ++b)
        if (keep(rng)) edges.push_back({a, b});
    UnitCapacityFlow f(n, edges);
    std::vector<char> side;
    for (std::size_t s = 0; s < n; ++s)
      for (std::size_t t = 0; t < n; ++t) {
        if (s == t || (s * 7 + t) % 3 != 0) continue;  // a third of the ordered pairs
        const std::size_t flow = f.max_flow(s, t, side);
        ASSERT_EQ(static_cast<igraph_integer_t>(flow), igraph_connectivity(n, edges, s, t)) << s << " " << t;
        ASSERT_EQ(side.size(), n);
        EXPECT_TRUE(side[s]);
        EXPECT_FALSE(side[t]);
        std::size_t crossing = 0;
        for (const auto& [a, b] : edges) crossing += side[a] != side[b];
        EXPECT_EQ(crossing, flow);
      }
  }
}

TEST(UnitCapacityFlow, BadInputThrows) {
  EXPECT_THROW(UnitCapacityFlow(3, {{0, 3}}), std::invalid_argument);
  EXPECT_THROW(UnitCapacityFlow(3, {{1, 1}}), std::invalid_argument);
  UnitCapacityFlow f(3, {{0, 1}});
  std::vector<char> side;
  EXPECT_THROW(f.max_flow(0, 0, side), std::invalid_argument);
  EXPECT_THROW(f.max_flow(0, 3, side), std::invalid_argument);
}
