// `reebshape repair IN OUT`: writes the repaired mesh (atomically), reports the counts.
#include <cstdio>
#include <memory>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "mesh_options.hpp"
#include "reebshape/io/json_formats.hpp"
#include "reebshape/io/element_files.hpp"
#include "reebshape/io/write_mesh.hpp"

namespace reebshape::cli {
namespace {

struct RepairCommandOptions {
  std::string input, output, face_map;
  bool json = false;
  RepairOptions repairs;
};

}  // namespace

Runner add_repair_command(CLI::App& app, const Context& ctx) {
  auto o = std::make_shared<RepairCommandOptions>();
  app.add_option("IN", o->input, "input mesh")->required();
  app.add_option("OUT", o->output, "output mesh (.off .obj .ply)")->required();
  app.add_option("--face-map", o->face_map,
                 "write, per output face, the index of its input face (to carry .seg labels along)");
  app.add_flag("--json", o->json, "print the repair counts as JSON");
  add_repair_options(app, o->repairs);
  app.footer(
      "Without any repair flag, repair drops degenerate, duplicate faces and unreferenced vertices and "
      "orients "
      "the components; welding happens only with --weld.");
  return [o, &ctx]() {
    RepairOptions repairs = o->repairs;
    if (!repairs.any()) {
      repairs.drop_degenerate = repairs.drop_duplicates = repairs.orient = repairs.drop_unreferenced = true;
    }
    PreparedMesh prepared = load_mesh(ctx, o->input, repairs);
    const RepairReport& report = *prepared.repairs;
    Stopwatch write_clock;
    write_mesh(o->output, prepared.loaded.mesh);
    if (!o->face_map.empty()) {
      write_face_labels(o->face_map,
                        std::vector<std::int32_t>(report.face_origin.begin(), report.face_origin.end()));
    }
    log_step(ctx, "write", write_clock);
    nlohmann::json j = repair_report_json(report);
    j["input"] = o->input;
    j["output"] = o->output;
    j["vertices"] = prepared.loaded.mesh.vertex_count();
    j["faces"] = prepared.loaded.mesh.face_count();
    if (o->json) {
      std::fputs((j.dump(2) + "\n").c_str(), stdout);
    } else if (!ctx.quiet) {
      std::printf(
          "%s -> %s: %zu vertices, %zu faces; welded %zu vertices, dropped %zu degenerate and %zu duplicate "
          "faces, "
          "flipped %zu faces (%zu non-orientable components left as they were), dropped %zu unreferenced "
          "vertices\n",
          o->input.c_str(), o->output.c_str(), prepared.loaded.mesh.vertex_count(),
          prepared.loaded.mesh.face_count(), report.welded_vertices, report.dropped_degenerate_faces,
          report.dropped_duplicate_faces, report.flipped_faces, report.non_orientable_components,
          report.dropped_unreferenced_vertices);
    }
    return 0;
  };
}

}  // namespace reebshape::cli
