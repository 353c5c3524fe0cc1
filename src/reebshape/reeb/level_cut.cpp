#include "reebshape/reeb/level_cut.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <utility>

#include <fmt/format.h>

#include "reebshape/common/error.hpp"
#include "reebshape/mesh/submesh.hpp"
#include "reebshape/mesh/union_find.hpp"

namespace reebshape {
namespace {

using u32 = std::uint32_t;
constexpr double kInf = std::numeric_limits<double>::infinity();

// A point of a face's boundary: an original vertex or a level crossing, with its value.
struct Point {
  u32 id;
  double value;
};

// Parameter of the crossing of level L along the edge lo -> hi (f_lo < L < f_hi). Infinite ends
// (allowed in fields: no source in a component) would give 0/0 or inf/inf; pin them instead.
double crossing_parameter(double f_lo, double f_hi, double level) {
  if (std::isinf(f_lo)) return std::isinf(f_hi) ? 0.5 : 1.0;
  const double t = (level - f_lo) / (f_hi - f_lo);  // 0 when f_hi = +inf
  return std::clamp(t, 0.0, 1.0);
}

// Twice the area of triangle (a, b, c).
double doubled_area(const std::vector<Vec3>& p, u32 a, u32 b, u32 c) {
  return norm(cross(p[b] - p[a], p[c] - p[a]));
}

// Fan-triangulates the convex polygon poly[0..n) (cyclic order = the face's orientation) from the
// corner whose fan has the largest smallest triangle: a corner next to a (numerically) coincident
// pair would make a zero-area sliver.
void emit_fan(const std::array<Point, 8>& poly, int n, const std::vector<Vec3>& positions, Mesh& out) {
  int apex = 0;
  if (n > 3) {
    double best = -1;
    for (int a = 0; a < n; ++a) {
      double worst = kInf;
      for (int i = 1; i + 1 < n; ++i)
        worst = std::min(worst,
                         doubled_area(positions, poly[a].id, poly[(a + i) % n].id, poly[(a + i + 1) % n].id));
      if (worst > best) {
        best = worst;
        apex = a;
      }
    }
  }
  for (int i = 1; i + 1 < n; ++i)
    out.triangles.push_back({poly[apex].id, poly[(apex + i) % n].id, poly[(apex + i + 1) % n].id});
}

// Gives each fan of faces around a vertex marked in `split` its own copy of the vertex (where
// the chart's region touches itself at a point, e.g. the arc below a split saddle reaches the
// saddle from two sides). vertex_origin is extended alike.
Mesh unpinch(const Mesh& mesh, const std::vector<bool>& split, std::vector<u32>& vertex_origin) {
  const Topology topo = compute_topology(mesh);
  const std::size_t nf = mesh.face_count();
  std::vector<u32> parent(3 * nf);  // union-find over corners 3 * face + k
  detail::make_sets(parent);
  auto corner_of = [&](u32 f, u32 v) {
    const Triangle& t = mesh.triangles[f];
    return 3 * f + (t[0] == v ? 0 : t[1] == v ? 1 : 2);
  };
  // Corners at the same vertex on the two faces of a manifold edge are one fan.
  for (u32 h = 0; h < 3 * nf; ++h) {
    const u32 twin = topo.half_edge_twin[h];
    if (twin == kInvalid || twin < h) continue;
    const Triangle& t = mesh.triangles[h / 3];
    for (const u32 v : {t[h % 3], t[(h % 3 + 1) % 3]})
      detail::unite_lowest(parent, corner_of(h / 3, v), corner_of(twin / 3, v));
  }
  Mesh out;
  out.triangles = mesh.triangles;
  out.triangle_polygon = mesh.triangle_polygon;
  out.polygon_count = mesh.polygon_count;
  std::vector<u32> origin;
  std::vector<u32> root_vertex(3 * nf, kInvalid);
  for (u32 v = 0; v < mesh.vertex_count(); ++v) {
    const auto faces = topo.vertex_faces.row(v);
    u32 single = kInvalid;
    for (const u32 f : faces) {  // ascending: copies numbered by their lowest face
      const u32 c = corner_of(f, v);
      const u32 root = split[v] ? detail::find_root(parent, c) : 0;
      u32& id = split[v] ? root_vertex[root] : single;
      if (id == kInvalid) {
        id = static_cast<u32>(out.positions.size());
        out.positions.push_back(mesh.positions[v]);
        origin.push_back(vertex_origin[v]);
      }
      for (int k = 0; k < 3; ++k)
        if (mesh.triangles[f][k] == v) out.triangles[f][k] = id;
    }
  }
  vertex_origin = std::move(origin);
  return out;
}

}  // namespace

LevelCut cut_at_levels(const Mesh& mesh, const Topology& topology, std::span<const double> values,
                       std::span<const double> levels) {
  const std::size_t nv = mesh.vertex_count(), nf = mesh.face_count(), ne = topology.edges.size();
  if (values.size() != nv)
    throw Error(fmt::format("cut_at_levels: {} values for {} vertices", values.size(), nv));
  if (topology.face_count != nf || topology.vertex_count != nv || topology.face_edges.size() != nf)
    throw Error("cut_at_levels: the topology was not computed from this mesh");
  for (std::size_t v = 0; v < nv; ++v)
    if (std::isnan(values[v])) throw InputError(fmt::format("cut_at_levels: value of vertex {} is NaN", v));

  LevelCut cut;
  cut.levels.assign(levels.begin(), levels.end());
  for (const double l : cut.levels)
    if (!std::isfinite(l)) throw InputError(fmt::format("cut_at_levels: level {} is not finite", l));
  std::sort(cut.levels.begin(), cut.levels.end());
  cut.levels.erase(std::unique(cut.levels.begin(), cut.levels.end()), cut.levels.end());
  const std::vector<double>& lv = cut.levels;
  const u32 nl = static_cast<u32>(lv.size());

  // Per vertex: number of levels < f and <= f. An edge (a, b) with f(a) < f(b) strictly
  // crosses the levels [le(a), lt(b)); a face's pieces lie in the bands [le(min), lt(max)].
  std::vector<u32> lt(nv), le(nv);
  for (std::size_t v = 0; v < nv; ++v) {
    lt[v] = static_cast<u32>(std::lower_bound(lv.begin(), lv.end(), values[v]) - lv.begin());
    le[v] = static_cast<u32>(std::upper_bound(lv.begin() + lt[v], lv.end(), values[v]) - lv.begin());
  }

  // New vertices, numbered by edge then level: edge e holds ids nv + offset[e] ... in increasing
  // order of level, starting at level first[e].
  std::vector<u32> offset(ne + 1, 0), first(ne, 0);
  for (std::size_t e = 0; e < ne; ++e) {
    u32 a = topology.edges[e][0], b = topology.edges[e][1];
    if (values[b] < values[a]) std::swap(a, b);
    first[e] = le[a];
    const u32 count = lt[b] > le[a] ? lt[b] - le[a] : 0;
    offset[e + 1] = offset[e] + count;
  }
  const std::size_t n_new = offset[ne];
  if (nv + n_new > std::numeric_limits<u32>::max())
    throw Error(fmt::format("cut_at_levels: {} new vertices exceed 32-bit vertex ids", n_new));

  Mesh& out = cut.mesh;
  out.positions.reserve(nv + n_new);
  out.positions.assign(mesh.positions.begin(), mesh.positions.end());
  cut.values.reserve(nv + n_new);
  cut.values.assign(values.begin(), values.end());
  cut.new_vertex_edge.resize(n_new);
  cut.new_vertex_level.resize(n_new);
  for (std::size_t e = 0; e < ne; ++e) {
    if (offset[e + 1] == offset[e]) continue;
    u32 a = topology.edges[e][0], b = topology.edges[e][1];
    if (values[b] < values[a]) std::swap(a, b);
    const Vec3 pa = mesh.positions[a], d = mesh.positions[b] - pa;
    for (u32 j = 0; j < offset[e + 1] - offset[e]; ++j) {
      const u32 level = first[e] + j;
      out.positions.push_back(pa + crossing_parameter(values[a], values[b], lv[level]) * d);
      cut.values.push_back(lv[level]);
      cut.new_vertex_edge[offset[e] + j] = static_cast<u32>(e);
      cut.new_vertex_level[offset[e] + j] = level;
    }
  }

  out.triangles.reserve(nf + 2 * n_new);
  cut.face_origin.reserve(nf + 2 * n_new);
  cut.face_band.reserve(nf + 2 * n_new);
  auto record = [&](std::size_t count, u32 face, u32 band) {
    for (std::size_t i = 0; i < count; ++i) {
      cut.face_origin.push_back(face);
      cut.face_band.push_back(band);
    }
  };
  std::vector<Point> ring;  // the face's boundary, in its orientation
  std::vector<Point> chain_a, chain_b;
  for (u32 f = 0; f < nf; ++f) {
    const Triangle& t = mesh.triangles[f];
    int kmin = 0, kmax = 0;  // corners of lowest and highest value (first on ties)
    for (int k = 1; k < 3; ++k) {
      if (values[t[k]] < values[t[kmin]]) kmin = k;
      if (values[t[k]] > values[t[kmax]]) kmax = k;
    }
    if (!is_proper(t)) {  // no interior to split
      out.triangles.push_back(t);
      record(1, f, le[t[kmin]]);
      continue;
    }
    ring.clear();
    std::array<std::size_t, 3> corner{};
    for (int k = 0; k < 3; ++k) {
      const u32 a = t[k], b = t[(k + 1) % 3], e = topology.face_edges[f][k];
      corner[k] = ring.size();
      ring.push_back({a, values[a]});
      const u32 n = offset[e + 1] - offset[e];
      for (u32 j = 0; j < n; ++j) {
        const u32 i = values[a] < values[b] ? j : n - 1 - j;  // walk from a to b
        ring.push_back({static_cast<u32>(nv + offset[e] + i), lv[first[e] + i]});
      }
    }
    if (ring.size() == 3) {  // no level strictly inside the face's range: one piece, as it is
      out.triangles.push_back(t);
      record(1, f, le[t[kmin]]);
      continue;
    }
    // Both ways around from the lowest corner to the highest, f is non-decreasing; the piece in
    // band [lo, hi] is chain a's points in [lo, hi] then chain b's, backwards.
    const std::size_t m = ring.size(), imin = corner[kmin], imax = corner[kmax];
    chain_a.clear();
    chain_b.clear();
    for (std::size_t i = imin;; i = (i + 1) % m) {
      chain_a.push_back(ring[i]);
      if (i == imax) break;
    }
    for (std::size_t i = imin;; i = (i + m - 1) % m) {
      chain_b.push_back(ring[i]);
      if (i == imax) break;
    }
    const u32 band_first = le[t[kmin]], band_last = lt[t[kmax]];
    std::size_t sa = 0, ea = 0, sb = 0, eb = 0;  // [s, e): the chains' points in the band
    for (u32 band = band_first; band <= band_last; ++band) {
      const double lo = band == 0 ? -kInf : lv[band - 1], hi = band == nl ? kInf : lv[band];
      while (sa < chain_a.size() && chain_a[sa].value < lo) ++sa;
      while (sb < chain_b.size() && chain_b[sb].value < lo) ++sb;
      ea = std::max(ea, sa);
      eb = std::max(eb, sb);
      while (ea < chain_a.size() && chain_a[ea].value <= hi) ++ea;
      while (eb < chain_b.size() && chain_b[eb].value <= hi) ++eb;
      std::array<Point, 8> poly;
      int n = 0;
      for (std::size_t i = sa; i < ea && n < 8; ++i) poly[n++] = chain_a[i];
      const int na = n;
      for (std::size_t i = eb; i-- > sb;) {
        const u32 id = chain_b[i].id;  // the ends of the chains are shared corners
        if (na > 0 && (id == poly[0].id || id == poly[na - 1].id)) continue;
        if (n == 8) throw Error("cut_at_levels: internal error (piece with more than 8 corners)");
        poly[n++] = chain_b[i];
      }
      if (n < 3) continue;  // cannot happen for a non-constant face; kept safe
      const std::size_t before = out.triangles.size();
      emit_fan(poly, n, out.positions, out);
      record(out.triangles.size() - before, f, band);
    }
  }

  // Writers still see where every triangle came from.
  out.triangle_polygon.resize(out.triangles.size());
  for (std::size_t i = 0; i < out.triangles.size(); ++i)
    out.triangle_polygon[i] = mesh.polygon_of(cut.face_origin[i]);
  out.polygon_count = mesh.triangle_polygon.empty() ? std::max<u32>(mesh.polygon_count, static_cast<u32>(nf))
                                                    : mesh.polygon_count;
  return cut;
}

std::vector<ReebChart> extract_reeb_charts(const Mesh& mesh, const Topology& topology,
                                           const ScalarField& field, const ReebGraph& graph,
                                           std::span<const std::uint32_t> arc_map) {
  if (field.size() != mesh.vertex_count())
    throw Error(fmt::format("extract_reeb_charts: field of {} values for {} vertices", field.size(),
                            mesh.vertex_count()));
  const std::size_t n_arcs = graph.arcs.size();
  for (const u32 a : arc_map)
    if (a >= n_arcs)
      throw Error(fmt::format("extract_reeb_charts: arc_map names arc {} of a graph of {} arcs", a, n_arcs));

  // Cut at every node value: inside a band no contour changes, so each refined face lies in
  // exactly one arc, the one of the contour through its barycentre.
  std::vector<double> levels(graph.nodes.size());
  for (std::size_t i = 0; i < graph.nodes.size(); ++i) levels[i] = graph.nodes[i].value;
  const LevelCut cut = cut_at_levels(mesh, topology, field.values, levels);

  const std::size_t nt = cut.mesh.face_count();
  std::vector<ContourQuery> queries;
  std::vector<u32> queried;  // refined face of each query
  queries.reserve(nt);
  queried.reserve(nt);
  for (u32 t = 0; t < nt; ++t) {
    if (!is_proper(mesh.triangles[cut.face_origin[t]])) continue;  // no interior, no arc
    const Triangle& tri = cut.mesh.triangles[t];
    double c = (cut.values[tri[0]] + cut.values[tri[1]] + cut.values[tri[2]]) / 3.0;
    // An infinite value (no source in a component) asks for the face's top or bottom contour.
    if (std::isinf(c)) c = c > 0 ? std::numeric_limits<double>::max() : std::numeric_limits<double>::lowest();
    if (std::isnan(c)) c = 0;  // +inf and -inf on one face: any level of it
    queries.push_back({cut.face_origin[t], c});
    queried.push_back(t);
  }
  ReebGraphParams params;
  params.queries = queries;
  std::vector<u32> answers;
  const ReebGraph swept = compute_reeb_graph(mesh, topology, field, params, &answers);
  if (answers.size() != queries.size())
    throw Error("extract_reeb_charts: compute_reeb_graph did not answer every query");
  // The sweep's arcs are `graph`'s only if both come from the same inputs (a simplified graph
  // needs its arc_map).
  check_same_sweep(graph, swept, arc_map, "extract_reeb_charts");

  // Group the refined faces by arc (counting sort: refined face order within each chart).
  std::vector<u32> face_arc(queried.size());
  std::vector<u32> start(n_arcs + 1, 0);
  for (std::size_t q = 0; q < queried.size(); ++q) {
    u32 a = answers[q];
    if (a != kInvalid && !arc_map.empty()) a = arc_map[a];
    if (a != kInvalid && a >= n_arcs)
      throw Error("extract_reeb_charts: compute_reeb_graph answered a bad arc");
    face_arc[q] = a;
    if (a != kInvalid) ++start[a + 1];
  }
  for (std::size_t a = 0; a < n_arcs; ++a) start[a + 1] += start[a];
  std::vector<u32> faces(start[n_arcs]);
  std::vector<u32> fill(start.begin(), start.end() - 1);
  for (std::size_t q = 0; q < queried.size(); ++q)
    if (face_arc[q] != kInvalid) faces[fill[face_arc[q]]++] = queried[q];

  const std::size_t nv = mesh.vertex_count();
  std::vector<bool> input_pinched(nv, false);
  for (const u32 v : topology.non_manifold_vertices) input_pinched[v] = true;
  std::vector<ReebChart> charts;
  for (u32 a = 0; a < n_arcs; ++a) {
    if (start[a] == start[a + 1]) continue;
    const std::span<const u32> mine(faces.data() + start[a], faces.data() + start[a + 1]);
    ReebChart chart;
    chart.arc = a;
    chart.mesh = extract_submesh(cut.mesh, mine, &chart.vertex_origin);
    // Split the chart's pinches, but not the input's own: a refined vertex is non-manifold
    // exactly where its original vertex, or the original edge it lies on, is.
    const Topology chart_topo = compute_topology(chart.mesh);
    std::vector<bool> split(chart.mesh.vertex_count(), false);
    bool any = false;
    for (const u32 v : chart_topo.non_manifold_vertices) {
      const u32 r = chart.vertex_origin[v];
      split[v] =
          r < nv ? !input_pinched[r] : topology.edge_faces.row(cut.new_vertex_edge[r - nv]).size() <= 2;
      any = any || split[v];
    }
    if (any) chart.mesh = unpinch(chart.mesh, split, chart.vertex_origin);
    chart.face_origin.reserve(mine.size());
    for (const u32 t : mine) chart.face_origin.push_back(cut.face_origin[t]);
    chart.values.reserve(chart.vertex_origin.size());
    for (const u32 v : chart.vertex_origin) chart.values.push_back(cut.values[v]);
    charts.push_back(std::move(chart));
  }
  return charts;
}

}  // namespace reebshape
