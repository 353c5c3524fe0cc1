#include "reebshape/retrieval/signature.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "reebshape/common/error.hpp"
#include "reebshape/common/parallel.hpp"
#include "reebshape/mesh/analysis.hpp"
#include "reebshape/reeb/level_cut.hpp"

namespace reebshape {

namespace {

/// v in [0, 1] over [lo, hi] (finite, lo < hi); +infinity (a component without a source) and
/// anything else not finite is 1, the far end. Halves first, so that a range of given values
/// wider than the largest double (-1e308 to 1e308) does not overflow.
double normalized_f(double v, double lo, double hi) {
  if (!std::isfinite(v)) return 1.0;
  const double t = (0.5 * v - 0.5 * lo) / (0.5 * hi - 0.5 * lo);
  return std::isfinite(t) ? std::clamp(t, 0.0, 1.0) : 1.0;
}

/// The mesh centred on its bounding box and scaled into [-1, 1]: the signature is invariant to
/// translation and scale, and this way no area or squared length of huge (1e300) or tiny (1e-300)
/// coordinates overflows or underflows.
Mesh unit_mesh(const Mesh& mesh) {
  Vec3 lo{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
          std::numeric_limits<double>::infinity()};
  Vec3 hi = -lo;
  for (const Triangle& t : mesh.triangles)
    for (std::uint32_t v : t)
      for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], mesh.positions[v][k]), hi[k] = std::max(hi[k], mesh.positions[v][k]);
  Mesh out = mesh;
  if (!(lo.x <= hi.x)) return out;  // no face
  const Vec3 centre = 0.5 * lo + 0.5 * hi;  // halves first: no overflow
  double half = 0;
  for (int k = 0; k < 3; ++k) half = std::max(half, 0.5 * hi[k] - 0.5 * lo[k]);
  if (!(half > 0) || !std::isfinite(half)) return out;
  const double scale = 1.0 / half;
  if (!std::isfinite(scale)) return out;
  for (Vec3& p : out.positions) p = (p - centre) * scale;
  return out;
}

/// Empty bins (NaN) take the linear interpolation of their nearest filled neighbours (the end
/// bins copy the nearest one); all empty gives zeros.
void fill_empty_bins(std::vector<double>& bins) {
  const std::size_t n = bins.size();
  std::size_t previous = n;  // last filled bin
  for (std::size_t k = 0; k < n; ++k) {
    if (std::isnan(bins[k])) continue;
    if (previous == n) {
      for (std::size_t j = 0; j < k; ++j) bins[j] = bins[k];
    } else {
      for (std::size_t j = previous + 1; j < k; ++j) {
        const double t = static_cast<double>(j - previous) / static_cast<double>(k - previous);
        bins[j] = (1 - t) * bins[previous] + t * bins[k];
      }
    }
    previous = k;
  }
  if (previous == n) {
    std::fill(bins.begin(), bins.end(), 0.0);
  } else {
    for (std::size_t j = previous + 1; j < n; ++j) bins[j] = bins[previous];
  }
}

