// `reebshape eval-landmarks --meshes DIR --landmarks DIR --classes FILE ...`: the pipeline's tips
// (feature points) and articulations (constriction and junction contours of the skeleton) against
// hand-placed landmarks (landmark_metrics.hpp): for every mesh with a <id>.vts, run_pipeline with
// the pipeline options of `reebshape skeleton` up to the skeleton, score, print a table per class
// and overall, and write JSON ("reebshape.eval-landmarks/1"). Method and numbers: docs/landmarks.md.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/task_arena.h>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "graph_options.hpp"
#include "reebshape/common/error.hpp"
#include "reebshape/eval/landmark_metrics.hpp"
#include "reebshape/io/distance_matrix.hpp"
#include "reebshape/io/landmark_files.hpp"
#include "reebshape/io/read_mesh.hpp"
#include "reebshape/io/write_mesh.hpp"
#include "reebshape/mesh/analysis.hpp"
#include "skeleton_options.hpp"

namespace reebshape::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct EvalLandmarksOptions {
  GraphOptions input;
  SkeletonOptions skeleton;
  std::string meshes, landmarks, classes, kinds, output;
  std::vector<std::string> ids;
  double radius = LandmarkParams{}.radius;
  int jobs = 0;
};

/// One shape to score: its files, class and the kinds of its class's landmarks.
struct Shape {
  std::string id, cls;
  fs::path mesh, vts;
  std::vector<LandmarkKindRow> kinds;  ///< of its class, in kinds.csv order
};

struct ShapeResult {
  ShapeLandmarkScore score;
  std::vector<std::uint32_t> feature_vertices;
  std::vector<ArticulationContour> articulations;  ///< polylines dropped (only kinds and joints kept)
  std::size_t vertices = 0;
  double seconds = 0;
};

/// DIR/<id>.off, or another mesh format with that stem; empty when there is none.
fs::path find_mesh(const fs::path& dir, const std::string& id) {
  for (const char* ext : {".off", ".obj", ".ply", ".stl", ".off.gz", ".obj.gz", ".ply.gz", ".stl.gz"}) {
    const fs::path p = dir / (id + ext);
    if (fs::is_regular_file(p)) return p;
  }
  return {};
}

/// The landmarks of the shape's class, split into tips and joints, at their mesh positions.
ShapeLandmarks shape_landmarks(const Shape& shape, const std::vector<Vec3>& positions,
                               const std::vector<VtsLandmark>& vts, const std::string& kinds_file) {
  ShapeLandmarks out;
  out.id = shape.id;
  out.class_name = shape.cls;
  for (const LandmarkKindRow& k : shape.kinds) {
    if (k.landmark >= positions.size())
      throw_at_line(kinds_file, k.line,
                    fmt::format("landmark {} of class {}, but {} has {} line(s) (line k is landmark k)",
                                k.landmark, k.class_name, shape.vts.string(), vts.size()));
    const Landmark l{k.landmark, positions[k.landmark]};
    (k.kind == LandmarkKind::tip ? out.tips : out.joints).push_back(l);
  }
  return out;
}

/// Reads the mesh and the .vts and checks they go together (vertex ids, positions, landmark count).
ShapeLandmarks check_shape(const Shape& shape, const std::string& kinds_file, Mesh* mesh_out = nullptr) {
  LoadedMesh loaded = read_mesh(shape.mesh);
  const std::vector<VtsLandmark> vts = read_vts(shape.vts);
  const std::vector<Vec3> positions = landmark_positions(vts, loaded.mesh, shape.vts.string());
  ShapeLandmarks out = shape_landmarks(shape, positions, vts, kinds_file);
  if (mesh_out) *mesh_out = std::move(loaded.mesh);
  return out;
}

json number(double v) {
  return std::isfinite(v) ? json(v) : json(nullptr);
}

