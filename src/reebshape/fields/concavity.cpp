#include "reebshape/fields/concavity.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <queue>

#include <tbb/enumerable_thread_specific.h>

#include "reebshape/common/error.hpp"
#include "reebshape/common/parallel.hpp"
#include "reebshape/mesh/analysis.hpp"
#include "reebshape/mesh/normals.hpp"
#include "reebshape/mesh/vec3.hpp"

namespace reebshape {
namespace {

using u32 = std::uint32_t;

Vec3 corner(const Mesh& mesh, std::size_t f, int k) {
  return mesh.positions[mesh.triangles[f][k]];
}

Vec3 unit_normal(const Mesh& mesh, std::size_t f) {
  const Vec3 n = cross(corner(mesh, f, 1) - corner(mesh, f, 0), corner(mesh, f, 2) - corner(mesh, f, 0));
  const double l = norm(n);
  return l > 0 && std::isfinite(l) ? n / l : Vec3{0, 0, 0};
}

/// Length of the segment [p, q] inside the ball (c, r).
double chord(const Vec3& p, const Vec3& q, const Vec3& c, double r) {
  const Vec3 d = q - p, m = p - c;
  const double a = dot(d, d);
  if (!(a > 0)) return 0;
  const double b = 2 * dot(d, m), k = dot(m, m) - r * r;
  const double disc = b * b - 4 * a * k;
  if (!(disc > 0)) return 0;
  const double s = std::sqrt(disc);
  const double t0 = std::clamp((-b - s) / (2 * a), 0.0, 1.0), t1 = std::clamp((-b + s) / (2 * a), 0.0, 1.0);
  return std::max(0.0, t1 - t0) * std::sqrt(a);
}

/// +1 when the component's faces are wound outward (or it is open: its winding is trusted), -1
/// when a closed component encloses a negative volume.
std::vector<double> outward_sign(const Mesh& mesh, const Topology& topology) {
  std::vector<double> volume(topology.component_count, 0);
  std::vector<bool> closed(topology.component_count, true);
  for (std::size_t f = 0; f < mesh.face_count(); ++f)
    volume[topology.face_component[f]] +=
        dot(corner(mesh, f, 0), cross(corner(mesh, f, 1), corner(mesh, f, 2)));
  for (const u32 e : topology.boundary_edges)
    closed[topology.face_component[topology.edge_faces.row(e)[0]]] = false;
  std::vector<double> sign(topology.component_count, 1);
  for (std::size_t c = 0; c < sign.size(); ++c)
    if (closed[c] && volume[c] < 0) sign[c] = -1;
  return sign;
}

}  // namespace

std::vector<double> face_concavity(const Mesh& mesh, const Topology& topology, const ConcavityParams& params,
                                   std::vector<double>* edge_angle) {
  const std::size_t nf = mesh.face_count(), ne = topology.edges.size();
  if (topology.face_count != nf) throw Error("face_concavity: the topology is not this mesh's");
  if (!(params.radius > 0)) throw Error("face_concavity: the radius must be positive");
  const std::vector<double> sign = outward_sign(mesh, topology);

  // Signed dihedral angle per edge: positive where the surface folds inward (concave).
  std::vector<double> theta(ne, 0);
  const auto dihedral = [&](std::size_t e) {
    const auto faces = topology.edge_faces.row(e);
    if (faces.size() != 2) return;
    const u32 f = faces[0], g = faces[1];
    const u32 a = topology.edges[e][0], b = topology.edges[e][1];
    // Consistent winding: the edge runs a->b in one face and b->a in the other.
    const auto runs = [&](u32 face, u32 from, u32 to) {
      for (int k = 0; k < 3; ++k)
        if (mesh.triangles[face][k] == from && mesh.triangles[face][(k + 1) % 3] == to) return true;
      return false;
    };
    const bool f_ab = runs(f, a, b), g_ab = runs(g, a, b);
    if (f_ab == g_ab || !(f_ab || runs(f, b, a)) || !(g_ab || runs(g, b, a))) return;
    const Vec3 nf_ = unit_normal(mesh, f), ng = unit_normal(mesh, g);
    if (dot(nf_, nf_) == 0 || dot(ng, ng) == 0) return;
    u32 d = mesh.triangles[g][0];
    for (int k = 0; k < 3; ++k)
      if (mesh.triangles[g][k] != a && mesh.triangles[g][k] != b) d = mesh.triangles[g][k];
    const double angle = std::atan2(norm(cross(nf_, ng)), dot(nf_, ng));
    const double side = dot(mesh.positions[d] - mesh.positions[a], nf_);
    theta[e] = (side > 0 ? angle : -angle) * sign[topology.face_component[f]];
  };
  detail::parallel_blocks(ne, 1, [&](std::size_t begin, std::size_t end) {
    for (std::size_t e = begin; e != end; ++e) dihedral(e);
  });

  std::vector<double> radius(topology.component_count, 0);
  {
    std::vector<double> area(topology.component_count, 0);
    for (std::size_t f = 0; f < nf; ++f) area[topology.face_component[f]] += triangle_area(mesh, f);
    for (std::size_t c = 0; c < area.size(); ++c)
      radius[c] = params.radius * std::sqrt(area[c] / (4 * std::numbers::pi));
  }

  // Per edge, theta e e^T / |e|^2 (xx xy xz yy yz zz): the ball's tensor is the sum of these
  // times each edge's length inside the ball.
  std::vector<std::array<double, 6>> edge_tensor(ne);
  detail::parallel_blocks(ne, 1, [&](std::size_t begin, std::size_t end) {
    for (std::size_t e = begin; e != end; ++e) {
      const Vec3 d = mesh.positions[topology.edges[e][1]] - mesh.positions[topology.edges[e][0]];
      const double dd = dot(d, d);
      const double w = dd > 0 ? theta[e] / dd : 0;
      edge_tensor[e] = {w * d.x * d.x, w * d.x * d.y, w * d.x * d.z,
                        w * d.y * d.y, w * d.y * d.z, w * d.z * d.z};
    }
  });
  // Vertex normals (area-weighted, each closed component turned outward), unit length at use.
  std::vector<double> face_sign(nf);
  for (std::size_t f = 0; f < nf; ++f) face_sign[f] = sign[topology.face_component[f]];
  const std::vector<Vec3> normal = vertex_normal_sums(mesh, {.face_sign = face_sign});

  // Per vertex (half as many balls as faces; a face takes the mean of its corners), a walk over
  // the faces whose edges reach into the ball (the surface piece around the vertex, not faces of
  // another part that the ball happens to hold). Stamps avoid clearing.
  struct Scratch {
    std::vector<u32> face_stamp, edge_stamp, stack;
  };
  tbb::enumerable_thread_specific<Scratch> scratch([&] {
    return Scratch{std::vector<u32>(nf, kInvalid), std::vector<u32>(ne, kInvalid), {}};
  });
  const std::size_t nv = mesh.vertex_count();
  std::vector<double> at_vertex(nv, 0);
  detail::parallel_blocks(nv, 256, [&](std::size_t begin, std::size_t end) {
    Scratch& s = scratch.local();
    for (std::size_t vertex = begin; vertex != end; ++vertex) {
      const auto around = topology.vertex_faces.row(vertex);
      const double nn = norm(normal[vertex]);
      if (around.empty() || !(nn > 0)) continue;
      const double r = radius[topology.face_component[around[0]]];
      if (!(r > 0)) continue;
      const Vec3 c = mesh.positions[vertex];
      const u32 stamp = static_cast<u32>(vertex);
      double t[6] = {0, 0, 0, 0, 0, 0};
      s.stack.clear();
      for (const u32 f : around) {
        s.face_stamp[f] = stamp;
        s.stack.push_back(f);
      }
      while (!s.stack.empty()) {
        const u32 x = s.stack.back();
        s.stack.pop_back();
        for (const u32 e : topology.face_edges[x]) {
          if (e == kInvalid || s.edge_stamp[e] == stamp) continue;
          s.edge_stamp[e] = stamp;
          const double l =
              chord(mesh.positions[topology.edges[e][0]], mesh.positions[topology.edges[e][1]], c, r);
          if (!(l > 0)) continue;
          const std::array<double, 6>& k = edge_tensor[e];
          for (int i = 0; i < 6; ++i) t[i] += k[i] * l;
          for (const u32 y : topology.edge_faces.row(e))
            if (s.face_stamp[y] != stamp) {
              s.face_stamp[y] = stamp;
              s.stack.push_back(y);
            }
        }
      }
      // The tensor restricted to the tangent plane (u, v); its eigenvalues are the integrated
      // principal curvatures (with their directions swapped: a crease's curvature lies along
      // the crease's edges), the largest the most concave.
      const Vec3 n = normal[vertex] / nn;
      Vec3 u = std::abs(n.x) < 0.9 ? cross(n, Vec3{1, 0, 0}) : cross(n, Vec3{0, 1, 0});
      u = u / norm(u);
      const Vec3 v = cross(n, u);
      const auto form = [&](Vec3 a, Vec3 b) {
        return a.x * (t[0] * b.x + t[1] * b.y + t[2] * b.z) + a.y * (t[1] * b.x + t[3] * b.y + t[4] * b.z) +
               a.z * (t[2] * b.x + t[4] * b.y + t[5] * b.z);
      };
      const double a = form(u, u), b = form(u, v), d = form(v, v);
      const double largest = 0.5 * (a + d) + std::sqrt(0.25 * (a - d) * (a - d) + b * b);
      at_vertex[vertex] = 0.5 * largest / (std::numbers::pi * r);
    }
  });
  std::vector<double> out(nf, 0);
  for (std::size_t f = 0; f < nf; ++f) {
    const Triangle& tri = mesh.triangles[f];
    out[f] = (at_vertex[tri[0]] + at_vertex[tri[1]] + at_vertex[tri[2]]) / 3.0;
  }
  if (edge_angle) *edge_angle = std::move(theta);
  return out;
}

}  // namespace reebshape
