#include "reebshape/skeleton/contour_samples.hpp"

#include <algorithm>
#include <cmath>

#include "reebshape/common/error.hpp"
#include "reebshape/common/parallel.hpp"
#include "reebshape/reeb/contour.hpp"

namespace reebshape {

namespace {

std::uint32_t sample_count(const ContourSamplingParams& params, std::size_t arc_vertices) {
  if (params.samples_per_arc > 0) return params.samples_per_arc;
  const auto k = static_cast<std::uint32_t>(std::lround(std::sqrt(static_cast<double>(arc_vertices))));
  return std::clamp(k, params.min_samples, std::max(params.min_samples, params.max_samples));
}

// `targets`: the graph whose arcs are sampled; `arc_target`: per arc of `original`, its arc in
// `targets` (identity when they are the same graph).
std::vector<std::vector<ContourSample>> sample(const Mesh& mesh, const Topology& topology,
                                               const ScalarField& field, const ReebGraph& original,
                                               const ReebGraph& targets,
                                               std::span<const std::uint32_t> arc_target,
                                               const ContourSamplingParams& params) {
  const std::size_t target_count = targets.arcs.size();
  // Original arcs grouped by target arc.
  Csr members;
  members.offsets.assign(target_count + 1, 0);
  for (std::uint32_t t : arc_target) {
    if (t == kInvalid || t >= target_count)
      throw Error("sample_arc_contours: arc map does not fit the graph");
    ++members.offsets[t + 1];
  }
  for (std::size_t t = 0; t < target_count; ++t) members.offsets[t + 1] += members.offsets[t];
  members.values.resize(arc_target.size());
  {
    std::vector<std::uint32_t> fill(members.offsets.begin(), members.offsets.end() - 1);
    for (std::uint32_t a = 0; a < arc_target.size(); ++a) members.values[fill[arc_target[a]]++] = a;
  }
  std::vector<ArcLevelQuery> queries;
  std::vector<std::uint32_t> query_target;
  std::vector<double> sorted_levels(params.levels), levels;
  std::sort(sorted_levels.begin(), sorted_levels.end());
  if (!std::all_of(sorted_levels.begin(), sorted_levels.end(), [](double f) { return std::isfinite(f); }))
    throw InputError("sample_arc_contours: a level is not finite");
  std::vector<std::vector<ContourSample>> out(target_count);
  for (std::uint32_t t = 0; t < target_count; ++t) {
    const ReebArc& arc = targets.arcs[t];
    if (targets.nodes[arc.lower].vertex == targets.nodes[arc.upper].vertex) continue;  // zero length
    const double lo = targets.nodes[arc.lower].value, hi = targets.nodes[arc.upper].value;
    if (!(hi > lo) || !std::isfinite(hi - lo)) continue;  // a plateau or an unreached component
    levels.clear();
    if (!params.levels.empty()) {
      for (double f : sorted_levels)
        if (lo < f && f < hi) levels.push_back(f);
    } else if (params.every_vertex) {
      double previous = lo;
      for (std::uint32_t v : targets.arc_vertices.row(t)) {
        const double x = field.values[v];
        if (x > previous) levels.push_back(0.5 * (previous + x));
        previous = std::max(previous, x);
      }
      if (hi > previous) levels.push_back(0.5 * (previous + hi));
    } else {
      const std::uint32_t k = sample_count(params, targets.arc_vertices.row(t).size());
      for (std::uint32_t i = 0; i < k; ++i) levels.push_back(lo + (i + 0.5) * (hi - lo) / k);
    }
    for (double f : levels) {
      // The largest original arc of this target whose open range holds f.
      std::uint32_t best = kInvalid;
      for (std::uint32_t a : members.row(t)) {
        const ReebArc& oa = original.arcs[a];
        if (!(original.nodes[oa.lower].value < f && f < original.nodes[oa.upper].value)) continue;
        if (best == kInvalid || original.arc_area[a] > original.arc_area[best]) best = a;
      }
      if (best == kInvalid) continue;
      queries.push_back({best, f});
      query_target.push_back(t);
    }
  }
  ReebGraphParams rp;
  rp.arc_levels = queries;
  std::vector<ContourSeed> seeds;
  const ReebGraph again = compute_reeb_graph(mesh, topology, field, rp, nullptr, &seeds);
  check_same_sweep(original, again, {}, "sample_arc_contours");
  // Traced in parallel (each contour is independent), then appended in query order, which is
  // increasing f per arc.
  std::vector<ContourSample> traced(queries.size());
  std::vector<std::uint8_t> found(queries.size(), 0);
  detail::parallel_blocks(queries.size(), 16, [&](std::size_t begin, std::size_t end) {
    for (std::size_t q = begin; q != end; ++q) {
      if (seeds[q].edge == kInvalid) continue;  // the level rounds onto an end of the arc
      Contour c = trace_contour(mesh, topology, field, seeds[q], queries[q].value);
      ContourSample& s = traced[q];
      s.f = queries[q].value;
      s.perimeter = c.length;
      s.area = c.area;
      s.centroid = c.centroid;
      s.closed = c.closed;
      s.branching = c.branching;
      s.polyline = std::move(c.points);
      s.edges = std::move(c.edges);
      found[q] = 1;
    }
  });
  for (std::size_t q = 0; q < queries.size(); ++q)
    if (found[q]) out[query_target[q]].push_back(std::move(traced[q]));
  return out;
}

}  // namespace

std::vector<std::vector<ContourSample>> sample_arc_contours(const Mesh& mesh, const Topology& topology,
                                                            const ScalarField& field, const ReebGraph& graph,
                                                            const ContourSamplingParams& params) {
  std::vector<std::uint32_t> identity(graph.arcs.size());
  for (std::uint32_t a = 0; a < identity.size(); ++a) identity[a] = a;
  return sample(mesh, topology, field, graph, graph, identity, params);
}

std::vector<std::vector<ContourSample>> sample_arc_contours(const Mesh& mesh, const Topology& topology,
                                                            const ScalarField& field, const ReebGraph& graph,
                                                            const ReebSimplification& simplified,
                                                            const ContourSamplingParams& params) {
  if (simplified.arc_map.size() != graph.arcs.size()) {
    throw Error("sample_arc_contours: the simplification is not of this graph");
  }
  return sample(mesh, topology, field, graph, simplified.graph, simplified.arc_map, params);
}

}  // namespace reebshape