/// The chart's signature along t ∈ [0, 1], t = 0 at the chart's extremum for a disk (so a tip
/// and a cap compare from their apex), at its lower end otherwise.
ChartSignature chart_signature(const ReebChart& chart, const ReebGraph& graph, double f_min, double f_max,
                               const SignatureParams& params, double shape_area) {
  ChartSignature sig;
  sig.arc = chart.arc;
  const ReebArc& arc = graph.arcs[chart.arc];
  sig.lower_node = arc.lower;
  sig.upper_node = arc.upper;
  sig.f_lower = normalized_f(graph.nodes[arc.lower].value, f_min, f_max);
  sig.f_upper = normalized_f(graph.nodes[arc.upper].value, f_min, f_max);

  const Mesh& m = chart.mesh;
  const ChartUnfolding unfolding = unfold_chart(m, chart.values, params.unfold);
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (double v : chart.values)
    if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
  bool reversed = false;
  if (unfolding.ok && unfolding.boundary_loops == 1) {
    sig.kind = ChartKind::disk;
    // The extremum is the end of f farther from the boundary.
    double boundary_f = 0;
    std::size_t count = 0;
    for (std::uint32_t v : unfolding.loops[0]) boundary_f += chart.values[v], ++count;
    boundary_f /= static_cast<double>(std::max<std::size_t>(count, 1));
    reversed = std::abs(boundary_f - lo) < std::abs(boundary_f - hi);
  } else if (unfolding.ok) {
    sig.kind = ChartKind::annulus;
  } else {
    sig.kind = ChartKind::other;
  }

  const std::size_t bins = std::max<std::uint32_t>(params.distortion_bins, 1);
  std::vector<double> a3(bins, 0.0), a2(bins, 0.0);
  double s3 = 0, s2 = 0;
  if (!(hi > lo)) lo = 0, hi = 1;
  for (std::size_t f = 0; f < m.face_count(); ++f) {
    const Triangle& t = m.triangles[f];
    if (!is_proper(t)) continue;
    const double fc = chart.values[t[0]] / 3 + chart.values[t[1]] / 3 + chart.values[t[2]] / 3;  // no overflow
    double s = normalized_f(fc, lo, hi);
    if (reversed) s = 1.0 - s;
    const auto k = std::min(bins - 1, static_cast<std::size_t>(std::clamp(s, 0.0, 1.0) * static_cast<double>(bins)));
    const double area3 = triangle_area(m, f);
    a3[k] += area3;
    s3 += area3;
    if (unfolding.ok) {
      const auto& p = unfolding.uv;
      const double area2 =
          0.5 * std::abs((p[t[1]][0] - p[t[0]][0]) * (p[t[2]][1] - p[t[0]][1]) -
                         (p[t[1]][1] - p[t[0]][1]) * (p[t[2]][0] - p[t[0]][0]));
      a2[k] += area2;
      s2 += area2;
    }
  }
  sig.area_ratio = shape_area > 0 ? s3 / shape_area : 0.0;
  if (!unfolding.ok) {
    // No canonical domain: the reference measure is the f range itself (each bin an equal share).
    std::fill(a2.begin(), a2.end(), 1.0);
    s2 = static_cast<double>(bins);
  }
  std::vector<double> values(bins, std::numeric_limits<double>::quiet_NaN());
  if (s3 > 0 && s2 > 0)
    for (std::size_t k = 0; k < bins; ++k)
      if (a3[k] > 0 && a2[k] > 0) values[k] = std::log2((a3[k] / s3) / (a2[k] / s2));
  fill_empty_bins(values);
  sig.distortion.assign(values.begin(), values.end());
  return sig;
}

/// splitmix64: a tiny, fully specified generator, so that D2 is the same on every platform
/// (std:: distributions are implementation-defined).
struct SplitMix {
  std::uint64_t state;
  std::uint64_t next() {
    std::uint64_t z = (state += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  }
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
};

}  // namespace

std::string_view chart_kind_name(ChartKind kind) {
  switch (kind) {
    case ChartKind::disk: return "disk";
    case ChartKind::annulus: return "annulus";
    case ChartKind::other: return "other";
  }
  return "?";
}

std::vector<float> d2_distribution(const Mesh& input, std::uint32_t points, std::uint32_t bins, std::uint64_t seed) {
  const Mesh mesh = unit_mesh(input);  // D2 is scale invariant; no distance overflows
  std::vector<float> histogram(std::max<std::uint32_t>(bins, 1), 0.0f);
  std::vector<double> cumulative;
  std::vector<std::uint32_t> faces;
  double total = 0;
  for (std::uint32_t f = 0; f < mesh.face_count(); ++f) {
    const double a = triangle_area(mesh, f);
    if (!(a > 0) || !std::isfinite(a)) continue;
    total += a;
    cumulative.push_back(total);
    faces.push_back(f);
  }
  if (faces.empty() || points < 2) return histogram;
  SplitMix rng{seed};
  std::vector<Vec3> p(points);
  for (Vec3& x : p) {
    const double r = rng.uniform() * total;
    const auto it = std::upper_bound(cumulative.begin(), cumulative.end(), r);
    const std::size_t k = std::min<std::size_t>(static_cast<std::size_t>(it - cumulative.begin()), faces.size() - 1);
    const Triangle& t = mesh.triangles[faces[k]];
    // Uniform on the triangle (Osada et al. 2002, eq. 1).
    const double s = std::sqrt(rng.uniform()), u = rng.uniform();
    x = (1 - s) * mesh.positions[t[0]] + s * (1 - u) * mesh.positions[t[1]] + s * u * mesh.positions[t[2]];
  }
  std::vector<double> d;
  d.reserve(static_cast<std::size_t>(points) * (points - 1) / 2);
  double sum = 0;
  for (std::uint32_t i = 0; i < points; ++i)
    for (std::uint32_t j = i + 1; j < points; ++j) {
      d.push_back(norm(p[i] - p[j]));
      sum += d.back();
    }
  const double mean = sum / static_cast<double>(d.size());
  if (!(mean > 0) || !std::isfinite(mean)) {
    histogram[0] = 1.0f;
    return histogram;
  }
  std::vector<double> h(histogram.size(), 0.0);
  for (double x : d) {
    const double s = x / mean / kD2Range * static_cast<double>(h.size());
    h[std::min(h.size() - 1, static_cast<std::size_t>(s))] += 1.0;
  }
  for (std::size_t k = 0; k < h.size(); ++k) histogram[k] = static_cast<float>(h[k] / static_cast<double>(d.size()));
  return histogram;
}

