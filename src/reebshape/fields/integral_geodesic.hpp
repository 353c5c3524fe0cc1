/// \file
/// The integral geodesic function: small at the shape's centre, large at its ends (Hilaga,
/// Shinagawa, Kohmura, Kunii, 2001).
///
/// Inputs: a mesh, its topology, a heat solver built on them, the number of base vertices.
/// Outputs: IntegralGeodesic (the field normalized to [0, 1] per component, the raw sums, the base
/// vertices and their Voronoi areas).
/// Throws: InputError when no base vertex is asked for.
/// Cost: one heat-method query per base vertex (100 by default), plus Dijkstra farthest point sampling.
#pragma once

#include <cstdint>
#include <vector>

#include "reebshape/fields/geodesic_heat.hpp"
#include "reebshape/fields/scalar_field.hpp"
#include "reebshape/mesh/mesh.hpp"
#include "reebshape/mesh/topology.hpp"

namespace reebshape {

/// mu(v) = sum over base vertices b of d(v, b) * area(b) (Hilaga, Shinagawa, Kohmura, Kunii,
/// "Topology matching for fully automatic similarity estimation of 3D shapes", SIGGRAPH 2001),
/// with B base vertices spread by farthest point sampling and area(b) the surface area of b's
/// Voronoi cell (vertices nearest to b, each weighing a third of its faces' area), then
/// normalized to [0, 1] per component. Departures: the paper's distances are Dijkstra on a
/// refined edge graph; here the farthest point sampling runs on edge-graph (Dijkstra) distances,
/// which is cheap, and mu sums heat-method distances, one query per base vertex. Invariant under
/// rotation and uniform scaling (up to the heat method's accuracy). Base vertices are shared out
/// among components in proportion to their area (at least one each).
struct IntegralGeodesicParams {
  std::size_t base_vertices = 100;
};

struct IntegralGeodesic {
  ScalarField field;                 ///< "integral", normalized mu
  std::vector<double> raw;           ///< mu before normalization
  std::vector<std::uint32_t> bases;  ///< the base vertices, in sampling order
  std::vector<double> base_areas;    ///< their Voronoi areas
};

IntegralGeodesic integral_geodesic(const Mesh& mesh, const Topology& topology, const HeatGeodesicSolver& heat,
                                   const IntegralGeodesicParams& params = {});

}  // namespace reebshape
