// Reeb graph by one sweep over the vertices in the field's total order, tracking the contours
// (components of the level set) with union-find and relabelling the smaller side at splits.
//
// Method. Between two consecutive vertex values the level set f = c is a graph whose nodes are
// the mesh edges crossing c and whose links are the faces crossing c (one segment each), so its
// components are the contours; this holds for any simplicial 2-complex, manifold or not. Only
// the vertex being swept changes it. Every crossing edge carries a contour id in a union-find:
// - at a vertex v the contours met by v's lower edges merge (union, O(α));
// - v's upper edges are grouped by the components of v's upper link; with one group the merged
//   contour goes on as one (O(deg v)); with several, an interleaved breadth-first search from
//   each group over the level-set graph finds which groups are still connected, stopping as soon
//   as at most one search is still running, so the cost is that of the smaller pieces; those get
//   fresh ids.
// This is the contour-tracking sweep of Cole-McLaughlin, Edelsbrunner, Harer, Natarajan and
// Pascucci (2003), with union-find and "relabel the smaller side" in place of their balanced
// trees of cyclic edge sequences (which need a manifold: contours of a non-manifold complex are
// not cycles). Parsa (2012) gets a deterministic O(m log m) with offline dynamic connectivity;
// we chose the simpler structure because almost every vertex is regular (no search at all) and
// a search at a saddle stops after the smaller side, measured in docs/benchmarks.md.
// Worst case: O(n log n + Σ over split-candidate vertices of the smaller sides' sizes), which is
// O(n · s) for s such vertices on adversarial inputs (a huge contour pinched many times).
//
// Unfolding. At a vertex whose level set changes in several elementary ways (a multi-saddle,
// or a contour that touches itself and goes on as one), the quotient space would hide loops. The
// Euler characteristic tells how many: the slab around the singular contour Γ through v retracts
// onto Γ, so for a surfaces its genus, i.e. the loops of a Morse perturbation, is
// h = (2 − χ(Γ) − a − k) / 2 for a contours below and k above. χ(Γ) follows from the contours'
// own Euler characteristics (kept per contour id) and v's star. We emit the chain of simple
// saddles of that perturbation on v: (a − 1) joins, h split/join pairs, (k − 1) splits.
#include "reebshape/reeb/reeb_graph.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "reebshape/common/error.hpp"
#include "reebshape/mesh/analysis.hpp"
#include "reebshape/mesh/memory.hpp"
#include "reebshape/mesh/union_find.hpp"
#include "reebshape/reeb/graph_build.hpp"

namespace reebshape {

std::string_view reeb_node_type_name(ReebNodeType type) {
  switch (type) {
    case ReebNodeType::minimum:
      return "minimum";
    case ReebNodeType::maximum:
      return "maximum";
    case ReebNodeType::join:
      return "join";
    case ReebNodeType::split:
      return "split";
    case ReebNodeType::saddle:
      return "saddle";
  }
  return "?";
}

std::string_view critical_type_name(CriticalType type) {
  switch (type) {
    case CriticalType::minimum:
      return "minimum";
    case CriticalType::maximum:
      return "maximum";
    case CriticalType::saddle:
      return "saddle";
  }
  return "?";
}

namespace {

// Union-find over contour ids, which are created during the sweep; per root, the arc the
// contour currently belongs to and the Euler characteristic of its level-set graph.
class ContourSets {
 public:
  std::uint32_t make(std::uint32_t arc, std::int64_t chi) {
    edge_.push_back(kInvalid);
    arc_.push_back(arc);
    chi_.push_back(chi);
    return sets_.add();
  }
  std::uint32_t find(std::uint32_t x) { return sets_.find(x); }
  /// Unites two roots; returns the new root (chi is summed).
  std::uint32_t unite_roots(std::uint32_t a, std::uint32_t b) {
    if (a == b) return a;
    const std::uint32_t root = sets_.unite_roots(a, b);
    chi_[root] += chi_[root == a ? b : a];
    return root;
  }
  std::uint32_t& arc(std::uint32_t root) { return arc_[root]; }
  /// An edge crossing the contour: an upper edge of the last vertex that touched it, which
  /// crosses until its upper end, itself a vertex that touches the contour.
  std::uint32_t& edge(std::uint32_t root) { return edge_[root]; }
  std::int64_t& chi(std::uint32_t root) { return chi_[root]; }

