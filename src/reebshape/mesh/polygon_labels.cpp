#include "reebshape/mesh/polygon_labels.hpp"

#include <algorithm>
#include <utility>

#include <fmt/format.h>

#include "reebshape/common/error.hpp"
#include "reebshape/mesh/analysis.hpp"

namespace reebshape {

std::vector<std::int32_t> polygon_labels(const Mesh& mesh, const std::vector<std::int32_t>& labels) {
  if (labels.size() != mesh.face_count())
    throw Error(fmt::format("polygon_labels: {} labels for {} triangles", labels.size(), mesh.face_count()));
  if (mesh.triangle_polygon.empty()) return labels;
  std::vector<std::int32_t> out(mesh.polygon_count, -1);
  std::vector<double> best(mesh.polygon_count, -1.0);
  std::vector<std::pair<std::int32_t, double>> areas;
  // A polygon's triangles are consecutive (fans): accumulate area per (polygon, label) in a run.
  for (std::size_t t = 0; t < mesh.face_count();) {
    const std::uint32_t p = mesh.triangle_polygon[t];
    areas.clear();
    for (; t < mesh.face_count() && mesh.triangle_polygon[t] == p; ++t) {
      const double area = triangle_area(mesh, t);
      auto it = std::find_if(areas.begin(), areas.end(), [&](const auto& x) { return x.first == labels[t]; });
      if (it == areas.end()) {
        areas.emplace_back(labels[t], area);
      } else {
        it->second += area;
      }
    }
    for (const auto& [l, area] : areas) {
      if (l < 0) continue;
      if (area > best[p] || (area == best[p] && l < out[p])) {
        best[p] = area;
        out[p] = l;
      }
    }
  }
  return out;
}

std::size_t source_face_count(const Mesh& mesh) {
  return mesh.triangle_polygon.empty() ? mesh.face_count() : mesh.polygon_count;
}

std::vector<std::int32_t> triangle_labels(const Mesh& mesh, const std::vector<std::int32_t>& labels) {
  const std::size_t polygons = source_face_count(mesh);
  if (labels.size() != polygons)
    throw Error(fmt::format("triangle_labels: {} labels for {} polygons", labels.size(), polygons));
  std::vector<std::int32_t> out(mesh.face_count());
  for (std::size_t t = 0; t < out.size(); ++t) out[t] = labels[mesh.polygon_of(t)];
  return out;
}

}  // namespace reebshape
