// `reebshape render MESH -o out.png`: an offscreen picture, optionally coloured.
#include <cstdio>
#include <memory>
#include <string_view>

#include "commands.hpp"
#include "mesh_options.hpp"
#include "reebshape/common/error.hpp"
#include "reebshape/io/element_files.hpp"
#include "reebshape/io/write_mesh.hpp"
#include "reebshape/mesh/polygon_labels.hpp"
#include "reebshape/render/render.hpp"
#include "render_options.hpp"

namespace reebshape::cli {
namespace {

struct RenderOptions {
  std::string mesh, output, vertex_scalar, face_labels, title;
  PictureOptions picture;
  bool edges = false, flat = false;
  int isolines = 0;
  RepairOptions repairs;
};

}  // namespace

Runner add_render_command(CLI::App& app, const Context& ctx) {
  auto o = std::make_shared<RenderOptions>();
  app.add_option("MESH", o->mesh, "mesh file")->required();
  app.add_option("-o,--output", o->output, "output PNG")->required();
  add_picture_options(app, o->picture);
  app.add_option("--vertex-scalar", o->vertex_scalar,
                 "colour by a per-vertex scalar file (one value per line)");
  app.add_option("--face-labels", o->face_labels, "colour by per-face labels (.seg: one integer per line)");
  app.add_option("--title", o->title, "legend title of the scalar");
  app.add_flag("--edges", o->edges, "draw the triangle edges");
  app.add_flag("--flat", o->flat, "flat shading (one normal per face)");
  app.add_option("--isolines", o->isolines, "draw N level lines of the scalar")->check(CLI::Range(0, 1000));
  add_repair_options(app, o->repairs);
  return [o, &ctx]() {
    RenderParams params;
    apply_picture_options(o->picture, params);
    params.draw_edges = o->edges;
    params.smooth_shading = !o->flat;
    params.isolines = o->isolines;
    PreparedMesh prepared = load_mesh(ctx, o->mesh, o->repairs);
    const Mesh& mesh = prepared.loaded.mesh;
    if (!o->vertex_scalar.empty()) {
      if (o->repairs.weld || o->repairs.drop_unreferenced)
        throw InputError(
            "--vertex-scalar indexes the input's vertices: do not combine with --weld or "
            "--drop-unreferenced");
      params.vertex_scalar = read_vertex_scalar(o->vertex_scalar, mesh.vertex_count());
      params.scalar_title =
          o->title.empty() ? std::filesystem::path(o->vertex_scalar).filename().string() : o->title;
    }
    if (!o->face_labels.empty()) {
      if (o->repairs.any())
        throw InputError("--face-labels index the input's faces: do not combine with repairs");
      params.face_labels = triangle_labels(mesh, read_face_labels(o->face_labels, source_face_count(mesh)));
    }
    Stopwatch render_clock;
    const Image image = render_mesh(mesh, params);
    log_step(ctx, "render", render_clock);
    const std::vector<std::uint8_t> png = encode_png(image);
    write_file_atomically(o->output, std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
    return 0;
  };
}

}  // namespace reebshape::cli
