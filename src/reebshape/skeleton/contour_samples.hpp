/// \file
/// Contours sampled along every arc of a Reeb graph, with the geometry the measuring functions of the
/// enhanced topological skeleton need: perimeter, enclosed area, centroid (Tierny, Vandeborre,
/// Daoudi, 2008).
///
/// Inputs: a mesh, its topology, the field, its Reeb graph (and its simplification, if any),
/// ContourSamplingParams.
/// Outputs: per arc, its ContourSample list in increasing f.
/// Throws: InputError on a non-finite explicit level; Error when the graph, the simplification or a
/// re-sweep do not fit the mesh and field.
/// Cost: one more Reeb sweep (O(n)) handing out one seed per (arc, level), then O(contour size) per
/// sample, in parallel over the samples.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "reebshape/fields/scalar_field.hpp"
#include "reebshape/mesh/mesh.hpp"
#include "reebshape/mesh/topology.hpp"
#include "reebshape/mesh/vec3.hpp"
#include "reebshape/reeb/reeb_graph.hpp"
#include "reebshape/reeb/simplify.hpp"

namespace reebshape {

/// One contour of an arc's family.
struct ContourSample {
  double f = 0;                      ///< its level
  double perimeter = 0;              ///< length of the contour
  double area = 0;                   ///< area of the fan from its centroid (a spanning surface)
  Vec3 centroid{};                   ///< length-weighted centre
  bool closed = false;               ///< a cycle (false: a path ending on the boundary, or branching)
  bool branching = false;            ///< crosses a non-manifold edge
  std::vector<Vec3> polyline;        ///< its points, in walking order (trace_contour)
  std::vector<std::uint32_t> edges;  ///< the mesh edge of each point
};

struct ContourSamplingParams {
  /// Samples per arc, at levels evenly spread inside its open f-range; 0 chooses per arc from the
  /// mesh resolution (see sample_arc_contours).
  std::uint32_t samples_per_arc = 0;
  /// One contour per interval between consecutive vertex values of the arc (at its midpoint):
  /// the finest sampling the mesh has. Overrides samples_per_arc.
  bool every_vertex = false;
  /// Explicit levels (sorted or not): each arc samples those inside its open range. Overrides
  /// the two above when not empty.
  std::vector<double> levels{};
  /// Bounds of the automatic count.
  std::uint32_t min_samples = 4, max_samples = 128;
};

/// Per arc of `graph`, its contours in increasing f: by default at K levels
/// f_i = lo + (i + 1/2)(hi - lo)/K strictly inside its range. The automatic K estimates the number of vertex
/// rings the arc spans as the square root of its vertex count (a tube of m rings of m vertices), clamped to
/// [min_samples, max_samples]. Zero-length arcs get none.
///
/// `graph` must come from compute_reeb_graph(mesh, topology, field): the contours are found by a
/// second run of that deterministic sweep (O(n)) which hands out one seed edge per (arc, level),
/// then each is traced in O(its size).
std::vector<std::vector<ContourSample>> sample_arc_contours(const Mesh& mesh, const Topology& topology,
                                                            const ScalarField& field, const ReebGraph& graph,
                                                            const ContourSamplingParams& params = {});

/// The same for a simplified graph (`simplified` = simplify_reeb_graph(graph, ...)): a simplified
/// arc's contour at a level is that of the largest original arc mapped to it whose range holds
/// the level (the arc it grew from, not a pruned bump beside it).
std::vector<std::vector<ContourSample>> sample_arc_contours(const Mesh& mesh, const Topology& topology,
                                                            const ScalarField& field, const ReebGraph& graph,
                                                            const ReebSimplification& simplified,
                                                            const ContourSamplingParams& params = {});

}  // namespace reebshape