ShapeCharts compute_shape_charts(const Mesh& input, const SignatureParams& params) {
  const Mesh mesh = unit_mesh(input);
  const PipelineResult run = run_pipeline(mesh, params.pipeline, Stage::graph);
  const ReebGraph& graph = run.final_graph();
  const ReebSimplification* simplification = run.simplification();
  std::span<const std::uint32_t> arc_map;
  if (simplification) arc_map = simplification->arc_map;
  const std::vector<ReebChart> charts = extract_reeb_charts(mesh, run.topology, run.field.field, graph, arc_map);

  double f_min = std::numeric_limits<double>::infinity(), f_max = -f_min;
  for (const ReebNode& n : graph.nodes)
    if (std::isfinite(n.value)) f_min = std::min(f_min, n.value), f_max = std::max(f_max, n.value);
  if (!(f_max > f_min)) f_min = 0, f_max = 1;

  ShapeCharts out;
  ShapeSignature& sig = out.signature;
  for (std::size_t f = 0; f < mesh.face_count(); ++f)
    if (is_proper(mesh.triangles[f])) sig.area += triangle_area(mesh, f);
  sig.faces = static_cast<std::uint32_t>(mesh.face_count());
  sig.node_count = static_cast<std::uint32_t>(graph.nodes.size());
  sig.node_f.reserve(graph.nodes.size());
  for (const ReebNode& n : graph.nodes) sig.node_f.push_back(normalized_f(n.value, f_min, f_max));
  const std::int64_t loops = graph.loop_count();
  sig.genus_loops = static_cast<std::uint32_t>(std::max<std::int64_t>(loops, 0));

  std::vector<std::uint8_t> face_on_boundary(mesh.face_count(), 0);
  for (std::uint32_t e : run.topology.boundary_edges)
    for (std::uint32_t f : run.topology.edge_faces.row(e)) face_on_boundary[f] = 1;
  sig.charts.resize(charts.size());
  detail::parallel_blocks(charts.size(), 1, [&](std::size_t begin, std::size_t end) {
    for (std::size_t c = begin; c < end; ++c) {
      sig.charts[c] = chart_signature(charts[c], graph, f_min, f_max, params, sig.area);
      for (std::uint32_t f : charts[c].face_origin)
        if (face_on_boundary[f]) sig.charts[c].on_boundary = true;
    }
  });
  sig.d2 = d2_distribution(mesh, params.d2_points, params.d2_bins, params.d2_seed);

  std::vector<std::uint32_t> arc_chart(graph.arcs.size(), kInvalid);
  for (std::size_t c = 0; c < charts.size(); ++c) arc_chart[charts[c].arc] = static_cast<std::uint32_t>(c);
  out.face_chart.assign(mesh.face_count(), kInvalid);
  for (std::size_t f = 0; f < mesh.face_count() && f < graph.face_arc.size(); ++f)
    if (graph.face_arc[f] != kInvalid) out.face_chart[f] = arc_chart[graph.face_arc[f]];
  return out;
}

ShapeSignature compute_shape_signature(const Mesh& mesh, const SignatureParams& params) {
  return compute_shape_charts(mesh, params).signature;
}

}  // namespace reebshape
