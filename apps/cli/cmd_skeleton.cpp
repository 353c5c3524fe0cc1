// `reebshape skeleton MESH -o skeleton.json`: the enhanced topological skeleton (contours and
// their geometric measures along every arc of the Reeb graph, constrictions, embedding, the
// deformation skeleton), as JSON, a picture, OBJ polylines and one g(f) plot per arc.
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
#include "reebshape/io/write_mesh.hpp"
#include "reebshape/mesh/analysis.hpp"
#include "reebshape/render/plot.hpp"
#include "reebshape/render/render.hpp"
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

json vec_json(Vec3 p) {
  return json::array({p.x, p.y, p.z});
}

json polyline_json(const std::vector<Vec3>& points) {
  json out = json::array();
  for (const Vec3& p : points) out.push_back(vec_json(p));
  return out;
}

json skeleton_json(const EnhancedSkeleton& sk) {
  json nodes = json::array();
  for (std::size_t i = 0; i < sk.nodes.size(); ++i) {
    const SkeletonNode& n = sk.nodes[i];
    nodes.push_back({{"id", i},
                     {"type", std::string(reeb_node_type_name(n.type))},
                     {"value", n.value},
                     {"position", vec_json(n.position)},
                     {"vertex", n.vertex}});
  }
  json arcs = json::array();
  for (std::size_t a = 0; a < sk.arcs.size(); ++a) {
    const SkeletonArc& arc = sk.arcs[a];
    json samples = json::array();
    for (std::size_t i = 0; i < arc.samples.size(); ++i) {
      const ContourSample& s = arc.samples[i];
      const ContourMeasures& m = arc.measures[i];
      samples.push_back({{"f", s.f},
                         {"g",
                          {{"perimeter", m.perimeter},
                           {"scaled_perimeter", m.scaled_perimeter},
                           {"curvature", m.curvature},
                           {"area", m.enclosed_area},
                           {"swept_area", m.swept_area}}},
                         {"centroid", vec_json(s.centroid)},
                         {"closed", s.closed}});
    }
    arcs.push_back({{"id", a},
                    {"from", arc.from},
                    {"to", arc.to},
                    {"samples", samples},
                    {"polyline", polyline_json(arc.polyline)}});
  }
  json constrictions = json::array();
  for (std::size_t c = 0; c < sk.constrictions.size(); ++c) {
    const Constriction& k = sk.constrictions[c];
    constrictions.push_back({{"id", c},
                             {"arc", k.arc},
                             {"f", k.f},
                             {"g", k.g},
                             {"prominence", k.prominence},
                             {"perimeter", k.perimeter},
                             {"centroid", vec_json(k.centroid)},
                             {"closed", k.closed},
                             {"contour", polyline_json(k.contour)}});
  }
  json joints = json::array();
  for (std::size_t j = 0; j < sk.joints.size(); ++j) {
    const Joint& joint = sk.joints[j];
    json e = {{"id", j}, {"position", vec_json(joint.position)}};
    if (joint.node != kInvalid) e["node"] = joint.node;
    if (joint.constriction != kInvalid) e["constriction"] = joint.constriction;
    joints.push_back(e);
  }
  json bones = json::array();
  for (std::size_t b = 0; b < sk.bones.size(); ++b) {
    const Bone& bone = sk.bones[b];
    bones.push_back({{"id", b},
                     {"from", bone.from},
                     {"to", bone.to},
                     {"arc", bone.arc},
                     {"polyline", polyline_json(bone.polyline)}});
  }
  return {{"nodes", nodes},
          {"arcs", arcs},
          {"constrictions", constrictions},
          {"joints", joints},
          {"bones", bones}};
}

// Skeleton points inside a closed mesh, by winding number (O(points x faces)).
json inside_check(const Mesh& mesh, const EnhancedSkeleton& sk) {
  std::size_t inside = 0, total = 0;
  for (const SkeletonArc& arc : sk.arcs) {
    for (const Vec3& p : arc.polyline) {
      ++total;
      inside += winding_number(mesh, p) > 0.5;
    }
  }
  return {{"points", total}, {"inside", inside}};
}

Image render_skeleton(const Mesh& mesh, const EnhancedSkeleton& sk, const PictureOptions& picture) {
  RenderParams params;
  apply_picture_options(picture, params);
  params.surface = {215, 215, 222};
  params.overlay.show_hidden = true;
  for (const Constriction& k : sk.constrictions)
    params.overlay.polylines.push_back({k.contour, {230, 40, 40}, 2.0, k.closed});
  for (const Bone& bone : sk.bones) {
    if (bone.polyline.size() < 2) continue;
    params.overlay.polylines.push_back({bone.polyline, {25, 25, 60}, 3.0, false});
  }
  for (const SkeletonNode& n : sk.nodes)
    params.overlay.points.push_back({n.position, node_color(n.type), 5.0, {}});
  for (const Constriction& k : sk.constrictions)
    params.overlay.points.push_back({k.centroid, {230, 40, 40}, 5.0, {}});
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

// One plot of g against f per arc that has samples, constrictions marked.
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
            {k.f, measure_value(arc.measures[k.sample], kind), {220, 30, 30}, 5, "constriction"});
    const std::vector<std::uint8_t> png = encode_png(render_plot(plot));
    write_file_atomically(dir / fmt::format("arc_{:03}.png", a),
                          std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
  }
}

}  // namespace

