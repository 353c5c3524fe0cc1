#include "reebshape/fields/feature_points.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>

#include "reebshape/common/error.hpp"
#include "reebshape/fields/geodesic_dijkstra.hpp"

namespace reebshape {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Strict order of the simulation of simplicity: by value, then by vertex id.
bool above(const std::vector<double>& f, std::uint32_t a, std::uint32_t b) {
  return f[a] > f[b] || (f[a] == f[b] && a > b);
}

// Per component, the vertex with the largest finite value (SoS ties); kInvalid if none.
std::vector<std::uint32_t> argmax_per_component(const Topology& topology, const std::vector<double>& f) {
  std::vector<std::uint32_t> best(topology.component_count, kInvalid);
  for (std::uint32_t v = 0; v < f.size(); ++v) {
    const std::uint32_t c = topology.vertex_component[v];
    if (c == kInvalid || !std::isfinite(f[v])) continue;
    if (best[c] == kInvalid || above(f, v, best[c])) best[c] = v;
  }
  return best;
}

std::vector<std::uint32_t> valid(const std::vector<std::uint32_t>& ids) {
  std::vector<std::uint32_t> out;
  for (std::uint32_t v : ids)
    if (v != kInvalid) out.push_back(v);
  return out;
}

// Maxima of f over graph balls of radius[component] around each vertex. 1-ring maxima are the
// only candidates (a ball maximum is a 1-ring maximum), so the balls are grown only around them.
std::vector<std::uint32_t> ball_maxima(const Mesh& mesh, const Topology& topology,
                                       const std::vector<double>& f, const std::vector<double>& radius) {
  std::vector<std::uint32_t> out;
  for (std::uint32_t v = 0; v < f.size(); ++v) {
    const std::uint32_t c = topology.vertex_component[v];
    if (c == kInvalid || !std::isfinite(f[v])) continue;
    bool candidate = true;
    for (std::uint32_t u : topology.vertex_vertices.row(v))
      if (above(f, u, v)) {
        candidate = false;
        break;
      }
    if (!candidate) continue;
    bool maximum = true;
    for (const BallVertex& b : edge_graph_ball(mesh, topology, v, radius[c]))
      if (above(f, b.vertex, v)) {
        maximum = false;
        break;
      }
    if (maximum) out.push_back(v);
  }
  return out;
}

}  // namespace

std::vector<BallVertex> edge_graph_ball(const Mesh& mesh, const Topology& topology, std::uint32_t center,
                                        double radius) {
  // Distances live in a small map, not a V-sized array, so a ball costs its size only.
  struct Sparse {
    std::unordered_map<std::uint32_t, double> d;
    double get(std::uint32_t v) const {
      const auto it = d.find(v);
      return it == d.end() ? kInf : it->second;
    }
    void set(std::uint32_t v, double x) { d[v] = x; }
  } store;
  std::vector<BallVertex> out;
  dijkstra_sweep(mesh, topology, std::span<const std::uint32_t>(&center, 1), radius, store,
                 [&](std::uint32_t v, double d) {
                   out.push_back({v, d});
                 });
  return out;
}