 private:
  detail::UnionFind sets_;
  std::vector<std::uint32_t> arc_, edge_;
  std::vector<std::int64_t> chi_;
};

struct Sweep {
  Sweep(const Mesh& m, const Topology& t, const ScalarField& f, ReebGraph& graph)
      : mesh(m), topo(t), field(f), g(graph) {}
  const Mesh& mesh;
  const Topology& topo;
  const ScalarField& field;
  ReebGraph& g;

  std::vector<std::uint32_t> order;  // vertex at each rank
  std::vector<std::uint32_t> label;  // per edge: contour id (valid while the edge crosses)
  std::vector<std::uint32_t> stamp;  // per edge: last vertex rank + 1 that collected it
  std::vector<std::uint32_t> local;  // per edge: index among the current vertex's upper edges
  std::vector<std::uint32_t> owner;  // per edge: search group (offset by search_base)
  std::uint32_t search_base = 0;
  std::vector<char> manifold_vertex;
  std::vector<std::array<std::uint32_t, 2>> segments;  // (vertex, bare edge), sorted
  ContourSets sets;
  Csr bucket;                           // queries answered after each rank
  std::vector<std::uint32_t> arc_root;  // per arc: its contour id while the arc is open
  std::size_t contour_query_end = 0;    // query ids below: faces and ContourQuery; above: arc levels
  std::vector<ContourSeed> seeds;

  void set_arc(std::uint32_t root, std::uint32_t arc) {
    sets.arc(root) = arc;
    if (arc_root.size() <= arc) arc_root.resize(arc + 1, kInvalid);
    arc_root[arc] = root;
  }
  void close_arc(std::uint32_t arc, std::uint32_t node) {
    g.arcs[arc].upper = node;
    if (arc < arc_root.size()) arc_root[arc] = kInvalid;
  }

  // Per-vertex scratch.
  std::vector<std::uint32_t> lower, upper, upper_parent, ids, in_arcs, out_roots;

  struct Group {
    std::vector<std::uint32_t> nodes;  // visited edges; nodes[head..] still to expand
    std::size_t head = 0;
    std::int64_t incidences = 0;  // (edge, crossing face) pairs expanded: twice the face count
  };
  std::vector<Group> groups;
  std::vector<std::uint32_t> group_parent;
  std::vector<std::vector<std::uint32_t>> group_members;
  std::vector<char> group_done;

  bool crossing(std::uint32_t e, std::uint32_t r) const {
    const std::uint32_t ra = field.rank[topo.edges[e][0]], rb = field.rank[topo.edges[e][1]];
    return std::min(ra, rb) <= r && r < std::max(ra, rb);
  }

  std::uint32_t group_find(std::uint32_t x) { return detail::find_root(group_parent, x); }
  std::uint32_t upper_find(std::uint32_t x) { return detail::find_root(upper_parent, x); }

  std::uint32_t new_node(std::uint32_t v) {
    g.nodes.push_back({v, field.values[v], ReebNodeType::minimum});
    return static_cast<std::uint32_t>(g.nodes.size() - 1);
  }
  std::uint32_t new_arc(std::uint32_t lower_node) {
    g.arcs.push_back({lower_node, kInvalid});
    return static_cast<std::uint32_t>(g.arcs.size() - 1);
  }