std::string cell(double v, const char* format = "{:.3f}") {
  return std::isnan(v)   ? std::string("-")
         : std::isinf(v) ? std::string("inf")
                         : fmt::format(fmt::runtime(format), v);
}

json row_json(const LandmarkSummaryRow& r) {
  return json{{"shapes", r.shapes},
              {"tips", r.tips},
              {"tips_found", r.tips_found},
              {"tip_recall", number(r.tip_recall)},
              {"feature_points", r.feature_points},
              {"feature_points_near_tip", r.feature_points_near_tip},
              {"tip_precision", number(r.tip_precision)},
              {"tip_precision_all", number(r.tip_precision_all)},
              {"precision_counts", r.precision_counts},
              {"joints", r.joints},
              {"joints_found", r.joints_found},
              {"joint_recall", number(r.joint_recall)},
              {"articulations", r.articulations},
              {"articulations_per_shape", number(r.articulations_per_shape)},
              {"class_articulations", r.class_articulations},
              {"articulation_ratio", number(r.articulation_ratio)},
              {"tip_distance_median", number(r.tip_distance_median)},
              {"joint_distance_median", number(r.joint_distance_median)}};
}

void print_header() {
  fmt::print("  {:<12} {:>6} {:>9} {:>6} {:>7} {:>9} {:>6} {:>8} {:>5} {:>6} {:>8} {:>9}\n", "class",
             "shapes", "tips", "recall", "prec.", "joints", "recall", "artic.", "count", "ratio", "tip d/D",
             "joint d/D");
}

void print_row(const LandmarkSummaryRow& r, bool overall) {
  const std::string tips = r.tips ? fmt::format("{}/{}", r.tips_found, r.tips) : "-";
  const std::string joints = r.joints ? fmt::format("{}/{}", r.joints_found, r.joints) : "-";
  std::string precision = cell(r.tip_precision);
  if (!overall && r.precision_counts && !std::isnan(r.tip_precision)) precision += "*";
  fmt::print(
      "  {:<12} {:>6} {:>9} {:>6} {:>7} {:>9} {:>6} {:>8} {:>5} {:>6} {:>8} {:>9}\n", r.name, r.shapes, tips,
      cell(r.tip_recall), precision, joints, cell(r.joint_recall), cell(r.articulations_per_shape, "{:.1f}"),
      overall || r.class_articulations == 0 ? std::string("-") : std::to_string(r.class_articulations),
      cell(r.articulation_ratio, "{:.2f}"), cell(r.tip_distance_median), cell(r.joint_distance_median));
}

json matches_json(const std::vector<LandmarkMatch>& matches, const ShapeLandmarkScore& s,
                  const std::map<std::uint32_t, std::string>& descriptions, const ShapeResult& r, bool tips) {
  json out = json::array();
  for (const LandmarkMatch& m : matches) {
    json j{{"landmark", m.index},
           {"found", m.found},
           {"distance", number(m.distance)},
           {"distance_over_diagonal", number(m.distance / s.diagonal)}};
    const auto d = descriptions.find(m.index);
    j["description"] = d != descriptions.end() ? d->second : "";
    if (tips) {
      j["nearest_vertex"] = m.nearest == kNoDetection ? json(nullptr) : json(r.feature_vertices[m.nearest]);
    } else {
      j["nearest_joint"] = m.nearest == kNoDetection ? json(nullptr) : json(r.articulations[m.nearest].joint);
      j["nearest_kind"] =
          m.nearest == kNoDetection ? json(nullptr) : json(joint_kind_name(r.articulations[m.nearest].kind));
    }
    out.push_back(std::move(j));
  }
  return out;
}

}  // namespace

