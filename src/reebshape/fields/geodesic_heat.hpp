/// \file
/// Geodesic distance by the heat method, with a reusable factorization (Crane, Weischedel,
/// Wardetzky, 2013).
///
/// Method, conventions of the result and measured accuracy: HeatGeodesicSolver.
///
/// Inputs: a mesh, its topology, HeatGeodesicParams; per query, source vertex ids.
/// Outputs: per vertex, the approximate geodesic distance to the nearest source (sources exactly 0;
/// +infinity where no source is connected).
/// Throws: InputError on a source id out of range; Error if a factorization fails.
/// Cost: two sparse Cholesky factorizations at construction (three with boundaries), then two or
/// three back-substitutions and two passes over the faces per query.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "reebshape/fields/intrinsic_delaunay.hpp"
#include "reebshape/mesh/mesh.hpp"
#include "reebshape/mesh/topology.hpp"

namespace reebshape {

struct HeatGeodesicParams {
  /// Time step t = time_step_factor * h^2, h = mean side length of the non-degenerate faces. The paper's
  /// choice is 1; larger values smooth the distance (and its cut locus), smaller ones approach
  /// the exact distance until round-off and mesh anisotropy take over.
  double time_step_factor = 1.0;
  /// Build the operators on the intrinsic Delaunay triangulation (see intrinsic_delaunay.hpp for
  /// when it pays off: obtuse and sliver triangles; the plain cotan Laplacian underestimates
  /// distances there, 22 % on a sphere stretched 3x). Costs a topology and the flips at set-up.
  /// On by default (as in the CLI since issue 3); false gives the textbook operator.
  bool intrinsic_delaunay = true;
  /// Where the mesh has boundary edges, heat flow u = average of the Neumann solution and the
  /// Dirichlet (u = 0 on the boundary) one, as the paper recommends: Neumann alone bends
  /// the distance's level sets to meet the boundary at right angles, Dirichlet alone bends
  /// them parallel to it. Costs one more factorization and one more solve per query. With
  /// false, Neumann only. Ignored on closed meshes. The Poisson step is always Neumann.
  bool average_boundary_conditions = true;
  /// Fill-reducing ordering for the Cholesky factors: geometric nested dissection (recursive
  /// median cuts of the vertex positions along the axis giving the smallest separator), or
  /// false for CHOLMOD's own choice (AMD), which is always used with intrinsic_delaunay. Measured on tori:
  /// factorization flops 2.0e8 vs AMD's 3.3e8 at 60k faces, 1.15e9 vs 2.57e9 at 200k (METIS: 1.7e8, 1.0e9,
  /// but its analysis costs more than the factorization saves). Any ordering gives the same factor up to
  /// round-off.
  bool geometric_ordering = true;
  /// Faces with area <= degenerate_epsilon * (longest side)^2 are left out (CotanParams).
  double degenerate_epsilon = 1e-8;
  IntrinsicDelaunayParams delaunay;  ///< used when intrinsic_delaunay
};

/// Numbers of the set-up, for reports.
struct HeatGeodesicInfo {
  std::size_t vertices = 0, faces = 0;
  std::size_t skipped_faces = 0;  ///< degenerate faces left out of the operators
  std::size_t components = 0;     ///< connected through used faces (one pinned vertex each)
  std::size_t boundary_vertices = 0;
  std::size_t flips = 0;  ///< intrinsic Delaunay flips (0 when not asked)
  double time_step = 0;
  double mean_edge_length = 0;
};

/// The heat method (Crane, Weischedel, Wardetzky, "Geodesics in heat: a new approach to
/// computing distance based on heat flow", ACM TOG 32(5), 2013): for sources S,
///   1. heat flow   (M + t K) u = delta_S          (one implicit Euler step)
///   2. direction   X = -grad u / |grad u|          per face
///   3. Poisson     K phi = -div X                  (integrated divergence at the vertices)
///   4. shift       phi -= min over S of phi, per component
/// with K the cotan stiffness matrix (-Laplacian) and M the barycentric lumped mass. Both systems
/// are factorized once at construction with CHOLMOD's supernodal Cholesky (side by side on two
/// threads; see geometric_ordering for the fill-reducing ordering), so each query costs two
/// back-substitutions (three with averaged boundary conditions) and two passes over the faces.
/// The Poisson system is made definite by pinning the lowest vertex of each component.
///
/// Conventions of the result:
/// - Each connected component (through faces that are not degenerate) is solved on its own;
///   vertices of a component without a source, and vertices on no face, get +infinity.
///   Vertices reached from a source only through degenerate faces get the edge-graph (Dijkstra)
///   distance from the heat result across those edges.
/// - Values are >= 0 and sources are exactly 0. With several sources the result approximates
///   the minimum of the single-source distances (the heat of the sources adds up).
/// - Accuracy (mean relative error away from the source, tests/fields/test_heat_geodesic.cpp):
///   0.68% on an icosphere of 20k faces, 0.48% at 82k; it falls slowly with refinement, and
///   the largest errors are near the source and on the cut locus, which t smooths. Non-manifold
///   edges are fine (the operators are sums over faces).
/// - Boundaries: see average_boundary_conditions. Distances are always measured inside the
///   surface (a flat domain's distance is Euclidean only where it is convex).
///
/// distance() may be called from several threads, but the calls are serialized by a mutex
/// (CHOLMOD's workspace is shared): for parallel queries use one solver per thread. With a BLAS
/// that is not thread safe (OpenBLAS's single-threaded build, see blas_info.hpp) the numeric
/// factorizations and solves of all solvers take turns.
///
/// With intrinsic_delaunay, the stiffness, the mass (barycentric, from the intrinsic faces'
/// areas) and the gradients all live on the intrinsic triangulation; the vertices and the
/// per-vertex output are the mesh's.
class HeatGeodesicSolver {
 public:
  /// Inputs: mesh (V positions, F triangles), its topology (compute_topology(mesh)).
  /// Throws Error if a factorization fails (it should not: both systems are definite).
  HeatGeodesicSolver(const Mesh& mesh, const Topology& topology, const HeatGeodesicParams& params = {});
  /// Same, computing the topology.
  explicit HeatGeodesicSolver(const Mesh& mesh, const HeatGeodesicParams& params = {});
  ~HeatGeodesicSolver();
  HeatGeodesicSolver(HeatGeodesicSolver&&) noexcept;
  HeatGeodesicSolver& operator=(HeatGeodesicSolver&&) noexcept;

  /// sources: vertex ids (duplicates allowed; empty gives all +infinity).
  /// Returns V distances. Throws InputError naming the id and the vertex count if a source is
  /// out of range.
  std::vector<double> distance(std::span<const std::uint32_t> sources) const;

  const HeatGeodesicInfo& info() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// One-shot convenience: builds a solver and runs one query.
std::vector<double> heat_geodesic_distance(const Mesh& mesh, std::span<const std::uint32_t> sources,
                                           const HeatGeodesicParams& params = {});

}  // namespace reebshape
