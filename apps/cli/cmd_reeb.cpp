// `reebshape reeb MESH --field F -o graph.json`: the Reeb graph of a field, simplified on request,
// written as JSON, Graphviz, legacy VTK, per-face arc labels and a picture.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "graph_options.hpp"
#include "mesh_options.hpp"
#include "reebshape/common/error.hpp"
#include "reebshape/fields/scalar_field.hpp"
#include "reebshape/io/element_files.hpp"
#include "reebshape/io/graph_export.hpp"
#include "reebshape/io/json_formats.hpp"
#include "reebshape/io/mesh_vtk.hpp"
#include "reebshape/io/write_mesh.hpp"
#include "reebshape/mesh/polygon_labels.hpp"
#include "reebshape/reeb/embedding.hpp"
#include "reebshape/mesh/topology.hpp"
#include "reebshape/reeb/reeb_graph.hpp"
#include "reebshape/reeb/simplify.hpp"
#include "reebshape/render/render.hpp"
#include "render_options.hpp"

namespace reebshape::cli {
namespace {

using nlohmann::json;

struct ReebOptions {
  GraphOptions input;
  std::string output, png, dot, vtk, vtk_mesh, labels;
  PictureOptions picture;
};

Image render_graph(const Mesh& mesh, const ReebGraph& g, const std::vector<EmbeddedArc>& embedded,
                   const PictureOptions& picture) {
  RenderParams params;
  apply_picture_options(picture, params);
  params.face_labels.resize(mesh.face_count());
  for (std::size_t t = 0; t < mesh.face_count(); ++t)
    params.face_labels[t] = g.face_arc[t] == kInvalid ? -1 : static_cast<std::int32_t>(g.face_arc[t]);
  params.label_borders = true;
  for (std::size_t a = 0; a < g.arcs.size(); ++a) {
    const EmbeddedArc& e = embedded[a];
    if (e.points.size() == 2 && g.nodes[g.arcs[a].lower].vertex == g.nodes[g.arcs[a].upper].vertex)
      continue;  // a zero-length arc inside an unfolded multi-saddle
    params.overlay.polylines.push_back({e.points, {35, 35, 35}, 2.5, false});
  }
  // Saddles first, extrema on top.
  for (int pass = 0; pass < 2; ++pass) {
    for (const ReebNode& n : g.nodes) {
      const bool extremum = n.type == ReebNodeType::minimum || n.type == ReebNodeType::maximum;
      if (extremum != (pass == 1)) continue;
      params.overlay.points.push_back({mesh.positions[n.vertex], node_type_rgb(n.type), 5.0, {}});
    }
  }
  return render_mesh(mesh, params);
}

}  // namespace

Runner add_reeb_command(CLI::App& app, const Context& ctx) {
  auto o = std::make_shared<ReebOptions>();
  add_graph_options(app, o->input, std::nullopt);
  app.add_option("-o,--output", o->output, "the graph as JSON (reebshape.reebgraph/1)");
  app.add_option("--png", o->png, "picture: faces coloured by arc, the graph drawn over them");
  add_picture_options(app, o->picture, "--png ");
  app.add_option("--dot", o->dot, "the graph for Graphviz");
  app.add_option("--vtk", o->vtk, "the embedded graph as legacy VTK (POLYDATA, ASCII)");
  app.add_option("--vtk-mesh", o->vtk_mesh,
                 "the mesh for ParaView (.vtp): f and arc per vertex, arc per face");
  app.add_option("--labels", o->labels, "per face, its arc id (.seg: one integer per line)");

  return [o, &ctx]() {
    if (o->output.empty() && o->png.empty() && o->dot.empty() && o->vtk.empty() && o->labels.empty() &&
        o->vtk_mesh.empty())
      throw InputError("reeb: nothing to do; give -o FILE.json, --png, --dot, --vtk, --vtk-mesh or --labels");
    for (const std::string* p : {&o->output, &o->png, &o->dot, &o->vtk, &o->vtk_mesh, &o->labels})
      check_output_dir(*p);
    check_graph_options(o->input);
    if (!o->png.empty()) parse_size(o->picture.size);  // bad --size: refuse before the work

    PipelineRun run = run_pipeline(ctx, o->input, PipelineParams{}, Stage::graph);
    const PipelineResult& computed = run.result;
    const Mesh& mesh = run.mesh();
    const ScalarField& field = computed.field.field;
    const ReebGraph& graph = computed.final_graph();
    const std::string& field_name = field.name;
    const bool simplifying = computed.simplified.has_value();

    // Every output is made in memory first, then written (each atomically).
    const bool embedded_needed = !o->png.empty() || !o->vtk.empty();
    const std::vector<EmbeddedArc> embedded =
        embedded_needed ? embed_reeb_graph(mesh, graph, field) : std::vector<EmbeddedArc>{};
    std::vector<std::uint8_t> png;
    if (!o->png.empty()) {
      Stopwatch clock;
      png = encode_png(render_graph(mesh, graph, embedded, o->picture));
      log_step(ctx, "render", clock);
    }
    const json report = reeb_graph_document(mesh, run.source(), run.params, computed);

    Stopwatch write_clock;
    if (!o->output.empty()) write_file_atomically(o->output, json_text(report));
    if (!o->dot.empty())
      write_file_atomically(
          o->dot, reeb_graph_dot(graph, fmt::format("Reeb graph of {} on {}", field_name,
                                                    std::filesystem::path(o->input.mesh).filename().string())));
    if (!o->vtk.empty()) write_file_atomically(o->vtk, reeb_graph_vtk(graph, mesh, embedded));
    if (!o->vtk_mesh.empty())
      write_file_atomically(o->vtk_mesh, encode_mesh_vtp(mesh, reeb_graph_mesh_data(field.values, graph)));
    if (!o->labels.empty()) {
      std::vector<std::int32_t> labels(mesh.face_count());
      for (std::size_t t = 0; t < labels.size(); ++t)
        labels[t] = graph.face_arc[t] == kInvalid ? -1 : static_cast<std::int32_t>(graph.face_arc[t]);
      write_face_labels(o->labels, polygon_labels(mesh, labels));
    }
    if (!o->png.empty())
      write_file_atomically(o->png, std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
    log_step(ctx, "write", write_clock);

    if (!ctx.quiet) {
      const std::string types = node_type_summary(graph);
      const json& cp = report["critical_points"];
      fmt::print(
          "{}, field {}: {} ({}), {}, {}, {}\n", o->input.mesh, field_name,
          plural(graph.nodes.size(), "node", "nodes"), types, plural(graph.arcs.size(), "arc", "arcs"),
          plural(static_cast<std::size_t>(std::max<std::int64_t>(0, graph.loop_count())), "loop", "loops"),
          plural(graph.component_count, "component", "components"));
      fmt::print("  critical points: {}, {}, {} (with multiplicity)\n",
                 plural(cp["minima"].get<std::size_t>(), "minimum", "minima"),
                 plural(cp["maxima"].get<std::size_t>(), "maximum", "maxima"),
                 plural(cp["saddles"].get<std::size_t>(), "saddle", "saddles"));
      if (simplifying)
        fmt::print("  simplified: {} branches and {} loops removed (from {} nodes, {} arcs)\n",
                   computed.simplified->removed_branches, computed.simplified->removed_loops,
                   computed.graph.nodes.size(), computed.graph.arcs.size());
      fmt::print("  seconds: field {:.3f}, reeb {:.3f}, simplify {:.3f}, total {:.3f}\n", computed.seconds.field,
                 computed.seconds.reeb, computed.seconds.simplify, report["seconds"]["total"].get<double>());
    }
    return 0;
  };
}

}  // namespace reebshape::cli
