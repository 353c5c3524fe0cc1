/// \file
/// Face labels between triangles and the source file's polygons.
///
/// Label files (.seg) hold one label per source polygon, in file order (the Princeton benchmark's
/// convention); algorithms label triangles. These two functions are the only conversions.
///
/// Inputs: the mesh (its triangle → polygon map) and labels.
/// Outputs: labels of the other kind.
/// Throws: Error when the label count does not match.
/// Cost: O(triangles).
#pragma once

#include <cstdint>
#include <vector>

#include "reebshape/mesh/mesh.hpp"

namespace reebshape {

/// Faces of the source file: polygon_count when the file had polygons, else the triangles.
std::size_t source_face_count(const Mesh& mesh);

/// Per source polygon: the label holding most of its triangles' area (the smaller label on a tie;
/// labels < 0 count only when the polygon has no other). Identity when every face was a triangle.
std::vector<std::int32_t> polygon_labels(const Mesh& mesh, const std::vector<std::int32_t>& triangle_labels);

/// Per triangle: its source polygon's label (the inverse on label files).
std::vector<std::int32_t> triangle_labels(const Mesh& mesh, const std::vector<std::int32_t>& polygon_labels);

}  // namespace reebshape
