/// \file
/// Height function: the simplest Morse function on a surface (generic directions only).
///
/// Inputs: a mesh (its positions), a direction.
/// Outputs: per vertex, dot(position, direction / |direction|).
/// Throws: InputError if the direction is zero or not finite.
/// Cost: O(V).
#pragma once

#include <vector>

#include "reebshape/mesh/mesh.hpp"
#include "reebshape/mesh/vec3.hpp"

namespace reebshape {

/// Projection of every vertex on a direction.
///   mesh       V positions (faces are not used)
///   direction  any non-zero finite vector; it is normalized, so values are lengths
/// Returns V values dot(position, direction / |direction|), unreferenced vertices included.
/// Throws InputError if the direction is zero or not finite.
std::vector<double> height_field(const Mesh& mesh, Vec3 direction);

}  // namespace reebshape
