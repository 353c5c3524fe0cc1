#include "reebshape/fields/curvature.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <string>
#include <utility>

#include <tbb/enumerable_thread_specific.h>

#include "reebshape/common/error.hpp"
#include "reebshape/common/parallel.hpp"
#include "reebshape/mesh/normals.hpp"
#include "reebshape/mesh/union_find.hpp"

namespace reebshape {
namespace {

using u32 = std::uint32_t;
constexpr double kPi = std::numbers::pi;

/// Faces that take part: three distinct ids and finite corners (a NaN corner would spread NaN).
bool is_usable(const Mesh& mesh, const Triangle& t) {
  return is_proper(t) && is_finite(mesh.positions[t[0]]) && is_finite(mesh.positions[t[1]]) &&
         is_finite(mesh.positions[t[2]]);
}

/// Twice the area below which a face counts as zero-area, relative to its longest edge squared:
/// the same scale-free tolerance as analyze_mesh's degenerate faces (area_epsilon 1e-14).
constexpr double kDegenerate = 2e-14;

/// Angles at the three corners. A corner with a zero-length side has no angle: those share what is
/// left of π, so that each proper face adds exactly π to the angle sums (Gauss–Bonnet stays exact).
std::array<double, 3> corner_angles(const std::array<Vec3, 3>& p) {
  std::array<double, 3> angle{};
  std::array<bool, 3> defined{};
  double known = 0;
  int unknown = 0;
  for (int i = 0; i < 3; ++i) {
    const Vec3 a = p[(i + 1) % 3] - p[i], b = p[(i + 2) % 3] - p[i];
    defined[i] = dot(a, a) > 0 && dot(b, b) > 0;
    if (defined[i]) {
      angle[i] = std::atan2(norm(cross(a, b)), dot(a, b));
      known += angle[i];
    } else {
      ++unknown;
    }
  }
  for (int i = 0; i < 3; ++i)
    if (!defined[i]) angle[i] = std::max(0.0, kPi - known) / unknown;
  return angle;
}

void check_radius(double radius) {
  if (!std::isfinite(radius) || radius <= 0)
    throw InputError("curvature index: the radius must be finite and > 0 (got " + std::to_string(radius) +
                     ")");
}

/// Where a segment a→b crosses the sphere |x − c|² = r²: 0, 1 or 2 parameters t in [0, 1].
/// Decided from the endpoints' inside flags (|x − c|² < r²) so that every face sharing the edge sees
/// the same crossings: one when the flags differ, else 0 or 2 (both outside, closest point inside).
struct EdgeCut {
  int count = 0;
  bool meets = false;  ///< the segment meets the open ball (an endpoint inside, or two crossings)
  std::array<double, 2> t{};
};

EdgeCut cut_edge(Vec3 a, Vec3 b, Vec3 c, double r2) {
  EdgeCut cut;
  const Vec3 d = b - a, ac = a - c;
  const double A = dot(d, d), B = dot(ac, d), C = dot(ac, ac) - r2;
  const bool in_a = C < 0, in_b = dot(b - c, b - c) < r2;
  cut.meets = in_a || in_b;
  if (in_a && in_b) return cut;
  if (A <= 0) return cut;  // coincident endpoints: both flags are equal
  const double disc = std::max(0.0, B * B - A * C), s = std::sqrt(disc);
  if (in_a != in_b) {
    // f(0) < 0 < f(1) takes the larger root, f(0) >= 0 > f(1) the smaller.
    const double t = in_a ? (-B + s) / A : (-B - s) / A;
    cut.count = 1;
    cut.t[0] = std::clamp(t, 0.0, 1.0);
    return cut;
  }
  const double tc = -B / A;
  if (tc > 0 && tc < 1 && C - B * B / A < 0) {
    cut.count = 2;
    cut.meets = true;
    cut.t[0] = std::clamp((-B - s) / A, 0.0, 1.0);
    cut.t[1] = std::clamp((-B + s) / A, 0.0, 1.0);
  }
  return cut;
}

/// Vertex ids sorted along a Morton (Z-order) curve of their positions; non-finite ones last.
std::vector<u32> spatial_order(const Mesh& mesh) {
  const std::size_t nv = mesh.vertex_count();
  Vec3 lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
  for (const Vec3& p : mesh.positions) {
    if (!is_finite(p)) continue;
    for (int i = 0; i < 3; ++i) {
      lo[i] = std::min(lo[i], p[i]);
      hi[i] = std::max(hi[i], p[i]);
    }
  }
  const auto spread = [](std::uint64_t x) {  // 21 bits to every third bit
    x &= 0x1fffff;
    x = (x | x << 32) & 0x1f00000000ffffULL;
    x = (x | x << 16) & 0x1f0000ff0000ffULL;
    x = (x | x << 8) & 0x100f00f00f00f00fULL;
    x = (x | x << 4) & 0x10c30c30c30c30c3ULL;
    x = (x | x << 2) & 0x1249249249249249ULL;
    return x;
  };
  std::vector<std::uint64_t> code(nv, ~std::uint64_t{0});
  for (std::size_t v = 0; v < nv; ++v) {
    const Vec3 p = mesh.positions[v];
    if (!is_finite(p)) continue;
    std::uint64_t c = 0;
    for (int i = 0; i < 3; ++i) {
      const double extent = hi[i] - lo[i], t = extent > 0 ? (p[i] - lo[i]) / extent : 0.0;
      c |= spread(static_cast<std::uint64_t>(std::clamp(t, 0.0, 1.0) * 2097151.0)) << i;
    }
    code[v] = c;
  }
  std::vector<u32> order(nv);
  for (std::size_t v = 0; v < nv; ++v) order[v] = static_cast<u32>(v);
  std::sort(order.begin(), order.end(),
            [&](u32 a, u32 b) { return code[a] != code[b] ? code[a] < code[b] : a < b; });
  return order;
}

}  // namespace

// ------------------------------------------------------------------------------------------------
// Gaussian and mean curvature

VertexCurvatures vertex_curvatures(const Mesh& mesh, const Topology& topology) {
  const std::size_t nv = mesh.vertex_count();
  VertexCurvatures out;
  out.angle_defect.assign(nv, 0.0);
  out.mixed_area.assign(nv, 0.0);
  out.gaussian.assign(nv, 0.0);
  out.mean.assign(nv, 0.0);
  // The same faces as below weigh in (usable, not slivers).
  out.normal = vertex_normal_sums(mesh, {.sliver = kDegenerate});
  out.boundary.assign(nv, 0);
  std::vector<double> angle_sum(nv, 0.0);
  std::vector<Vec3> laplacian(nv, Vec3{});
  std::vector<std::uint8_t> has_face(nv, 0);
  std::vector<u32> boundary_edges(nv, 0);

  for (const Triangle& t : mesh.triangles) {
    if (!is_usable(mesh, t)) continue;
    const std::array<Vec3, 3> p{mesh.positions[t[0]], mesh.positions[t[1]], mesh.positions[t[2]]};
    const std::array<double, 3> angle = corner_angles(p);
    for (int i = 0; i < 3; ++i) {
      angle_sum[t[i]] += angle[i];
      has_face[t[i]] = 1;
    }
    const Vec3 cr = cross(p[1] - p[0], p[2] - p[0]);
    const double area2 = norm(cr);
    double longest2 = 0;
    for (int i = 0; i < 3; ++i)
      longest2 = std::max(longest2, dot(p[(i + 1) % 3] - p[i], p[(i + 1) % 3] - p[i]));
    if (!(area2 > kDegenerate * longest2) || !std::isfinite(area2)) continue;  // no area, no weight

    // cot at corner i = (a·b) / |a × b|, with a, b the sides leaving the corner.
    std::array<double, 3> cot{}, side2{};  // side2[i] = squared length of the side opposite i
    for (int i = 0; i < 3; ++i) {
      const Vec3 a = p[(i + 1) % 3] - p[i], b = p[(i + 2) % 3] - p[i];
      cot[i] = dot(a, b) / area2;
      const Vec3 opp = p[(i + 2) % 3] - p[(i + 1) % 3];
      side2[i] = dot(opp, opp);
    }
    for (int i = 0; i < 3; ++i) {
      // Side opposite corner i joins j and k.
      const int j = (i + 1) % 3, k = (i + 2) % 3;
      laplacian[t[j]] += cot[i] * (p[k] - p[j]);
      laplacian[t[k]] += cot[i] * (p[j] - p[k]);
    }
    const double area = area2 / 2;
    const int obtuse = cot[0] < 0 ? 0 : (cot[1] < 0 ? 1 : (cot[2] < 0 ? 2 : -1));
    for (int i = 0; i < 3; ++i) {
      double a;
      if (obtuse < 0) {
        // Voronoi region of corner i: (|PQ|² cot R + |PR|² cot Q) / 8 (Meyer et al.).
        const int j = (i + 1) % 3, k = (i + 2) % 3;
        a = (side2[k] * cot[k] + side2[j] * cot[j]) / 8;
      } else {
        a = obtuse == i ? area / 2 : area / 4;
      }
      out.mixed_area[t[i]] += a;
    }
  }
  for (const u32 e : topology.boundary_edges) {
    ++boundary_edges[topology.edges[e][0]];
    ++boundary_edges[topology.edges[e][1]];
  }
  for (std::size_t v = 0; v < nv; ++v) {
    if (!has_face[v]) continue;
    out.boundary[v] = boundary_edges[v] > 0;
    out.angle_defect[v] = 2 * kPi - angle_sum[v] - kPi / 2 * boundary_edges[v];
    out.normal[v] = normalized(out.normal[v]);
    const double a = out.mixed_area[v];
    if (!(a > 0)) continue;
    out.gaussian[v] = out.angle_defect[v] / a;
    const Vec3 delta = laplacian[v] / (2 * a);
    const double along = dot(delta, out.normal[v]);
    // Δx = −2H n: on a convex part Δx points against the outward normal.
    out.mean[v] = out.boundary[v] ? -along / 2 : (along <= 0 ? 1.0 : -1.0) * norm(delta) / 2;
  }
  return out;
}

std::vector<double> gaussian_curvature(const Mesh& mesh) {
  return vertex_curvatures(mesh, compute_topology(mesh)).gaussian;
}

std::vector<double> mean_curvature(const Mesh& mesh) {
  return vertex_curvatures(mesh, compute_topology(mesh)).mean;
}

// ------------------------------------------------------------------------------------------------
// Curvature index

CurvatureIndexer::CurvatureIndexer(const Mesh& mesh) : CurvatureIndexer(mesh, compute_topology(mesh)) {}

CurvatureIndexer::CurvatureIndexer(const Mesh& mesh, Topology topology)
    : mesh_(&mesh), topology_(std::move(topology)), pinched_(mesh.vertex_count(), 0) {
  if (topology_.vertex_count != mesh.vertex_count() || topology_.face_count != mesh.face_count())
    throw Error("curvature index: the topology is not that of the mesh");
  for (const u32 v : topology_.non_manifold_vertices) pinched_[v] = 1;
}

CurvatureIndexSample CurvatureIndexer::at_vertex(u32 v, double radius,
                                                 CurvatureIndexWorkspace& workspace) const {
  check_radius(radius);
  if (v >= mesh_->vertex_count())
    throw InputError("curvature index: vertex " + std::to_string(v) + " out of range");
  return query(v, kInvalid, mesh_->positions[v], radius, workspace);
}

CurvatureIndexSample CurvatureIndexer::at_vertex(u32 v, double radius) {
  return at_vertex(v, radius, own_);
}

CurvatureIndexSample CurvatureIndexer::at_point(u32 face, Vec3 point, double radius,
                                                CurvatureIndexWorkspace& workspace) const {
  check_radius(radius);
  if (face >= mesh_->face_count())
    throw InputError("curvature index: face " + std::to_string(face) + " out of range");
  if (!is_finite(point)) throw InputError("curvature index: the centre must be finite");
  return query(kInvalid, face, point, radius, workspace);
}

CurvatureIndexSample CurvatureIndexer::at_point(u32 face, Vec3 point, double radius) {
  return at_point(face, point, radius, own_);
}

// Long (about 170 lines): one query in passes (grow the piece inside the ball, cut its faces by the
// sphere, chain the crossings into curves) over the workspace's stamped marks, which every pass
// reads and writes.
CurvatureIndexSample CurvatureIndexer::query(u32 seed_vertex, u32 seed_face, Vec3 centre, double radius,
                                             CurvatureIndexWorkspace& ws) const {
  const Mesh& mesh = *mesh_;
  const Topology& topo = topology_;
  const double r2 = radius * radius;
  CurvatureIndexSample sample;

  // Marks are stamps, so a query costs only what it touches.
  if (ws.face_mark_.size() != mesh.face_count() || ws.vertex_mark_.size() != mesh.vertex_count() ||
      ws.edge_mark_.size() != topo.edges.size() || ws.stamp_ == 0xffffffffu) {
    ws.face_mark_.assign(mesh.face_count(), 0);
    ws.vertex_mark_.assign(mesh.vertex_count(), 0);
    ws.edge_mark_.assign(topo.edges.size(), 0);
    ws.edge_slot_.assign(topo.edges.size(), 0);
    ws.stamp_ = 0;
  }
  const u32 stamp = ++ws.stamp_;
  ws.queue_.clear();
  ws.keys_parent_.clear();
  ws.key_degree_.clear();

  const auto inside = [&](u32 w) {
    const Vec3 d = mesh.positions[w] - centre;
    return dot(d, d) < r2;
  };
  const auto push_face = [&](u32 f) {
    if (ws.face_mark_[f] == stamp) return;
    ws.face_mark_[f] = stamp;
    if (is_usable(mesh, mesh.triangles[f])) ws.queue_.push_back(f);
  };
  // A vertex inside the ball joins all its faces (also across a pinched, non-manifold vertex).
  const auto visit_vertex = [&](u32 w) {
    if (ws.vertex_mark_[w] == stamp) return;
    ws.vertex_mark_[w] = stamp;
    if (inside(w))
      for (const u32 f : topo.vertex_faces.row(w)) push_face(f);
  };
  // Key of crossing j of edge e (each edge gets two keys when first seen).
  const auto key_of = [&](u32 e, int j) {
    if (ws.edge_mark_[e] != stamp) {
      ws.edge_mark_[e] = stamp;
      ws.edge_slot_[e] = static_cast<u32>(ws.keys_parent_.size() / 2);
      for (int k = 0; k < 2; ++k) {
        ws.keys_parent_.push_back(static_cast<u32>(ws.keys_parent_.size()));
        ws.key_degree_.push_back(0);
      }
    }
    return 2 * ws.edge_slot_[e] + static_cast<u32>(j);
  };

  if (seed_vertex != kInvalid) {
    if (!is_finite(centre)) return sample;
    visit_vertex(seed_vertex);
  } else {
    push_face(seed_face);
  }
  if (ws.queue_.empty()) return sample;  // unreferenced, or only in faces that do not take part

  struct Crossing {
    double angle;
    u32 key;
    Vec3 point;
  };
  std::array<Crossing, 6> crossings{};
  for (std::size_t head = 0; head < ws.queue_.size(); ++head) {
    const u32 f = ws.queue_[head];
    const Triangle& t = mesh.triangles[f];
    const std::array<Vec3, 3> p{mesh.positions[t[0]], mesh.positions[t[1]], mesh.positions[t[2]]};
    // Faces around a pinched vertex inside the ball are joined through it, not through edges.
    for (int i = 0; i < 3; ++i)
      if (pinched_[t[i]]) visit_vertex(t[i]);
    int m = 0;
    for (int k = 0; k < 3; ++k) {
      // Canonical direction (lower id first): both faces of the edge see the same crossings.
      const u32 lo = std::min(t[k], t[(k + 1) % 3]), hi = std::max(t[k], t[(k + 1) % 3]);
      const Vec3 a = mesh.positions[lo], b = mesh.positions[hi];
      const EdgeCut cut = cut_edge(a, b, centre, r2);
      if (!cut.meets) continue;
      // The side meets the open ball: the faces across it belong to the same piece.
      const u32 twin = topo.half_edge_twin[3 * f + k];
      if (twin != kInvalid) {
        push_face(twin / 3);
      } else {
        for (const u32 g : topo.edge_faces.row(topo.face_edges[f][k])) push_face(g);
      }
      if (cut.count == 0) continue;
      const u32 e = topo.face_edges[f][k];
      for (int j = 0; j < cut.count; ++j) crossings[m++] = {0.0, key_of(e, j), a + cut.t[j] * (b - a)};
    }
    ++sample.faces;
    if (m == 0) continue;

    const Vec3 cr = cross(p[1] - p[0], p[2] - p[0]);
    const double area2 = norm(cr);
    double longest2 = 0;
    for (int i = 0; i < 3; ++i)
      longest2 = std::max(longest2, dot(p[(i + 1) % 3] - p[i], p[(i + 1) % 3] - p[i]));
    const Vec3 n = area2 > 0 ? cr / area2 : Vec3{};
    const double h = dot(centre - p[0], n), rho2 = r2 - h * h;
    if (!(area2 > kDegenerate * longest2) || !(rho2 > 0)) {
      // No area (or the plane only touches the sphere): the crossings meet at no length.
      for (int j = 0; j < m; ++j) {
        ++ws.key_degree_[crossings[j].key];
        detail::unite_lowest(ws.keys_parent_, crossings[0].key, crossings[j].key);
      }
      continue;
    }
    // The plane cuts the sphere in a circle (centre q, radius rho); the face holds arcs of it
    // between consecutive crossings, alternately inside and outside the triangle.
    const double rho = std::sqrt(rho2);
    const Vec3 q = centre - h * n;
    const Vec3 u = normalized(p[1] - p[0]), w = cross(n, u);
    for (int j = 0; j < m; ++j) {
      const Vec3 d = crossings[j].point - q;
      crossings[j].angle = std::atan2(dot(d, w), dot(d, u));
    }
    std::sort(crossings.begin(), crossings.begin() + m,
              [](const Crossing& x, const Crossing& y) { return x.angle < y.angle; });
    // Which alternate arcs are inside: by the signed distances of the arc midpoints to the sides
    // (a vote over all arcs, robust to a crossing close to a corner).
    std::array<double, 3> vx{}, vy{};
    for (int i = 0; i < 3; ++i) {
      vx[i] = dot(p[i] - q, u);
      vy[i] = dot(p[i] - q, w);
    }
    double vote = 0;
    std::array<double, 6> span{};
    for (int j = 0; j < m; ++j) {
      const double a0 = crossings[j].angle,
                   a1 = j + 1 < m ? crossings[j + 1].angle : crossings[0].angle + 2 * kPi;
      span[j] = a1 - a0;
      const double mid = (a0 + a1) / 2, mx = rho * std::cos(mid), my = rho * std::sin(mid);
      double margin = 1e300;
      for (int i = 0; i < 3; ++i) {
        const int k = (i + 1) % 3;
        const double ex = vx[k] - vx[i], ey = vy[k] - vy[i], len = std::hypot(ex, ey);
        // p0, p1, p2 are counter-clockwise in the (u, w) frame, so inside is to the left.
        margin = std::min(margin, (ex * (my - vy[i]) - ey * (mx - vx[i])) / len);
      }
      vote += (j % 2 == 0 ? margin : -margin);
    }
    const int first = vote >= 0 ? 0 : 1;
    for (int j = first; j < m; j += 2) {
      sample.length += rho * span[j];
      const u32 k0 = crossings[j].key, k1 = crossings[(j + 1) % m].key;
      ++ws.key_degree_[k0];
      ++ws.key_degree_[k1];
      detail::unite_lowest(ws.keys_parent_, k0, k1);
    }
  }

  // Curves = connected sets of crossings; open ones have an end of degree != 2 (boundary edge).
  const std::size_t keys = ws.keys_parent_.size();
  const std::vector<std::uint8_t>& degree = ws.key_degree_;
  std::vector<std::uint8_t>& root_flags = ws.key_flags_;  // bit 1: curve counted, bit 2: open
  root_flags.assign(keys, 0);
  for (std::size_t k = 0; k < keys; ++k) {
    if (degree[k] == 0) continue;  // a slot's unused second key
    const u32 root = detail::find_root(ws.keys_parent_, static_cast<u32>(k));
    if (!(root_flags[root] & 1)) {
      root_flags[root] |= 1;
      ++sample.curves;
    }
    if (degree[k] != 2 && !(root_flags[root] & 2)) {
      root_flags[root] |= 2;
      ++sample.open_curves;
    }
  }
  sample.index = 1.0 - sample.length / (2 * kPi * radius);
  return sample;
}

CurvatureIndexResult curvature_index(const CurvatureIndexer& indexer, const CurvatureIndexParams& params) {
  check_radius(params.radius);
  const std::size_t nv = indexer.topology().vertex_count;
  CurvatureIndexResult out;
  out.index.assign(nv, 0.0);
  out.curves.assign(nv, 0);
  // Neighbouring centres share most of their balls: visiting them in space order keeps the faces
  // in cache (about 1.2x on a 100k-face scan at r = 5% of the diagonal).
  const std::vector<u32> order = spatial_order(indexer.mesh());
  tbb::enumerable_thread_specific<CurvatureIndexWorkspace> workspaces;
  detail::parallel_blocks(nv, 64, [&](std::size_t begin, std::size_t end) {
    CurvatureIndexWorkspace& ws = workspaces.local();
    for (std::size_t i = begin; i != end; ++i) {
      const u32 v = order[i];
      const CurvatureIndexSample s = indexer.at_vertex(v, params.radius, ws);
      out.index[v] = s.index;
      out.curves[v] = s.curves;
    }
  });
  return out;
}

CurvatureIndexResult curvature_index(const Mesh& mesh, const CurvatureIndexParams& params) {
  check_radius(params.radius);
  const CurvatureIndexer indexer(mesh);
  return curvature_index(indexer, params);
}

}  // namespace reebshape
