/// \file
/// One contour (a connected component of a level set), traced exactly from a seed edge.
///
/// Inputs: mesh, topology, field, a seed (ContourSeed from the Reeb sweep) and a level.
/// Outputs: Contour (its points on the crossed edges, closed or not, length, centroid, fan area).
/// Throws: Error if the seed does not cross that level.
/// Cost: O(its size).
#pragma once

#include <cstdint>
#include <vector>

#include "reebshape/fields/scalar_field.hpp"
#include "reebshape/mesh/mesh.hpp"
#include "reebshape/mesh/topology.hpp"
#include "reebshape/mesh/vec3.hpp"
#include "reebshape/reeb/reeb_graph.hpp"

namespace reebshape {

/// A contour as a polyline on the surface: one point on each mesh edge it crosses.
struct Contour {
  std::vector<Vec3> points;          ///< in walking order (search order if it branches)
  std::vector<std::uint32_t> edges;  ///< the crossed edge of each point
  bool closed = false;               ///< a cycle; otherwise a path from boundary to boundary
  bool branching = false;            ///< crosses a non-manifold edge: a graph, not a curve
  double length = 0;                 ///< sum of its segments (one per crossed face)
  Vec3 centroid{};                   ///< length-weighted centre of its segments
  double area = 0;                   ///< area of the fan of triangles from the centroid
};

/// Traces the contour through seed.edge at level `value`, in O(its size). Which edges cross is
/// decided by the field's total order (one end of rank <= seed.rank, the other above), so ties
/// follow the same symbolic perturbation as the Reeb graph; points are placed by linear
/// interpolation of the values, clamped to the edge (midpoint where both ends are equal).
/// Throws Error if the seed does not cross that level.
Contour trace_contour(const Mesh& mesh, const Topology& topology, const ScalarField& field, ContourSeed seed,
                      double value);

}  // namespace reebshape