  // Splits the merged contour `root` at level rank r into the contours of the upper-link
  // groups; fills out_roots (root first if it survives). Interleaved searches, see the top.
  void split_contour(std::uint32_t root, std::uint32_t r, std::size_t group_count) {
    if (search_base > 0xffffffffu - static_cast<std::uint32_t>(group_count) - 1) {
      std::fill(owner.begin(), owner.end(), 0u);
      search_base = 0;
    }
    const std::uint32_t base = search_base + 1;
    search_base += static_cast<std::uint32_t>(group_count);
    groups.resize(group_count);
    group_parent.resize(group_count);
    group_members.resize(group_count);
    group_done.assign(group_count, 0);
    for (std::size_t i = 0; i < group_count; ++i) {
      groups[i].nodes.clear();
      groups[i].head = 0;
      groups[i].incidences = 0;
      group_parent[i] = static_cast<std::uint32_t>(i);
      group_members[i].assign(1, static_cast<std::uint32_t>(i));
    }
    for (std::size_t i = 0; i < upper.size(); ++i) {
      const std::uint32_t grp = local[upper[i]];  // set by the caller to the group index
      groups[grp].nodes.push_back(upper[i]);
      owner[upper[i]] = base + grp;
    }
    std::size_t alive = group_count;
    while (alive > 1) {
      for (std::uint32_t gi = 0; gi < group_count && alive > 1; ++gi) {
        if (group_parent[gi] != gi || group_done[gi]) continue;
        // One expansion step for root gi: any member with work left.
        Group* member = nullptr;
        for (std::uint32_t m : group_members[gi]) {
          if (groups[m].head < groups[m].nodes.size()) {
            member = &groups[m];
            break;
          }
        }
        if (!member) {
          group_done[gi] = 1;
          --alive;
          continue;
        }
        const std::uint32_t e = member->nodes[member->head++];
        for (std::uint32_t t : topo.edge_faces.row(e)) {
          if (!is_proper(mesh.triangles[t])) continue;
          std::uint32_t other = kInvalid;
          for (std::uint32_t s : topo.face_edges[t]) {
            if (s != e && s != kInvalid && crossing(s, r)) {
              other = s;
              break;
            }
          }
          if (other == kInvalid) continue;
          ++member->incidences;
          const std::uint32_t o = owner[other];
          if (o < base || o >= base + group_count) {
            owner[other] = base + gi;
            member->nodes.push_back(other);
          } else {
            const std::uint32_t og = group_find(o - base);
            if (og != gi) {  // two searches met: one contour
              group_parent[og] = gi;
              group_members[gi].insert(group_members[gi].end(), group_members[og].begin(),
                                       group_members[og].end());
              group_members[og].clear();
              --alive;
            }
          }
        }
      }
    }
    // Roots: at most one still running (it keeps `root`); finished ones are whole contours.
    out_roots.clear();
    std::uint32_t keeper = kInvalid;
    for (std::uint32_t gi = 0; gi < group_count; ++gi) {
      if (group_parent[gi] == gi && !group_done[gi]) keeper = gi;
    }
    if (keeper == kInvalid) {  // all finished: the last root keeps the old id
      for (std::uint32_t gi = 0; gi < group_count; ++gi) {
        if (group_parent[gi] == gi) keeper = gi;
      }
    }
    out_roots.push_back(root);
    for (std::uint32_t gi = 0; gi < group_count; ++gi) {
      if (group_parent[gi] != gi || gi == keeper) continue;
      std::int64_t nodes = 0, incidences = 0;
      for (std::uint32_t m : group_members[gi]) {
        nodes += static_cast<std::int64_t>(groups[m].nodes.size());
        incidences += groups[m].incidences;
      }
      const std::int64_t chi = nodes - incidences / 2;
      const std::uint32_t id = sets.make(kInvalid, chi);
      sets.chi(root) -= chi;
      for (std::uint32_t m : group_members[gi]) {
        for (std::uint32_t e : groups[m].nodes) label[e] = id;
      }
      out_roots.push_back(id);
    }
  }

  // The sweep's per-vertex and per-edge state, the bare edges (segments) and the empty augmentation.
  void prepare() {
    const std::size_t n = mesh.vertex_count();
    const std::size_t edge_count = topo.edges.size();
    order = detail::huge_vector<std::uint32_t>(n, 0);
    for (std::size_t v = 0; v < n; ++v) order[field.rank[v]] = static_cast<std::uint32_t>(v);
    label = detail::huge_vector<std::uint32_t>(edge_count, 0);
    stamp = detail::huge_vector<std::uint32_t>(edge_count, 0);
    local = detail::huge_vector<std::uint32_t>(edge_count, 0);
    owner = detail::huge_vector<std::uint32_t>(edge_count, 0);
    manifold_vertex = detail::huge_vector<char>(n, 1);
    for (std::uint32_t u : topo.non_manifold_vertices) manifold_vertex[u] = 0;
    // Edges of faces with a repeated id that no proper face has: segments of the complex. Their
    // points are contours of their own (level-set nodes without links).
    for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
      if (is_proper(mesh.triangles[f])) continue;
      for (std::uint32_t e : topo.face_edges[f]) {
        if (e == kInvalid) continue;
        bool bare = true;
        for (std::uint32_t t : topo.edge_faces.row(e)) bare = bare && !is_proper(mesh.triangles[t]);
        if (!bare) continue;
        for (std::uint32_t u : topo.edges[e]) {
          segments.push_back({u, e});
          manifold_vertex[u] = 0;
        }
      }
    }
    std::sort(segments.begin(), segments.end());
    segments.erase(std::unique(segments.begin(), segments.end()), segments.end());
    g.vertex_arc = detail::huge_vector<std::uint32_t>(n, kInvalid);
    g.vertex_node = detail::huge_vector<std::uint32_t>(n, kInvalid);
    g.face_arc = detail::huge_vector<std::uint32_t>(mesh.triangles.size(), kInvalid);
  }

