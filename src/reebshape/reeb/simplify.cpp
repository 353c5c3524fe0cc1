// Persistence / area simplification of an augmented Reeb graph by leaf pruning, in the manner of
// Carr, Snoeyink and van de Panne (2004, "Simplifying flexible isosurfaces using local geometric
// measures") for contour trees: a leaf arc is pruned when its saddle keeps another arc on the
// leaf's side; the saddle, if left with one arc below and one above, is merged away. Departure:
// on a Reeb graph we also cancel two-arc loops on request (the smaller arc is absorbed).
#include "reebshape/reeb/simplify.hpp"

#include <algorithm>
#include <queue>

#include "reebshape/common/error.hpp"
#include "reebshape/mesh/union_find.hpp"
#include "reebshape/reeb/graph_build.hpp"

namespace reebshape {

namespace {

struct WorkGraph {
  std::vector<std::vector<std::uint32_t>> down, up;  // per node: arcs below / above
  std::vector<ReebArc> arcs;
  std::vector<char> arc_alive, node_alive;
  std::vector<double> area;
  std::vector<std::uint32_t> forward;        // per arc: the arc it was absorbed into (itself if alive)
  std::vector<std::uint32_t> node_absorbed;  // per removed node: the arc it went into

  explicit WorkGraph(const ReebGraph& graph);
  std::uint32_t find(std::uint32_t a) { return detail::find_root(forward, a); }
  static void erase(std::vector<std::uint32_t>& list, std::uint32_t a) {
    list.erase(std::find(list.begin(), list.end(), a));
  }
  void absorb(std::uint32_t from, std::uint32_t into) {
    arc_alive[from] = 0;
    forward[from] = into;
    area[into] += area[from];
    area[from] = 0;
  }
};

struct Candidate {
  double key;  // < 1: remove (persistence / tau or area / min_area, whichever is smaller)
  std::uint32_t arc;
  bool loop;
  bool operator>(const Candidate& o) const { return key > o.key || (key == o.key && arc > o.arc); }
};

WorkGraph::WorkGraph(const ReebGraph& graph) {
  const std::size_t node_count = graph.nodes.size(), arc_count = graph.arcs.size();
  down.resize(node_count);
  up.resize(node_count);
  arcs = graph.arcs;
  arc_alive.assign(arc_count, 1);
  node_alive.assign(node_count, 1);
  area = graph.arc_area;
  forward.resize(arc_count);
  for (std::uint32_t a = 0; a < arc_count; ++a) {
    forward[a] = a;
    down[graph.arcs[a].upper].push_back(a);
    up[graph.arcs[a].lower].push_back(a);
  }
  node_absorbed.assign(node_count, kInvalid);
}

// Per graph component: f range and area, the scales of the two criteria.
struct ComponentScales {
  std::vector<double> lo, hi, area;
};

ComponentScales component_scales(const ReebGraph& graph) {
  const std::size_t node_count = graph.nodes.size(), arc_count = graph.arcs.size();
  ComponentScales s{std::vector<double>(graph.component_count, 0),
                    std::vector<double>(graph.component_count, 0),
                    std::vector<double>(graph.component_count, 0)};
  std::vector<char> seen(graph.component_count, 0);
  for (std::size_t i = 0; i < node_count; ++i) {
    const std::uint32_t c = graph.node_component[i];
    const double v = graph.nodes[i].value;
    if (!seen[c]) {
      s.lo[c] = s.hi[c] = v;
      seen[c] = 1;
    }
    s.lo[c] = std::min(s.lo[c], v);
    s.hi[c] = std::max(s.hi[c], v);
  }
  for (std::uint32_t a = 0; a < arc_count; ++a) {
    s.area[graph.node_component[graph.arcs[a].lower]] += graph.arc_area[a];
  }
  return s;
}

// Removes leaf branches and (on request) two-arc loops from w, smallest key first, counting them
// in out.
void prune(const ReebGraph& graph, const ReebSimplifyParams& params, WorkGraph& w, ReebSimplification& out) {
  const std::size_t arc_count = graph.arcs.size();
  const ComponentScales scales = component_scales(graph);
  const std::vector<double>&lo = scales.lo, &hi = scales.hi, &comp_area = scales.area;
  std::vector<std::uint32_t>& node_absorbed = w.node_absorbed;

  auto zero_length = [&](std::uint32_t a) {
    return graph.nodes[w.arcs[a].lower].vertex == graph.nodes[w.arcs[a].upper].vertex;
  };
  auto key_of = [&](std::uint32_t a, double area) {
    const std::uint32_t c = graph.node_component[w.arcs[a].lower];
    const double range = hi[c] - lo[c];
    const double persistence =
        range > 0 ? (graph.nodes[w.arcs[a].upper].value - graph.nodes[w.arcs[a].lower].value) / range : 0;
    double key = 2;  // "keep"
    if (params.persistence > 0) key = std::min(key, persistence / params.persistence);
    if (params.min_area > 0 && comp_area[c] > 0) key = std::min(key, area / comp_area[c] / params.min_area);
    return key;
  };
  // A leaf arc that may be pruned: an extremum at one end, and at the other end a node that
  // keeps another arc on the same side.
  auto leaf_ok = [&](std::uint32_t a) {
    if (!w.arc_alive[a] || zero_length(a)) return false;
    const std::uint32_t l = w.arcs[a].lower, u = w.arcs[a].upper;
    const bool min_leaf = w.down[l].empty() && w.up[l].size() == 1 && w.down[u].size() >= 2;
    const bool max_leaf = w.up[u].empty() && w.down[u].size() == 1 && w.up[l].size() >= 2;
    return min_leaf || max_leaf;
  };
  // The smaller of two parallel arcs between a split and a join.
  auto loop_partner = [&](std::uint32_t a) -> std::uint32_t {
    if (!w.arc_alive[a] || zero_length(a)) return kInvalid;
    const std::uint32_t l = w.arcs[a].lower, u = w.arcs[a].upper;
    for (std::uint32_t b : w.up[l]) {
      if (b != a && w.arcs[b].upper == u && !zero_length(b)) return b;
    }
    return kInvalid;
  };
  std::priority_queue<Candidate, std::vector<Candidate>, std::greater<>> queue;
  auto consider = [&](std::uint32_t a) {
    if (leaf_ok(a)) {
      const double key = key_of(a, w.area[a]);
      if (key < 1) queue.push({key, a, false});
    }
    if (params.simplify_loops) {
      const std::uint32_t b = loop_partner(a);
      if (b != kInvalid) {
        const double key = key_of(a, std::min(w.area[a], w.area[b]));
        if (key < 1) queue.push({key, a, true});
      }
    }
  };
  for (std::uint32_t a = 0; a < arc_count; ++a) consider(a);

  // Merges away node s if it has one arc below and one above; returns the surviving arc.
  auto merge_regular = [&](std::uint32_t s) -> std::uint32_t {
    if (w.down[s].size() != 1 || w.up[s].size() != 1) return kInvalid;
    const std::uint32_t d = w.down[s][0], u = w.up[s][0];
    if (d == u) return kInvalid;
    const std::uint32_t top = w.arcs[u].upper;
    std::replace(w.down[top].begin(), w.down[top].end(), u, d);
    w.arcs[d].upper = top;
    w.absorb(u, d);
    w.down[s].clear();
    w.up[s].clear();
    w.node_alive[s] = 0;
    node_absorbed[s] = d;
    return d;
  };

  while (!queue.empty()) {
    const Candidate c = queue.top();
    queue.pop();
    if (!w.arc_alive[c.arc]) continue;
    const std::uint32_t a = c.arc, l = w.arcs[a].lower, u = w.arcs[a].upper;
    std::vector<std::uint32_t> touched;
    if (!c.loop) {
      if (!leaf_ok(a) || key_of(a, w.area[a]) != c.key) continue;
      const bool min_leaf = w.down[l].empty() && w.up[l].size() == 1;
      const std::uint32_t leaf = min_leaf ? l : u, saddle = min_leaf ? u : l;
      auto& side = min_leaf ? w.down[saddle] : w.up[saddle];
      WorkGraph::erase(side, a);
      w.up[leaf].clear();
      w.down[leaf].clear();
      w.node_alive[leaf] = 0;
      // The branch goes to the largest arc left on its side, or to the merged arc.
      std::uint32_t into = side[0];
      for (std::uint32_t b : side) {
        if (w.area[b] > w.area[into]) into = b;
      }
      const std::uint32_t merged = merge_regular(saddle);
      if (merged != kInvalid) into = merged;
      w.absorb(a, into);
      node_absorbed[leaf] = into;
      touched.push_back(into);
      ++out.removed_branches;
    } else {
      const std::uint32_t b = loop_partner(a);
      if (b == kInvalid || key_of(a, std::min(w.area[a], w.area[b])) != c.key) continue;
      const std::uint32_t small = w.area[a] <= w.area[b] ? a : b, big = small == a ? b : a;
      WorkGraph::erase(w.up[l], small);
      WorkGraph::erase(w.down[u], small);
      w.absorb(small, big);
      std::uint32_t keep = big;
      for (std::uint32_t s : {l, u}) {
        const std::uint32_t merged = merge_regular(s);
        if (merged != kInvalid) keep = merged;
      }
      touched.push_back(keep);
      ++out.removed_loops;
    }
    // New leaves or loops may have appeared around the touched arc.
    for (std::uint32_t t : touched) {
      const std::uint32_t alive = w.find(t);
      for (std::uint32_t n : {w.arcs[alive].lower, w.arcs[alive].upper}) {
        for (std::uint32_t x : w.down[n]) consider(x);
        for (std::uint32_t x : w.up[n]) consider(x);
      }
    }
  }
}

// The graph of w's live nodes and arcs, renumbered, with the augmentation carried over.
void compact(const ReebGraph& graph, const ScalarField& field, WorkGraph& w, ReebSimplification& out) {
  const std::size_t node_count = graph.nodes.size(), arc_count = graph.arcs.size();
  const std::vector<std::uint32_t>& node_absorbed = w.node_absorbed;
  ReebGraph& g = out.graph;
  std::vector<std::uint32_t> node_id(node_count, kInvalid), arc_id(arc_count, kInvalid);
  for (std::size_t i = 0; i < node_count; ++i) {
    if (w.node_alive[i]) {
      node_id[i] = static_cast<std::uint32_t>(g.nodes.size());
      g.nodes.push_back(graph.nodes[i]);
    }
  }
  for (std::uint32_t a = 0; a < arc_count; ++a) {
    if (w.arc_alive[a]) {
      arc_id[a] = static_cast<std::uint32_t>(g.arcs.size());
      g.arcs.push_back({node_id[w.arcs[a].lower], node_id[w.arcs[a].upper]});
      g.arc_area.push_back(w.area[a]);
    }
  }
  out.arc_map.resize(arc_count);
  for (std::uint32_t a = 0; a < arc_count; ++a) out.arc_map[a] = arc_id[w.find(a)];
  g.vertex_arc.assign(graph.vertex_arc.size(), kInvalid);
  g.vertex_node.assign(graph.vertex_node.size(), kInvalid);
  for (std::size_t v = 0; v < graph.vertex_arc.size(); ++v) {
    if (graph.vertex_arc[v] != kInvalid) {
      g.vertex_arc[v] = out.arc_map[graph.vertex_arc[v]];
    } else if (graph.vertex_node[v] != kInvalid) {
      const std::uint32_t n = graph.vertex_node[v];
      if (w.node_alive[n]) {
        g.vertex_node[v] = node_id[n];
      } else {
        g.vertex_arc[v] = out.arc_map[node_absorbed[n]];
      }
    }
  }
  // A vertex whose first node was merged but whose chain (an unfolded multi-saddle) still has
  // a node keeps that node.
  for (std::size_t i = 0; i < node_count; ++i) {
    if (w.node_alive[i] && g.vertex_node[graph.nodes[i].vertex] == kInvalid) {
      g.vertex_node[graph.nodes[i].vertex] = node_id[i];
      g.vertex_arc[graph.nodes[i].vertex] = kInvalid;
    }
  }
  g.face_arc.resize(graph.face_arc.size());
  for (std::size_t f = 0; f < graph.face_arc.size(); ++f) {
    g.face_arc[f] = graph.face_arc[f] == kInvalid ? kInvalid : out.arc_map[graph.face_arc[f]];
  }
  detail::finish_reeb_graph(g, field);
}

}  // namespace

ReebSimplification simplify_reeb_graph(const ReebGraph& graph, const ScalarField& field,
                                       const ReebSimplifyParams& params) {
  if (!(params.persistence >= 0) || !(params.min_area >= 0)) {
    throw InputError("simplification thresholds must be non-negative numbers");
  }
  WorkGraph w(graph);
  ReebSimplification out;
  prune(graph, params, w, out);
  compact(graph, field, w, out);
  return out;
}

}  // namespace reebshape
