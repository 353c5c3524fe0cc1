#include "field_options.hpp"

#include <filesystem>

#include "reebshape/io/element_files.hpp"

namespace reebshape::cli {

void add_field_parameter_options(CLI::App& app, FieldOptions& o) {
  FieldSpec& p = o.spec;
  app.add_option("--axis", o.axis, "height: x, y, z or a direction \"a,b,c\" (default y)");
  app.add_option("--sources", o.sources, "geodesic, dijkstra, exact: source vertex ids \"i,j,...\" (default 0)");
  app.add_option("--radius", p.radius, "curvature-index: sphere radius, fraction of the bounding-box diagonal")
      ->capture_default_str()
      ->check(CLI::Range(1e-6, 1.0));
  app.add_option("--intrinsic-delaunay", p.heat.intrinsic_delaunay,
                 "heat method on the intrinsic Delaunay triangulation (true by default: robust on poor "
                 "triangulations at little cost; false for the plain cotan Laplacian)")
      ->capture_default_str();
  app.add_option("--time-step", p.heat.time_step_factor, "heat method: t = FACTOR x mean edge length squared")
      ->capture_default_str()
      ->check(CLI::Range(1e-3, 1e3));
  app.add_option("--base-vertices", p.base_vertices, "integral: number of base vertices")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  app.add_option("--neighbourhood", p.features.neighbourhood,
                 "features: local-maximum radius, fraction of the diameter")
      ->capture_default_str();
  app.add_option("--tolerance", p.features.tolerance, "features: pairing tolerance, fraction of the diameter")
      ->capture_default_str();
  app.add_option("--merge", p.features.merge_radius, "features: merge radius, fraction of the diameter")
      ->capture_default_str();
  app.add_option("--refine", p.features.refine,
                 "features: move each feature point to the maximum of f1 + f2 within its neighbourhood "
                 "(false: keep the local maximum of f1)")
      ->capture_default_str();
}

FieldSpec resolve_field_spec(const std::string& type_or_file, const FieldOptions& o, const Mesh& mesh) {
  FieldSpec spec = o.spec;
  if (const std::optional<FieldKind> kind = field_kind_from_name(type_or_file)) {
    spec.kind = *kind;
    if (o.axis) spec.axis = parse_axis(*o.axis);
    if (o.sources) spec.sources = parse_sources(*o.sources, mesh.vertex_count());
    return spec;
  }
  spec.kind = FieldKind::given;
  spec.values = read_vertex_scalar(type_or_file, mesh.vertex_count());
  spec.name = std::filesystem::path(type_or_file).filename().string();
  spec.file = type_or_file;
  return spec;
}

}  // namespace reebshape::cli
