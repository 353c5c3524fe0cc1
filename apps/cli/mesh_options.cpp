#include "mesh_options.hpp"

namespace reebshape::cli {

RepairParams RepairOptions::params() const {
  RepairParams p;
  p.weld_epsilon = weld;
  p.drop_degenerate_faces = drop_degenerate;
  p.drop_duplicate_faces = drop_duplicates;
  p.orient_components = orient;
  p.drop_unreferenced_vertices = drop_unreferenced;
  return p;
}

void add_repair_options(CLI::App& app, RepairOptions& o) {
  app.add_option("--weld", o.weld, "merge vertices closer than EPS x bounding-box diagonal")
      ->check(CLI::Range(0.0, 1.0));
  app.add_flag("--drop-degenerate", o.drop_degenerate, "drop faces with a repeated vertex or zero area");
  app.add_flag("--drop-duplicates", o.drop_duplicates, "drop faces repeating an earlier face's vertices");
  app.add_flag("--orient", o.orient, "orient each orientable component consistently (outward if closed)");
  app.add_flag("--drop-unreferenced", o.drop_unreferenced, "drop vertices used by no face");
}

PreparedMesh load_mesh(const Context& ctx, const std::string& path, const RepairOptions& repairs) {
  PreparedMesh out;
  Stopwatch read_clock;
  out.loaded = read_mesh(path);
  out.read_seconds = log_step(ctx, "read", read_clock);
  if (repairs.any()) {
    Stopwatch repair_clock;
    RepairReport report;
    out.loaded.mesh = repair_mesh(out.loaded.mesh, repairs.params(), &report);
    out.repairs = std::move(report);
    log_step(ctx, "repair", repair_clock);
  }
  return out;
}

}  // namespace reebshape::cli