FeaturePoints find_feature_points(const Mesh& mesh, const Topology& topology, const HeatGeodesicSolver& heat,
                                  const FeaturePointParams& params) {
  for (double p : {params.neighbourhood, params.tolerance, params.merge_radius})
    if (!(p >= 0 && p <= 1))
      throw InputError("feature points: radii are fractions of the diameter, in [0, 1]");
  const std::size_t nc = topology.component_count;

  // Double sweep, all components at once: one source per component keeps them independent.
  std::vector<std::uint32_t> lowest(nc, kInvalid);
  for (std::uint32_t v = 0; v < mesh.vertex_count(); ++v) {
    const std::uint32_t c = topology.vertex_component[v];
    if (c != kInvalid && lowest[c] == kInvalid) lowest[c] = v;
  }
  const std::vector<double> d0 = heat.distance(valid(lowest));
  const std::vector<std::uint32_t> s1 = argmax_per_component(topology, d0);
  const std::vector<double> f1 = heat.distance(valid(s1));
  const std::vector<std::uint32_t> s2 = argmax_per_component(topology, f1);
  const std::vector<double> f2 = heat.distance(valid(s2));

  FeaturePoints out;
  out.diameter_ends.resize(nc);
  out.diameter.assign(nc, 0.0);
  std::vector<double> neighbourhood(nc), tolerance(nc), merge(nc);
  for (std::size_t c = 0; c < nc; ++c) {
    out.diameter_ends[c] = {s1[c], s2[c]};
    if (s2[c] != kInvalid) out.diameter[c] = f1[s2[c]];
    neighbourhood[c] = params.neighbourhood * out.diameter[c];
    tolerance[c] = params.tolerance * out.diameter[c];
    merge[c] = params.merge_radius * out.diameter[c];
  }

  const std::vector<std::uint32_t> e1 = ball_maxima(mesh, topology, f1, neighbourhood);
  const std::vector<std::uint32_t> e2 = ball_maxima(mesh, topology, f2, neighbourhood);
  std::vector<std::uint8_t> in_e2(mesh.vertex_count(), 0);
  for (std::uint32_t v : e2) in_e2[v] = 1;

  // Candidates: the diameter's ends, then the points of E1 that E2 confirms.
  std::vector<std::uint32_t> candidates;
  for (std::size_t c = 0; c < nc; ++c)
    for (std::uint32_t s : out.diameter_ends[c])
      if (s != kInvalid) candidates.push_back(s);
  const auto ends = static_cast<std::ptrdiff_t>(candidates.size());
  for (std::uint32_t v : e1) {
    const double tol = tolerance[topology.vertex_component[v]];
    for (const BallVertex& b : edge_graph_ball(mesh, topology, v, tol))
      if (in_e2[b.vertex]) {
        candidates.push_back(v);
        break;
      }
  }
  const auto strength = [&](std::uint32_t v) { return f1[v] + f2[v]; };
  // A confirmed point sits where f1 peaks, on the side of the extremity away from s1; the tip is
  // where both distances are large: the maximum of f1 + f2 within the neighbourhood.
  if (params.refine) {
    for (auto it = candidates.begin() + ends; it != candidates.end(); ++it) {
      std::uint32_t best = *it;
      for (const BallVertex& b : edge_graph_ball(mesh, topology, *it, neighbourhood[topology.vertex_component[*it]]))
        if (strength(b.vertex) > strength(best) || (strength(b.vertex) == strength(best) && b.vertex > best)) best = b.vertex;
      *it = best;
    }
  }
  // Stronger first: farther from both diameter ends; the diameter's ends lead.
  std::stable_sort(candidates.begin() + ends, candidates.end(),
                   [&](std::uint32_t a, std::uint32_t b) { return strength(a) > strength(b); });
  std::vector<std::uint8_t> taken(mesh.vertex_count(), 0);  // within merge radius of a kept point
  std::vector<std::uint32_t> kept;
  for (std::uint32_t v : candidates) {
    if (taken[v]) continue;
    kept.push_back(v);
    for (const BallVertex& b : edge_graph_ball(mesh, topology, v, merge[topology.vertex_component[v]]))
      taken[b.vertex] = 1;
  }
  std::sort(kept.begin(), kept.end(), [&](std::uint32_t a, std::uint32_t b) {
    const std::uint32_t ca = topology.vertex_component[a], cb = topology.vertex_component[b];
    return ca < cb || (ca == cb && a < b);
  });
  out.vertices = kept;
  for (std::uint32_t v : kept) out.component_of.push_back(topology.vertex_component[v]);
  return out;
}

ScalarField feature_distance_field(const Topology& topology, const HeatGeodesicSolver& heat,
                                   const FeaturePoints& features) {
  std::vector<double> d = heat.distance(features.vertices);
  std::vector<double> top(topology.component_count, 0.0);
  for (std::uint32_t v = 0; v < d.size(); ++v) {
    const std::uint32_t c = topology.vertex_component[v];
    if (c != kInvalid && std::isfinite(d[v])) top[c] = std::max(top[c], d[v]);
  }
  for (std::uint32_t v = 0; v < d.size(); ++v) {
    const std::uint32_t c = topology.vertex_component[v];
    if (c == kInvalid || !std::isfinite(d[v])) {
      d[v] = 1.0;
    } else {
      d[v] = top[c] > 0 ? d[v] / top[c] : 0.0;
    }
  }
  return make_scalar_field("features", std::move(d));
}

}  // namespace reebshape
