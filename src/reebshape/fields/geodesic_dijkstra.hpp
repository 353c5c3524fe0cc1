/// \file
/// Graph distance along mesh edges (Dijkstra, 1959): the cheap approximation of the geodesic distance.
///
/// Inputs: mesh, topology (its vertex_vertices), source vertex ids.
/// Outputs: per vertex, the shortest path length along edges to the nearest source; +infinity
/// where no source is connected.
/// Throws: InputError naming the id and the vertex count if a source is out of range; Error when
/// the topology is not the mesh's.
/// Cost: O(E log V); dijkstra_sweep only visits the vertices within its radius (or that new
/// sources take over).
#pragma once

#include <cmath>
#include <cstdint>
#include <functional>
#include <queue>
#include <span>
#include <utility>
#include <vector>

#include "reebshape/mesh/mesh.hpp"
#include "reebshape/mesh/topology.hpp"

namespace reebshape {

/// Shortest paths through the edge graph (Dijkstra 1959), edge weight = Euclidean length.
/// Biased upward: a path along edges is never shorter than the geodesic (up to chords being
/// shorter than arcs on curved surfaces). On a square grid split by diagonals it overestimates by
/// up to ~8% between edge directions (measured 8.2%) and up to 41% across the diagonals, and
/// refining the mesh does not remove the bias. Exact along straight chains of edges. Use the
/// heat method (geodesic_heat.hpp) when accuracy matters; this is for quick estimates and tests.
///
/// Inputs:
///   mesh      V positions, F triangles
///   topology  compute_topology(mesh) (its vertex_vertices adjacency is used)
///   sources   vertex ids (duplicates allowed), each at distance 0
/// Output: V distances; +infinity for vertices not connected to a source (other components,
/// unreferenced vertices). Edges with a non-finite length are skipped.
/// Throws InputError naming the id and the vertex count if a source is out of range.
std::vector<double> dijkstra_distance(const Mesh& mesh, const Topology& topology,
                                      std::span<const std::uint32_t> sources);

/// The one Dijkstra sweep behind every edge-graph distance of reebshape (full fields, bounded
/// balls, incremental farthest point sampling). Starting from `sources` at distance 0, it lowers
/// the distances held by `store` (get(v) -> double, +inf when unknown; set(v, d)), never beyond
/// `radius`, and calls settle(v, d) once for each vertex whose distance it fixed, in increasing
/// order. A store that already holds distances (say to earlier sources) is only improved, so
/// the sweep visits only the vertices the new sources take over.
template <class Store, class Settle>
void dijkstra_sweep(const Mesh& mesh, const Topology& topology, std::span<const std::uint32_t> sources,
                    double radius, Store& store, Settle&& settle) {
  using Item = std::pair<double, std::uint32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> heap;
  for (const std::uint32_t s : sources)
    if (store.get(s) != 0) {
      store.set(s, 0.0);
      heap.push({0.0, s});
    }
  while (!heap.empty()) {
    const auto [d, v] = heap.top();
    heap.pop();
    if (d > store.get(v)) continue;  // stale entry
    settle(v, d);
    for (const std::uint32_t w : topology.vertex_vertices.row(v)) {
      const double nd = d + norm(mesh.positions[w] - mesh.positions[v]);
      if (!std::isfinite(nd) || nd > radius) continue;
      if (nd < store.get(w)) {
        store.set(w, nd);
        heap.push({nd, w});
      }
    }
  }
}

/// Same, building the topology first.
std::vector<double> dijkstra_distance(const Mesh& mesh, std::span<const std::uint32_t> sources);

}  // namespace reebshape
