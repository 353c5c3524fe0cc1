#include "reebshape/segment/segmentation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <numeric>
#include <optional>
#include <queue>
#include <unordered_map>

#include <fmt/format.h>

#include "reebshape/common/error.hpp"
#include "reebshape/mesh/analysis.hpp"
#include "reebshape/mesh/union_find.hpp"
#include "reebshape/reeb/level_cut.hpp"

namespace reebshape {
namespace {

using u32 = std::uint32_t;
using i32 = std::int32_t;

/// The boundary between two regions: its length, and how much of it is constriction contour or
/// junction cut (the strong cuts, which the merging rules keep).
struct Border {
  double length = 0;
  double constriction = 0;
  double junction = 0;
  double crease = 0;
  double crease_across_arc = 0;  ///< the part of `crease` between pieces of one arc (across a limb)
  bool strong() const { return constriction + junction + crease > 0.5 * length; }
};

/// What the merging rules need to know of a region (a union of raw pieces).
struct Region {
  double area = 0;
  u32 component = 0;
  bool has_minimum = false;       ///< holds a minimum of f (a feature point: a tip)
  bool has_maximum = false;       ///< holds a maximum of f
  std::map<u32, Border> borders;  ///< by neighbouring region (ordered: deterministic ties)
  bool alive = true;
};

/// Regions merged by rules; region ids are the raw piece ids of their first piece.
class RegionGraph {
 public:
  explicit RegionGraph(std::vector<Region> regions) : regions_(std::move(regions)), owner_(regions_.size()) {
    detail::make_sets(owner_);
  }
  std::size_t size() const { return regions_.size(); }
  const Region& operator[](u32 r) const { return regions_[r]; }
  u32 find(u32 r) { return detail::find_root(owner_, r); }
  /// The neighbour sharing the longest boundary with `r` (kInvalid when it has none). Borders
  /// that are mostly constriction contour count only when there is no other: a cut at a
  /// constriction is the one a person draws, so a small piece goes across a node cut instead.
  u32 longest_border(u32 r) const {
    u32 best = kInvalid;
    double length = -1;
    bool best_constriction = true;
    for (const auto& [n, b] : regions_[r].borders) {
      const bool constriction = b.strong();
      if ((best_constriction && !constriction) || (constriction == best_constriction && b.length > length))
        best = n, length = b.length, best_constriction = constriction;
    }
    return best;
  }
  double strong_border(u32 r) const {
    double c = 0;
    for (const auto& [n, b] : regions_[r].borders) c += b.constriction + b.junction + b.crease;
    return c;
  }
  /// Merges region `from` into region `into` (both alive, distinct).
  void merge(u32 from, u32 into) {
    Region& a = regions_[from];
    Region& b = regions_[into];
    b.area += a.area;
    b.has_minimum = b.has_minimum || a.has_minimum;
    b.has_maximum = b.has_maximum || a.has_maximum;
    for (const auto& [n, border] : a.borders) {
      Region& other = regions_[n];
      other.borders.erase(from);
      if (n == into) continue;
      Border& mine = b.borders[n];
      mine.length += border.length;
      mine.constriction += border.constriction;
      mine.junction += border.junction;
      mine.crease += border.crease;
      mine.crease_across_arc += border.crease_across_arc;
      other.borders[into] = mine;
    }
    b.borders.erase(from);
    a.borders.clear();
    a.alive = false;
    owner_[from] = into;
  }

