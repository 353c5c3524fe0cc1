#include "graph_options.hpp"

#include <array>
#include <filesystem>

#include <fmt/format.h>

#include "reebshape/common/error.hpp"

namespace reebshape::cli {

void add_graph_options(CLI::App& app, GraphOptions& o, std::optional<double> default_persistence) {
  o.persistence = default_persistence;
  app.add_option("MESH", o.mesh, "mesh file")->required();
  app.add_option("--field", o.field,
                 "the function: height, geodesic, features, integral (or any type of `reebshape field`), "
                 "or a file with one value per vertex")
      ->capture_default_str();
  add_field_parameter_options(app, o.parameters);
  CLI::Option* simplify =
      app.add_option("--simplify", o.persistence,
                     "remove leaf branches of persistence below TAU x the range of f (per component)")
          ->check(CLI::Range(0.0, 1.0));
  if (default_persistence) simplify->default_str(fmt::format("{}", *default_persistence));
  app.add_option("--min-area", o.min_area, "remove leaf branches whose region is below A x the area")
      ->check(CLI::Range(0.0, 1.0));
  app.add_flag("--simplify-loops", o.simplify_loops,
               "also cancel loops of persistence below --simplify TAU (the smaller arc is absorbed)");
  add_repair_options(app, o.repairs);
}

void check_graph_options(const GraphOptions& o) {
  if (!field_kind_from_name(o.field) && (o.repairs.weld || o.repairs.drop_unreferenced))
    throw InputError(
        "--field FILE indexes the input's vertices: do not combine with --weld or --drop-unreferenced");
  if (o.simplify_loops && !o.persistence) throw InputError("--simplify-loops: loops need --simplify TAU");
}

MeshSource PipelineRun::source() const {
  return {file, prepared.repairs ? &*prepared.repairs : nullptr, prepared.read_seconds};
}

PipelineRun run_pipeline(const Context& ctx, const GraphOptions& o, PipelineParams params, Stage last) {
  PipelineRun run;
  run.file = o.mesh;
  run.prepared = load_mesh(ctx, o.mesh, o.repairs);
  const Mesh& mesh = run.mesh();
  params.field = resolve_field_spec(o.field, o.parameters, mesh);
  params.simplify = {};
  params.simplify.persistence = o.persistence.value_or(0.0);
  params.simplify.min_area = o.min_area.value_or(0.0);
  params.simplify.simplify_loops = o.simplify_loops;
  run.params = params;
  const StepObserver log = [&ctx](std::string_view step, double seconds) {
    if (ctx.log) ctx.log->info("{}: {:.3f} s", step, seconds);
  };
  try {
    run.result = reebshape::run_pipeline(mesh, params, last, log);
  } catch (const InputError& e) {
    throw InputError(fmt::format("{}: {}", o.mesh, e.what()));
  }
  return run;
}

std::string plural(std::size_t n, const char* one, const char* many) {
  return fmt::format("{} {}", n, n == 1 ? one : many);
}

void check_output_dir(const std::string& path) {
  if (path.empty()) return;
  const std::filesystem::path dir = std::filesystem::path(path).parent_path();
  if (!dir.empty() && !std::filesystem::is_directory(dir))
    throw InputError(path + ": no such directory " + dir.string());
}

std::string node_type_summary(const ReebGraph& graph) {
  std::array<std::size_t, 5> by_type{};
  for (const ReebNode& n : graph.nodes) ++by_type[static_cast<std::size_t>(n.type)];
  std::string types;
  for (std::size_t t = 0; t < by_type.size(); ++t) {
    if (by_type[t] == 0) continue;
    if (!types.empty()) types += ", ";
    static constexpr std::array<const char*, 5> kPlural{"minima", "maxima", "joins", "splits", "saddles"};
    types += by_type[t] == 1 ? fmt::format("1 {}", reeb_node_type_name(static_cast<ReebNodeType>(t)))
                             : fmt::format("{} {}", by_type[t], kPlural[t]);
  }
  return types;
}

}  // namespace reebshape::cli
