/// \file
/// Discrete curvatures per vertex (Meyer, Desbrun, Schröder, Barr, 2003) and the multi-scale
/// curvature index of a sphere blown at a point (Mortara et al., 2004).
///
/// Gaussian (angle defect) and mean (cotangent Laplacian) curvature, both over the mixed Voronoi
/// area; the curvature index of a sphere of radius r centred on the surface, from the exact length of
/// its intersection curves. Conventions, the index's formula and its measured values on known
/// surfaces: the two sections below.
///
/// Inputs: a mesh (any: degenerate faces, non-manifold parts, unreferenced vertices), its topology;
/// for the index a radius and a point (vertex, or point of a face).
/// Outputs: per-vertex arrays (VertexCurvatures, all finite), CurvatureIndexSample per query,
/// CurvatureIndexResult per vertex.
/// Throws: InputError on a bad radius, vertex or face id or a non-finite point; Error when a given
/// topology does not fit the mesh.
/// Cost: O(V + F) for the curvatures; O(faces of the piece inside the ball) per index query, in
/// parallel over the vertices for curvature_index.
#pragma once

#include <cstdint>
#include <vector>

#include "reebshape/mesh/mesh.hpp"
#include "reebshape/mesh/topology.hpp"
#include "reebshape/mesh/vec3.hpp"