 private:
  std::vector<Region> regions_;
  std::vector<u32> owner_;
};

/// The raw pieces: per input face, the (arc, band) holding most of its area.
struct RawPieces {
  std::vector<i32> face_piece;
  std::vector<u32> piece_arc, piece_band;
  std::map<std::pair<u32, u32>, u32> id;  ///< (arc, band) -> piece
};

RawPieces cut_raw_pieces(const Mesh& mesh, const Topology& topology, const ScalarField& field,
                         const ReebGraph& graph, const ReebSimplification* simplified,
                         const std::vector<std::vector<double>>& arc_levels) {
  const ReebGraph& final_graph = simplified ? simplified->graph : graph;
  // Refine along every node level (inside a band no contour changes, so a refined face lies in
  // one arc: the one of the contour through its barycentre) and every constriction level.
  std::vector<double> levels;
  for (const ReebNode& n : final_graph.nodes) levels.push_back(n.value);
  for (const auto& arc : arc_levels) levels.insert(levels.end(), arc.begin(), arc.end());
  std::erase_if(levels, [](double v) { return !std::isfinite(v); });
  const LevelCut cut = cut_at_levels(mesh, topology, field.values, levels);

  const std::size_t nt = cut.mesh.face_count();
  std::vector<ContourQuery> queries;
  std::vector<u32> queried;
  std::vector<double> centre;
  for (u32 t = 0; t < nt; ++t) {
    if (!is_proper(mesh.triangles[cut.face_origin[t]])) continue;
    const Triangle& tri = cut.mesh.triangles[t];
    double c = (cut.values[tri[0]] + cut.values[tri[1]] + cut.values[tri[2]]) / 3.0;
    if (std::isinf(c)) c = c > 0 ? std::numeric_limits<double>::max() : std::numeric_limits<double>::lowest();
    if (std::isnan(c)) c = 0;
    queries.push_back({cut.face_origin[t], c});
    queried.push_back(t);
    centre.push_back(c);
  }
  ReebGraphParams params;
  params.queries = queries;
  std::vector<u32> answers;
  const ReebGraph swept = compute_reeb_graph(mesh, topology, field, params, &answers);
  if (answers.size() != queries.size()) throw Error("segment_mesh: the sweep did not answer every query");
  check_same_sweep(graph, swept, {}, "segment_mesh");

  // Per input face, the area of each piece inside it; the largest wins.
  RawPieces raw;
  struct Share {
    u32 face, piece;
    double area;
  };
  std::vector<Share> shares;
  shares.reserve(queried.size());
  for (std::size_t q = 0; q < queried.size(); ++q) {
    u32 arc = answers[q];
    if (arc == kInvalid) continue;
    if (simplified) arc = simplified->arc_map[arc];
    const auto& lv = arc_levels[arc];
    const u32 band = static_cast<u32>(std::upper_bound(lv.begin(), lv.end(), centre[q]) - lv.begin());
    auto [it, inserted] = raw.id.try_emplace({arc, band}, static_cast<u32>(raw.piece_arc.size()));
    if (inserted) {
      raw.piece_arc.push_back(arc);
      raw.piece_band.push_back(band);
    }
    shares.push_back({queries[q].face, it->second, triangle_area(cut.mesh, queried[q])});
  }
  std::sort(shares.begin(), shares.end(), [](const Share& a, const Share& b) {
    return a.face != b.face ? a.face < b.face : a.piece < b.piece;
  });
  raw.face_piece.assign(mesh.face_count(), -1);
  std::vector<double> best(mesh.face_count(), -1);
  for (std::size_t i = 0; i < shares.size();) {
    std::size_t j = i;
    double area = 0;
    while (j < shares.size() && shares[j].face == shares[i].face && shares[j].piece == shares[i].piece)
      area += shares[j++].area;
    if (area > best[shares[i].face]) {
      best[shares[i].face] = area;
      raw.face_piece[shares[i].face] = static_cast<i32>(shares[i].piece);
    }
    i = j;
  }
  // Faces without interior (repeated vertex ids) take the label of a face around one of their
  // vertices, so that every face is labelled.
  for (std::size_t f = 0; f < mesh.face_count(); ++f) {
    if (raw.face_piece[f] >= 0) continue;
    for (const u32 v : mesh.triangles[f]) {
      for (const u32 g : topology.vertex_faces.row(v))
        if (raw.face_piece[g] >= 0) {
          raw.face_piece[f] = raw.face_piece[g];
          break;
        }
      if (raw.face_piece[f] >= 0) break;
    }
  }
  if (raw.piece_arc.empty()) {  // nothing proper at all: one piece
    raw.piece_arc.push_back(0);
    raw.piece_band.push_back(0);
  }
  for (i32& p : raw.face_piece)
    if (p < 0) p = 0;
  return raw;
}

/// Relabels `face_region` (any ids) to 0..k-1 in order of first appearance in face order.
std::vector<i32> compact(std::span<const u32> face_region, std::vector<u32>* region_of_label) {
  std::unordered_map<u32, i32> label;
  std::vector<i32> out(face_region.size());
  region_of_label->clear();
  for (std::size_t f = 0; f < face_region.size(); ++f) {
    auto [it, inserted] = label.try_emplace(face_region[f], static_cast<i32>(label.size()));
    if (inserted) region_of_label->push_back(face_region[f]);
    out[f] = it->second;
  }
  return out;
}

/// The junction cut of one arc, if any (SegmentationParams::junction_growth).
std::optional<JunctionCut> find_junction(const ReebGraph& graph, const EnhancedSkeleton& sk, u32 a,
                                         const SegmentationParams& params) {
  const SkeletonArc& arc = sk.arcs[a];
  const std::size_t n = arc.samples.size();
  if (n < 6 || params.junction_growth <= 1) return std::nullopt;
  const ReebNodeType low = graph.nodes[graph.arcs[a].lower].type;
  const ReebNodeType high = graph.nodes[graph.arcs[a].upper].type;
  // Walk up from a minimum or a join, else down from a maximum.
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  // From a tip, or from a join (where limbs' fronts merged: the arc above may still be a limb).
  const bool from_join = low == ReebNodeType::join;
  if (low != ReebNodeType::minimum && !from_join) {
    if (high != ReebNodeType::maximum) return std::nullopt;
    std::reverse(order.begin(), order.end());
  }
  std::vector<double> travel(n, 0), perimeter(n);
  for (std::size_t i = 0; i < n; ++i) {
    perimeter[i] = arc.measures[order[i]].perimeter;
    if (i)
      travel[i] = travel[i - 1] + norm(arc.samples[order[i]].centroid - arc.samples[order[i - 1]].centroid);
  }
  // growth(i): the largest perimeter within the window ahead of i, over P_i.
  const auto growth = [&](std::size_t i) {
    const double reach = travel[i] + params.junction_window * perimeter[i] / (2 * std::numbers::pi);
    double most = perimeter[i];
    for (std::size_t j = i + 1; j < n && travel[j] <= reach; ++j) most = std::max(most, perimeter[j]);
    return perimeter[i] > 0 ? most / perimeter[i] : 0.0;
  };
  std::size_t i = 0;
  while (i < n && growth(i) >= params.junction_growth) ++i;  // the tip's cap
  for (; i + 1 < n; ++i) {
    if (growth(i) < params.junction_growth) continue;
    // Too near the far node: the node's own cut is there.
    if (static_cast<double>(i) > 0.9 * static_cast<double>(n - 1)) return std::nullopt;
    const ContourSample& c = arc.samples[order[i]];
    return JunctionCut{a, static_cast<u32>(order[i]), c.f, perimeter[i], c.polyline, c.closed};
  }
  return std::nullopt;
}

}  // namespace

// Long (about 400 lines): the cut, the three merge rules and the four levels share one region graph
// (regions, borders, their union-find) that every step updates; each step is marked by a comment.
// To be split into functions over that graph (issue 12) once the changes to this file settle.
Segmentation segment_mesh(const Mesh& mesh, const Topology& topology, const ScalarField& field,
                          const ReebGraph& graph, const ReebSimplification* simplified,
                          const EnhancedSkeleton& sk, const SegmentationParams& params) {
  const ReebGraph& fg = simplified ? simplified->graph : graph;
  if (field.size() != mesh.vertex_count() || graph.face_arc.size() != mesh.face_count())
    throw Error("segment_mesh: the field or the graph does not fit the mesh");
  if (sk.arcs.size() != fg.arcs.size()) throw Error("segment_mesh: the skeleton was not built on this graph");
  // No arc: no face of the mesh spans two values of f (e.g. every face repeats a vertex id).
  if (fg.arcs.empty())
    throw InputError(
        "segment_mesh: the Reeb graph has no arc (no face with three distinct vertices "
        "spans two values of f): nothing to segment");
  const std::size_t nf = mesh.face_count();

  // Constriction levels per arc, sorted; constriction k of an arc separates its bands k and k+1.
  std::vector<std::vector<double>> arc_levels(fg.arcs.size());
  std::vector<std::vector<u32>> arc_constrictions(fg.arcs.size());
  {
    std::vector<u32> order(sk.constrictions.size());
    std::iota(order.begin(), order.end(), u32{0});
    std::sort(order.begin(), order.end(),
              [&](u32 a, u32 b) { return sk.constrictions[a].f < sk.constrictions[b].f; });
    for (const u32 c : order) {
      const Constriction& k = sk.constrictions[c];
      if (k.arc >= fg.arcs.size()) throw Error("segment_mesh: a constriction names a missing arc");
      // Only where the girth narrows: a bend of even girth (an elbow, a knee) is a joint of the
      // skeleton, not a boundary people draw between parts.
      if (!k.neck) continue;
      arc_levels[k.arc].push_back(k.f);
      arc_constrictions[k.arc].push_back(c);
    }
  }

  // Junction cuts join the constrictions as cut levels (they are strong borders too).
  Segmentation out;
  std::vector<std::vector<bool>> arc_level_is_constriction(fg.arcs.size());
  for (u32 a = 0; a < fg.arcs.size(); ++a) arc_level_is_constriction[a].assign(arc_levels[a].size(), true);
  for (u32 a = 0; a < fg.arcs.size(); ++a) {
    const std::optional<JunctionCut> cut = find_junction(fg, sk, a, params);
    if (!cut) continue;
    // Not next to a constriction of the arc (that cut is already there).
    const bool near = std::any_of(arc_constrictions[a].begin(), arc_constrictions[a].end(), [&](u32 c) {
      const Constriction& k = sk.constrictions[c];
      return std::abs(static_cast<double>(k.sample) - static_cast<double>(cut->sample)) <= 2;
    });
    if (near) continue;
    const auto at =
        std::lower_bound(arc_levels[a].begin(), arc_levels[a].end(), cut->f) - arc_levels[a].begin();
    arc_levels[a].insert(arc_levels[a].begin() + at, cut->f);
    arc_constrictions[a].insert(arc_constrictions[a].begin() + at, kInvalid);
    arc_level_is_constriction[a].insert(arc_level_is_constriction[a].begin() + at, false);
    out.junctions.push_back(*cut);
  }
  RawPieces raw = cut_raw_pieces(mesh, topology, field, graph, simplified, arc_levels);
  // Crease patches split the raw pieces: a piece per (raw piece, patch) met.
  std::vector<u32> face_patch;
  if (params.crease_cuts) {
    CreasePatches creases = crease_patches(mesh, topology, params.creases);
    out.crease_patches = creases.patch_count;
    face_patch = std::move(creases.face_patch);
    std::map<std::pair<i32, u32>, i32> split;
    const std::size_t before = raw.piece_arc.size();
    std::vector<bool> piece_used(before, false);
    for (std::size_t f = 0; f < nf; ++f) {
      const i32 p = raw.face_piece[f];
      const auto [it, inserted] = split.try_emplace({p, face_patch[f]}, p);
      if (inserted && piece_used[p]) {
        it->second = static_cast<i32>(raw.piece_arc.size());
        raw.piece_arc.push_back(raw.piece_arc[p]);
        raw.piece_band.push_back(raw.piece_band[p]);
      }
      piece_used[p] = true;
      raw.face_piece[f] = it->second;
    }
  }
  out.raw_label = raw.face_piece;
  const std::size_t np = raw.piece_arc.size();
  out.raw_pieces = np;

  // Regions start as the raw pieces.
  std::vector<Region> regions(np);
  std::vector<std::size_t> piece_faces(np, 0);
  std::vector<double> face_area(nf);
  for (std::size_t f = 0; f < nf; ++f) {
    face_area[f] = triangle_area(mesh, f);
    regions[raw.face_piece[f]].area += face_area[f];
    ++piece_faces[raw.face_piece[f]];
  }
  for (u32 p = 0; p < np; ++p) {
    const ReebArc& arc = fg.arcs[raw.piece_arc[p]];
    regions[p].component = fg.nodes.empty() ? 0 : fg.node_component[arc.lower];
    const bool first = raw.piece_band[p] == 0;
    const bool last = raw.piece_band[p] == arc_levels[raw.piece_arc[p]].size();
    regions[p].has_minimum = !fg.nodes.empty() && first && fg.nodes[arc.lower].type == ReebNodeType::minimum;
    regions[p].has_maximum = !fg.nodes.empty() && last && fg.nodes[arc.upper].type == ReebNodeType::maximum;
    // A piece that holds no input face's majority (a sliver of refined faces) is no region.
    regions[p].alive = piece_faces[p] > 0;
  }
  // Borders from the mesh edges between faces of different pieces.
  for (std::size_t e = 0; e < topology.edges.size(); ++e) {
    const auto faces = topology.edge_faces.row(e);
    if (faces.size() < 2) continue;
    const double length = norm(mesh.positions[topology.edges[e][0]] - mesh.positions[topology.edges[e][1]]);
    for (std::size_t i = 0; i < faces.size(); ++i)
      for (std::size_t j = i + 1; j < faces.size(); ++j) {
        const u32 a = static_cast<u32>(raw.face_piece[faces[i]]);
        const u32 b = static_cast<u32>(raw.face_piece[faces[j]]);
        if (a == b) continue;
        const bool crease = !face_patch.empty() && face_patch[faces[i]] != face_patch[faces[j]];
        // Pieces of one arc in different bands meet at one of its cut levels: a constriction or a
        // junction cut. Pieces of one band meet only where a crease split them.
        const bool across_level =
            raw.piece_arc[a] == raw.piece_arc[b] && raw.piece_band[a] != raw.piece_band[b];
        const bool constriction =
            across_level &&
            arc_level_is_constriction[raw.piece_arc[a]][std::min(raw.piece_band[a], raw.piece_band[b])];
        for (const auto& [x, y] : {std::pair{a, b}, std::pair{b, a}}) {
          Border& border = regions[x].borders[y];
          border.length += length;
          if (constriction)
            border.constriction += length;
          else if (across_level)
            border.junction += length;
          else if (crease) {
            border.crease += length;
            if (raw.piece_arc[a] == raw.piece_arc[b]) border.crease_across_arc += length;
          }
        }
      }
  }
  std::vector<double> component_area;
  for (const Region& r : regions) {
    if (r.component >= component_area.size()) component_area.resize(r.component + 1, 0);
    component_area[r.component] += r.area;
  }

  RegionGraph rg(std::move(regions));
  // Rule 1: collision caps (a maximum of f, no tip, no constriction on the border) go to the
  // neighbour they share the longest boundary with.
  if (params.merge_collision_caps) {
    for (bool changed = true; changed;) {
      changed = false;
      for (u32 r = 0; r < rg.size(); ++r) {
        if (!rg[r].alive || !rg[r].has_maximum || rg[r].has_minimum || rg.strong_border(r) > 0) continue;
        const u32 into = rg.longest_border(r);
        if (into == kInvalid) continue;
        rg.merge(r, into);
        ++out.merged_caps;
        changed = true;
      }
    }
  }
  // Rule 2: small pieces, smallest first, go to their longest-boundary neighbour. "Small" is
  // relative to the piece's own component, so the heap is ordered by that share: ordered by
  // absolute area, a small component's pieces (above its own threshold) would stop the loop
  // before the small pieces of a larger component.
  {
    const auto share = [&](u32 r) {
      const double total = component_area[rg[r].component];
      return total > 0 ? rg[r].area / total : std::numeric_limits<double>::infinity();
    };
    using Item = std::pair<double, u32>;
    std::priority_queue<Item, std::vector<Item>, std::greater<>> heap;
    for (u32 r = 0; r < rg.size(); ++r)
      if (rg[r].alive) heap.push({share(r), r});
    while (!heap.empty()) {
      const auto [key, r] = heap.top();
      heap.pop();
      if (!rg[r].alive || key != share(r)) continue;  // stale
      if (key >= params.min_area) break;              // every piece left is as large or larger
      const u32 into = rg.longest_border(r);
      if (into == kInvalid) continue;
      rg.merge(r, into);
      ++out.merged_small;
      heap.push({share(into), into});
    }
  }

  // Rule 3: cuts at Reeb nodes that do not separate a protrusion go, worst first. A region's
  // score is (its node-cut border)^2 / its area: one border (a limb) or all of them (a patch of a
  // flat body cut by several node cuts), as params.flat_cut_whole_border says.
  if (params.flat_cut > 0) {
    for (;;) {
      double worst = params.flat_cut;
      u32 from = kInvalid, into = kInvalid;
      for (u32 r = 0; r < rg.size(); ++r) {
        if (!rg[r].alive) continue;
        double weak = 0, longest = 0;
        u32 across = kInvalid;
        for (const auto& [n, b] : rg[r].borders) {
          if (b.strong()) continue;  // constriction and junction cuts stay
          if (!params.flat_cut_whole_border) {
            if (rg[n].area < rg[r].area || (rg[n].area == rg[r].area && n < r))
              continue;  // r the smaller side
            const double score = b.length * b.length / std::max(rg[r].area, 1e-300);
            if (score > worst) worst = score, from = r, into = n;
            continue;
          }
          weak += b.length;
          if (b.length > longest) longest = b.length, across = n;
        }
        if (!params.flat_cut_whole_border || across == kInvalid) continue;
        const double score = weak * weak / std::max(rg[r].area, 1e-300);
        if (score > worst) worst = score, from = r, into = across;
      }
      if (from == kInvalid) break;
      rg.merge(from, into);
      ++out.merged_flat;
    }
  }

  // Level 3: the regions. Level 2: regions joined across constriction borders and crease
  // borders that cut across one arc (as a constriction does; not those between a limb's arc and
  // the body's). Level 1: the core
  // (the level-2 part of largest area of each component, with the tipless dead ends around it)
  // and the limbs (connected sets of the other parts). Level 0: the components.
  std::vector<u32> region_of(np);
  for (u32 p = 0; p < np; ++p) region_of[p] = rg.find(p);
  std::vector<u32> alive;
  for (u32 r = 0; r < rg.size(); ++r)
    if (rg[r].alive) alive.push_back(r);

  std::vector<u32> part_of(rg.size());
  detail::make_sets(part_of);
  const auto find_part = [&](u32 x) { return detail::find_root(part_of, x); };
  for (const u32 r : alive)
    for (const auto& [n, b] : rg[r].borders)
      if (b.constriction + b.crease_across_arc > 0.5 * b.length) detail::unite_lowest(part_of, r, n);
  // Part adjacency, areas, tips.
  std::map<u32, double> part_area;
  std::map<u32, bool> part_tip;
  std::map<u32, std::map<u32, double>> part_borders;
  for (const u32 r : alive) {
    const u32 p = find_part(r);
    part_area[p] += rg[r].area;
    part_tip[p] = part_tip[p] || rg[r].has_minimum;
    for (const auto& [n, b] : rg[r].borders) {
      const u32 q = find_part(n);
      if (q != p) part_borders[p][q] += b.length;
    }
  }
  std::map<u32, bool> part_core;
  {
    std::map<u32, u32> largest;  // component -> part
    for (const auto& [p, area] : part_area) {
      const u32 c = rg[p].component;
      if (!largest.count(c) || area > part_area[largest[c]]) largest[c] = p;
    }
    for (const auto& [c, p] : largest) part_core[p] = true;
    // A part next to the core, holding no tip, whose only neighbours are core parts, is core too
    // (junction bands and collision regions that pruning left behind).
    for (bool changed = true; changed;) {
      changed = false;
      for (const auto& [p, area] : part_area) {
        if (part_core[p] || part_tip[p]) continue;
        const auto& nb = part_borders[p];
        if (nb.empty()) continue;
        const bool dead_end =
            std::all_of(nb.begin(), nb.end(), [&](const auto& kv) { return part_core[kv.first]; });
        if (dead_end) part_core[p] = changed = true;
      }
    }
  }
  // Limbs: connected sets of non-core parts.
  std::map<u32, u32> limb_of;
  for (const auto& [p, area] : part_area) {
    if (part_core[p] || limb_of.count(p)) continue;
    std::vector<u32> stack{p};
    limb_of[p] = p;
    while (!stack.empty()) {
      const u32 x = stack.back();
      stack.pop_back();
      for (const auto& [q, length] : part_borders[x])
        if (!part_core[q] && !limb_of.count(q)) {
          limb_of[q] = p;
          stack.push_back(q);
        }
    }
  }
  std::map<u32, u32> core_of_component;
  for (const auto& [p, core] : part_core)
    if (core) {
      const u32 c = rg[p].component;
      if (!core_of_component.count(c)) core_of_component[c] = p;
    }

  // Per face, the region at each level as an id of its own kind, then compacted.
  std::vector<std::vector<u32>> level_region(4, std::vector<u32>(nf));
  for (std::size_t f = 0; f < nf; ++f) {
    const u32 r = region_of[raw.face_piece[f]];
    const u32 p = find_part(r);
    const u32 c = rg[r].component;
    level_region[3][f] = r;
    level_region[2][f] = p;
    level_region[1][f] = part_core[p] ? core_of_component[c] : limb_of[p];
    level_region[0][f] = c;
  }
  std::vector<std::vector<u32>> label_region(4);
  std::vector<std::vector<i32>> labels(4);
  for (int l = 0; l < 4; ++l) labels[l] = compact(level_region[l], &label_region[l]);

  // Segments, level by level, with parents, areas, boundary lengths and constrictions.
  out.levels.resize(4);
  std::vector<i32> first_segment(5, 0);
  for (int l = 0; l < 4; ++l) {
    const std::size_t k = label_region[l].size();
    first_segment[l + 1] = first_segment[l] + static_cast<i32>(k);
    for (std::size_t s = 0; s < k; ++s) {
      Segment seg;
      seg.level = l;
      out.levels[l].segments.push_back(static_cast<i32>(out.segments.size()));
      out.segments.push_back(seg);
    }
    out.levels[l].face_label = labels[l];
  }
  for (std::size_t f = 0; f < nf; ++f)
    for (int l = 0; l < 4; ++l) {
      Segment& seg = out.segments[first_segment[l] + labels[l][f]];
      ++seg.faces;
      seg.area += face_area[f];
      seg.component = rg[region_of[raw.face_piece[f]]].component;
      if (l == 1) seg.core = part_core[find_part(region_of[raw.face_piece[f]])];
      if (l > 0) seg.parent = first_segment[l - 1] + labels[l - 1][f];
    }
  for (i32 s = 0; s < static_cast<i32>(out.segments.size()); ++s)
    if (out.segments[s].parent >= 0) {
      auto& children = out.segments[out.segments[s].parent].children;
      if (children.empty() || children.back() != s) children.push_back(s);
    }
  for (auto& seg : out.segments) {
    std::sort(seg.children.begin(), seg.children.end());
    seg.children.erase(std::unique(seg.children.begin(), seg.children.end()), seg.children.end());
  }
  for (std::size_t e = 0; e < topology.edges.size(); ++e) {
    const auto faces = topology.edge_faces.row(e);
    if (faces.size() != 2) continue;
    const double length = norm(mesh.positions[topology.edges[e][0]] - mesh.positions[topology.edges[e][1]]);
    for (int l = 0; l < 4; ++l) {
      const i32 a = labels[l][faces[0]], b = labels[l][faces[1]];
      if (a == b) continue;
      out.segments[first_segment[l] + a].boundary_length += length;
      out.segments[first_segment[l] + b].boundary_length += length;
    }
  }
  // A constriction bounds the segments on its two sides when they differ at that level.
  for (u32 a = 0; a < fg.arcs.size(); ++a)
    for (std::size_t k = 0; k < arc_constrictions[a].size(); ++k) {
      if (arc_constrictions[a][k] == kInvalid) continue;  // a junction cut
      const auto below = raw.id.find({a, static_cast<u32>(k)});
      const auto above = raw.id.find({a, static_cast<u32>(k + 1)});
      if (below == raw.id.end() || above == raw.id.end()) continue;
      // The label of a piece at a level: that of any face of it.
      for (int l = 1; l < 4; ++l) {
        const auto label_of_piece = [&](u32 piece) -> i32 {
          const u32 r = region_of[piece];
          const u32 p = find_part(r);
          const u32 c = rg[r].component;
          const u32 id = l == 3 ? r : l == 2 ? p : (part_core[p] ? core_of_component[c] : limb_of[p]);
          const auto it = std::find(label_region[l].begin(), label_region[l].end(), id);
          return it == label_region[l].end() ? -1 : static_cast<i32>(it - label_region[l].begin());
        };
        const i32 x = label_of_piece(below->second), y = label_of_piece(above->second);
        if (x < 0 || y < 0 || x == y) continue;
        out.segments[first_segment[l] + x].constrictions.push_back(arc_constrictions[a][k]);
        out.segments[first_segment[l] + y].constrictions.push_back(arc_constrictions[a][k]);
      }
    }

  if (label_region[3].size() == label_region[0].size())
    out.notes.push_back(sk.constrictions.empty()
                            ? "no constriction, and no Reeb node cut kept: one segment per component"
                            : "every cut was merged away: one segment per component");

  // K segments: the finest level merged down, smallest segment first.
  if (params.segments > 0) {
    std::size_t count = alive.size();
    using Item = std::pair<double, u32>;
    std::priority_queue<Item, std::vector<Item>, std::greater<>> heap;
    for (const u32 r : alive) heap.push({rg[r].area, r});
    while (count > static_cast<std::size_t>(params.segments) && !heap.empty()) {
      const auto [area, r] = heap.top();
      heap.pop();
      if (!rg[r].alive || area != rg[r].area) continue;
      const u32 into = rg.longest_border(r);
      if (into == kInvalid) continue;  // a component of its own: cannot merge
      rg.merge(r, into);
      --count;
      heap.push({rg[into].area, into});
    }
    std::vector<u32> face_region(nf);
    for (std::size_t f = 0; f < nf; ++f) face_region[f] = rg.find(raw.face_piece[f]);
    std::vector<u32> unused;
    out.requested_label = compact(face_region, &unused);
    if (count > static_cast<std::size_t>(params.segments))
      out.notes.push_back(
          fmt::format("asked for {} segments; the mesh has {} components", params.segments, count));
    else if (unused.size() < static_cast<std::size_t>(params.segments))
      out.notes.push_back(
          fmt::format("asked for {} segments; the method has only {}", params.segments, unused.size()));
  }
  return out;
}

}  // namespace reebshape