Runner add_eval_landmarks_command(CLI::App& app, const Context& ctx) {
  auto o = std::make_shared<EvalLandmarksOptions>();
  add_graph_options(app, o->input, kSkeletonSimplifyPersistence);
  add_skeleton_options(app, o->skeleton);
  // The meshes come from --meshes: the graph options' positional MESH is dropped; --radius is the
  // landmarks' here, not the curvature-index field's.
  app.remove_option(app.get_option("MESH"));
  app.remove_option(app.get_option("--radius"));
  app.add_option("--meshes", o->meshes, "folder of <id>.off meshes")->required();
  app.add_option("--landmarks", o->landmarks, "folder of <id>.vts landmark files (and kinds.csv)")
      ->required();
  app.add_option("--classes", o->classes, "CSV of model_id,class")->required();
  app.add_option("--kinds", o->kinds,
                 "CSV of the tip and joint landmarks per class (default: LANDMARKS/kinds.csv)");
  app.add_option("-o,--json", o->output, "write the results as JSON (reebshape.eval-landmarks/1)");
  app.add_option("-j,--jobs", o->jobs, "meshes run at once (default: all cores)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--radius", o->radius,
                 "a detection is near a landmark within this fraction of the bounding-box diagonal")
      ->capture_default_str()
      ->check(CLI::Range(1e-9, 10.0));
  app.add_option("--ids", o->ids, "score these shapes only (ids, comma-separated or repeated)")
      ->delimiter(',');

  return [o, &ctx]() {
    Stopwatch clock;
    require_folder(o->meshes, "--meshes");
    require_folder(o->landmarks, "--landmarks");
    check_output_dir(o->output);
    check_graph_options(o->input);
    if (o->input.repairs.weld || o->input.repairs.drop_unreferenced)
      throw InputError(
          "eval-landmarks: landmarks index the input's vertices; do not combine with --weld or "
          "--drop-unreferenced");
    const SkeletonParams skeleton_params = o->skeleton.resolved();
    if (o->input.persistence && *o->input.persistence == 0 && !o->input.min_area)
      o->input.persistence.reset();
    const std::string kinds_file =
        o->kinds.empty() ? (fs::path(o->landmarks) / "kinds.csv").string() : o->kinds;
    const std::vector<LandmarkKindRow> kinds = read_landmark_kinds(kinds_file);
    std::map<std::string, std::string> class_of;
    for (const ModelClass& c : read_model_classes(o->classes)) class_of[c.id] = c.cls;

    // The shapes: every <id>.vts with a mesh (or those of --ids).
    std::vector<std::string> ids;
    std::vector<std::string> no_mesh;  // ids with landmarks but no mesh: skipped
    if (o->ids.empty()) {
      for (const auto& e : fs::directory_iterator(o->landmarks))
        if (e.is_regular_file() && e.path().extension() == ".vts") ids.push_back(e.path().stem().string());
    } else {
      for (const std::string& id : o->ids)
        if (!id.empty() && std::find(ids.begin(), ids.end(), id) == ids.end()) ids.push_back(id);
    }
    std::sort(ids.begin(), ids.end(), id_less);
    std::vector<Shape> shapes;
    for (const std::string& id : ids) {
      Shape s;
      s.id = id;
      s.vts = fs::path(o->landmarks) / (id + ".vts");
      s.mesh = find_mesh(o->meshes, id);
      if (!o->ids.empty() && !fs::is_regular_file(s.vts))
        throw InputError(fmt::format("--ids {}: no {}", id, s.vts.string()));
      if (s.mesh.empty()) {
        if (!o->ids.empty()) throw InputError(fmt::format("--ids {}: no mesh {}/{}.off", id, o->meshes, id));
        no_mesh.push_back(id);
        continue;
      }
      const auto c = class_of.find(id);
      if (c == class_of.end()) throw InputError(fmt::format("{}: no class for shape {}", o->classes, id));
      s.cls = c->second;
      for (const LandmarkKindRow& k : kinds)
        if (k.class_name == s.cls) s.kinds.push_back(k);
      shapes.push_back(std::move(s));
    }
    const std::size_t without_mesh = no_mesh.size();
    if (!no_mesh.empty() && !ctx.quiet) {
      std::string list;
      for (std::size_t i = 0; i < no_mesh.size() && i < 5; ++i) list += (i ? ", " : "") + no_mesh[i];
      ctx.log->warn("{} landmark file(s) without a mesh in {}, skipped: {}{}", no_mesh.size(), o->meshes,
                    list, no_mesh.size() > 5 ? ", ..." : "");
    }
    if (shapes.empty())
      throw InputError(fmt::format("{}: no <id>.vts with a mesh in {}", o->landmarks, o->meshes));
    // Every file checked before any pipeline runs: a bad file costs no work.
    for (const Shape& s : shapes) check_shape(s, kinds_file);
    log_step(ctx, "read landmarks", clock);

    PipelineParams pipeline;
    pipeline.skeleton = skeleton_params;
    LandmarkParams params;
    params.radius = o->radius;
    std::vector<ShapeResult> results(shapes.size());
    std::vector<std::exception_ptr> errors(shapes.size());
    std::atomic<bool> failed{false};
    std::atomic<std::size_t> done{0};
    std::mutex progress_mutex;
    Progress progress(ctx, "eval-landmarks", shapes.size());
    const int jobs = o->jobs > 0 ? o->jobs : tbb::this_task_arena::max_concurrency();
    tbb::task_arena arena(jobs);
    arena.execute([&] {
      tbb::parallel_for(
          std::size_t{0}, shapes.size(),
          [&](std::size_t i) {
            if (failed) return;  // the first error ends the run: skip the rest
            try {
              const Shape& shape = shapes[i];
              GraphOptions input = o->input;
              input.mesh = shape.mesh.string();
              const PipelineRun run = run_pipeline(ctx, input, pipeline, Stage::skeleton);
              const Mesh& mesh = run.mesh();
              const std::vector<VtsLandmark> vts = read_vts(shape.vts);
              const ShapeLandmarks landmarks =
                  shape_landmarks(shape, landmark_positions(vts, mesh, shape.vts.string()), vts, kinds_file);
              ShapeDetections detections;
              ShapeResult& r = results[i];
              r.feature_vertices = run.result.field.feature_vertices;
              for (std::uint32_t v : r.feature_vertices)
                detections.feature_points.push_back(mesh.positions[v]);
              detections.articulations = articulation_contours(*run.result.skeleton);
              detections.diagonal = referenced_bounds(mesh).diagonal();
              r.score = score_shape_landmarks(landmarks, detections, params);
              for (const ArticulationContour& a : detections.articulations)
                r.articulations.push_back({{}, a.closed, a.joint, a.kind});
              r.vertices = mesh.vertex_count();
              r.seconds = run.prepared.read_seconds + run.result.seconds.total;
            } catch (...) {
              errors[i] = std::current_exception();
              failed = true;
            }
            const std::size_t n = ++done;
            const std::lock_guard lock(progress_mutex);
            progress.update(n, shapes[i].id);
          },
          tbb::simple_partitioner{});
    });
    progress.finish();
    for (const auto& e : errors)
      if (e) std::rethrow_exception(e);  // the first in id order of those that ran
    const double seconds = clock.seconds();

    std::vector<ShapeLandmarkScore> scores;
    for (const ShapeResult& r : results) scores.push_back(r.score);
    const std::vector<LandmarkClass> classes = landmark_dev_classes();
    const LandmarkSummary summary = summarize_landmark_scores(scores, classes);

    const bool features = field_kind_from_name(o->input.field) == FieldKind::features;
    fmt::print(
        "{} shapes ({} landmark file(s) without a mesh), field {}, radius {} of the diagonal, {:.1f} s\n",
        shapes.size(), without_mesh, o->input.field, o->radius, seconds);
    if (!features) fmt::print("  the field {} has no feature points: every tip is missed\n", o->input.field);
    print_header();
    for (const LandmarkSummaryRow& r : summary.classes) print_row(r, false);
    print_row(summary.micro, true);
    print_row(summary.macro, true);
    fmt::print(
        "  prec.: feature points within the radius of a tip landmark; * where every extremity is one\n"
        "  (the precision that counts: micro and macro are over those classes only; over every class\n"
        "  with tips: micro {}, macro {}). artic.: articulation contours per shape; count: the class's\n"
        "  articulations; ratio: artic. / count (target <= {}). d/D: median distance of a landmark to\n"
        "  the nearest detection over the bounding-box diagonal.\n",
        cell(summary.micro.tip_precision_all), cell(summary.macro.tip_precision_all),
        kArticulationRatioTarget);

    if (!o->output.empty()) {
      json jclasses = json::array();
      for (const LandmarkSummaryRow& r : summary.classes) {
        json j = row_json(r);
        j["class"] = r.name;
        jclasses.push_back(std::move(j));
      }
      json jshapes = json::array();
      for (std::size_t i = 0; i < shapes.size(); ++i) {
        const ShapeResult& r = results[i];
        const ShapeLandmarkScore& s = r.score;
        std::map<std::uint32_t, std::string> descriptions;
        for (const LandmarkKindRow& k : shapes[i].kinds) descriptions[k.landmark] = k.description;
        json missed_tips = json::array(), missed_joints = json::array();
        for (const LandmarkMatch& m : s.tips)
          if (!m.found) missed_tips.push_back(m.index);
        for (const LandmarkMatch& m : s.joints)
          if (!m.found) missed_joints.push_back(m.index);
        std::size_t constrictions = 0, junctions = 0;
        for (const ArticulationContour& a : r.articulations)
          (a.kind == JointKind::junction ? junctions : constrictions) += 1;
        json near_tip = json::array();
        for (double d : s.feature_point_distance) near_tip.push_back(number(d));
        jshapes.push_back(json{{"id", s.id},
                               {"class", s.class_name},
                               {"mesh", shapes[i].mesh.string()},
                               {"vertices", r.vertices},
                               {"diagonal", s.diagonal},
                               {"radius", s.radius},
                               {"seconds", r.seconds},
                               {"tips_found", s.tips_found},
                               {"joints_found", s.joints_found},
                               {"missed_tips", missed_tips},
                               {"missed_joints", missed_joints},
                               {"tips", matches_json(s.tips, s, descriptions, r, true)},
                               {"joints", matches_json(s.joints, s, descriptions, r, false)},
                               {"feature_points", r.feature_vertices},
                               {"feature_point_tip_distance", near_tip},
                               {"feature_points_near_tip", s.feature_points_near_tip},
                               {"articulations", s.articulations},
                               {"constrictions", constrictions},
                               {"junctions", junctions}});
      }
      json jinfo = json::array();
      for (const LandmarkClass& c : classes)
        jinfo.push_back(
            json{{"class", c.name}, {"articulations", c.articulations}, {"tips_complete", c.tips_complete}});
      const json out{{"format", "reebshape.eval-landmarks/1"},
                     {"meshes", o->meshes},
                     {"landmarks", o->landmarks},
                     {"classes_file", o->classes},
                     {"kinds", kinds_file},
                     {"field", o->input.field},
                     {"simplify", o->input.persistence ? json(*o->input.persistence) : json(nullptr)},
                     {"radius", o->radius},
                     {"articulation_ratio_target", kArticulationRatioTarget},
                     {"class_info", std::move(jinfo)},
                     {"shapes_without_mesh", without_mesh},
                     {"seconds", seconds},
                     {"overall", {{"micro", row_json(summary.micro)}, {"macro", row_json(summary.macro)}}},
                     {"classes", std::move(jclasses)},
                     {"shapes", std::move(jshapes)}};
      write_file_atomically(o->output, out.dump(1) + "\n");
    }
    return 0;
  };
}

}  // namespace reebshape::cli
