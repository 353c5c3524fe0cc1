/// \file
/// The Reeb graph of a piecewise-linear function on a triangle mesh, exact and augmented
/// (Cole-McLaughlin, Edelsbrunner, Harer, Natarajan, Pascucci, 2003).
///
/// A contour-tracking sweep with union-find, on any simplicial 2-complex; multi-saddles are unfolded
/// into chains of simple nodes. Algorithm and departures: docs/reeb_graph.md.
///
/// Inputs: a mesh (any: non-manifold, with boundaries, non-orientable, several components), its
/// topology, a ScalarField; optionally contour queries answered during the sweep.
/// Outputs: ReebGraph (nodes, arcs, per-vertex and per-face arcs, arc areas, components); the
/// critical points of the PL field (Banchoff, 1967).
/// Throws: Error if the field's size differs from the vertex count, on a query outside the mesh or at
/// a non-finite level, and (check_same_sweep) when a re-sweep does not give the same graph.
/// Cost: O(n log n + the smaller sides' sizes at split candidates): O(n s) at worst for s such
/// vertices on adversarial inputs; measured in docs/benchmarks.md.
#pragma once

#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "reebshape/fields/scalar_field.hpp"
#include "reebshape/mesh/mesh.hpp"
#include "reebshape/mesh/topology.hpp"

namespace reebshape {

/// Type of a Reeb graph node, from its degrees (arcs below, arcs above).
/// After unfolding every node but an extremum of a non-manifold vertex is simple.
enum class ReebNodeType : std::uint8_t {
  minimum,  ///< no arc below
  maximum,  ///< no arc above
  join,     ///< two or more arcs below, one above (contours merge)
  split,    ///< one arc below, two or more above (a contour splits)
  saddle,   ///< several below and several above (only inside an unfolded multi-saddle)
};
std::string_view reeb_node_type_name(ReebNodeType type);

struct ReebNode {
  std::uint32_t vertex = 0;  ///< the mesh vertex (critical point) it stands for
  double value = 0;          ///< f at that vertex
  ReebNodeType type = ReebNodeType::minimum;
};

/// An arc joins a lower node to an upper node (lower before upper in the field's total order;
/// for the zero-length arcs inside an unfolded multi-saddle, both nodes share a vertex).
struct ReebArc {
  std::uint32_t lower = 0;
  std::uint32_t upper = 0;
};

/// R(f), augmented: every vertex and every face knows which arc (or node) it belongs to.
///
/// A vertex where several simple saddles coincide (a multi-saddle, or any vertex whose level
/// set changes in more than one elementary way) is unfolded into a chain of nodes on that
/// vertex, joined by zero-length arcs, as the simple saddles of a small perturbation of f would
/// be; so arcs - nodes + components is the number of loops of the perturbed (Morse) function,
/// which is the genus for a closed orientable surface.
struct ReebGraph {
  std::vector<ReebNode> nodes;
  std::vector<ReebArc> arcs;

  /// Per vertex: the arc whose contour family holds it, or kInvalid if the vertex is a node.
  std::vector<std::uint32_t> vertex_arc;
  /// Per vertex: its (first) node, or kInvalid for a regular vertex.
  std::vector<std::uint32_t> vertex_node;
  /// Per arc: its vertices in increasing order of f (the field's total order).
  Csr arc_vertices;
  /// Per face: the arc holding the contour through its barycentre; kInvalid for a face with a
  /// repeated vertex id (it has no interior).
  std::vector<std::uint32_t> face_arc;
  /// Per arc: total area of its faces.
  std::vector<double> arc_area;
  /// Per node: its graph component. Each mesh component gives its own graph components.
  std::vector<std::uint32_t> node_component;
  std::size_t component_count = 0;

