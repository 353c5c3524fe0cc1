/// \file
/// Variants of a shape for invariance tests and synthetic libraries: a random rotation, a scale,
/// 1-to-4 subdivisions (a remeshing that keeps the surface) and noise along the normals.
///
/// Inputs: a triangle mesh, ShapeVariantParams and a seed.
/// Outputs: the variant (same surface up to the noise; 4^subdivisions times the faces).
/// Throws: nothing.
/// Cost: O(output size).
#pragma once

#include <cstdint>

#include "reebshape/mesh/mesh.hpp"

namespace reebshape {

struct ShapeVariantParams {
  bool rotate = true;        ///< a uniformly random rotation (from the seed)
  double scale = 1.0;        ///< applied after the rotation
  int subdivisions = 0;      ///< 1-to-4 midpoint subdivisions
  /// Displacement of every vertex along its normal, uniform in ±noise × the bounding-box diagonal.
  double noise = 0.0;
};

/// Splits every triangle into four at its edge midpoints (shared per edge); the surface is
/// unchanged. triangle_polygon maps each new triangle to its original's polygon.
Mesh subdivide_midpoint(const Mesh& mesh);

/// The variant of `mesh` for these parameters; deterministic for a seed.
Mesh make_shape_variant(const Mesh& mesh, const ShapeVariantParams& params, std::uint64_t seed);

}  // namespace reebshape
