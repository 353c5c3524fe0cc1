// `reebshape skeleton MESH -o skeleton.json`: the enhanced topological skeleton (contours and
// their geometric measures along every arc of the Reeb graph, constrictions, limb junctions,
// embedding, the deformation skeleton), as JSON, a picture, OBJ polylines and one g(f) plot per arc.
#include <cmath>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "graph_options.hpp"
#include "reebshape/common/error.hpp"
#include "reebshape/io/element_files.hpp"
#include "reebshape/io/graph_export.hpp"
#include "reebshape/io/json_formats.hpp"
#include "reebshape/io/write_mesh.hpp"
#include "reebshape/render/plot.hpp"
#include "reebshape/render/render.hpp"
#include "reebshape/skeleton/inside.hpp"
#include "reebshape/skeleton/skeleton.hpp"
#include "render_options.hpp"
#include "skeleton_options.hpp"

namespace reebshape::cli {
namespace {

using nlohmann::json;

struct SkeletonCommandOptions {
  GraphOptions input;
  SkeletonOptions skeleton;
  std::string output, png, obj, plot_dir, vertex_arcs;
  bool check_inside = false;
  PictureOptions picture;
};

// Constrictions red, junctions orange, in the picture and the plots.
constexpr Color kConstrictionRgb{230, 40, 40}, kJunctionRgb{240, 150, 20};

Image render_skeleton(const Mesh& mesh, const EnhancedSkeleton& sk, const PictureOptions& picture) {
  RenderParams params;
  apply_picture_options(picture, params);
  params.surface = {215, 215, 222};
  params.overlay.show_hidden = true;
  for (const Constriction& k : sk.constrictions)
    params.overlay.polylines.push_back({k.contour, kConstrictionRgb, 2.0, k.closed});
  for (const Junction& k : sk.junctions)
    params.overlay.polylines.push_back({k.contour, kJunctionRgb, 2.0, k.closed});
  for (const Bone& bone : sk.bones) {
    if (bone.polyline.size() < 2) continue;
    params.overlay.polylines.push_back({bone.polyline, {25, 25, 60}, 3.0, false});
  }
  for (const SkeletonNode& n : sk.nodes)
    params.overlay.points.push_back({n.position, node_type_rgb(n.type), 5.0, {}});
  for (const Constriction& k : sk.constrictions)
    params.overlay.points.push_back({k.centroid, kConstrictionRgb, 5.0, {}});
  for (const Junction& k : sk.junctions) params.overlay.points.push_back({k.centroid, kJunctionRgb, 5.0, {}});
  return render_mesh(mesh, params);
}

std::string skeleton_obj(const EnhancedSkeleton& sk) {
  std::string s = "# reebshape skeleton: joints as points, bones as polylines\n";
  std::size_t next = 1;
  for (const Joint& j : sk.joints) s += fmt::format("v {} {} {}\n", j.position.x, j.position.y, j.position.z);
  s += "o joints\n";
  for (std::size_t j = 0; j < sk.joints.size(); ++j) s += fmt::format("p {}\n", next + j);
  next += sk.joints.size();
  for (std::size_t b = 0; b < sk.bones.size(); ++b) {
    const Bone& bone = sk.bones[b];
    if (bone.polyline.size() < 2) continue;
    for (const Vec3& p : bone.polyline) s += fmt::format("v {} {} {}\n", p.x, p.y, p.z);
    s += fmt::format("o bone_{}\nl", b);
    for (std::size_t i = 0; i < bone.polyline.size(); ++i) s += fmt::format(" {}", next + i);
    s += "\n";
    next += bone.polyline.size();
  }
  return s;
}

// One plot of g against f per arc that has samples, constrictions and junctions marked.
void write_plots(const std::filesystem::path& dir, const EnhancedSkeleton& sk, MeasureKind kind,
                 const std::string& field_name) {
  std::filesystem::create_directories(dir);
  for (std::size_t a = 0; a < sk.arcs.size(); ++a) {
    const SkeletonArc& arc = sk.arcs[a];
    if (arc.samples.size() < 2) continue;
    PlotParams plot;
    plot.title = fmt::format("arc {}: {} {} to {} {}", a, reeb_node_type_name(sk.nodes[arc.from].type),
                             arc.from, reeb_node_type_name(sk.nodes[arc.to].type), arc.to);
    plot.x_label = "f (" + field_name + ")";
    plot.y_label = std::string(measure_kind_name(kind));
    PlotSeries series;
    series.label = "g = " + plot.y_label;
    for (std::size_t i = 0; i < arc.samples.size(); ++i) {
      series.x.push_back(arc.samples[i].f);
      series.y.push_back(measure_value(arc.measures[i], kind));
    }
    series.markers = arc.samples.size() <= 40;
    plot.series.push_back(std::move(series));
    plot.x_lines = {sk.nodes[arc.from].value, sk.nodes[arc.to].value};
    for (const Constriction& k : sk.constrictions)
      if (k.arc == a)
        plot.markers.push_back(
            {k.f, measure_value(arc.measures[k.sample], kind), kConstrictionRgb, 5, "constriction"});
    for (const Junction& k : sk.junctions)
      if (k.arc == a)
        plot.markers.push_back(
            {k.f, measure_value(arc.measures[k.sample], kind), kJunctionRgb, 5, "junction"});
    const std::vector<std::uint8_t> png = encode_png(render_plot(plot));
    write_file_atomically(dir / fmt::format("arc_{:03}.png", a),
                          std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
  }
}

}  // namespace

Runner add_skeleton_command(CLI::App& app, const Context& ctx) {
  auto o = std::make_shared<SkeletonCommandOptions>();
  add_graph_options(app, o->input, kSkeletonSimplifyPersistence);
  add_skeleton_options(app, o->skeleton);
  app.add_option("-o,--output", o->output, "the skeleton as JSON (reebshape.skeleton/1)");
  app.add_option("--png", o->png,
                 "picture: the shaded mesh with the skeleton, constrictions in red, junctions in orange");
  add_picture_options(app, o->picture, "--png ");
  app.add_option("--obj", o->obj, "the deformation skeleton as OBJ (joints as points, bones as polylines)");
  app.add_option("--plot-dir", o->plot_dir,
                 "one PNG plot of g against f per arc, constrictions and junctions marked");
  app.add_option("--vertex-arcs", o->vertex_arcs, "per vertex, its arc id (-1 for a node), one per line");
  app.add_flag("--check-inside", o->check_inside,
               "report how many skeleton points lie inside the mesh (winding number; O(points x faces))");

  return [o, &ctx]() {
    if (o->output.empty() && o->png.empty() && o->obj.empty() && o->plot_dir.empty() &&
        o->vertex_arcs.empty())
      throw InputError(
          "skeleton: nothing to do; give -o FILE.json, --png, --obj, --plot-dir or --vertex-arcs");
    for (const std::string* path : {&o->output, &o->png, &o->obj, &o->vertex_arcs}) check_output_dir(*path);
    check_graph_options(o->input);
    const SkeletonParams params = o->skeleton.resolved();
    const MeasureKind kind = params.constriction_measure;
    if (!o->png.empty()) parse_size(o->picture.size);
    if (o->input.persistence && *o->input.persistence == 0 && !o->input.min_area)
      o->input.persistence.reset();

    PipelineParams pipeline;
    pipeline.skeleton = params;
    const PipelineRun run = run_pipeline(ctx, o->input, pipeline, Stage::skeleton);
    const Mesh& mesh = run.mesh();
    const EnhancedSkeleton& sk = *run.result.skeleton;

    std::vector<std::uint8_t> png;
    if (!o->png.empty()) {
      Stopwatch render_clock;
      png = encode_png(render_skeleton(mesh, sk, o->picture));
      log_step(ctx, "render", render_clock);
    }
    const ReebGraph& graph = run.result.final_graph();
    json report = skeleton_document(mesh, run.source(), run.params, run.result);
    InsideCount inside;
    if (o->check_inside) {
      inside = count_points_inside(mesh, sk);
      report["inside"] = {{"points", inside.points}, {"inside", inside.inside}};
    }

    Stopwatch write_clock;
    if (!o->output.empty()) write_file_atomically(o->output, json_text(report));
    if (!o->png.empty())
      write_file_atomically(o->png, std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
    if (!o->obj.empty()) write_file_atomically(o->obj, skeleton_obj(sk));
    if (!o->vertex_arcs.empty()) {
      std::vector<std::int32_t> labels(mesh.vertex_count(), -1);
      for (std::size_t v = 0; v < labels.size(); ++v)
        if (graph.vertex_arc[v] != kInvalid) labels[v] = static_cast<std::int32_t>(graph.vertex_arc[v]);
      write_face_labels(o->vertex_arcs, labels);
    }
    if (!o->plot_dir.empty()) write_plots(o->plot_dir, sk, kind, run.result.field.field.name);
    log_step(ctx, "write", write_clock);

    if (!ctx.quiet) {
      std::size_t samples = 0;
      for (const SkeletonArc& arc : sk.arcs) samples += arc.samples.size();
      fmt::print("{}, field {}: {} ({}), {}, {} contours, {}, {}, {} joints, {} bones\n", o->input.mesh,
                 run.result.field.field.name, plural(sk.nodes.size(), "node", "nodes"),
                 node_type_summary(graph), plural(sk.arcs.size(), "arc", "arcs"), samples,
                 plural(sk.constrictions.size(), "constriction", "constrictions"),
                 plural(sk.junctions.size(), "junction", "junctions"), sk.joints.size(), sk.bones.size());
      if (o->check_inside)
        fmt::print("  skeleton points inside the mesh: {} of {}\n", inside.inside, inside.points);
      fmt::print("  seconds: field {:.3f}, reeb {:.3f}, contours {:.3f}, measures {:.3f}, total {:.3f}\n",
                 run.result.seconds.field, run.result.seconds.reeb, sk.seconds.contours, sk.seconds.measures,
                 report["seconds"]["total"].get<double>());
    }
    return 0;
  };
}

}  // namespace reebshape::cli