  // Queries (face barycentres first, then the caller's), bucketed by the rank after which
  // they are answered: the contour at a value between ranks p and p + 1.
  void bucket_queries(std::span<const ContourQuery> queries, std::span<const ArcLevelQuery> arc_levels) {
    const std::size_t n = mesh.vertex_count();
    const std::size_t face_count = mesh.triangles.size();
    const std::size_t query_count = face_count + queries.size() + arc_levels.size();
    contour_query_end = face_count + queries.size();
    std::vector<double> sorted_values = detail::huge_vector<double>(n, 0.0);
    for (std::size_t r = 0; r < n; ++r) sorted_values[r] = field.values[order[r]];
    std::vector<std::uint32_t> query_rank = detail::huge_vector<std::uint32_t>(query_count, kInvalid);
    auto place = [&](std::uint32_t face, double value) -> std::uint32_t {
      const Triangle& t = mesh.triangles[face];
      if (!is_proper(t)) return kInvalid;
      const std::uint32_t lo = std::min({field.rank[t[0]], field.rank[t[1]], field.rank[t[2]]});
      const std::uint32_t hi = std::max({field.rank[t[0]], field.rank[t[1]], field.rank[t[2]]});
      const auto first = sorted_values.begin() + lo, last = sorted_values.begin() + hi + 1;
      // Clamp first, so that every value at or beyond an end of the face's range is one query.
      const auto it = std::upper_bound(first, last, std::clamp(value, *first, *(last - 1)));
      const std::int64_t p = static_cast<std::int64_t>(it - sorted_values.begin()) - 1;
      return static_cast<std::uint32_t>(std::clamp<std::int64_t>(p, lo, hi - 1));
    };
    for (std::size_t f = 0; f < face_count; ++f) {
      const Triangle& t = mesh.triangles[f];
      if (!is_proper(t)) continue;
      // The barycentre's level compared exactly with vertex values (w <= b iff 3w <= f0 + f1 + f2,
      // in long double: exact for values within a factor 2^9 of each other, which covers the
      // near-ties where rounding b to a double would move it onto a vertex value).
      const std::uint32_t lo = std::min({field.rank[t[0]], field.rank[t[1]], field.rank[t[2]]});
      const std::uint32_t hi = std::max({field.rank[t[0]], field.rank[t[1]], field.rank[t[2]]});
      std::array<double, 3> x{field.values[t[0]], field.values[t[1]], field.values[t[2]]};
      std::sort(x.begin(), x.end());  // the same sum whatever the face's vertex order
      const long double total =
          static_cast<long double>(x[0]) + static_cast<long double>(x[1]) + static_cast<long double>(x[2]);
      const auto first = sorted_values.begin() + lo, last = sorted_values.begin() + hi + 1;
      const auto it = std::partition_point(first, last, [&](double w) { return 3.0L * w <= total; });
      const std::int64_t p = static_cast<std::int64_t>(it - sorted_values.begin()) - 1;
      query_rank[f] = static_cast<std::uint32_t>(std::clamp<std::int64_t>(p, lo, hi - 1));
    }
    for (std::size_t q = 0; q < queries.size(); ++q) {
      if (queries[q].face >= face_count) throw Error("contour query on a face that does not exist");
      if (!std::isfinite(queries[q].value)) throw Error("contour query at a non-finite value");
      query_rank[face_count + q] = place(queries[q].face, queries[q].value);
    }
    for (std::size_t q = 0; q < arc_levels.size(); ++q) {
      if (!std::isfinite(arc_levels[q].value)) throw Error("contour query at a non-finite value");
      const auto it = std::upper_bound(sorted_values.begin(), sorted_values.end(), arc_levels[q].value);
      const std::int64_t p = static_cast<std::int64_t>(it - sorted_values.begin()) - 1;
      if (p >= 0 && p + 1 < static_cast<std::int64_t>(n)) {
        query_rank[contour_query_end + q] = static_cast<std::uint32_t>(p);
      }
    }
    bucket.offsets = detail::huge_vector<std::uint32_t>(n + 1, 0);
    for (std::uint32_t p : query_rank) {
      if (p != kInvalid) ++bucket.offsets[p + 1];
    }
    for (std::size_t r = 0; r < n; ++r) bucket.offsets[r + 1] += bucket.offsets[r];
    bucket.values = detail::huge_vector<std::uint32_t>(bucket.offsets[n], 0);
    {
      std::vector<std::uint32_t> fill = detail::huge_vector<std::uint32_t>(n, 0);
      std::copy(bucket.offsets.begin(), bucket.offsets.end() - 1, fill.begin());
      for (std::size_t q = 0; q < query_count; ++q) {
        if (query_rank[q] != kInvalid) bucket.values[fill[query_rank[q]]++] = static_cast<std::uint32_t>(q);
      }
    }
  }

