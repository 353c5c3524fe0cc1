#include "reebshape/fields/laplacian.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "reebshape/common/parallel.hpp"

namespace reebshape {

LengthTriangulation length_triangulation(const Mesh& mesh) {
  LengthTriangulation tri;
  tri.vertex_count = mesh.vertex_count();
  tri.triangles = mesh.triangles;
  tri.lengths.resize(mesh.face_count());
  detail::parallel_blocks(mesh.face_count(), 4096, [&](std::size_t begin, std::size_t end) {
    for (std::size_t f = begin; f < end; ++f) {
      const Triangle& t = mesh.triangles[f];
      for (int k = 0; k < 3; ++k)
        tri.lengths[f][k] = norm(mesh.positions[t[(k + 1) % 3]] - mesh.positions[t[k]]);
    }
  });
  return tri;
}

double area_from_lengths(double a, double b, double c) {
  if (std::isnan(a) || std::isnan(b) || std::isnan(c)) return std::numeric_limits<double>::quiet_NaN();
  // Kahan, "Miscalculating area and angles of a needle-like triangle": a >= b >= c.
  if (a < b) std::swap(a, b);
  if (b < c) std::swap(b, c);
  if (a < b) std::swap(a, b);
  const double p = (a + (b + c)) * (c - (a - b)) * (c + (a - b)) * (a + (b - c));
  return p > 0 ? 0.25 * std::sqrt(p) : 0.0;
}

CotanOperators assemble_cotan_operators(const LengthTriangulation& tri, const CotanParams& params) {
  const std::size_t nv = tri.vertex_count, nf = tri.triangles.size();
  CotanOperators ops;
  // Written per face in parallel into bytes: std::vector<bool> packs 64 faces per word, and two
  // threads setting bits of one word lose each other's writes (a data race, seen as a face
  // dropped from the mass and the gradient in about one assembly in a thousand).
  std::vector<std::uint8_t> used(nf, 0);
  ops.half_grad.assign(nf, {});
  std::vector<double> face_area(nf, 0.0);
  using Trip = Eigen::Triplet<double, int>;
  // 6 slots per face (3 edges, 3 diagonal contributions), then one structural zero per vertex.
  std::vector<Trip> trips(6 * nf + nv);

  detail::parallel_blocks(nf, 2048, [&](std::size_t begin, std::size_t end) {
    for (std::size_t f = begin; f < end; ++f) {
      const Triangle& t = tri.triangles[f];
      const std::array<double, 3>& l = tri.lengths[f];  // l[k] = |v_k v_{k+1}|
      Trip* out = &trips[6 * f];
      for (int k = 0; k < 6; ++k) out[k] = Trip(static_cast<int>(t[0]), static_cast<int>(t[0]), 0.0);
      const double lmax = std::max({l[0], l[1], l[2]});
      const double area = area_from_lengths(l[0], l[1], l[2]);
      const bool distinct = t[0] != t[1] && t[1] != t[2] && t[2] != t[0];
      if (!distinct || !std::isfinite(lmax) || !(area > params.degenerate_epsilon * lmax * lmax)) continue;
      used[f] = 1;
      face_area[f] = area;
      // Layout: p0 = (0,0), p1 = (l0,0), p2 = (x,y) with |p0p2| = l2, |p1p2| = l1.
      const double x = (l[0] * l[0] + l[2] * l[2] - l[1] * l[1]) / (2 * l[0]), y = 2 * area / l[0];
      const double p[3][2] = {{0, 0}, {l[0], 0}, {x, y}};
      double w[3];  // w[i] = cot(angle at v_i) / 2, the weight of the side opposite v_i
      for (int i = 0; i < 3; ++i) {
        const int j = (i + 1) % 3, k = (i + 2) % 3;
        // Edge opposite v_i, counter-clockwise: p_k - p_j; A grad(phi_i) = rot90(edge) / 2.
        const double ex = p[k][0] - p[j][0], ey = p[k][1] - p[j][1];
        ops.half_grad[f][i] = {-0.5 * ey, 0.5 * ex};
        // Sides at v_i are l[i] (v_i v_j) and l[k] (v_k v_i); the opposite one is l[j].
        w[i] = (l[i] * l[i] + l[k] * l[k] - l[j] * l[j]) / (8 * area);
      }
      for (int i = 0; i < 3; ++i) {
        const int j = (i + 1) % 3, k = (i + 2) % 3;
        const int a = static_cast<int>(t[j]), b = static_cast<int>(t[k]), c = static_cast<int>(t[i]);
        out[2 * i] = Trip(std::max(a, b), std::min(a, b), -w[i]);
        out[2 * i + 1] = Trip(c, c, w[j] + w[k]);  // the two sides at v_i
      }
    }
  });
  ops.face_used.assign(used.begin(), used.end());
  for (std::size_t v = 0; v < nv; ++v)
    trips[6 * nf + v] = Trip(static_cast<int>(v), static_cast<int>(v), 0.0);

  ops.stiffness.resize(static_cast<Eigen::Index>(nv), static_cast<Eigen::Index>(nv));
  ops.stiffness.setFromTriplets(trips.begin(), trips.end());
  ops.mass = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(nv));
  for (std::size_t f = 0; f < nf; ++f) {
    if (!ops.face_used[f]) continue;
    ops.area += face_area[f];
    for (int i = 0; i < 3; ++i) ops.mass[tri.triangles[f][i]] += face_area[f] / 3;
  }
  return ops;
}

}  // namespace reebshape