  /// First Betti number of the graph: arcs - nodes + components.
  std::int64_t loop_count() const {
    return static_cast<std::int64_t>(arcs.size()) - static_cast<std::int64_t>(nodes.size()) +
           static_cast<std::int64_t>(component_count);
  }
};

/// A point of a face at a given level: the contour of f = value through that face. Used to ask
/// which arc holds a point that is not a vertex (refined faces of a level-set cut, samples).
struct ContourQuery {
  std::uint32_t face = 0;
  double value = 0;
};

/// An arc and a level: the contour of that arc's family at f = value (arc ids of the graph the
/// same inputs give: the sweep is deterministic).
struct ArcLevelQuery {
  std::uint32_t arc = 0;
  double value = 0;
};

/// Where to start tracing a contour: one edge crossing it, and the rank p such that the level lies
/// between the vertices of ranks p and p + 1 (an edge crosses it when one end has rank <= p and the
/// other > p). edge is kInvalid when the arc has no contour at that level.
struct ContourSeed {
  std::uint32_t edge = kInvalid;
  std::uint32_t rank = 0;
};

struct ReebGraphParams {
  /// Extra contour queries answered during the same sweep (see compute_reeb_graph).
  std::span<const ContourQuery> queries;
  /// Contours of given arcs at given levels, answered during the same sweep.
  std::span<const ArcLevelQuery> arc_levels;
};

/// Computes the augmented Reeb graph of `field` on `mesh` (any triangle mesh: non-manifold,
/// with boundaries, non-orientable, several components). `field` must have one value per
/// vertex; its total order (simulation of simplicity) decides every tie.
///
/// If params.queries is not empty, *query_arcs receives, per query, the arc holding the
/// contour f = value through that face (the value is clamped to the face's f-range).
///
/// If params.arc_levels is not empty, *arc_level_seeds receives, per query, a seed to trace that
/// contour from (O(1) each: every contour keeps one edge that crosses it).
///
/// Throws Error if the field's size differs from the vertex count.
ReebGraph compute_reeb_graph(const Mesh& mesh, const Topology& topology, const ScalarField& field,
                             const ReebGraphParams& params = {},
                             std::vector<std::uint32_t>* query_arcs = nullptr,
                             std::vector<ContourSeed>* arc_level_seeds = nullptr);

/// Critical points of the PL field (Banchoff 1967), from the components of each vertex's
/// lower and upper links. Regular vertices are not listed.
enum class CriticalType : std::uint8_t { minimum, maximum, saddle };
std::string_view critical_type_name(CriticalType type);

struct CriticalPoint {
  std::uint32_t vertex = 0;
  CriticalType type = CriticalType::minimum;
  std::uint32_t lower_components = 0;  ///< components of the lower link
  std::uint32_t upper_components = 0;  ///< components of the upper link
  /// Number of simple saddles it unfolds into: lower_components - 1 at an interior manifold
  /// vertex, lower + upper - 2 on a boundary or non-manifold vertex; 0 for extrema.
  std::uint32_t multiplicity = 0;
  bool boundary = false;      ///< on a boundary edge, or on a bare edge (of a face with a repeated id)
  bool non_manifold = false;  ///< star not a disk or half-disk
};

/// Every critical vertex, in increasing order of the field. O(n).
std::vector<CriticalPoint> find_critical_points(const Mesh& mesh, const Topology& topology,
                                                const ScalarField& field);

/// The check of a re-sweep (a stage that reruns compute_reeb_graph to answer its own queries):
/// throws Error("<who>: the graph does not come from this mesh and field: ...") unless `swept`
/// is `graph` — same nodes (vertex, type), arcs and augmentation (vertex_arc, face_arc) — or, when
/// `arc_map` is given (graph is a simplification of swept), unless every vertex and face of swept's
/// arcs maps to graph's arc of that vertex or face. O(vertices + faces).
void check_same_sweep(const ReebGraph& graph, const ReebGraph& swept, std::span<const std::uint32_t> arc_map,
                      std::string_view who);

}  // namespace reebshape
