#include "reebshape/skeleton/skeleton.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <optional>
#include <tuple>

#include "reebshape/common/error.hpp"
#include "reebshape/mesh/analysis.hpp"
#include "reebshape/mesh/normals.hpp"
#include "reebshape/mesh/union_find.hpp"

namespace reebshape {

std::string_view joint_kind_name(JointKind kind) {
  switch (kind) {
    case JointKind::node:
      return "node";
    case JointKind::root:
      return "root";
    case JointKind::constriction:
      return "constriction";
    case JointKind::junction:
      return "junction";
  }
  return "node";
}

double measure_value(const ContourMeasures& m, MeasureKind kind) {
  switch (kind) {
    case MeasureKind::curvature:
      return m.curvature;
    case MeasureKind::perimeter:
      return m.perimeter;
    case MeasureKind::area:
      return m.enclosed_area;
  }
  return 0;
}

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Umbrella smoothing with the ends fixed.
void smooth_polyline(std::vector<Vec3>& points, int iterations) {
  if (points.size() < 3) return;
  std::vector<Vec3> next(points);
  for (int it = 0; it < iterations; ++it) {
    for (std::size_t i = 1; i + 1 < points.size(); ++i)
      next[i] = 0.5 * points[i] + 0.25 * (points[i - 1] + points[i + 1]);
    points.swap(next);
  }
}

bool closed_orientable(const Topology& topology) {
  if (!topology.boundary_edges.empty() || !topology.non_manifold_edges.empty()) return false;
  return std::all_of(topology.component_orientable.begin(), topology.component_orientable.end(),
                     [](bool b) { return b; });
}

}  // namespace

