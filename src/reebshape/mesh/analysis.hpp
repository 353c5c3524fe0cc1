/// \file
/// Validation report of a mesh: counts and locations of everything worth knowing, and the bounds,
/// areas and winding numbers (Jacobson, Kavan, Sorkine-Hornung, 2013) other stages ask for.
///
/// Inputs: a mesh and its topology (compute_topology).
/// Outputs: MeshReport (counts, per-component Euler characteristic, genus, orientability, area,
/// volume, example ids of each problem).
/// Throws: nothing on any mesh that compute_topology accepted.
/// Cost: O(V + F), plus sorting the candidate duplicate faces; winding_number is O(F) per point.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "reebshape/mesh/mesh.hpp"
#include "reebshape/mesh/topology.hpp"

namespace reebshape {

struct ComponentReport {
  std::size_t faces = 0;
  std::size_t vertices = 0;
  std::size_t edges = 0;
  long long euler_characteristic = 0;  ///< V - E + F of the component
  std::size_t boundary_loops = 0;
  bool orientable = true;
  bool edge_manifold = true;
  /// (2 - chi - boundary_loops) / 2 when edge-manifold and orientable; nullopt otherwise.
  std::optional<long long> genus;
  double area = 0;
};

struct MeshReport {
  std::size_t vertices = 0;  ///< all vertices of the mesh, unreferenced ones included
  std::size_t faces = 0, edges = 0;
  std::size_t components = 0;
  std::size_t boundary_edges = 0, boundary_loops = 0;
  std::size_t non_manifold_edges = 0, non_manifold_vertices = 0;
  std::size_t degenerate_faces = 0;  ///< repeated vertex id or zero area
  std::size_t duplicate_faces = 0;   ///< same vertex set as an earlier face (counted after the first)
  std::size_t unreferenced_vertices = 0;
  long long euler_characteristic = 0;  ///< over referenced vertices: V_ref - E + F
  bool orientable = true;
  /// Integer genus when the mesh is one edge-manifold orientable component (and the formula
  /// gives an integer >= 0, which a vertex pinching several sheets can prevent).
  std::optional<long long> genus;
  std::vector<ComponentReport> components_detail;
  /// Over the referenced vertices with finite coordinates (all zero when there are none).
  Vec3 bbox_min, bbox_max;
  double area = 0;
  /// When every component is closed (no boundary edge), edge-manifold and orientable: the sum
  /// over patches (see orient_patches) of |signed tetrahedron sum| of the consistently oriented
  /// patch. Absolute values, because parts may be oriented against each other; so a cavity
  /// (an inner shell) adds to the volume instead of subtracting. nullopt otherwise or if there
  /// are no faces.
  std::optional<double> volume;

  /// First few ids of each problem (at most `max_examples` each), for the report.
  std::vector<std::uint32_t> examples_non_manifold_edges;  ///< edge ids
  std::vector<std::array<std::uint32_t, 2>> examples_non_manifold_edge_vertices;
  std::vector<std::uint32_t> examples_non_manifold_vertices;
  std::vector<std::uint32_t> examples_degenerate_faces;
  std::vector<std::uint32_t> examples_duplicate_faces;
  std::vector<std::uint32_t> examples_unreferenced_vertices;
};

struct AnalysisParams {
  std::size_t max_examples = 10;
  /// A face is degenerate when its area is <= area_epsilon * bbox_diagonal^2.
  double area_epsilon = 1e-14;
};

MeshReport analyze_mesh(const Mesh& mesh, const Topology& topology, const AnalysisParams& params = {});

/// Axis-aligned box of the vertices used by some face, skipping non-finite coordinates (a stray
/// unreferenced point is not part of the surface; trimesh's bounds do the same).
struct Bounds {
  Vec3 min, max;
  bool empty = true;
  double diagonal() const { return empty ? 0.0 : norm(max - min); }
};
Bounds referenced_bounds(const Mesh& mesh);

double triangle_area(const Mesh& mesh, std::size_t face);

/// Generalized winding number of the surface around `point` (Jacobson et al. 2013): the sum of the
/// faces' signed solid angles (Van Oosterom & Strackee 1983) over 4π. 1 inside a closed surface
/// oriented outward, 0 outside, fractional near holes. O(F); faces with a repeated id are skipped.
double winding_number(const Mesh& mesh, Vec3 point);
/// A face with a repeated vertex id, or with area <= area_epsilon * diagonal^2 (or non-finite).
bool is_degenerate_face(const Mesh& mesh, std::size_t face, double area_epsilon, double diagonal);

}  // namespace reebshape
