#include "reebshape/pipeline/field_spec.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <chrono>
#include <cmath>
#include <memory>

#include <fast_float/fast_float.h>
#include <fmt/format.h>

#include "reebshape/common/error.hpp"
#include "reebshape/fields/curvature.hpp"
#include "reebshape/fields/geodesic_dijkstra.hpp"
#include "reebshape/fields/geodesic_exact.hpp"
#include "reebshape/fields/height.hpp"
#include "reebshape/fields/integral_geodesic.hpp"
#include "reebshape/mesh/analysis.hpp"

namespace reebshape {
namespace {

constexpr std::array<std::pair<FieldKind, std::string_view>, 10> kNames{{
    {FieldKind::height, "height"},
    {FieldKind::geodesic, "geodesic"},
    {FieldKind::dijkstra, "dijkstra"},
    {FieldKind::exact, "exact"},
    {FieldKind::features, "features"},
    {FieldKind::integral, "integral"},
    {FieldKind::gaussian, "gaussian"},
    {FieldKind::mean, "mean"},
    {FieldKind::curvature_index, "curvature-index"},
    {FieldKind::given, "given"},
}};

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

}  // namespace

std::string_view field_kind_name(FieldKind kind) {
  for (const auto& [k, name] : kNames)
    if (k == kind) return name;
  return "unknown";
}

std::optional<FieldKind> field_kind_from_name(std::string_view name) {
  for (const auto& [k, n] : kNames)
    if (n == name && k != FieldKind::given) return k;
  return std::nullopt;
}

const std::vector<std::string>& field_kind_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (const auto& [k, n] : kNames)
      if (k != FieldKind::given) out.emplace_back(n);
    return out;
  }();
  return names;
}

Vec3 parse_axis(std::string_view text) {
  const std::string_view s = trim(text);
  if (s == "x") return {1, 0, 0};
  if (s == "y") return {0, 1, 0};
  if (s == "z") return {0, 0, 1};
  std::array<double, 3> c{};
  const char* p = s.data();
  const char* end = s.data() + s.size();
  for (std::size_t i = 0; i < 3; ++i) {
    while (p < end && *p == ' ') ++p;
    const auto r = fast_float::from_chars(p, end, c[i]);
    if (r.ec != std::errc() || !std::isfinite(c[i])) p = nullptr;
    if (p) p = r.ptr;
    while (p && p < end && *p == ' ') ++p;
    if (!p || (i < 2 && (p == end || *p++ != ',')))
      throw InputError(fmt::format("--axis: expected x, y, z or \"a,b,c\", got '{}'", text));
  }
  if (p != end) throw InputError(fmt::format("--axis: expected x, y, z or \"a,b,c\", got '{}'", text));
  if (c[0] == 0 && c[1] == 0 && c[2] == 0) throw InputError("--axis: the direction is zero");
  return {c[0], c[1], c[2]};
}

std::vector<std::uint32_t> parse_sources(std::string_view text, std::size_t vertex_count) {
  std::vector<std::uint32_t> out;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = std::min(text.find(',', start), text.size());
    const std::string_view item = trim(text.substr(start, comma - start));
    unsigned long long v = 0;
    const auto r = std::from_chars(item.data(), item.data() + item.size(), v);
    if (item.empty() || r.ec != std::errc() || r.ptr != item.data() + item.size())
      throw InputError(fmt::format("--sources: '{}' is not a vertex id", item));
    if (v >= vertex_count)
      throw InputError(
          fmt::format("--sources: vertex {} out of range (the mesh has {} vertices)", v, vertex_count));
    out.push_back(static_cast<std::uint32_t>(v));
    start = comma + 1;
  }
  if (out.empty()) throw InputError("--sources: give at least one vertex id");
  return out;
}

bool uses_sources(FieldKind kind) {
  return kind == FieldKind::geodesic || kind == FieldKind::dijkstra || kind == FieldKind::exact;
}

bool uses_heat(FieldKind kind) {
  return kind == FieldKind::geodesic || kind == FieldKind::features || kind == FieldKind::integral;
}

ComputedField compute_field(const Mesh& mesh, const Topology& topology, const FieldSpec& spec) {
  ComputedField out;
  const std::size_t n = mesh.vertex_count();
  if (uses_sources(spec.kind)) {
    if (spec.sources.empty()) throw InputError("--sources: give at least one vertex id");
    for (const std::uint32_t s : spec.sources)
      if (s >= n)
        throw InputError(fmt::format("--sources: vertex {} out of range (the mesh has {} vertices)", s, n));
  }
  std::unique_ptr<HeatGeodesicSolver> heat;
  if (uses_heat(spec.kind)) {
    const auto start = std::chrono::steady_clock::now();
    heat = std::make_unique<HeatGeodesicSolver>(mesh, topology, spec.heat);
    out.heat_setup_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }

  std::vector<double> values;
  std::string name(field_kind_name(spec.kind));
  switch (spec.kind) {
    case FieldKind::height:
      values = height_field(mesh, spec.axis);
      break;
    case FieldKind::geodesic:
      values = heat->distance(spec.sources);
      break;
    case FieldKind::dijkstra:
      values = dijkstra_distance(mesh, topology, spec.sources);
      break;
    case FieldKind::exact:
      values = exact_geodesic_distance(mesh, spec.sources);
      break;
    case FieldKind::features: {
      const FeaturePoints fp = find_feature_points(mesh, topology, *heat, spec.features);
      values = feature_distance_field(topology, *heat, fp).values;
      out.feature_vertices = fp.vertices;
      out.feature_component = fp.component_of;
      break;
    }
    case FieldKind::integral: {
      IntegralGeodesicParams ip;
      ip.base_vertices = spec.base_vertices;
      IntegralGeodesic ig = integral_geodesic(mesh, topology, *heat, ip);
      out.base_vertices = ig.bases.size();
      values = std::move(ig.field.values);
      break;
    }
    case FieldKind::gaussian:
      values = gaussian_curvature(mesh);
      break;
    case FieldKind::mean:
      values = mean_curvature(mesh);
      break;
    case FieldKind::curvature_index: {
      CurvatureIndexParams cp;
      cp.radius = spec.radius * referenced_bounds(mesh).diagonal();
      out.radius = cp.radius;
      values = curvature_index(CurvatureIndexer(mesh, topology), cp).index;
      break;
    }
    case FieldKind::given:
      if (spec.values.size() != n)
        throw InputError(fmt::format("{}: {} values for {} vertices", spec.name.empty() ? "field" : spec.name,
                                     spec.values.size(), n));
      for (std::size_t v = 0; v < n; ++v)
        if (!std::isfinite(spec.values[v]))
          throw InputError(fmt::format("{}: the value of vertex {} is not finite",
                                       spec.name.empty() ? "field" : spec.name, v));
      values = spec.values;
      if (!spec.name.empty()) name = spec.name;
      break;
  }
  for (std::size_t v = 0; v < values.size(); ++v)
    if (std::isnan(values[v])) throw Error(fmt::format("field {}: the value of vertex {} is not a number", name, v));
  out.field = make_scalar_field(std::move(name), std::move(values));
  return out;
}

}  // namespace reebshape