  void run(std::span<const ContourQuery> queries, std::span<const ArcLevelQuery> arc_levels,
           std::vector<std::uint32_t>* query_arcs, std::vector<ContourSeed>* arc_level_seeds) {
    prepare();
    bucket_queries(queries, arc_levels);
    const std::size_t n = mesh.vertex_count();
    std::vector<std::uint32_t> answers(queries.size(), kInvalid);
    seeds.assign(arc_levels.size(), ContourSeed{});

    for (std::uint32_t r = 0; r < n; ++r) {
      const std::uint32_t v = order[r];
      lower.clear();
      upper.clear();
      upper_parent.clear();
      std::int64_t t_max = 0, t_min = 0;
      std::size_t upper_groups = 0;
      // One pass over the star: lower and upper edges, and the upper edges grouped by the
      // components of the upper link (faces where v is lowest).
      for (std::uint32_t f : topo.vertex_faces.row(v)) {
        const Triangle& t = mesh.triangles[f];
        if (!is_proper(t)) continue;
        const int i = t[0] == v ? 0 : (t[1] == v ? 1 : 2);
        const std::uint32_t ex = topo.face_edges[f][i], ey = topo.face_edges[f][(i + 2) % 3];
        const bool x_low = field.rank[t[(i + 1) % 3]] < r, y_low = field.rank[t[(i + 2) % 3]] < r;
        for (int s = 0; s < 2; ++s) {
          const std::uint32_t e = s == 0 ? ex : ey;
          if (stamp[e] == r + 1) continue;
          stamp[e] = r + 1;
          if (s == 0 ? x_low : y_low) {
            lower.push_back(e);
          } else {
            local[e] = static_cast<std::uint32_t>(upper.size());
            upper_parent.push_back(static_cast<std::uint32_t>(upper.size()));
            upper.push_back(e);
            ++upper_groups;
          }
        }
        if (x_low && y_low) {
          ++t_max;
        } else if (!x_low && !y_low) {
          ++t_min;
          if (detail::unite_lowest(upper_parent, local[ex], local[ey])) --upper_groups;
        }
      }

      if (!segments.empty()) {
        auto it = std::lower_bound(segments.begin(), segments.end(), std::array<std::uint32_t, 2>{v, 0});
        for (; it != segments.end() && (*it)[0] == v; ++it) {
          const std::uint32_t e = (*it)[1];
          if (stamp[e] == r + 1) continue;
          stamp[e] = r + 1;
          const std::uint32_t other = topo.edges[e][0] == v ? topo.edges[e][1] : topo.edges[e][0];
          if (field.rank[other] < r) {
            lower.push_back(e);
          } else {
            local[e] = static_cast<std::uint32_t>(upper.size());
            upper_parent.push_back(static_cast<std::uint32_t>(upper.size()));
            upper.push_back(e);
            ++upper_groups;
          }
        }
      }

      // Contours met from below, and their arcs (read before the unions move the roots).
      ids.clear();
      in_arcs.clear();
      std::int64_t chi_below = 0;
      // Contours that are cycles or paths (χ = 0 or 1) cross manifold edges only.
      bool surface_below = manifold_vertex[v] != 0;
      for (std::uint32_t e : lower) {
        const std::uint32_t c = sets.find(label[e]);
        if (std::find(ids.begin(), ids.end(), c) == ids.end()) {
          ids.push_back(c);
          in_arcs.push_back(sets.arc(c));
          chi_below += sets.chi(c);
          if (sets.chi(c) < 0) surface_below = false;
        }
      }
      const std::size_t a = ids.size();
      if (a > 0 || !upper.empty())
        sweep_vertex(v, r, a, chi_below, surface_below, t_max, t_min, upper_groups);
      answer_queries(r, queries, arc_levels, answers);
    }
    if (query_arcs) *query_arcs = std::move(answers);
    if (arc_level_seeds) *arc_level_seeds = std::move(seeds);
  }

