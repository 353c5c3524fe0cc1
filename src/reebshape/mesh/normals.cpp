#include "reebshape/mesh/normals.hpp"

#include <algorithm>
#include <cmath>

#include "reebshape/common/error.hpp"

namespace reebshape {

std::vector<Vec3> vertex_normal_sums(const Mesh& mesh, const VertexNormalParams& params) {
  const std::size_t nf = mesh.face_count();
  if (!params.face_sign.empty() && params.face_sign.size() != nf)
    throw Error("vertex_normal_sums: face_sign needs one sign per face");
  std::vector<Vec3> sum(mesh.vertex_count(), Vec3{});
  for (std::size_t f = 0; f < nf; ++f) {
    const Triangle& t = mesh.triangles[f];
    if (!is_proper(t)) continue;
    const Vec3 p0 = mesh.positions[t[0]], p1 = mesh.positions[t[1]], p2 = mesh.positions[t[2]];
    Vec3 n = cross(p1 - p0, p2 - p0);
    const double twice_area = norm(n);
    if (!std::isfinite(twice_area)) continue;
    const double longest2 = std::max({dot(p1 - p0, p1 - p0), dot(p2 - p1, p2 - p1), dot(p0 - p2, p0 - p2)});
    if (!(twice_area > params.sliver * longest2)) continue;
    if (!params.face_sign.empty()) n = n * params.face_sign[f];
    for (const std::uint32_t v : t) sum[v] += n;
  }
  return sum;
}

std::vector<Vec3> vertex_normals(const Mesh& mesh, const VertexNormalParams& params) {
  std::vector<Vec3> n = vertex_normal_sums(mesh, params);
  for (Vec3& x : n) x = normalized(x);
  return n;
}

}  // namespace reebshape
