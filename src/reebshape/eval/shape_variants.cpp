#include "reebshape/eval/shape_variants.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <unordered_map>

#include "reebshape/mesh/analysis.hpp"
#include "reebshape/mesh/normals.hpp"

namespace reebshape {

Mesh subdivide_midpoint(const Mesh& mesh) {
  Mesh out;
  out.positions = mesh.positions;
  out.polygon_count = mesh.polygon_count;
  std::unordered_map<std::uint64_t, std::uint32_t> midpoint;
  const auto mid = [&](std::uint32_t a, std::uint32_t b) {
    const std::uint64_t key = (static_cast<std::uint64_t>(std::min(a, b)) << 32) | std::max(a, b);
    const auto [it, inserted] = midpoint.try_emplace(key, static_cast<std::uint32_t>(out.positions.size()));
    if (inserted) out.positions.push_back(0.5 * (mesh.positions[a] + mesh.positions[b]));
    return it->second;
  };
  out.triangles.reserve(4 * mesh.triangles.size());
  out.triangle_polygon.reserve(4 * mesh.triangles.size());
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const Triangle& f = mesh.triangles[t];
    if (!is_proper(f)) {  // nothing inside to split
      out.triangles.push_back(f);
      out.triangle_polygon.push_back(mesh.polygon_of(t));
      continue;
    }
    const std::uint32_t ab = mid(f[0], f[1]), bc = mid(f[1], f[2]), ca = mid(f[2], f[0]);
    for (const Triangle& n : {Triangle{f[0], ab, ca}, Triangle{ab, f[1], bc}, Triangle{ca, bc, f[2]}, Triangle{ab, bc, ca}}) {
      out.triangles.push_back(n);
      out.triangle_polygon.push_back(mesh.polygon_of(t));
    }
  }
  return out;
}

Mesh make_shape_variant(const Mesh& mesh, const ShapeVariantParams& params, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  Mesh out = mesh;
  for (int k = 0; k < params.subdivisions; ++k) out = subdivide_midpoint(out);
  if (params.noise > 0) {
    const double amplitude = params.noise * referenced_bounds(out).diagonal();
    const std::vector<Vec3> normals = vertex_normals(out);
    for (std::size_t v = 0; v < out.positions.size(); ++v)
      out.positions[v] += (amplitude * uniform(rng)) * normals[v];
  }
  if (params.rotate) {
    // A uniformly random unit quaternion (normalized Gaussian 4-vector).
    double q[4];
    double n = 0;
    for (double& c : q) c = gauss(rng), n += c * c;
    n = std::sqrt(n);
    for (double& c : q) c /= n;
    const double w = q[0], x = q[1], y = q[2], z = q[3];
    const double r[3][3] = {{1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)},
                            {2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)},
                            {2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)}};
    for (Vec3& p : out.positions)
      p = {r[0][0] * p.x + r[0][1] * p.y + r[0][2] * p.z, r[1][0] * p.x + r[1][1] * p.y + r[1][2] * p.z,
           r[2][0] * p.x + r[2][1] * p.y + r[2][2] * p.z};
  }
  for (Vec3& p : out.positions) p = params.scale * p;
  return out;
}

}  // namespace reebshape
