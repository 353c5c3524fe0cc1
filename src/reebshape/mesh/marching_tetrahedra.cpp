#include "reebshape/mesh/marching_tetrahedra.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <string>
#include <unordered_map>

#include "reebshape/common/error.hpp"

namespace reebshape {
namespace {

using u32 = std::uint32_t;
using u64 = std::uint64_t;

void require(bool ok, const std::string& what) {
  if (!ok) throw Error(what);
}

}  // namespace

// Hand-written: Debian's polygonizers (VTK, CGAL, OpenVDB) would be heavy new deps of mesh.
Mesh make_implicit_surface(const std::function<double(Vec3)>& sdf, Vec3 lo, Vec3 hi, double cell) {
  require(std::isfinite(cell) && cell > 0, "implicit surface needs a finite cell > 0");
  long long n[3];
  for (int a = 0; a < 3; ++a) {
    require(std::isfinite(lo[a]) && std::isfinite(hi[a]) && hi[a] > lo[a], "implicit surface needs hi > lo");
    const double cells = std::ceil((hi[a] - lo[a]) / cell - 1e-9);
    require(cells < (1 << 20), "implicit surface grid too large");
    n[a] = std::max(2LL, static_cast<long long>(cells) + 1);
  }
  require(n[0] * n[1] * n[2] <= (1LL << 28), "implicit surface grid too large");
  const auto point_id = [&](long long i, long long j, long long k) { return (k * n[1] + j) * n[0] + i; };
  const auto point = [&](long long i, long long j, long long k) {
    return Vec3{lo.x + cell * i, lo.y + cell * j, lo.z + cell * k};
  };
  std::vector<double> value(static_cast<std::size_t>(n[0] * n[1] * n[2]));
  // The smallest positive normal double is "outside" for the signs and still interpolates a vertex
  // at the grid point, which the clamp below then moves off it.
  const double tiny = std::numeric_limits<double>::min();
  for (long long k = 0; k < n[2]; ++k)
    for (long long j = 0; j < n[1]; ++j)
      for (long long i = 0; i < n[0]; ++i) {
        double v = sdf(point(i, j, k));
        require(std::isfinite(v), "implicit surface sdf is not finite at a grid point");
        // Outside on the box's faces: the surface closes even where the set is clipped.
        const bool face = i == 0 || j == 0 || k == 0 || i == n[0] - 1 || j == n[1] - 1 || k == n[2] - 1;
        if (face && v < 0) v = cell;
        if (v == 0) v = tiny;
        value[point_id(i, j, k)] = v;
      }

  // Cube corner c has offset (c & 1, c >> 1 & 1, c >> 2 & 1). Tetrahedron (a, b, c) of the split
  // runs 0 -> e_a -> e_a + e_b -> 7; odd permutations get their last two corners swapped so that all
  // six are positively oriented. Along every tetrahedron edge the corner bits only grow, so an edge
  // is (lower grid point, direction bits 1..7), the same key from every cube that holds it.
  static constexpr int kTets[6][4] = {{0, 1, 3, 7}, {0, 2, 6, 7}, {0, 4, 5, 7},
                                      {0, 1, 7, 5}, {0, 4, 7, 6}, {0, 2, 7, 3}};
  Mesh mesh;
  std::unordered_map<u64, u32> edge_vertex;
  long long corner_id[8];
  Vec3 corner_pos[8];
  double corner_value[8];
  const auto edge_vertex_id = [&](int c0, int c1) {
    if ((c0 & c1) != c0) std::swap(c0, c1);  // c0 is the lower end
    const u64 key = static_cast<u64>(corner_id[c0]) << 3 | static_cast<u64>(c1 & ~c0);
    const auto [it, inserted] = edge_vertex.try_emplace(key, static_cast<u32>(mesh.positions.size()));
    if (inserted) {
      const double v0 = corner_value[c0], v1 = corner_value[c1];
      // Kept 1e-3 cell away from the grid points, so no face has a side of zero length.
      const double t = std::clamp(v0 / (v0 - v1), 1e-3, 1 - 1e-3);
      mesh.positions.push_back(corner_pos[c0] + t * (corner_pos[c1] - corner_pos[c0]));
    }
    return it->second;
  };
  for (long long k = 0; k + 1 < n[2]; ++k)
    for (long long j = 0; j + 1 < n[1]; ++j)
      for (long long i = 0; i + 1 < n[0]; ++i) {
        int inside_corners = 0;
        for (int c = 0; c < 8; ++c) {
          const long long ci = i + (c & 1), cj = j + (c >> 1 & 1), ck = k + (c >> 2 & 1);
          corner_id[c] = point_id(ci, cj, ck);
          corner_value[c] = value[corner_id[c]];
          inside_corners += corner_value[c] < 0;
        }
        if (inside_corners == 0 || inside_corners == 8) continue;
        for (int c = 0; c < 8; ++c) corner_pos[c] = point(i + (c & 1), j + (c >> 1 & 1), k + (c >> 2 & 1));
        for (const auto& tet : kTets) {
          int mask = 0;
          for (int q = 0; q < 4; ++q) mask |= (corner_value[tet[q]] < 0) << q;
          const int count = std::popcount(static_cast<unsigned>(mask));
          if (count == 0 || count == 4) continue;
          const auto e = [&](int p, int q) { return edge_vertex_id(tet[p], tet[q]); };
          if (count == 1 || count == 3) {
            // (l, l^1, l^2, l^3) is an even permutation, so still positive; the triangle on the edges
            // from the lone corner l faces away from l, i.e. outward when l is the inside one.
            const int lone = std::countr_zero(static_cast<unsigned>(count == 1 ? mask : ~mask & 15));
            const u32 a = e(lone, lone ^ 1), b = e(lone, lone ^ 2), c = e(lone, lone ^ 3);
            if (count == 1)
              mesh.triangles.push_back({a, b, c});
            else
              mesh.triangles.push_back({a, c, b});
            continue;
          }
          // Two inside (p, q), two outside (r, s), with (p, q, r, s) an even permutation: the quad
          // pr, ps, qs, qr is counter-clockwise seen from outside. Split along its shorter diagonal.
          int in[2], out[2], ni = 0, no = 0;
          for (int v = 0; v < 4; ++v) (mask >> v & 1 ? in[ni++] : out[no++]) = v;
          const int perm[4] = {in[0], in[1], out[0], out[1]};
          int inversions = 0;
          for (int x = 0; x < 4; ++x)
            for (int y = x + 1; y < 4; ++y) inversions += perm[x] > perm[y];
          if (inversions % 2) std::swap(out[0], out[1]);
          const u32 pr = e(in[0], out[0]), ps = e(in[0], out[1]), qs = e(in[1], out[1]),
                    qr = e(in[1], out[0]);
          const auto dist = [&](u32 x, u32 y) { return norm(mesh.positions[x] - mesh.positions[y]); };
          if (dist(pr, qs) <= dist(ps, qr)) {
            mesh.triangles.push_back({pr, ps, qs});
            mesh.triangles.push_back({pr, qs, qr});
          } else {
            mesh.triangles.push_back({pr, ps, qr});
            mesh.triangles.push_back({ps, qs, qr});
          }
        }
      }
  mesh.polygon_count = static_cast<u32>(mesh.triangles.size());
  return mesh;
}

}  // namespace reebshape