  // Updates the contours at vertex v (rank r) and emits its nodes.
  void sweep_vertex(std::uint32_t v, std::uint32_t r, std::size_t a, std::int64_t chi_below, bool surface,
                    std::int64_t t_max, std::int64_t t_min, std::size_t upper_groups) {
    std::uint32_t root;
    if (a == 0) {
      root = sets.make(kInvalid, 0);
    } else {
      root = ids[0];
      for (std::size_t i = 1; i < a; ++i) root = sets.unite_roots(root, ids[i]);
    }
    const auto lower_count = static_cast<std::int64_t>(lower.size());
    const auto upper_count = static_cast<std::int64_t>(upper.size());
    sets.chi(root) = chi_below - lower_count + t_max + upper_count - t_min;
    const std::int64_t chi_gamma = chi_below + 1 - lower_count + t_max;
    for (std::uint32_t e : upper) label[e] = root;

    out_roots.clear();
    if (upper_groups == 1) {
      out_roots.push_back(root);
    } else if (upper_groups > 1) {
      // Renumber the groups 0..k-1 into `local` for the searches.
      std::vector<std::uint32_t>& remap = ids;  // ids no longer needed beyond `a`
      remap.assign(upper.size(), kInvalid);
      std::uint32_t next = 0;
      for (std::size_t i = 0; i < upper.size(); ++i) {
        const std::uint32_t gr = upper_find(static_cast<std::uint32_t>(i));
        if (remap[gr] == kInvalid) remap[gr] = next++;
        local[upper[i]] = remap[gr];
      }
      split_contour(root, r, upper_groups);
    }
    const std::size_t k = out_roots.size();
    if (k == 1) {
      sets.edge(root) = upper[0];
    } else {
      for (std::uint32_t e : upper) sets.edge(label[e]) = e;
    }
    // Hidden loops only where the slab around Γ is a surface (see the top); elsewhere the quotient
    // is kept, whose loops never exceed the first Betti number of the complex.
    for (std::uint32_t c : out_roots) {
      if (sets.chi(c) < 0) surface = false;
    }
    std::int64_t hidden = 0;
    if (surface && a > 0 && k > 0) {
      const std::int64_t twice = 2 - chi_gamma - static_cast<std::int64_t>(a) - static_cast<std::int64_t>(k);
      hidden = twice > 0 ? twice / 2 : 0;
    }

    if (a == 1 && k == 1 && hidden == 0) {  // regular: the arc goes on
      set_arc(root, in_arcs[0]);
      g.vertex_arc[v] = in_arcs[0];
    } else {
      std::uint32_t first = kInvalid, cur;
      auto node = [&] {
        const std::uint32_t id = new_node(v);
        if (first == kInvalid) first = id;
        return id;
      };
      if (a == 0) {
        cur = new_arc(node());
      } else {
        cur = in_arcs[0];
        for (std::size_t i = 1; i < a; ++i) {
          const std::uint32_t j = node();
          close_arc(cur, j);
          close_arc(in_arcs[i], j);
          cur = new_arc(j);
        }
      }
      for (std::int64_t l = 0; l < hidden; ++l) {
        const std::uint32_t s = node();
        close_arc(cur, s);
        const std::uint32_t x = new_arc(s), y = new_arc(s);
        const std::uint32_t j = node();
        close_arc(x, j);
        close_arc(y, j);
        cur = new_arc(j);
      }
      if (k == 0) {
        close_arc(cur, node());
      } else {
        for (std::size_t i = 0; i + 1 < k; ++i) {
          const std::uint32_t s = node();
          close_arc(cur, s);
          set_arc(out_roots[i], new_arc(s));
          cur = new_arc(s);
        }
        set_arc(out_roots[k - 1], cur);
      }
      g.vertex_node[v] = first;
    }
  }

