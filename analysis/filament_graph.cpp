#include "analysis/filament_graph.hpp"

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

struct RealVector {
  igraph_vector_t v;
  explicit RealVector(igraph_integer_t n) { check(igraph_vector_init(&v, n), "igraph_vector_init"); }
  ~RealVector() { igraph_vector_destroy(&v); }
  RealVector(const RealVector&) = delete;
  RealVector& operator=(const RealVector&) = delete;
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

double mean_node_connectivity(const FilamentGraph& fg) {
  const std::size_t n = fg.nodes;
  if (n < 2) return std::numeric_limits<double>::quiet_NaN();
  Graph g, tree;
  build(fg, g);
  RealVector flows(0);
  check(igraph_gomory_hu_tree(&g.g, &tree.g, &flows.v, nullptr), "igraph_gomory_hu_tree");
  tree.made = true;
  // Sum over pairs of the least flow on their tree path: join the tree's edges from the
  // largest flow down; an edge joining parts of sizes a and b is the least on the paths of
  // exactly a b pairs.
  struct Edge {
    std::size_t a, b;
    double flow;
  };
  std::vector<Edge> edges;
  for (igraph_integer_t i = 0; i < igraph_ecount(&tree.g); ++i) {
    igraph_integer_t a = 0, b = 0;
    check(igraph_edge(&tree.g, i, &a, &b), "igraph_edge");
    edges.push_back({static_cast<std::size_t>(a), static_cast<std::size_t>(b), VECTOR(flows.v)[i]});
  }
  std::stable_sort(edges.begin(), edges.end(), [](const Edge& x, const Edge& y) { return x.flow > y.flow; });
  std::vector<std::size_t> parent(n), size(n, 1);
  std::iota(parent.begin(), parent.end(), std::size_t{0});
  auto find = [&](std::size_t a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
  };
  double sum = 0.0;
  for (const auto& e : edges) {
    const std::size_t ra = find(e.a), rb = find(e.b);
    if (ra == rb) throw std::runtime_error("igraph_gomory_hu_tree returned a graph that is not a tree");
    sum += e.flow * static_cast<double>(size[ra]) * static_cast<double>(size[rb]);
    if (size[ra] < size[rb]) parent[ra] = rb, size[rb] += size[ra];
    else parent[rb] = ra, size[ra] += size[rb];
  }
  const double pairs = 0.5 * static_cast<double>(n) * static_cast<double>(n - 1);
  return sum / pairs;
}

}  // namespace cytoquake::analysis
