/// \file
/// The triangle mesh: positions and triangles in the file's order, with the map from triangles to
/// the source file's polygons.
///
/// Inputs: none (a value type; add_polygon appends a polygon as a fan).
/// Outputs: Mesh.
/// Throws: nothing (no invariant beyond index range is assumed).
/// Cost: add_polygon is O(polygon size).
#pragma once

#include <array>
#include <cstdint>
#include <utility>
#include <vector>

#include "reebshape/mesh/vec3.hpp"

namespace reebshape {

using Triangle = std::array<std::uint32_t, 3>;

/// A triangle soup with shared vertices. Face order is the file's order (label files index
/// faces in that order); polygons of the file are fan-triangulated in place, and
/// `triangle_polygon[t]` names the source polygon of triangle t. No invariant beyond index
/// range is assumed: degenerate, duplicate and non-manifold faces are kept as they are.
struct Mesh {
  std::vector<Vec3> positions;
  std::vector<Triangle> triangles;
  /// Per triangle, the index of the polygon of the source file it came from. Empty means
  /// the identity (every source face was a triangle).
  std::vector<std::uint32_t> triangle_polygon;
  /// Number of polygons in the source file (== triangles.size() when all were triangles).
  std::uint32_t polygon_count = 0;

  std::size_t vertex_count() const { return positions.size(); }
  std::size_t face_count() const { return triangles.size(); }
  /// Source polygon of triangle t (identity when the map is empty).
  std::uint32_t polygon_of(std::size_t t) const {
    return triangle_polygon.empty() ? static_cast<std::uint32_t>(t) : triangle_polygon[t];
  }
};

/// Three distinct vertex ids: a "proper" face (one with a repeated id bounds no area and is in no
/// vertex link; see Topology).
inline bool is_proper(const Triangle& t) {
  return t[0] != t[1] && t[1] != t[2] && t[2] != t[0];
}

/// The vertex ids of a triangle in ascending order: the key of "same face, any orientation".
inline Triangle sorted_ids(Triangle t) {
  if (t[0] > t[1]) std::swap(t[0], t[1]);
  if (t[1] > t[2]) std::swap(t[1], t[2]);
  if (t[0] > t[1]) std::swap(t[0], t[1]);
  return t;
}

/// Appends a polygon (>= 3 vertex ids) as a fan of triangles, keeping the polygon map.
/// Call with every face of a file in order; `polygon_count` is advanced by one.
void add_polygon(Mesh& mesh, const std::uint32_t* ids, std::size_t n);

}  // namespace reebshape