namespace reebshape {

// ---------------------------------------------------------------------------------------------
// Gaussian and mean curvature
//
// Meyer, Desbrun, Schröder, Barr, "Discrete differential-geometry operators for triangulated
// 2-manifolds", VisMath 2002 (published 2003).
//
// Conventions, shared by everything below:
// - Only "proper" faces (three distinct vertex ids) with finite corners take part; a face with a
//   repeated id or a non-finite corner is ignored.
// - A zero-area proper face (collinear or coincident corners) keeps its three angles (0/π for a
//   collinear one; coincident corners share what is left of π), so that angle defects still sum to
//   2πχ, but it adds no area and no cotangent weight (cot would be infinite): no NaN anywhere.
// - The angle defect of vertex v is 2π − Σθ − (π/2)·b(v), b(v) = number of boundary edges (edges
//   with one face) at v. That is 2π − Σθ inside and π − Σθ (the turning angle of the boundary,
//   i.e. the integrated geodesic curvature) at a regular boundary vertex. With this term,
//   Σ_v defect(v) = 2πχ holds exactly for every edge-manifold mesh, with or without boundary,
//   pinched vertices included (discrete Gauss–Bonnet); on non-manifold edges it does not.
// - Non-manifold vertices are computed from all their incident proper faces; unreferenced
//   vertices (and vertices with zero mixed area) get 0 everywhere (ScalarField forbids NaN).
// ---------------------------------------------------------------------------------------------

/// Everything the per-vertex operators produce, for callers that want more than one of them.
struct VertexCurvatures {
  /// 2π − Σθ − (π/2)·(boundary edges at v); sums to 2πχ (see above).
  std::vector<double> angle_defect;
  /// Mixed Voronoi area A_M(v) (Meyer et al.): Voronoi area of non-obtuse triangles,
  /// area/2 at an obtuse corner and area/4 at the other corners of an obtuse triangle.
  /// Sums to the total area of the proper faces.
  std::vector<double> mixed_area;
  /// K(v) = angle_defect(v) / A_M(v) (0 where A_M = 0). At boundary vertices this is the boundary's
  /// geodesic turning per area, not an estimate of the surface's K: mask with `boundary`.
  std::vector<double> gaussian;
  /// H(v) = ±|Δx(v)| / 2 with Δx(v) = 1/(2 A_M) Σ_j (cot α_ij + cot β_ij)(x_j − x_i), signed so that
  /// H > 0 where the surface is convex with respect to the vertex normal (the area-weighted sum of
  /// face normals, so the faces' winding decides): a sphere wound outward (counter-clockwise seen
  /// from outside, as the generators) gives H = +1/R, wound inward −1/R. Precisely
  /// H = −sign(Δx·n)|Δx|/2. At boundary vertices Δx has a large tangential part (the missing half
  /// of the ring), so there H = −(Δx·n)/2 (normal part only) — a rough value.
  std::vector<double> mean;
  /// Unit vertex normal (area-weighted face normals; zero where undefined).
  std::vector<Vec3> normal;
  /// 1 for a vertex on a boundary edge.
  std::vector<std::uint8_t> boundary;
};

/// Computes all of VertexCurvatures in O(V + F).
///
/// Inputs:
///   mesh      triangle mesh (any: degenerate faces, non-manifold parts, unreferenced vertices)
///   topology  compute_topology(mesh)
/// Output: per-vertex arrays of mesh.vertex_count() entries, all finite.
VertexCurvatures vertex_curvatures(const Mesh& mesh, const Topology& topology);

/// Gaussian curvature K(v) = angle defect / mixed area (see VertexCurvatures::gaussian).
std::vector<double> gaussian_curvature(const Mesh& mesh);
/// Signed mean curvature H(v) (see VertexCurvatures::mean for the sign convention).
std::vector<double> mean_curvature(const Mesh& mesh);

// ---------------------------------------------------------------------------------------------
// Curvature index of a blown sphere
//
// After Mortara, Patanè, Spagnuolo, Falcidieno, Rossignac, "Blowing bubbles for multi-scale
// analysis and decomposition of triangle meshes", Algorithmica 38(1):227–248, 2004: centre a sphere of
// radius r at a point p of the surface and look at the curve γ = sphere ∩ (the connected piece of
// surface ∩ ball that contains p). The number of curves of γ tells the local topology (1: a disk,
// 2: a tube, ...), its length L the curvature. Mortara et al.'s exact index, and how Tierny,
// Vandeborre, Daoudi ("Enhancing 3D mesh topological skeletons with discrete contour
// constrictions", Visual Computer 24(3), 2008) use it for contour curvature, were not checked
// against the papers' texts; this module adopts the following length-based index, positive on
// tips, ≈ 0 on flats and negative on saddles and necks (the sign Tierny et al.'s constrictions,
// negative minima of contour curvature, need):
//
//     I(p, r) = (2πr − L(γ)) / (2πr)       (L = total length of all curves of γ)
//
// Sign and values (expansion for a smooth surface with principal curvatures k1, k2 at p,
// H = (k1+k2)/2, K = k1·k2; derived from the curve ρ(φ)² + z(φ)² = r², z = κ_n(φ)ρ²/2):
//     I = (r²/16)·(3K − H²) + O(r⁴)
// - plane: exactly 0 (the curve is a circle of length 2πr, computed exactly by arcs);
// - sphere of radius R: I = 1 − sqrt(1 − r²/(4R²)) > 0 exactly (convex cap, tip); a concave pit
//   gives the same value (L does not see the side of the normal);
// - saddle (K < 0), e.g. z = x² − y²: I ≈ −(3/4)·r² < 0 (the curve is wavy, longer than 2πr);
//   a neck (catenoid, H = 0, K = −1/c²): I ≈ −3r²/(16c²) < 0;
// - cylinder of radius R (r < 2R): slightly negative, I ≈ −r²/(64R²) (measured against the exact
//   curve: −0.00402 at r = R/2, −0.0108 at r = 0.8R): the curve is a saddle-shaped ring longer
//   than 2πr. A tube thus reads as weakly hyperbolic, an eighth of the magnitude of a sphere's
//   +r²/(8R²). For r > 2R the sphere cuts a thin tube (finger) into two curves of length ≈ 2πR
//   each, so I ≈ 1 − 2R/r > 0 with curves == 2.
// - several curves: L sums them, so a ball taking in the base of several limbs can give I < −1
//   (seen on scans at r = 1% of the diagonal); read `curves` with the index.
// - a ball holding the whole piece (a small component): no curve, I = 1.
// The area of the surface inside the ball is no substitute: on a sphere it is exactly πr², as on a
// plane (Archimedes), so it is not computed.
// - at a mesh boundary γ is cut open (a half-disk gives L = πr, I = 0.5): not meaningful there
//   (open_curves > 0 tells).
// The index is invariant under rigid motions and under uniform scaling when r scales too.
//
// γ is exact for the piecewise-linear surface: every triangle meets the sphere in arcs of the
// circle where its plane cuts the sphere, whose lengths are summed exactly (no chord error).
// The piece around p is grown from p's faces: a face joins when it shares with a face of the
// piece an edge that meets the open ball, or a non-manifold vertex inside it (so a part of the
// mesh that passes through the ball without being connected to p inside it is ignored). Curves
// are the connected sets of arcs, chained through their crossing points on the edges.
// Faces with a repeated vertex id are ignored; a zero-area face adds no length but chains the
// crossings on its sides together.
// ---------------------------------------------------------------------------------------------

struct CurvatureIndexParams {
  /// Sphere radius, in mesh units (e.g. 0.02 * referenced_bounds(mesh).diagonal()). Must be finite
  /// and > 0, else InputError.
  double radius = 0;
};

/// One blown sphere.
struct CurvatureIndexSample {
  double index = 0;          ///< (2πr − length) / (2πr)
  double length = 0;         ///< total length of γ
  std::uint32_t curves = 0;  ///< connected curves of γ (closed or open), 0 if the ball holds the whole piece
  std::uint32_t open_curves = 0;  ///< curves of γ ending on the mesh boundary (or a non-manifold edge)
  std::uint32_t faces = 0;        ///< faces of the piece of surface inside the ball (the work done)
};

struct CurvatureIndexResult {
  /// Per vertex; 0 for unreferenced vertices (and those only in faces that do not take part: a
  /// repeated id or a non-finite corner, which are ignored as in vertex_curvatures).
  std::vector<double> index;
  std::vector<std::uint32_t> curves;  ///< per vertex: number of curves of γ; 0 for unreferenced
};

/// Scratch memory of the queries (marks per face, edge and vertex). One per thread.
class CurvatureIndexWorkspace {
 public:
  CurvatureIndexWorkspace() = default;

