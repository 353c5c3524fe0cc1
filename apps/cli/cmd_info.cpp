// `reebshape info MESH... [--json]`: the validation report.
#include <cstdio>
#include <memory>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "mesh_options.hpp"
#include "reebshape/io/json_formats.hpp"
#include "reebshape/common/error.hpp"
#include "reebshape/mesh/analysis.hpp"
#include "reebshape/mesh/topology.hpp"

namespace reebshape::cli {
namespace {

using nlohmann::json;

json optional_json(const std::optional<long long>& v) {
  return v ? json(*v) : json(nullptr);
}
json vec_json(Vec3 v) {
  return json::array({v.x, v.y, v.z});
}

json report_json(const std::string& path, const LoadedMesh& loaded, const MeshReport& r) {
  json components = json::array();
  for (const ComponentReport& c : r.components_detail) {
    components.push_back({{"faces", c.faces},
                          {"vertices", c.vertices},
                          {"edges", c.edges},
                          {"euler_characteristic", c.euler_characteristic},
                          {"boundary_loops", c.boundary_loops},
                          {"orientable", c.orientable},
                          {"edge_manifold", c.edge_manifold},
                          {"genus", optional_json(c.genus)},
                          {"area", c.area}});
  }
  json nm_edges = json::array();
  for (const auto& e : r.examples_non_manifold_edge_vertices) nm_edges.push_back({e[0], e[1]});
  return {{"file", path},
          {"format", format_name(loaded.format)},
          {"gzip", loaded.gzip},
          {"vertices", r.vertices},
          {"faces", r.faces},
          {"source_polygons", loaded.mesh.polygon_count},
          {"edges", r.edges},
          {"components", r.components},
          {"boundary_edges", r.boundary_edges},
          {"boundary_loops", r.boundary_loops},
          {"non_manifold_edges", r.non_manifold_edges},
          {"non_manifold_vertices", r.non_manifold_vertices},
          {"degenerate_faces", r.degenerate_faces},
          {"duplicate_faces", r.duplicate_faces},
          {"unreferenced_vertices", r.unreferenced_vertices},
          {"euler_characteristic", r.euler_characteristic},
          {"orientable", r.orientable},
          {"genus", optional_json(r.genus)},
          {"components_detail", components},
          {"bbox", {{"min", vec_json(r.bbox_min)}, {"max", vec_json(r.bbox_max)}}},
          {"area", r.area},
          {"volume", r.volume ? json(*r.volume) : json(nullptr)},
          {"examples",
           {{"non_manifold_edges", nm_edges},
            {"non_manifold_vertices", r.examples_non_manifold_vertices},
            {"degenerate_faces", r.examples_degenerate_faces},
            {"duplicate_faces", r.examples_duplicate_faces},
            {"unreferenced_vertices", r.examples_unreferenced_vertices}}}};
}

std::string examples(const std::vector<std::uint32_t>& ids, std::size_t count) {
  if (ids.empty()) return "";
  return fmt::format(" (first: {}{})", fmt::join(ids, " "), count > ids.size() ? " ..." : "");
}

void print_human(const json& j, const MeshReport& r) {
  const auto yes = [](bool b) { return b ? "yes" : "no"; };
  fmt::print("{} ({}{})\n", j["file"].get<std::string>(), j["format"].get<std::string>(),
             j["gzip"].get<bool>() ? ", gzip" : "");
  fmt::print("  vertices {}  faces {}  edges {}  components {}\n", r.vertices, r.faces, r.edges,
             r.components);
  fmt::print("  euler characteristic {}  orientable {}  genus {}\n", r.euler_characteristic,
             yes(r.orientable),
             r.genus ? fmt::format("{}", *r.genus) : std::string("n/a (not one manifold orientable piece)"));
  fmt::print("  boundary: {} edges in {} loops\n", r.boundary_edges, r.boundary_loops);
  std::string nm;
  for (const auto& e : r.examples_non_manifold_edge_vertices) nm += fmt::format(" {}-{}", e[0], e[1]);
  fmt::print("  non-manifold edges {}{}\n", r.non_manifold_edges,
             nm.empty() ? "" : fmt::format(" (first:{}{})", nm, r.non_manifold_edges > 10 ? " ..." : ""));
  fmt::print("  non-manifold vertices {}{}\n", r.non_manifold_vertices,
             examples(r.examples_non_manifold_vertices, r.non_manifold_vertices));
  fmt::print("  degenerate faces {}{}\n", r.degenerate_faces,
             examples(r.examples_degenerate_faces, r.degenerate_faces));
  fmt::print("  duplicate faces {}{}\n", r.duplicate_faces,
             examples(r.examples_duplicate_faces, r.duplicate_faces));
  fmt::print("  unreferenced vertices {}{}\n", r.unreferenced_vertices,
             examples(r.examples_unreferenced_vertices, r.unreferenced_vertices));
  fmt::print("  bbox [{:.6g} {:.6g} {:.6g}] .. [{:.6g} {:.6g} {:.6g}]\n", r.bbox_min.x, r.bbox_min.y,
             r.bbox_min.z, r.bbox_max.x, r.bbox_max.y, r.bbox_max.z);
  fmt::print("  area {:.6g}  volume {}\n", r.area,
             r.volume ? fmt::format("{:.6g}", *r.volume) : "n/a (not closed)");
  if (r.components_detail.size() > 1) {
    std::size_t shown = 0;
    for (const ComponentReport& c : r.components_detail) {
      if (shown == 20) {
        fmt::print("  ... {} more components\n", r.components_detail.size() - shown);
        break;
      }
      fmt::print("  component {}: faces {} vertices {} chi {} boundary loops {} orientable {} genus {}\n",
                 shown, c.faces, c.vertices, c.euler_characteristic, c.boundary_loops, yes(c.orientable),
                 c.genus ? fmt::format("{}", *c.genus) : std::string("n/a"));
      ++shown;
    }
  }
  if (j.contains("repairs")) fmt::print("  repairs: {}\n", j["repairs"].dump());
  fmt::print("  {:.3f} s\n", j["seconds"].get<double>());
}

struct InfoOptions {
  std::vector<std::string> meshes;
  bool json = false;
  RepairOptions repairs;
};

}  // namespace

Runner add_info_command(CLI::App& app, const Context& ctx) {
  auto o = std::make_shared<InfoOptions>();
  app.add_option("MESH", o->meshes, "mesh files (.off .obj .ply .stl, optionally .gz)")->required();
  app.add_flag("--json", o->json, "print one JSON object per mesh on stdout (an array for several meshes)");
  add_repair_options(app, o->repairs);
  return [o, &ctx]() {
    json all = json::array();
    int status = 0;
    Progress progress(ctx, "info", o->meshes.size());
    for (std::size_t i = 0; i < o->meshes.size(); ++i) {
      const std::string& path = o->meshes[i];
      progress.update(i, path);
      try {
        Stopwatch total;
        PreparedMesh prepared = load_mesh(ctx, path, o->repairs);
        Stopwatch topo_clock;
        const Topology topology = compute_topology(prepared.loaded.mesh);
        log_step(ctx, "topology", topo_clock);
        Stopwatch analysis_clock;
        const MeshReport report = analyze_mesh(prepared.loaded.mesh, topology);
        log_step(ctx, "analysis", analysis_clock);
        json j = report_json(path, prepared.loaded, report);
        if (prepared.repairs) j["repairs"] = repair_report_json(*prepared.repairs);
        j["seconds"] = total.seconds();
        if (o->json) {
          all.push_back(std::move(j));
        } else {
          progress.finish();
          print_human(j, report);
        }
      } catch (const InputError& e) {
        if (o->meshes.size() == 1) throw;
        // In a batch, a bad file is reported and the others still go through.
        progress.finish();
        std::fprintf(stderr, "reebshape: %s\n", e.what());
        status = 2;
      }
    }
    progress.finish();
    if (o->json) {
      const json& out = o->meshes.size() == 1 ? all.at(0) : all;
      std::fputs((out.dump(2) + "\n").c_str(), stdout);
    }
    return status;
  };
}

}  // namespace reebshape::cli
