// `reebshape field MESH --type T -o FIELD`: the Morse functions and curvatures of the fields module.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "field_options.hpp"
#include "mesh_options.hpp"
#include "reebshape/common/error.hpp"
#include "reebshape/fields/blas_info.hpp"
#include "reebshape/io/element_files.hpp"
#include "reebshape/io/json_formats.hpp"
#include "reebshape/io/write_mesh.hpp"
#include "reebshape/mesh/topology.hpp"
#include "reebshape/render/render.hpp"

namespace reebshape::cli {
namespace {

using nlohmann::json;

struct FieldCommandOptions {
  std::string mesh, type = "features", output, png, view = "iso";
  bool json = false;
  FieldOptions parameters;
  RepairOptions repairs;
};

}  // namespace

Runner add_field_command(CLI::App& app, const Context& ctx) {
  auto o = std::make_shared<FieldCommandOptions>();
  app.add_option("MESH", o->mesh, "mesh file")->required();
  app.add_option("--type", o->type, "the field")->check(CLI::IsMember(field_kind_names()));
  add_field_parameter_options(app, o->parameters);
  app.add_option("-o,--output", o->output,
                 "output: .txt (one value per line) or .ply (mesh with the scalar)");
  app.add_option("--png", o->png, "render the field to a PNG");
  app.add_option("--view", o->view, "--png camera: front, side, top or iso")
      ->check(CLI::IsMember({"front", "side", "top", "iso"}));
  app.add_flag("--json", o->json, "print timings (and feature points) as JSON on stdout");
  add_repair_options(app, o->repairs);

  return [o, &ctx]() {
    if (o->output.empty() && o->png.empty() && !o->json)
      throw InputError("field: nothing to do; give -o FILE, --png FILE or --json");
    PreparedMesh prepared = load_mesh(ctx, o->mesh, o->repairs);
    const Mesh& mesh = prepared.loaded.mesh;
    if (mesh.face_count() == 0) throw InputError(o->mesh + ": the mesh has no faces");
    json report = {{"file", o->mesh},
                   {"type", o->type},
                   {"vertices", mesh.vertex_count()},
                   {"faces", mesh.face_count()},
                   {"read_seconds", prepared.read_seconds}};
    Stopwatch total;
    Stopwatch topo_clock;
    const Topology topology = compute_topology(mesh);
    log_step(ctx, "topology", topo_clock);

    const FieldSpec spec = resolve_field_spec(o->type, o->parameters, mesh);
    Overlay overlay;
    Stopwatch compute_clock;
    const ComputedField field = compute_field(mesh, topology, spec);
    const std::vector<double>& values = field.field.values;
    for (std::size_t i = 0; i < field.feature_vertices.size(); ++i)
      overlay.points.push_back(
          {mesh.positions[field.feature_vertices[i]], {220, 30, 30}, 6.0, std::to_string(i)});
    if (uses_heat(spec.kind)) {
      ctx.log->info("heat set-up: {:.3f} s", field.heat_setup_seconds);
      report["heat_setup_seconds"] = field.heat_setup_seconds;
      const std::string blas = blas_description(blas_info());  // it decides the set-up's speed
      ctx.log->info("BLAS: {}", blas);
      report["blas"] = blas;
    }
    if (spec.kind == FieldKind::features) {
      json points = json::array();
      for (std::size_t i = 0; i < field.feature_vertices.size(); ++i)
        points.push_back({{"vertex", field.feature_vertices[i]},
                          {"component", field.feature_component[i]},
                          {"position", vec3_json(mesh.positions[field.feature_vertices[i]])}});
      report["feature_points"] = points;
      report["feature_point_count"] = field.feature_vertices.size();
    }
    if (spec.kind == FieldKind::integral) report["base_vertices"] = field.base_vertices;
    if (spec.kind == FieldKind::curvature_index) report["radius"] = field.radius;
    report["parameters"] = field_parameters_json(spec);
    report["compute_seconds"] = log_step(ctx, "field", compute_clock);
    report["seconds"] = total.seconds();

    if (!o->output.empty()) {
      Stopwatch clock;
      const std::string ext = std::filesystem::path(o->output).extension().string();
      if (ext == ".ply") {
        MeshAttributes attributes;
        attributes.vertex_scalar = values;
        write_mesh(o->output, mesh, attributes);
      } else {
        write_vertex_scalar(o->output, values);
      }
      log_step(ctx, "write", clock);
    }
    if (!o->png.empty()) {
      Stopwatch clock;
      RenderParams params;
      params.vertex_scalar = values;
      params.scalar_title = o->type;
      params.isolines = 12;
      params.overlay = overlay;
      params.view = view_from_name(o->view).value_or(View::iso);
      if (spec.kind == FieldKind::gaussian || spec.kind == FieldKind::mean ||
          spec.kind == FieldKind::curvature_index) {
        params.colormap = Colormap::cool_warm;
        // Symmetric range around 0 over the central 98% of the values, so outliers do not wash it out.
        std::vector<double> finite;
        for (double v : values)
          if (std::isfinite(v)) finite.push_back(std::abs(v));
        if (!finite.empty()) {
          auto nth =
              finite.begin() + static_cast<std::ptrdiff_t>(0.98 * static_cast<double>(finite.size() - 1));
          std::nth_element(finite.begin(), nth, finite.end());
          params.scalar_min = -*nth;
          params.scalar_max = *nth;
        }
        params.isolines = 0;
      }
      const std::vector<std::uint8_t> png = encode_png(render_mesh(mesh, params));
      write_file_atomically(o->png, std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
      log_step(ctx, "render", clock);
    }
    if (o->json) std::fputs((report.dump(2) + "\n").c_str(), stdout);
    return 0;
  };
}

}  // namespace reebshape::cli