EnhancedSkeleton compute_enhanced_skeleton(const Mesh& mesh, const Topology& topology,
                                           const ScalarField& field, const ReebGraph& graph,
                                           const ReebSimplification* simplified,
                                           const SkeletonParams& params) {
  const ReebGraph& target = simplified ? simplified->graph : graph;
  EnhancedSkeleton sk;
  auto t0 = std::chrono::steady_clock::now();
  std::vector<std::vector<ContourSample>> samples =
      simplified ? sample_arc_contours(mesh, topology, field, graph, *simplified, params.sampling)
                 : sample_arc_contours(mesh, topology, field, graph, params.sampling);
  sk.seconds.contours = seconds_since(t0);

  t0 = std::chrono::steady_clock::now();
  const CurvatureIndexer indexer(mesh, topology);
  MeasureParams mp = params.measures;
  mp.compute_curvature = mp.compute_curvature || params.constriction_measure == MeasureKind::curvature;
  std::vector<std::vector<ContourMeasures>> measures =
      compute_contour_measures(indexer, field, target, samples, mp);
  sk.seconds.measures = seconds_since(t0);

  // Embedding: nodes at the mean centroid of the nearest contour of each incident arc.
  t0 = std::chrono::steady_clock::now();
  sk.nodes.resize(target.nodes.size());
  std::vector<Vec3> sum(target.nodes.size(), Vec3{});
  std::vector<std::uint32_t> count(target.nodes.size(), 0);
  for (std::size_t a = 0; a < target.arcs.size(); ++a) {
    if (samples[a].empty()) continue;
    sum[target.arcs[a].lower] += samples[a].front().centroid;
    ++count[target.arcs[a].lower];
    sum[target.arcs[a].upper] += samples[a].back().centroid;
    ++count[target.arcs[a].upper];
  }
  for (std::size_t n = 0; n < target.nodes.size(); ++n) {
    const ReebNode& rn = target.nodes[n];
    sk.nodes[n] = {rn.vertex, rn.value, rn.type,
                   count[n] > 0 ? sum[n] / count[n] : mesh.positions[rn.vertex]};
  }
  if (params.keep_nodes_inside && closed_orientable(topology)) {
    std::vector<Vec3> normals;  // area-weighted (the winding decides the side), at the first use
    for (std::size_t n = 0; n < sk.nodes.size(); ++n) {
      SkeletonNode& node = sk.nodes[n];
      if (std::abs(winding_number(mesh, node.position)) >= 0.5) continue;
      // The contour radius sets the step; try both sides of the normal (the winding may be inward).
      double radius = 0;
      for (std::size_t a = 0; a < target.arcs.size(); ++a) {
        if (samples[a].empty()) continue;
        if (target.arcs[a].lower == n) radius = std::max(radius, samples[a].front().perimeter);
        if (target.arcs[a].upper == n) radius = std::max(radius, samples[a].back().perimeter);
      }
      radius /= 2 * std::numbers::pi;
      if (normals.empty()) normals = vertex_normals(mesh);
      const Vec3 normal = normals[node.vertex];
      const Vec3 origin = mesh.positions[node.vertex];
      bool moved = false;
      for (double t : {0.25, 0.5, 1.0}) {
        for (double side : {-1.0, 1.0}) {
          const Vec3 q = origin + (side * t * radius) * normal;
          if (!moved && std::abs(winding_number(mesh, q)) >= 0.5) {
            node.position = q;
            moved = true;
          }
        }
      }
    }
  }
  // Nodes of an unfolded multi-saddle share a vertex: they share a position too.
  for (std::size_t a = 0; a < target.arcs.size(); ++a) {
    const ReebArc& arc = target.arcs[a];
    if (target.nodes[arc.lower].vertex != target.nodes[arc.upper].vertex) continue;
    const Vec3 mid = 0.5 * (sk.nodes[arc.lower].position + sk.nodes[arc.upper].position);
    sk.nodes[arc.lower].position = sk.nodes[arc.upper].position = mid;
  }
  sk.arcs.resize(target.arcs.size());
  for (std::size_t a = 0; a < target.arcs.size(); ++a) {
    SkeletonArc& arc = sk.arcs[a];
    arc.from = target.arcs[a].lower;
    arc.to = target.arcs[a].upper;
    arc.polyline.push_back(sk.nodes[arc.from].position);
    for (const ContourSample& s : samples[a]) arc.polyline.push_back(s.centroid);
    arc.polyline.push_back(sk.nodes[arc.to].position);
    smooth_polyline(arc.polyline, params.embedding_smoothing);
  }
  sk.seconds.embedding = seconds_since(t0);

  // Constrictions per arc, at the measure's scale and, for the curvature, at the finer one too
  // (a crease shows at a small radius, not at the contour's); a fine one is kept where no coarse
  // one is close.
  t0 = std::chrono::steady_clock::now();
  ConstrictionParams cp = params.constrictions;
  cp.negative_only = params.constriction_measure == MeasureKind::curvature;
  std::vector<std::vector<ContourMeasures>> fine;
  if (cp.negative_only && params.fine_curvature_radius > 0) {
    MeasureParams fp = mp;
    fp.curvature_radius = params.fine_curvature_radius;
    fine = compute_contour_measures(indexer, field, target, samples, fp);
  }
  const auto radius_of = [](double perimeter) { return perimeter / (2 * std::numbers::pi); };
  for (std::uint32_t a = 0; a < target.arcs.size(); ++a) {
    const auto& s = samples[a];
    const std::size_t first = sk.constrictions.size();
    for (const auto* m : {&measures, &fine}) {
      if (m->empty()) continue;
      std::vector<double> f(s.size()), g(s.size()), p(s.size());
      std::vector<Vec3> c(s.size());
      for (std::size_t i = 0; i < s.size(); ++i) {
        f[i] = s[i].f;
        g[i] = measure_value((*m)[a][i], params.constriction_measure);
        p[i] = s[i].perimeter;
        c[i] = s[i].centroid;
      }
      const ArcProfile profile{
          f, g, p, c, target.nodes[target.arcs[a].lower].value, target.nodes[target.arcs[a].upper].value};
      const std::size_t coarse_end = sk.constrictions.size();
      for (const ProfileMinimum& pm : find_constrictions(profile, cp)) {
        Constriction k;
        k.arc = a;
        k.sample = pm.sample;
        k.f = s[pm.sample].f;
        k.g = pm.g;
        k.prominence = pm.prominence;
        k.perimeter = s[pm.sample].perimeter;
        k.fine = m == &fine;
        k.neck = pm.neck;
        // The skeleton's point at this contour (the smoothed centroid).
        k.centroid = sk.arcs[a].polyline[pm.sample + 1];
        const bool near = std::any_of(sk.constrictions.begin() + first, sk.constrictions.begin() + coarse_end,
                                      [&](const Constriction& o) {
                                        return norm(o.centroid - k.centroid) <
                                               cp.suppression * std::min(radius_of(o.perimeter), radius_of(k.perimeter));
                                      });
        if (near) continue;
        k.contour = s[pm.sample].polyline;
        k.closed = s[pm.sample].closed;
        sk.constrictions.push_back(std::move(k));
      }
    }
    std::sort(sk.constrictions.begin() + first, sk.constrictions.end(),
              [](const Constriction& x, const Constriction& y) { return x.sample < y.sample; });
  }
  // Limb junctions; a constriction close by is the articulation already.
  for (const ArcJunction& j : find_junctions(target, samples, params.junctions)) {
    const ContourSample& c = samples[j.arc][j.sample];
    const Vec3 centroid = sk.arcs[j.arc].polyline[j.sample + 1];
    const double radius = c.perimeter / (2 * std::numbers::pi);
    const bool near = std::any_of(sk.constrictions.begin(), sk.constrictions.end(), [&](const Constriction& k) {
      return k.arc == j.arc && norm(k.centroid - centroid) < params.constrictions.suppression *
                                                                  std::min(radius, k.perimeter / (2 * std::numbers::pi));
    });
    if (near) continue;
    sk.junctions.push_back({j.arc, j.sample, j.node, c.f, c.perimeter, j.share, centroid, c.polyline, c.closed});
  }
  // The deformation skeleton: joints = nodes (the highest of each graph component is the root),
  // then each arc's articulations in increasing f; each arc cut at them into bones.
  {
    detail::UnionFind components(target.nodes.size());
    for (const ReebArc& arc : target.arcs) components.unite(arc.lower, arc.upper);
    const auto find = [&](std::uint32_t n) { return components.find(n); };
    std::vector<std::uint32_t> root(target.nodes.size(), kInvalid);
    for (std::uint32_t n = 0; n < target.nodes.size(); ++n) {
      std::uint32_t& r = root[find(n)];
      if (r == kInvalid || target.nodes[n].value > target.nodes[r].value) r = n;
    }
    for (std::uint32_t n = 0; n < sk.nodes.size(); ++n) {
      Joint joint;
      joint.position = sk.nodes[n].position;
      joint.kind = root[find(n)] == n ? JointKind::root : JointKind::node;
      joint.node = n;
      joint.f = sk.nodes[n].value;
      sk.joints.push_back(std::move(joint));
    }
  }
  struct Cut {
    std::uint32_t arc, sample;
    JointKind kind;
    std::uint32_t index;
  };
  std::vector<Cut> cuts;
  for (std::uint32_t c = 0; c < sk.constrictions.size(); ++c)
    cuts.push_back({sk.constrictions[c].arc, sk.constrictions[c].sample, JointKind::constriction, c});
  for (std::uint32_t c = 0; c < sk.junctions.size(); ++c)
    cuts.push_back({sk.junctions[c].arc, sk.junctions[c].sample, JointKind::junction, c});
  std::sort(cuts.begin(), cuts.end(), [](const Cut& x, const Cut& y) {
    return std::tie(x.arc, x.sample, x.kind) < std::tie(y.arc, y.sample, y.kind);
  });
  std::size_t next = 0;
  for (std::uint32_t a = 0; a < sk.arcs.size(); ++a) {
    const std::vector<Vec3>& line = sk.arcs[a].polyline;
    std::uint32_t from = sk.arcs[a].from;
    std::size_t start = 0;
    for (; next < cuts.size() && cuts[next].arc == a; ++next) {
      const Cut& cut = cuts[next];
      const auto id = static_cast<std::uint32_t>(sk.joints.size());
      Joint joint;
      joint.kind = cut.kind;
      joint.arc = a;
      if (cut.kind == JointKind::constriction) {
        const Constriction& k = sk.constrictions[cut.index];
        joint.constriction = cut.index;
        joint.position = k.centroid, joint.f = k.f, joint.contour = k.contour, joint.closed = k.closed;
      } else {
        const Junction& k = sk.junctions[cut.index];
        joint.junction = cut.index;
        joint.position = k.centroid, joint.f = k.f, joint.contour = k.contour, joint.closed = k.closed;
      }
      sk.joints.push_back(std::move(joint));
      const std::size_t at = cut.sample + 1;
      sk.bones.push_back({from, id, a, {line.begin() + start, line.begin() + at + 1}});
      from = id;
      start = at;
    }
    sk.bones.push_back({from, sk.arcs[a].to, a, {line.begin() + start, line.end()}});
  }
  for (std::size_t a = 0; a < sk.arcs.size(); ++a) {
    sk.arcs[a].samples = std::move(samples[a]);
    sk.arcs[a].measures = std::move(measures[a]);
  }
  sk.seconds.constrictions = seconds_since(t0);
  return sk;
}

}  // namespace reebshape
