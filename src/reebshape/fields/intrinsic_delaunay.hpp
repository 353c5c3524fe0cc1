/// \file
/// Intrinsic Delaunay triangulation by edge flips on the edge-length metric (Fisher, Springborn,
/// Schröder, Bobenko, 2007).
///
/// Inputs: a mesh, its topology, IntrinsicDelaunayParams.
/// Outputs: a LengthTriangulation of the same vertices and surface (as many faces; face f is
/// generally not the mesh's face f), and optionally a report of the flips.
/// Throws: nothing (the flip count is capped against round-off).
/// Cost: O(E) plus O(1) per flip (a stack of edges to check), at most max_flips_per_edge x E flips.
#pragma once

#include <cstddef>

#include "reebshape/fields/laplacian.hpp"
#include "reebshape/mesh/mesh.hpp"
#include "reebshape/mesh/topology.hpp"

namespace reebshape {

struct IntrinsicDelaunayParams {
  /// An edge is flipped while cot(alpha) + cot(beta) < -tolerance (alpha, beta: the angles
  /// opposite it); a small tolerance keeps round-off from cycling on co-circular quads.
  double tolerance = 1e-10;
  /// A flip is refused when a new triangle would have area <= degenerate_epsilon * (longest
  /// side)^2 (the same test as CotanParams).
  double degenerate_epsilon = 1e-8;
  /// Safety cap: at most max_flips_per_edge * (number of edges) flips (the algorithm provably
  /// terminates in exact arithmetic; the cap only guards against round-off).
  std::size_t max_flips_per_edge = 50;
};

struct IntrinsicDelaunayReport {
  std::size_t flips = 0;
  std::size_t flippable_edges = 0;         ///< interior edges that may be flipped (see below)
  std::size_t non_delaunay_remaining = 0;  ///< flippable edges still not Delaunay at the end
};

/// Flips edges of the mesh's intrinsic metric until every flippable edge is locally Delaunay
/// (Fisher, Springborn, Schröder, Bobenko, SGP 2007; Sharp, Soliman, Crane, "Navigating
/// intrinsic triangulations", SIGGRAPH 2019). Vertices are the mesh's; the surface and its
/// metric are unchanged, only the triangulation of it. The cotan Laplacian of the result has
/// non-negative weights (Bobenko & Springborn 2007), hence a maximum principle.
///
/// When to use it: on poor triangulations (obtuse or sliver triangles, anisotropic or skewed
/// tessellations, as CAD exports and scans often have), where the mesh's own cotan Laplacian has
/// negative weights and the heat method's distance is biased. On good meshes it changes little.
///
/// Flippable edges: exactly two faces, both with three distinct ids, traversing the edge in
/// opposite directions (locally orientable). Boundary, non-manifold and inconsistently oriented
/// edges are kept as they are, and so are edges whose flip would give a degenerate triangle or
/// a self-edge.
///
/// Inputs: mesh, its topology (compute_topology(mesh)). Output: a triangulation of the same
/// vertex set with as many faces as the mesh; face f is generally not the mesh's face f.
LengthTriangulation intrinsic_delaunay(const Mesh& mesh, const Topology& topology,
                                       const IntrinsicDelaunayParams& params = {},
                                       IntrinsicDelaunayReport* report = nullptr);

}  // namespace reebshape