  // Contours between rank r and r + 1.
  void answer_queries(std::uint32_t r, std::span<const ContourQuery> queries,
                      std::span<const ArcLevelQuery> arc_levels, std::vector<std::uint32_t>& answers) {
    const std::size_t face_count = mesh.triangles.size();
    for (std::uint32_t q : bucket.row(r)) {
      if (q >= contour_query_end) {
        const std::uint32_t arc = arc_levels[q - contour_query_end].arc;
        if (arc < arc_root.size() && arc_root[arc] != kInvalid) {
          seeds[q - contour_query_end] = {sets.edge(sets.find(arc_root[arc])), r};
        }
        continue;
      }
      const std::uint32_t face = q < face_count ? q : queries[q - face_count].face;
      const Triangle& t = mesh.triangles[face];
      int lo = 0, hi = 0;
      for (int i = 1; i < 3; ++i) {
        if (field.rank[t[i]] < field.rank[t[lo]]) lo = i;
        if (field.rank[t[i]] > field.rank[t[hi]]) hi = i;
      }
      // Side s joins t[s] and t[s+1]; the long side joins lo and hi.
      const int side = (lo + 1) % 3 == hi ? lo : hi;
      const std::uint32_t arc = sets.arc(sets.find(label[topo.face_edges[face][side]]));
      if (q < face_count) {
        g.face_arc[q] = arc;
      } else {
        answers[q - face_count] = arc;
      }
    }
  }
};

}  // namespace

namespace detail {

void finish_reeb_graph(ReebGraph& g, const ScalarField& field) {
  std::vector<std::uint32_t> order = detail::huge_vector<std::uint32_t>(field.rank.size(), 0);
  for (std::size_t v = 0; v < order.size(); ++v) order[field.rank[v]] = static_cast<std::uint32_t>(v);
  // Node types from their degrees.
  std::vector<std::uint32_t> down(g.nodes.size(), 0), up(g.nodes.size(), 0);
  for (const ReebArc& arc : g.arcs) {
    ++up[arc.lower];
    ++down[arc.upper];
  }
  for (std::size_t i = 0; i < g.nodes.size(); ++i) {
    ReebNodeType& type = g.nodes[i].type;
    if (down[i] == 0) {
      type = ReebNodeType::minimum;
    } else if (up[i] == 0) {
      type = ReebNodeType::maximum;
    } else if (up[i] == 1) {
      type = ReebNodeType::join;
    } else if (down[i] == 1) {
      type = ReebNodeType::split;
    } else {
      type = ReebNodeType::saddle;
    }
  }

  // Arc vertices in the field's order.
  const std::size_t arc_count = g.arcs.size();
  g.arc_vertices.offsets.assign(arc_count + 1, 0);
  for (std::uint32_t arc : g.vertex_arc) {
    if (arc != kInvalid) ++g.arc_vertices.offsets[arc + 1];
  }
  for (std::size_t a = 0; a < arc_count; ++a) g.arc_vertices.offsets[a + 1] += g.arc_vertices.offsets[a];
  g.arc_vertices.values = detail::huge_vector<std::uint32_t>(g.arc_vertices.offsets[arc_count], 0);
  {
    std::vector<std::uint32_t> fill(g.arc_vertices.offsets.begin(), g.arc_vertices.offsets.end() - 1);
    for (std::uint32_t v : order) {
      if (g.vertex_arc[v] != kInvalid) g.arc_vertices.values[fill[g.vertex_arc[v]]++] = v;
    }
  }
  detail::UnionFind components(g.nodes.size());
  for (const ReebArc& arc : g.arcs) components.unite(arc.lower, arc.upper);
  g.component_count = 0;
  g.node_component.assign(g.nodes.size(), kInvalid);
  std::vector<std::uint32_t> component_id(g.nodes.size(), kInvalid);
  for (std::size_t i = 0; i < g.nodes.size(); ++i) {
    const std::uint32_t root = components.find(static_cast<std::uint32_t>(i));
    if (component_id[root] == kInvalid) component_id[root] = static_cast<std::uint32_t>(g.component_count++);
    g.node_component[i] = component_id[root];
  }
}

}  // namespace detail

