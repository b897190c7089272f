#include "analysis/filament_graph.hpp"

#include "analysis/unit_capacity_flow.hpp"

#include <igraph.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <numeric>
#include <stdexcept>
#include <string>

namespace cytoquake::analysis {

namespace {

// igraph aborts the process on an error by default; here an error becomes an exception at
// the call that failed (the handler is set once, before the first igraph call of this file).
void check(igraph_error_t rc, const char* what) {
  if (rc != IGRAPH_SUCCESS)
    throw std::runtime_error(std::string("igraph: ") + what + " failed: " + igraph_strerror(rc));
}

struct IgraphErrorsReturned {
  IgraphErrorsReturned() { igraph_set_error_handler(igraph_error_handler_ignore); }
};

void ensure_error_handler() { static const IgraphErrorsReturned once; }

// Owners of igraph objects, destroyed whatever happens.
struct IntVector {
  igraph_vector_int_t v;
  explicit IntVector(igraph_integer_t n) { check(igraph_vector_int_init(&v, n), "igraph_vector_int_init"); }
  ~IntVector() { igraph_vector_int_destroy(&v); }
  IntVector(const IntVector&) = delete;
  IntVector& operator=(const IntVector&) = delete;
};

struct Graph {
  igraph_t g;
  bool made = false;
  Graph() = default;
  ~Graph() {
    if (made) igraph_destroy(&g);
  }
  Graph(const Graph&) = delete;
  Graph& operator=(const Graph&) = delete;
};

void build(const FilamentGraph& fg, Graph& out) {
  ensure_error_handler();
  IntVector e(static_cast<igraph_integer_t>(2 * fg.edges.size()));
  for (std::size_t i = 0; i < fg.edges.size(); ++i) {
    VECTOR(e.v)[2 * i] = static_cast<igraph_integer_t>(fg.edges[i].first);
    VECTOR(e.v)[2 * i + 1] = static_cast<igraph_integer_t>(fg.edges[i].second);
  }
  check(igraph_create(&out.g, &e.v, static_cast<igraph_integer_t>(fg.nodes), IGRAPH_UNDIRECTED), "igraph_create");
  out.made = true;
}

}  // namespace

FilamentGraph filament_graph(const sim::Network& net, const FilamentGraphOptions& options) {
  if (options.edge_threshold == 0) throw std::invalid_argument("filament graph: edge_threshold must be >= 1");
  std::map<std::pair<std::size_t, std::size_t>, std::size_t> joins;
  auto join = [&](const sim::BindingSite& a, const sim::BindingSite& b) {
    if (a.filament == b.filament) return;
    ++joins[std::minmax(a.filament, b.filament)];
  };
  for (const auto& l : net.linkers) join(l.a, l.b);
  if (options.count_motors)
    for (const auto& m : net.motors) join(m.a, m.b);
  FilamentGraph g;
  g.nodes = net.filaments.size();
  for (const auto& [pair, n] : joins)
    if (n >= options.edge_threshold) g.edges.push_back(pair);
  return g;
}

Components connected_components(const FilamentGraph& fg) {
  Components c;
  c.membership.assign(fg.nodes, 0);
  if (fg.nodes == 0) return c;
  Graph g;
  build(fg, g);
  IntVector membership(0), sizes(0);
  igraph_integer_t count = 0;
  check(igraph_connected_components(&g.g, &membership.v, &sizes.v, &count, IGRAPH_WEAK),
        "igraph_connected_components");
  c.count = static_cast<std::size_t>(count);
  for (std::size_t k = 0; k < fg.nodes; ++k)
    c.membership[k] = static_cast<std::size_t>(VECTOR(membership.v)[static_cast<igraph_integer_t>(k)]);
  for (std::size_t k = 0; k < c.count; ++k) {
    const auto s = static_cast<std::size_t>(VECTOR(sizes.v)[static_cast<igraph_integer_t>(k)]);
    if (s > c.largest) c.largest = s, c.largest_index = k;
  }
  return c;
}

namespace {

// Sum over the pairs of a tree's nodes of the least weight on their path: join the tree's
// edges from the largest weight down; an edge joining parts of sizes a and b is the least on
// the paths of exactly a b pairs.
struct TreeEdge {
  std::size_t a, b;
  double weight;
};

double sum_of_path_minima(std::size_t n, std::vector<TreeEdge> edges) {
  std::stable_sort(edges.begin(), edges.end(), [](const TreeEdge& x, const TreeEdge& y) { return x.weight > y.weight; });
  std::vector<std::size_t> parent(n), size(n, 1);
  std::iota(parent.begin(), parent.end(), std::size_t{0});
  auto find = [&](std::size_t a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
  };
  double sum = 0.0;
  for (const auto& e : edges) {
    const std::size_t ra = find(e.a), rb = find(e.b);
    if (ra == rb) throw std::logic_error("mean node connectivity: the flow tree has a cycle");
    sum += e.weight * static_cast<double>(size[ra]) * static_cast<double>(size[rb]);
    if (size[ra] < size[rb]) parent[ra] = rb, size[rb] += size[ra];
    else parent[rb] = ra, size[ra] += size[rb];
  }
  return sum;
}

// Sum of the local edge connectivities of all pairs of a connected 2-edge-core's nodes
// (0 .. n-1, edges a < b): Gusfield's equivalent flow tree, n - 1 minimum cuts of the
// unit-capacity flow (unit_capacity_flow.hpp). Any minimum cut gives a valid tree, and every
// tree gives the same connectivities, so the sum does not depend on which cut a flow returns.
double core_connectivity_sum(std::size_t n, const std::vector<std::pair<std::size_t, std::size_t>>& edges) {
  UnitCapacityFlow flows(n, edges);
  std::vector<std::size_t> p(n, 0);
  std::vector<TreeEdge> tree;
  std::vector<char> in_side;
  for (std::size_t s = 1; s < n; ++s) {
    const std::size_t t = p[s];
    const std::size_t flow = flows.max_flow(s, t, in_side);
    tree.push_back({s, t, static_cast<double>(flow)});
    for (std::size_t i = s + 1; i < n; ++i)
      if (in_side[i] && p[i] == t) p[i] = s;
  }
  return sum_of_path_minima(n, std::move(tree));
}

}  // namespace

double mean_node_connectivity(const FilamentGraph& fg) {
  return mean_node_connectivity(fg, connected_components(fg));
}

double mean_node_connectivity(const FilamentGraph& fg, const Components& comp) {
  const std::size_t n = fg.nodes;
  if (n < 2) return std::numeric_limits<double>::quiet_NaN();
  // Pairs in different components count 0. Within a component, a node outside its 2-core
  // (in a tree hanging off the core, or in a tree component) is cut off from every other node
  // by one bridge, so each of its pairs has connectivity 1; the core's pairs keep their
  // connectivity (the hanging trees hold no second path). Only the cores need max-flows.
  Graph g;
  build(fg, g);
  IntVector coreness(0);
  check(igraph_coreness(&g.g, &coreness.v, IGRAPH_ALL), "igraph_coreness");
  if (comp.membership.size() != n) throw std::invalid_argument("mean node connectivity: components of another graph");
  std::vector<double> component_nodes(comp.count, 0.0);
  std::vector<std::vector<std::size_t>> core(comp.count);
  std::vector<std::size_t> local(n, 0);
  for (std::size_t v = 0; v < n; ++v) {
    component_nodes[comp.membership[v]] += 1.0;
    if (VECTOR(coreness.v)[static_cast<igraph_integer_t>(v)] >= 2) {
      local[v] = core[comp.membership[v]].size();
      core[comp.membership[v]].push_back(v);
    }
  }
  std::vector<std::vector<std::pair<std::size_t, std::size_t>>> core_edges(comp.count);
  for (const auto& [a, b] : fg.edges)
    if (VECTOR(coreness.v)[static_cast<igraph_integer_t>(a)] >= 2 && VECTOR(coreness.v)[static_cast<igraph_integer_t>(b)] >= 2)
      core_edges[comp.membership[a]].push_back({local[a], local[b]});
  double sum = 0.0;
  for (std::size_t c = 0; c < comp.count; ++c) {
    const double nc = component_nodes[c], kc = static_cast<double>(core[c].size());
    sum += 0.5 * nc * (nc - 1.0) - 0.5 * kc * (kc - 1.0);
    if (core[c].size() >= 2) sum += core_connectivity_sum(core[c].size(), core_edges[c]);
  }
  return sum / (0.5 * static_cast<double>(n) * static_cast<double>(n - 1));
}

}  // namespace cytoquake::analysis
