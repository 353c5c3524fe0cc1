#include "reebshape/reeb/embedding.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

namespace reebshape {

std::vector<EmbeddedArc> embed_reeb_graph(const Mesh& mesh, const ReebGraph& g, const ScalarField& f,
                                          const ReebEmbeddingParams& params) {
  const int k = std::max(1, params.levels);
  const std::size_t arc_count = g.arcs.size();
  const auto range = [&](std::size_t a) {
    return std::pair{g.nodes[g.arcs[a].lower].value, g.nodes[g.arcs[a].upper].value};
  };
  const auto by_level = [&](std::size_t a) {
    const auto [f0, f1] = range(a);
    return std::isfinite(f0) && std::isfinite(f1) && f1 > f0;
  };
  std::vector<Vec3> sum(arc_count * k, Vec3{0, 0, 0});
  std::vector<double> weight(arc_count * k, 0.0);
  for (std::size_t t = 0; t < mesh.face_count(); ++t) {
    const std::uint32_t a = g.face_arc[t];
    if (a == kInvalid || !by_level(a)) continue;
    const auto [f0, f1] = range(a);
    const double step = (f1 - f0) / k;
    const Triangle& tri = mesh.triangles[t];
    const std::array<double, 3> fv{f.values[tri[0]], f.values[tri[1]], f.values[tri[2]]};
    const double lo = std::min({fv[0], fv[1], fv[2]}), hi = std::max({fv[0], fv[1], fv[2]});
    if (!std::isfinite(lo) || !std::isfinite(hi)) continue;
    // Levels c_j = f0 + (j + 1/2) step with lo <= c_j <= hi.
    const int j0 = std::max(0, static_cast<int>(std::ceil((lo - f0) / step - 0.5)));
    const int j1 = std::min(k - 1, static_cast<int>(std::floor((hi - f0) / step - 0.5)));
    for (int j = j0; j <= j1; ++j) {
      const double c = f0 + (j + 0.5) * step;
      std::array<Vec3, 2> ends;
      int found = 0;
      for (int e = 0; e < 3 && found < 2; ++e) {
        const int e1 = (e + 1) % 3;
        if ((fv[e] < c) == (fv[e1] < c)) continue;
        const double s = (c - fv[e]) / (fv[e1] - fv[e]);
        const Vec3 p = mesh.positions[tri[e]], q = mesh.positions[tri[e1]];
        ends[found++] = p + (q - p) * s;
      }
      if (found < 2) continue;
      const Vec3 d = ends[1] - ends[0];
      const double len = std::sqrt(d.x * d.x + d.y * d.y + d.z * d.z);
      const std::size_t slot = a * k + static_cast<std::size_t>(j);
      sum[slot] = sum[slot] + (ends[0] + ends[1]) * (0.5 * len);
      weight[slot] += len;
    }
  }

  std::vector<EmbeddedArc> out(arc_count);
  for (std::size_t a = 0; a < arc_count; ++a) {
    const ReebNode& lo = g.nodes[g.arcs[a].lower];
    const ReebNode& hi = g.nodes[g.arcs[a].upper];
    EmbeddedArc& e = out[a];
    e.points.push_back(mesh.positions[lo.vertex]);
    e.values.push_back(lo.value);
    if (by_level(a)) {
      const double step = (hi.value - lo.value) / k;
      for (std::size_t j = 0; j < static_cast<std::size_t>(k); ++j) {
        const std::size_t slot = a * k + j;
        if (weight[slot] <= 0) continue;
        e.points.push_back(sum[slot] / weight[slot]);
        e.values.push_back(lo.value + (static_cast<double>(j) + 0.5) * step);
      }
    } else {
      const auto verts = g.arc_vertices.row(a);
      const std::size_t n = verts.size(), runs = std::min<std::size_t>(k, n);
      for (std::size_t r = 0; r < runs; ++r) {
        Vec3 p{0, 0, 0};
        double fsum = 0;
        const std::size_t begin = r * n / runs, end = (r + 1) * n / runs;
        for (std::size_t i = begin; i < end; ++i) {
          p = p + mesh.positions[verts[i]];
          fsum += f.values[verts[i]];
        }
        const double inv = 1.0 / static_cast<double>(end - begin);
        e.points.push_back(p * inv);
        e.values.push_back(fsum * inv);
      }
    }
    e.points.push_back(mesh.positions[hi.vertex]);
    e.values.push_back(hi.value);
  }
  return out;
}

}  // namespace reebshape