ReebGraph compute_reeb_graph(const Mesh& mesh, const Topology& topology, const ScalarField& field,
                             const ReebGraphParams& params, std::vector<std::uint32_t>* query_arcs,
                             std::vector<ContourSeed>* arc_level_seeds) {
  if (field.values.size() != mesh.vertex_count() || field.rank.size() != mesh.vertex_count()) {
    throw Error("Reeb graph: the field has " + std::to_string(field.values.size()) + " values for " +
                std::to_string(mesh.vertex_count()) + " vertices");
  }
  if (topology.face_count != mesh.triangles.size()) {
    throw Error("Reeb graph: the topology does not belong to this mesh");
  }
  ReebGraph g;
  Sweep sweep{mesh, topology, field, g};
  sweep.run(params.queries, params.arc_levels, query_arcs, arc_level_seeds);

  detail::finish_reeb_graph(g, field);
  const std::size_t arc_count = g.arcs.size();
  g.arc_area.assign(arc_count, 0.0);
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    if (g.face_arc[f] != kInvalid) g.arc_area[g.face_arc[f]] += triangle_area(mesh, f);
  }

  return g;
}

std::vector<CriticalPoint> find_critical_points(const Mesh& mesh, const Topology& topology,
                                                const ScalarField& field) {
  if (field.values.size() != mesh.vertex_count() || field.rank.size() != mesh.vertex_count()) {
    throw Error("critical points: the field does not have one value per vertex");
  }
  const std::size_t n = mesh.vertex_count();
  std::vector<char> non_manifold(n, 0);
  for (std::uint32_t v : topology.non_manifold_vertices) non_manifold[v] = 1;
  std::vector<CriticalPoint> points;
  // Local union-find over the neighbours of v, found by position in vertex_vertices.
  std::vector<std::uint32_t> parent;
  std::vector<char> in_face;
  for (std::size_t v = 0; v < n; ++v) {
    const auto neighbours = topology.vertex_vertices.row(v);
    if (neighbours.empty()) continue;
    parent.resize(neighbours.size());
    detail::make_sets(parent);
    auto index_of = [&](std::uint32_t u) {
      return static_cast<std::uint32_t>(std::lower_bound(neighbours.begin(), neighbours.end(), u) -
                                        neighbours.begin());
    };
    const std::uint32_t rv = field.rank[v];
    std::uint32_t lower_count = 0, upper_count = 0, merges_low = 0, merges_up = 0;
    in_face.assign(neighbours.size(), 0);
    for (std::uint32_t u : neighbours) (field.rank[u] < rv ? lower_count : upper_count) += 1;
    for (std::uint32_t f : topology.vertex_faces.row(v)) {
      const Triangle& t = mesh.triangles[f];
      if (!is_proper(t)) continue;
      const int i = t[0] == v ? 0 : (t[1] == v ? 1 : 2);
      const std::uint32_t x = t[(i + 1) % 3], y = t[(i + 2) % 3];
      const bool xl = field.rank[x] < rv, yl = field.rank[y] < rv;
      const std::uint32_t ix = index_of(x), iy = index_of(y);
      in_face[ix] = in_face[iy] = 1;
      if (xl != yl) continue;
      if (detail::unite_lowest(parent, ix, iy)) ++(xl ? merges_low : merges_up);
    }
    CriticalPoint p;
    p.vertex = static_cast<std::uint32_t>(v);
    p.lower_components = lower_count - merges_low;
    p.upper_components = upper_count - merges_up;
    p.non_manifold = non_manifold[v] != 0;
    // A neighbour through no proper face: a bare edge (of a face with a repeated id), an end of
    // the complex like a boundary edge.
    p.boundary = std::find(in_face.begin(), in_face.end(), 0) != in_face.end();
    for (std::uint32_t f : topology.vertex_faces.row(v)) {
      const Triangle& t = mesh.triangles[f];
      if (!is_proper(t)) continue;
      const int i = t[0] == v ? 0 : (t[1] == v ? 1 : 2);
      for (int s : {i, (i + 2) % 3}) {
        const std::uint32_t e = topology.face_edges[f][s];
        if (e != kInvalid && topology.edge_faces.row(e).size() == 1) p.boundary = true;
      }
    }
    if (p.lower_components == 0) {
      p.type = CriticalType::minimum;
    } else if (p.upper_components == 0) {
      p.type = CriticalType::maximum;
    } else if (p.lower_components == 1 && p.upper_components == 1) {
      continue;  // regular
    } else {
      p.type = CriticalType::saddle;
      p.multiplicity = (p.boundary || p.non_manifold) ? p.lower_components + p.upper_components - 2
                                                      : p.lower_components - 1;
    }
    points.push_back(p);
  }
  std::sort(points.begin(), points.end(), [&](const CriticalPoint& a, const CriticalPoint& b) {
    return field.rank[a.vertex] < field.rank[b.vertex];
  });
  return points;
}

}  // namespace reebshape
