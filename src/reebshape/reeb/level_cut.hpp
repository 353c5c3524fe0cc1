/// \file
/// Exact cuts of a mesh along level sets of a PL function, and the Reeb charts built on them.
///
/// Inputs: a mesh, its topology, per-vertex values (or a field and its Reeb graph) and levels.
/// Outputs: LevelCut (the refined mesh, its values, each triangle's origin face and band), or one
/// ReebChart per arc (the arc's region cut out along the level sets of its end nodes).
/// Throws: InputError on a NaN value or a non-finite level; Error when the inputs do not fit the
/// mesh (or a re-sweep disagrees with the graph).
/// Cost: O(V log L + E + F + new elements) for the cut; the charts add one Reeb sweep.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "reebshape/fields/scalar_field.hpp"
#include "reebshape/mesh/mesh.hpp"
#include "reebshape/mesh/topology.hpp"
#include "reebshape/reeb/reeb_graph.hpp"

namespace reebshape {

/// A mesh refined so that every level line f = levels[i] runs along its edges.
struct LevelCut {
  /// The refined mesh: the original vertices first with the same ids, then the new ones.
  /// triangle_polygon names each triangle's source polygon (that of its origin face).
  Mesh mesh;
  /// f on the refined mesh; a new vertex gets exactly its level.
  std::vector<double> values;
  /// Per refined triangle: the original face it lies in.
  std::vector<std::uint32_t> face_origin;
  /// Per new vertex (id - original vertex count): the original edge it lies on (Topology::edges).
  std::vector<std::uint32_t> new_vertex_edge;
  /// Per new vertex: its level, as an index into `levels`.
  std::vector<std::uint32_t> new_vertex_level;
  /// The cut levels, sorted, duplicates removed.
  std::vector<double> levels;
  /// Per refined triangle: the band i with levels[i-1] <= f <= levels[i] on its three vertices
  /// (levels[-1] = -inf, levels[size] = +inf). A triangle on which f is constant and equal to a
  /// level is in the band above it. Faces with a repeated vertex id (copied unsplit, see
  /// cut_at_levels) get the band of their lowest vertex and may reach beyond it.
  std::vector<std::uint32_t> face_band;
};

/// Cuts every triangle of `mesh` along the level lines of the PL function `values` at `levels`.
///   mesh, topology  any triangle mesh (non-manifold, with boundaries, several components) and
///                   compute_topology(mesh)
///   values          one per vertex; +-infinity allowed, NaN not
///   levels          any order, duplicates allowed; finite
/// A new vertex is put on every edge whose values strictly enclose a level, at the linear
/// interpolation computed from the edge's lower endpoint (so it does not depend on the face or
/// on the edge's direction), and shared by all the faces on that edge. A vertex whose value
/// equals a level is not duplicated. Each proper triangle is split by the level lines into its
/// convex pieces (triangles, quads, pentagons), each fan-triangulated from the corner that
/// maximises its smallest triangle (no zero-area sliver unless the piece itself is degenerate);
/// every piece keeps the orientation of its face, and an uncut triangle is copied as it is.
/// Faces with a repeated vertex id have no interior and are copied as they are.
/// So the refined mesh has the topology of the input (Euler characteristic, boundary loops,
/// components, manifoldness) and the same area, face by face.
///
/// New vertices are numbered by original edge, then by level. O(V log L + E + F + new elements).
/// Throws Error if values or topology do not fit the mesh, InputError on a NaN value or a
/// non-finite level.
LevelCut cut_at_levels(const Mesh& mesh, const Topology& topology, std::span<const double> values,
                       std::span<const double> levels);

/// The region of one Reeb graph arc, cut out exactly along the level sets of its end nodes.
struct ReebChart {
  std::uint32_t arc = 0;  ///< arc of the graph it belongs to
  /// The chart: the refined faces of the arc, in refined order, over their own vertices
  /// (ascending refined id; see extract_reeb_charts for pinches). triangle_polygon names the
  /// source polygons.
  Mesh mesh;
  std::vector<std::uint32_t> face_origin;    ///< per chart triangle: its face in the original mesh
  std::vector<std::uint32_t> vertex_origin;  ///< per chart vertex: its vertex in the refined cut mesh
  std::vector<double> values;                ///< per chart vertex: f
};

/// One chart per arc holding at least one refined face, in increasing arc order. The mesh is cut
/// at the values of all graph nodes (cut_at_levels), and each refined face is assigned the arc
/// of the contour through its barycentre, asked of compute_reeb_graph on the original mesh
/// (ReebGraphParams::queries). Faces with a repeated vertex id belong to no chart.
///
/// Where an arc's region touches itself at a vertex (the arc below a split saddle reaches the
/// saddle from its two lower sectors, the arc above a join from its two upper ones), the chart
/// gets one copy of the vertex per fan, so that charts are surfaces: on a Morse function an
/// arc ending at an extremum gives a disk and an arc between two saddles of a closed orientable
/// surface an annulus. vertex_origin then names such a vertex twice. Pinches of the input itself
/// (non-manifold vertices and edges) are kept.
///
/// The arc ids are those of compute_reeb_graph(mesh, topology, field): its sweep is
/// deterministic, so they equal `graph`'s when `graph` was computed from the same inputs. For
/// a simplified graph, pass the simplification's arc_map (per arc of the unsimplified graph
/// computed from the same inputs, its arc in `graph`); the charts are then those of `graph`.
/// Throws Error if the field does not fit the mesh or arc_map does not fit the graph.
std::vector<ReebChart> extract_reeb_charts(const Mesh& mesh, const Topology& topology,
                                           const ScalarField& field, const ReebGraph& graph,
                                           std::span<const std::uint32_t> arc_map = {});

}  // namespace reebshape
