/// \file
/// Area-weighted vertex normals (Max, 1999): the one vertex-normal routine of the library.
///
/// Inputs: a mesh, and optionally a sliver tolerance and one sign per face.
/// Outputs: per vertex, the sum of its faces' doubled-area normals, or that sum made unit length.
/// Throws: Error when face_sign is given with a size other than the face count.
/// Cost: O(F), summed in face order (the same bits whatever the thread count).
#pragma once

#include <span>
#include <vector>

#include "reebshape/mesh/mesh.hpp"

namespace reebshape {

struct VertexNormalParams {
  /// Leaves out a face when |(p1 - p0) x (p2 - p0)| <= sliver * (its longest edge)^2: a face of
  /// near-zero area, whose direction is rounding noise. 0 leaves out only faces of zero area.
  double sliver = 0;
  /// One sign per face (+1 or -1), optional: flips faces, e.g. per component so that every
  /// closed component points outward. Empty: the faces' winding decides.
  std::span<const double> face_sign;
};

/// Per vertex, the sum of (p1 - p0) x (p2 - p0) over its faces: the face normals weighted by
/// twice their area ("mean weighted by area", Max, "Weights for computing vertex normals from
/// facet normals", JGT 1999), summed in face order. Faces with a repeated vertex id, or a
/// non-finite corner or cross product, are left out. Not normalized: the length tells whether
/// there is a normal (zero where no face counts). O(F).
std::vector<Vec3> vertex_normal_sums(const Mesh& mesh, const VertexNormalParams& params = {});

/// The sums above made unit length (zero where there is no normal).
std::vector<Vec3> vertex_normals(const Mesh& mesh, const VertexNormalParams& params = {});

}  // namespace reebshape
