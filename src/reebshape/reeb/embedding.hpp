/// \file
/// The Reeb graph drawn in space: each arc as a polyline through the centroids of its contours.
///
/// Used by the DOT/VTK exports and the pictures of `reebshape reeb`; the enhanced skeleton has its
/// own, finer embedding (skeleton.hpp).
///
/// Inputs: the mesh, its (possibly simplified) graph, the field.
/// Outputs: per arc, points and the value of f at each (lower node's vertex, contour centroids at
/// `levels` evenly spaced levels of (f(lower), f(upper)), each contour cut from the arc's faces and
/// weighted by length, upper node's vertex). Where f is constant or not finite along an arc (a
/// plateau), the centroids of its vertices in `levels` runs of the field's order instead.
/// Throws: nothing.
/// Cost: O(faces x levels crossed).
#pragma once

#include <vector>

#include "reebshape/fields/scalar_field.hpp"
#include "reebshape/reeb/reeb_graph.hpp"

namespace reebshape {

struct EmbeddedArc {
  std::vector<Vec3> points;
  std::vector<double> values;  ///< f at each point
};

struct ReebEmbeddingParams {
  int levels = 12;  ///< contour centroids per arc
};

std::vector<EmbeddedArc> embed_reeb_graph(const Mesh& mesh, const ReebGraph& graph, const ScalarField& field,
                                          const ReebEmbeddingParams& params = {});

}  // namespace reebshape