 private:
  friend class CurvatureIndexer;
  std::uint32_t stamp_ = 0;
  std::vector<std::uint32_t> face_mark_, vertex_mark_, edge_mark_, edge_slot_;
  std::vector<std::uint32_t> queue_, keys_parent_;
  std::vector<std::uint8_t> key_degree_, key_flags_;
};

/// Repeated curvature-index queries on one mesh (keeps its topology). The mesh is referenced, not
/// copied: it must outlive the indexer. Queries are const and thread-safe when each thread passes
/// its own workspace; the overloads without one use an internal workspace and are not.
///
/// Cost of a query: O(faces of the piece inside the ball) (plus, on the first query of a workspace,
/// O(V + F + E) to size it).
class CurvatureIndexer {
 public:
  explicit CurvatureIndexer(const Mesh& mesh);
  /// With the mesh's topology already computed (throws Error if its sizes are not the mesh's).
  CurvatureIndexer(const Mesh& mesh, Topology topology);
  CurvatureIndexer(Mesh&&) = delete;  // the mesh is referenced: no temporaries
  CurvatureIndexer(Mesh&&, Topology) = delete;

  /// Sphere of radius `radius` centred at vertex v (throws InputError on a bad radius or vertex id).
  /// An unreferenced vertex gives an all-zero sample.
  CurvatureIndexSample at_vertex(std::uint32_t v, double radius, CurvatureIndexWorkspace& workspace) const;
  CurvatureIndexSample at_vertex(std::uint32_t v, double radius);
  /// Sphere centred at `point`, a point of triangle `face` (on it or on its edges: e.g. a contour
  /// vertex on edge e, with face topology().edge_faces.row(e)[0]). The piece of surface is grown
  /// from `face`. Throws InputError on a bad radius, face id or non-finite point.
  CurvatureIndexSample at_point(std::uint32_t face, Vec3 point, double radius,
                                CurvatureIndexWorkspace& workspace) const;
  CurvatureIndexSample at_point(std::uint32_t face, Vec3 point, double radius);

  const Topology& topology() const { return topology_; }
  const Mesh& mesh() const { return *mesh_; }

 private:
  CurvatureIndexSample query(std::uint32_t seed_vertex, std::uint32_t seed_face, Vec3 centre, double radius,
                             CurvatureIndexWorkspace& ws) const;
  const Mesh* mesh_;
  Topology topology_;
  std::vector<std::uint8_t> pinched_;  ///< non-manifold vertices: their fans are joined through them
  CurvatureIndexWorkspace own_;
};

/// The curvature index at every vertex, in parallel (oneTBB). Deterministic.
///
/// Inputs:
///   mesh    triangle mesh
///   params  radius (absolute)
/// Output: per-vertex index and number of intersection curves. Throws InputError on a bad radius.
CurvatureIndexResult curvature_index(const Mesh& mesh, const CurvatureIndexParams& params);
CurvatureIndexResult curvature_index(const CurvatureIndexer& indexer, const CurvatureIndexParams& params);

}  // namespace reebshape
