/// \file
/// How many points of the skeleton's embedding lie inside a closed mesh (a check of the embedding).
///
/// Inputs: the mesh (closed, consistently oriented for the answer to mean anything) and its skeleton.
/// Outputs: the polyline points counted and those with winding number above 1/2.
/// Throws: nothing.
/// Cost: O(points x faces) (a brute-force winding number per point).
#pragma once

#include <cstddef>

#include "reebshape/skeleton/skeleton.hpp"

namespace reebshape {

struct InsideCount {
  std::size_t points = 0, inside = 0;
};

InsideCount count_points_inside(const Mesh& mesh, const EnhancedSkeleton& skeleton);

}  // namespace reebshape
