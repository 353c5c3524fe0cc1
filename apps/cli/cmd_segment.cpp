// `reebshape segment MESH -o labels.seg`: the topology-driven hierarchical segmentation (core,
// limbs, parts between topological transitions, parts between constrictions) as Princeton labels,
// its hierarchy as JSON, a picture and a coloured PLY; `reebshape segment-all` over a folder.
#include <algorithm>
#include <atomic>
#include <cctype>
#include <charconv>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "graph_options.hpp"
#include "reebshape/common/error.hpp"
#include "reebshape/io/csv.hpp"
#include "reebshape/io/element_files.hpp"
#include "reebshape/io/json_formats.hpp"
#include "reebshape/io/mesh_vtk.hpp"
#include "reebshape/io/read_mesh.hpp"
#include "reebshape/io/write_mesh.hpp"
#include "reebshape/mesh/polygon_labels.hpp"
#include "reebshape/render/render.hpp"
#include "reebshape/segment/segmentation.hpp"
#include "render_options.hpp"
#include "skeleton_options.hpp"

namespace reebshape::cli {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

constexpr int kFinestLevel = 3;

struct SegmentInputOptions {
  GraphOptions input;
  SkeletonOptions skeleton;
  SegmentationParams params;
  int level = kFinestLevel;
};

void add_segment_input_options(CLI::App& app, SegmentInputOptions& o) {
  add_graph_options(app, o.input, kSkeletonSimplifyPersistence);
  add_skeleton_options(app, o.skeleton);
  app.add_option("--merge-area", o.params.min_area,
                 "pieces below this fraction of their component's area merge into a neighbour")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  app.add_option(
         "--flat-cut", o.params.flat_cut,
         "drop a Reeb node cut whose border length^2 / smaller side's area exceeds this (0: keep all)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_flag("--flat-cut-whole-border", o.params.flat_cut_whole_border,
               "--flat-cut scores a region's node borders together, not each alone (furniture: better)");
  app.add_option("--junction-growth", o.params.junction_growth,
                 "cut a limb where its contours' perimeter grows by this factor within --junction-window "
                 "(0: no junction cuts)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--junction-window", o.params.junction_window,
                 "the distance, in contour radii along the skeleton, of --junction-growth")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--creases", o.params.crease_cuts,
                 "also cut along concave creases (the minima rule; a watershed on concavity)")
      ->capture_default_str();
  app.add_option("--crease-radius", o.params.creases.concavity.radius,
                 "creases: ball radius for the concavity, fraction of sqrt(component area / 4 pi)")
      ->capture_default_str()
      ->check(CLI::Range(1e-4, 1.0));
  app.add_option("--crease-threshold", o.params.creases.threshold,
                 "creases: a face is in a crease band above this concavity (1/2: a right-angled edge)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option(
         "--crease-area", o.params.creases.min_area,
         "creases: patches between bands below this fraction of their component's area do not seed a part")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  app.add_option(
         "--crease-convexity", o.params.creases.min_convexity,
         "creases: ... and only when they bulge: integrated mean curvature / boundary length at least this")
      ->capture_default_str();
  app.add_flag("--merge-caps", o.params.merge_collision_caps,
               "merge the pieces around maxima of f that hold no feature point into a neighbour");
  app.add_option("--level", o.level,
                 "hierarchy level written: 0 components, 1 core and limbs, 2 parts between "
                 "topological transitions, 3 parts between constrictions and creases")
      ->capture_default_str()
      ->check(CLI::Range(0, kFinestLevel));
  app.add_option("--segments", o.params.segments,
                 "ask for K segments: the finest level merged down to K (0: the method chooses)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
}

PipelineRun run_segmentation(const Context& ctx, const GraphOptions& input, const SkeletonOptions& skeleton,
                             const SegmentationParams& params) {
  PipelineParams pipeline;
  pipeline.skeleton = skeleton.resolved();
  pipeline.segmentation = params;
  return run_pipeline(ctx, input, pipeline, Stage::segmentation);
}

/// The labelled mesh with the constriction contours that bound segments at the level drawn.
Image render_segmentation(const PipelineRun& run, const std::vector<std::int32_t>& labels,
                          const PictureOptions& picture) {
  RenderParams params;
  apply_picture_options(picture, params);
  params.face_labels = labels;
  params.overlay.show_hidden = false;
  for (const Constriction& k : run.result.skeleton->constrictions)
    params.overlay.polylines.push_back({k.contour, {230, 40, 40}, 2.0, k.closed});
  for (const JunctionCut& j : run.result.segmentation->junctions)
    params.overlay.polylines.push_back({j.contour, {40, 40, 40}, 2.0, j.closed});
  return render_mesh(run.mesh(), params);
}

void check_face_order(const GraphOptions& input) {
  if (input.repairs.any())
    throw InputError("segment: labels index the input's faces; do not combine with repairs");
}

/// model_id -> K from a CSV with a header naming `column` (the benchmark's nseg.csv).
std::map<std::string, int> read_segment_counts(const std::string& path, const std::string& column) {
  const CsvTable table = read_csv(path);
  if (table.rows.empty()) throw InputError(fmt::format("{}: empty file", path));
  const std::size_t c = table.column(column);
  std::map<std::string, int> out;
  for (std::size_t r = 1; r < table.rows.size(); ++r) {
    const CsvRow& row = table.rows[r];
    int k = 0;
    const std::string* cell = c < row.cells.size() ? &row.cells[c] : nullptr;
    const auto [end, ec] = cell ? std::from_chars(cell->data(), cell->data() + cell->size(), k)
                                : std::from_chars_result{};
    if (!cell || ec != std::errc() || end != cell->data() + cell->size() || k < 1)
      throw InputError(
          fmt::format("{}:{}: expected a positive segment count in column {}", path, row.line, column));
    out[row.cells[0]] = k;
  }
  return out;
}

}  // namespace

