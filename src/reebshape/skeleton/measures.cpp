#include "reebshape/skeleton/measures.hpp"

#include <tbb/enumerable_thread_specific.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "reebshape/common/error.hpp"
#include "reebshape/common/parallel.hpp"
#include "reebshape/mesh/analysis.hpp"

namespace reebshape {

std::string_view measure_kind_name(MeasureKind kind) {
  switch (kind) {
    case MeasureKind::curvature:
      return "curvature";
    case MeasureKind::perimeter:
      return "perimeter";
    case MeasureKind::area:
      return "area";
  }
  return "?";
}

MeasureKind measure_kind_from_name(std::string_view name) {
  for (MeasureKind k : {MeasureKind::curvature, MeasureKind::perimeter, MeasureKind::area})
    if (measure_kind_name(k) == name) return k;
  throw InputError("unknown measure '" + std::string(name) + "' (curvature, perimeter or area)");
}

namespace {

// Eq. 2 of Tierny et al. 2008, g(c) = Σ_v I(v)·(L_e1(v) + L_e2(v)) / (2 P(c)). Departure: with
// params.curvature_points = m > 0 the sum is a quadrature over m pieces of equal length, each
// represented by the contour point nearest its middle, since one index costs O(faces in the
// ball) and the ball grows with the contour (the paper's exact sum would make g cost O(|c|³) on a
// tube).
double contour_curvature(const CurvatureIndexer& indexer, const ContourSample& s, const MeasureParams& params,
                         CurvatureIndexWorkspace& ws) {
  const std::size_t n = s.polyline.size();
  if (n == 0 || !(s.perimeter > 0)) return 0;
  const double radius = params.curvature_radius * s.perimeter / (2 * std::numbers::pi);
  if (!(radius > 0) || !std::isfinite(radius)) return 0;
  const Topology& topo = indexer.topology();
  auto index_at = [&](std::size_t j) {
    const std::uint32_t face = topo.edge_faces.row(s.edges[j])[0];
    return indexer.at_point(face, s.polyline[j], radius, ws).index;
  };
  const bool wrap = s.closed;
  // Half the lengths of the two segments at each point.
  std::vector<double> weight(n, 0.0);
  for (std::size_t j = 0; j + 1 < n || (wrap && j < n); ++j) {
    const std::size_t k = (j + 1) % n;
    const double l = 0.5 * norm(s.polyline[k] - s.polyline[j]);
    weight[j] += l;
    weight[k] += l;
  }
  double total = 0;
  for (double w : weight) total += w;
  if (!(total > 0)) return 0;
  const std::uint32_t m = params.curvature_points;
  if (m == 0 || m >= n) {
    double sum = 0;
    for (std::size_t j = 0; j < n; ++j)
      if (weight[j] > 0) sum += weight[j] * index_at(j);
    return sum / total;
  }
  // The point whose weight interval holds the middle of piece k, for k = 0..m-1.
  double sum = 0, before = 0;
  std::size_t j = 0;
  for (std::uint32_t piece = 0; piece < m; ++piece) {
    const double target = (piece + 0.5) * total / m;
    while (j + 1 < n && before + weight[j] < target) before += weight[j++];
    sum += index_at(j);
  }
  return sum / m;
}

}  // namespace

std::vector<std::vector<ContourMeasures>> compute_contour_measures(
    const CurvatureIndexer& indexer, const ScalarField& field, const ReebGraph& graph,
    const std::vector<std::vector<ContourSample>>& samples, const MeasureParams& params) {
  const Mesh& mesh = indexer.mesh();
  if (samples.size() != graph.arcs.size())
    throw Error("compute_contour_measures: samples do not fit the graph");
  if (graph.face_arc.size() != mesh.face_count() || field.values.size() != mesh.vertex_count())
    throw Error("compute_contour_measures: graph or field does not fit the mesh");
  double surface = 0;
  for (double a : graph.arc_area) surface += a;
  const double scale = surface > 0 ? 1 / std::sqrt(surface) : 0;

  // Swept area: the faces of each arc sorted by barycentre value, with prefix sums of area.
  const std::size_t arcs = graph.arcs.size();
  std::vector<std::uint32_t> offsets(arcs + 1, 0);
  for (std::uint32_t a : graph.face_arc)
    if (a != kInvalid) ++offsets[a + 1];
  for (std::size_t a = 0; a < arcs; ++a) offsets[a + 1] += offsets[a];
  std::vector<std::pair<double, double>> keyed(offsets.back());  // (barycentre value, area)
  {
    std::vector<std::uint32_t> fill(offsets.begin(), offsets.end() - 1);
    for (std::uint32_t f = 0; f < mesh.face_count(); ++f) {
      const std::uint32_t a = graph.face_arc[f];
      if (a == kInvalid) continue;
      const Triangle& t = mesh.triangles[f];
      const double bary = (field.values[t[0]] + field.values[t[1]] + field.values[t[2]]) / 3;
      keyed[fill[a]++] = {bary, triangle_area(mesh, f)};
    }
  }
  std::vector<std::vector<ContourMeasures>> out(arcs);
  for (std::size_t a = 0; a < arcs; ++a) {
    auto first = keyed.begin() + offsets[a], last = keyed.begin() + offsets[a + 1];
    std::sort(first, last);
    for (auto it = first; it != last; ++it) it->second += it == first ? 0 : std::prev(it)->second;
    out[a].resize(samples[a].size());
    for (std::size_t i = 0; i < samples[a].size(); ++i) {
      const ContourSample& s = samples[a][i];
      ContourMeasures& m = out[a][i];
      m.perimeter = s.perimeter;
      m.scaled_perimeter = s.perimeter * scale;
      m.enclosed_area = s.area;
      const auto below = std::lower_bound(first, last, std::pair<double, double>{s.f, -INFINITY});
      m.swept_area = below == first ? 0 : std::prev(below)->second;
    }
  }
  if (!params.compute_curvature) return out;
  // The samples where the index is evaluated: the first and last of each arc, and between them
  // every sample at least curvature_spacing contour radii (along the centroids) from the last one.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> jobs;
  std::vector<std::vector<std::uint8_t>> evaluated(arcs);
  for (std::uint32_t a = 0; a < arcs; ++a) {
    const auto& arc = samples[a];
    evaluated[a].assign(arc.size(), 0);
    double travelled = 0;
    for (std::uint32_t i = 0; i < arc.size(); ++i) {
      if (i > 0) travelled += norm(arc[i].centroid - arc[i - 1].centroid);
      const double radius = arc[i].perimeter / (2 * std::numbers::pi);
      if (i == 0 || i + 1 == arc.size() || travelled >= params.curvature_spacing * radius) {
        evaluated[a][i] = 1;
        jobs.emplace_back(a, i);
        travelled = 0;
      }
    }
  }
  tbb::enumerable_thread_specific<CurvatureIndexWorkspace> workspaces;
  detail::parallel_blocks(jobs.size(), 2, [&](std::size_t begin, std::size_t end) {
    CurvatureIndexWorkspace& ws = workspaces.local();
    for (std::size_t q = begin; q != end; ++q) {
      const auto [a, i] = jobs[q];
      out[a][i].curvature = contour_curvature(indexer, samples[a][i], params, ws);
    }
  });
  // Linear interpolation in f between evaluated samples.
  for (std::uint32_t a = 0; a < arcs; ++a) {
    std::uint32_t last = 0;
    for (std::uint32_t i = 1; i < samples[a].size(); ++i) {
      if (!evaluated[a][i]) continue;
      const double f0 = samples[a][last].f, f1 = samples[a][i].f;
      for (std::uint32_t k = last + 1; k < i; ++k) {
        const double t = f1 > f0 ? (samples[a][k].f - f0) / (f1 - f0) : 0.5;
        out[a][k].curvature = (1 - t) * out[a][last].curvature + t * out[a][i].curvature;
      }
      last = i;
    }
  }
  return out;
}

std::vector<double> level_set_length(const Mesh& mesh, const ScalarField& field,
                                     std::span<const double> levels) {
  if (field.values.size() != mesh.vertex_count())
    throw Error("level_set_length: field does not fit the mesh");
  std::vector<std::uint32_t> order(levels.size());
  for (std::uint32_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](auto a, auto b) { return levels[a] < levels[b]; });
  std::vector<double> sorted(levels.size());
  for (std::size_t i = 0; i < order.size(); ++i) sorted[i] = levels[order[i]];
  std::vector<double> total(levels.size(), 0.0);
  for (const Triangle& t : mesh.triangles) {
    if (!is_proper(t)) continue;
    std::array<std::uint32_t, 3> v{t[0], t[1], t[2]};
    std::sort(v.begin(), v.end(), [&](auto a, auto b) { return field.values[a] < field.values[b]; });
    const double fa = field.values[v[0]], fb = field.values[v[1]], fc = field.values[v[2]];
    if (!(fc > fa)) continue;
    const Vec3 pa = mesh.positions[v[0]], pb = mesh.positions[v[1]], pc = mesh.positions[v[2]];
    auto on = [](Vec3 p, Vec3 q, double fp, double fq, double c) {
      return p + ((c - fp) / (fq - fp)) * (q - p);
    };
    auto i = std::upper_bound(sorted.begin(), sorted.end(), fa);
    for (; i != sorted.end() && *i < fc; ++i) {
      const double c = *i;
      const Vec3 x = on(pa, pc, fa, fc, c);
      const Vec3 y = c < fb ? on(pa, pb, fa, fb, c) : (fc > fb ? on(pb, pc, fb, fc, c) : pb);
      total[i - sorted.begin()] += norm(x - y);
    }
  }
  std::vector<double> out(levels.size());
  for (std::size_t i = 0; i < order.size(); ++i) out[order[i]] = total[i];
  return out;
}

}  // namespace reebshape
