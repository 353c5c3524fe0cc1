// A reebshape::Mesh copied into a CGAL::Surface_mesh, for the programs that run a CGAL peer on
// meshes read by reebshape's readers.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "reebshape/mesh/mesh.hpp"

namespace reebshape::bench {

/// Adds the referenced vertices and then the triangles in order (so face i is triangle i when
/// none is refused). Returns how many faces CGAL refused (non-manifold, or inconsistently
/// oriented); *first_refused names the first, *vertex_map gives each mesh vertex's CGAL vertex
/// (null_vertex when no face uses it). Vertex coordinates are copied as they are.
template <class SurfaceMesh>
std::size_t copy_to_surface_mesh(const Mesh& mesh, SurfaceMesh& sm, std::size_t* first_refused = nullptr,
                                 std::vector<typename SurfaceMesh::Vertex_index>* vertex_map = nullptr) {
  using Vertex = typename SurfaceMesh::Vertex_index;
  using Size = typename SurfaceMesh::size_type;
  std::vector<Vertex> vmap(mesh.vertex_count(), SurfaceMesh::null_vertex());
  for (const Triangle& t : mesh.triangles)
    for (const std::uint32_t v : t) vmap[v] = Vertex(0);  // referenced
  sm.reserve(static_cast<Size>(mesh.vertex_count()), static_cast<Size>(3 * mesh.face_count() / 2),
             static_cast<Size>(mesh.face_count()));
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
    if (vmap[v] == SurfaceMesh::null_vertex()) continue;
    const Vec3& p = mesh.positions[v];
    vmap[v] = sm.add_vertex(typename SurfaceMesh::Point(p.x, p.y, p.z));
  }
  std::size_t refused = 0;
  for (std::size_t f = 0; f < mesh.face_count(); ++f) {
    const Triangle& t = mesh.triangles[f];
    if (sm.add_face(vmap[t[0]], vmap[t[1]], vmap[t[2]]) == SurfaceMesh::null_face()) {
      if (refused++ == 0 && first_refused) *first_refused = f;
    }
  }
  if (vertex_map) *vertex_map = std::move(vmap);
  return refused;
}

}  // namespace reebshape::bench