Runner add_segment_command(CLI::App& app, const Context& ctx) {
  struct Options : SegmentInputOptions {
    std::string output, hierarchy, png, ply, vtk;
    PictureOptions picture;
  };
  auto o = std::make_shared<Options>();
  add_segment_input_options(app, *o);
  app.add_option("-o,--output", o->output, "per-face labels (Princeton .seg: one 0-based label per line)");
  app.add_option("--hierarchy", o->hierarchy, "the hierarchy as JSON (reebshape.segmentation/1)");
  app.add_option("--png", o->png, "picture: one colour per segment, the constriction contours in red");
  add_picture_options(app, o->picture, "--png ");
  app.add_option("--ply", o->ply, "the mesh as binary PLY with per-face colours and labels");
  app.add_option("--vtk", o->vtk,
                 "the mesh for ParaView (.vtp): labels of every level per face, f per vertex");

  return [o, &ctx]() {
    if (o->output.empty() && o->hierarchy.empty() && o->png.empty() && o->ply.empty() && o->vtk.empty())
      throw InputError("segment: nothing to do; give -o FILE.seg, --hierarchy, --png, --ply or --vtk");
    for (const std::string* path : {&o->output, &o->hierarchy, &o->png, &o->ply, &o->vtk})
      check_output_dir(*path);
    check_graph_options(o->input);
    check_face_order(o->input);
    if (!o->png.empty()) parse_size(o->picture.size);
    const PipelineRun run = run_segmentation(ctx, o->input, o->skeleton, o->params);
    const Segmentation& s = *run.result.segmentation;
    const std::vector<std::int32_t>& labels = requested_labels(s, o->level);

    Stopwatch write_clock;
    if (!o->output.empty()) write_face_labels(o->output, polygon_labels(run.mesh(), labels));
    if (!o->hierarchy.empty())
      write_file_atomically(o->hierarchy,
                            json_text(segmentation_document(run.mesh(), run.source(), run.params, run.result)));
    if (!o->png.empty()) {
      const std::vector<std::uint8_t> png = encode_png(render_segmentation(run, labels, o->picture));
      write_file_atomically(o->png, std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
    }
    if (!o->ply.empty()) {
      MeshAttributes attributes;
      attributes.face_labels = labels;
      attributes.face_colors.reserve(labels.size());
      for (const std::int32_t l : labels) attributes.face_colors.push_back(label_color(l));
      write_mesh(o->ply, run.mesh(), attributes);
    }
    if (!o->vtk.empty())
      write_file_atomically(o->vtk, encode_mesh_vtp(run.mesh(), segmentation_mesh_data(run.result, labels)));
    log_step(ctx, "write", write_clock);

    if (!ctx.quiet) {
      fmt::print("{}: {} raw pieces ({}, {}, {}), segments per level:", o->input.mesh, s.raw_pieces,
                 plural(run.result.skeleton->constrictions.size(), "constriction", "constrictions"),
                 plural(s.junctions.size(), "junction cut", "junction cuts"),
                 plural(s.crease_patches, "crease patch", "crease patches"));
      for (std::size_t l = 0; l < s.levels.size(); ++l) fmt::print(" {}", s.levels[l].segments.size());
      fmt::print(
          "; written: {} segments{}\n", segment_count(labels),
          s.requested_label.empty() ? fmt::format(" (level {})", o->level) : std::string(" (--segments)"));
      for (const std::string& note : s.notes) fmt::print("  note: {}\n", note);
      fmt::print("  seconds: field {:.3f}, reeb {:.3f}, skeleton {:.3f}, segment {:.3f}, total {:.3f}\n",
                 run.result.seconds.field, run.result.seconds.reeb, run.result.seconds.skeleton,
                 run.result.seconds.segment, run.prepared.read_seconds + run.result.seconds.total);
    }
    return 0;
  };
}

Runner add_segment_all_command(CLI::App& app, const Context& ctx) {
  struct Options : SegmentInputOptions {
    std::vector<std::string> inputs;
    std::string output_dir, segments_csv, segments_column = "nseg_by_model";
    int jobs = 2;
  };
  auto o = std::make_shared<Options>();
  add_segment_input_options(app, *o);
  // MESH is a folder or files here; the graph options' positional MESH is replaced.
  app.remove_option(app.get_option("MESH"));
  app.add_option("inputs", o->inputs, "meshes, or folders of meshes (.off, .obj, .ply, .stl, .gz)")
      ->required();
  app.add_option("-o,--output-dir", o->output_dir, "folder for <stem>.seg and segment-all.json")->required();
  app.add_option("--segments-csv", o->segments_csv,
                 "K per model from a CSV (model_id,<column>; the Princeton benchmark's nseg.csv)");
  app.add_option("--segments-column", o->segments_column, "the CSV column holding K")->capture_default_str();
  app.add_option("-j,--jobs", o->jobs, "meshes segmented at once")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);

  return [o, &ctx]() {
    std::error_code ec;
    fs::create_directories(o->output_dir, ec);
    if (!fs::is_directory(o->output_dir))
      throw InputError(
          fmt::format("{}: cannot create the folder{}", o->output_dir, ec ? ": " + ec.message() : ""));
    check_face_order(o->input);
    std::vector<fs::path> files;
    for (const std::string& in : o->inputs) {
      if (fs::is_directory(in)) {
        std::vector<fs::path> found;
        for (const auto& entry : fs::directory_iterator(in))
          if (entry.is_regular_file() && is_mesh_path(entry.path())) found.push_back(entry.path());
        std::sort(found.begin(), found.end());
        files.insert(files.end(), found.begin(), found.end());
      } else if (fs::is_regular_file(in)) {
        files.emplace_back(in);
      } else {
        throw InputError(fmt::format("{}: no such file or folder", in));
      }
    }
    std::map<std::string, int> wanted;
    if (!o->segments_csv.empty()) wanted = read_segment_counts(o->segments_csv, o->segments_column);

    struct Result {
      std::string error;
      bool bad_input = false;
      std::size_t faces = 0, segments = 0;
      double seconds = 0;
    };
    std::vector<Result> results(files.size());
    Progress progress(ctx, "segment-all", files.size());
    std::atomic<std::size_t> done{0};
    std::mutex progress_mutex;
    tbb::task_arena arena(o->jobs);
    arena.execute([&] {
      tbb::parallel_for(std::size_t{0}, files.size(), [&](std::size_t i) {
        Result& r = results[i];
        try {
          GraphOptions input = o->input;
          input.mesh = files[i].string();
          SegmentationParams params = o->params;
          const std::string stem = mesh_stem(files[i]);
          if (!wanted.empty()) {
            const auto it = wanted.find(stem);
            params.segments = it == wanted.end() ? 0 : it->second;
          }
          const PipelineRun run = run_segmentation(ctx, input, o->skeleton, params);
          const std::vector<std::int32_t> labels =
              polygon_labels(run.mesh(), requested_labels(*run.result.segmentation, o->level));
          write_face_labels(fs::path(o->output_dir) / (stem + ".seg"), labels);
          r.faces = labels.size();
          r.segments = segment_count(labels);
          r.seconds = run.prepared.read_seconds + run.result.seconds.total;
        } catch (const InputError& e) {
          r.error = e.what();
          r.bad_input = true;
        } catch (const std::exception& e) {
          r.error = e.what();
        }
        const std::lock_guard lock(progress_mutex);
        progress.update(++done, files[i].filename().string());
      });
    });
    progress.finish();

    json per_mesh = json::array();
    std::size_t failed = 0, bad_input = 0, faces = 0, segments = 0;
    double seconds = 0;
    for (std::size_t i = 0; i < files.size(); ++i) {
      const Result& r = results[i];
      if (!r.error.empty()) {
        ++failed;
        bad_input += r.bad_input;
        fmt::print(stderr, "reebshape: {}\n", r.error);
        per_mesh.push_back({{"file", files[i].string()}, {"error", r.error}});
        continue;
      }
      faces += r.faces;
      segments += r.segments;
      seconds += r.seconds;
      per_mesh.push_back({{"file", files[i].string()},
                          {"faces", r.faces},
                          {"segments", r.segments},
                          {"seconds", r.seconds}});
    }
    const std::size_t ok = files.size() - failed;
    const json summary = {{"format", "reebshape.segment-all/1"},
                          {"meshes", files.size()},
                          {"failed", failed},
                          {"level", o->level},
                          {"skeleton", skeleton_params_json(o->skeleton.resolved())},
                          {"parameters", segmentation_params_json(o->params)},
                          {"segments_csv", o->segments_csv},
                          {"mean_seconds", ok ? seconds / ok : 0.0},
                          {"mean_faces", ok ? static_cast<double>(faces) / ok : 0.0},
                          {"mean_segments", ok ? static_cast<double>(segments) / ok : 0.0},
                          {"results", per_mesh}};
    write_file_atomically(fs::path(o->output_dir) / "segment-all.json", summary.dump(1) + "\n");
    if (!ctx.quiet)
      fmt::print("segment-all: {} meshes, {} failed; {:.1f} segments and {:.3f} s per mesh ({:.0f} faces)\n",
                 files.size(), failed, ok ? static_cast<double>(segments) / ok : 0.0, ok ? seconds / ok : 0.0,
                 ok ? static_cast<double>(faces) / ok : 0.0);
    // Bad input (exit 2) only when every failure was the input's; any other error wins (1).
    return failed == 0 ? 0 : (bad_input == failed ? 2 : 1);
  };
}

}  // namespace reebshape::cli