Runner add_skeleton_command(CLI::App& app, const Context& ctx) {
  auto o = std::make_shared<SkeletonCommandOptions>();
  o->input.persistence = 0.02;  // the features field has many small bumps; see docs/skeleton.md
  add_graph_options(app, o->input);
  add_skeleton_options(app, o->skeleton);
  app.add_option("-o,--output", o->output, "the skeleton as JSON (reebshape.skeleton/1)");
  app.add_option("--png", o->png, "picture: the shaded mesh with the skeleton, constrictions in red");
  add_picture_options(app, o->picture, "--png ");
  app.add_option("--obj", o->obj, "the deformation skeleton as OBJ (joints as points, bones as polylines)");
  app.add_option("--plot-dir", o->plot_dir, "one PNG plot of g against f per arc, constrictions marked");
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

    Stopwatch total;
    GraphComputation computed = compute_graph(ctx, o->input);
    const Mesh& mesh = computed.mesh();
    Stopwatch clock;
    const EnhancedSkeleton sk =
        compute_enhanced_skeleton(mesh, computed.topology, computed.field, computed.graph,
                                  computed.simplified ? &*computed.simplified : nullptr, params);
    log_step(ctx, "skeleton", clock);

    std::vector<std::uint8_t> png;
    if (!o->png.empty()) {
      Stopwatch render_clock;
      png = encode_png(render_skeleton(mesh, sk, o->picture));
      log_step(ctx, "render", render_clock);
    }
    const ReebGraph& graph = computed.final_graph();
    json report = {{"format", "reebshape.skeleton/1"},
                   {"mesh",
                    {{"file", o->input.mesh},
                     {"vertices", mesh.vertex_count()},
                     {"faces", mesh.face_count()},
                     {"source_polygons", mesh.polygon_count}}},
                   {"field", computed.field_json},
                   {"measure", o->skeleton.measure},
                   {"parameters", o->skeleton.json()},
                   {"loops", graph.loop_count()},
                   {"components", graph.component_count}};
    if (computed.prepared.repairs) report["mesh"]["repairs"] = repair_report_json(*computed.prepared.repairs);
    if (computed.simplified) report["simplification"] = computed.simplification;
    report.update(skeleton_json(sk));
    if (o->check_inside) report["inside"] = inside_check(mesh, sk);
    report["seconds"] = {
        {"read", computed.prepared.read_seconds}, {"topology", computed.topology_seconds},
        {"field", computed.field_seconds},        {"reeb", computed.reeb_seconds + computed.critical_seconds},
        {"simplify", computed.simplify_seconds},  {"contours", sk.seconds.contours},
        {"measures", sk.seconds.measures},        {"constrictions", sk.seconds.constrictions},
        {"embedding", sk.seconds.embedding},      {"total", total.seconds()}};

    Stopwatch write_clock;
    if (!o->output.empty()) write_file_atomically(o->output, report.dump(1) + "\n");
    if (!o->png.empty())
      write_file_atomically(o->png, std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
    if (!o->obj.empty()) write_file_atomically(o->obj, skeleton_obj(sk));
    if (!o->vertex_arcs.empty()) {
      std::vector<std::int32_t> labels(mesh.vertex_count(), -1);
      for (std::size_t v = 0; v < labels.size(); ++v)
        if (graph.vertex_arc[v] != kInvalid) labels[v] = static_cast<std::int32_t>(graph.vertex_arc[v]);
      write_face_labels(o->vertex_arcs, labels);
    }
    if (!o->plot_dir.empty()) write_plots(o->plot_dir, sk, kind, computed.field.name);
    log_step(ctx, "write", write_clock);

    if (!ctx.quiet) {
      std::size_t samples = 0;
      for (const SkeletonArc& arc : sk.arcs) samples += arc.samples.size();
      fmt::print("{}, field {}: {} ({}), {}, {} contours, {}, {} joints, {} bones\n", o->input.mesh,
                 computed.field.name, plural(sk.nodes.size(), "node", "nodes"), node_type_summary(graph),
                 plural(sk.arcs.size(), "arc", "arcs"), samples,
                 plural(sk.constrictions.size(), "constriction", "constrictions"), sk.joints.size(),
                 sk.bones.size());
      if (o->check_inside)
        fmt::print("  skeleton points inside the mesh: {} of {}\n",
                   report["inside"]["inside"].get<std::size_t>(),
                   report["inside"]["points"].get<std::size_t>());
      fmt::print("  seconds: field {:.3f}, reeb {:.3f}, contours {:.3f}, measures {:.3f}, total {:.3f}\n",
                 computed.field_seconds, computed.reeb_seconds, sk.seconds.contours, sk.seconds.measures,
                 total.seconds());
    }
    return 0;
  };
}

}  // namespace reebshape::cli
