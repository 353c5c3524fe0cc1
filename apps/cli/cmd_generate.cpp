// `reebshape generate KIND -o OUT`: test surfaces with exactly known topology.
#include <cmath>
#include <cstdio>
#include <memory>

#include "commands.hpp"
#include "reebshape/common/error.hpp"
#include "reebshape/io/write_mesh.hpp"
#include "reebshape/eval/part_shapes.hpp"
#include "reebshape/mesh/generators.hpp"

namespace reebshape::cli {
namespace {

struct GenerateOptions {
  std::string kind, output;
  int resolution = 16;
  int genus = 2;
  std::size_t faces = 0;
};

Mesh generate(const GenerateOptions& o) {
  const int r = o.resolution;
  if (r < 1 || r > 20000) throw InputError("--resolution must be in 1..20000");
  if (o.kind == "sphere") {
    // Subdivision level with 20 * 4^s faces closest to the target, if one is given.
    int s = std::max(0, r / 8);
    if (o.faces > 0) s = std::max(0, static_cast<int>(std::lround(std::log(o.faces / 20.0) / std::log(4.0))));
    if (s > 11) throw InputError("sphere: too many faces asked");
    return make_sphere(s);
  }
  if (o.kind == "torus") {
    int n = 2 * r, m = r;
    if (o.faces > 0) {
      m = std::max(3, static_cast<int>(std::sqrt(o.faces / 4.0)));
      n = std::max(3, static_cast<int>(o.faces / (2.0 * m)));
    }
    return make_torus(n, m);
  }
  if (o.kind == "genus") {
    if (o.genus < 0 || o.genus > 100) throw InputError("--genus must be in 0..100");
    return make_genus_surface(o.genus, r);
  }
  if (o.kind == "cylinder") return make_cylinder(2 * r, r);
  if (o.kind == "disk") return make_disk(r, 2 * r);
  if (o.kind == "mobius") return make_mobius(2 * r, std::max(2, r / 4));
  if (o.kind == "bowtie") return make_bowtie();
  if (o.kind == "nonmanifold-edge") return make_nonmanifold_edge();
  if (o.kind == "components") {
    return merge_meshes({make_sphere(std::max(1, r / 8)), translated(make_torus(2 * r, r), {3, 0, 0}),
                         translated(make_cylinder(2 * r, r), {-3, 0, 0})});
  }
  // Shapes of known geometry for the skeleton: a capsule of radius 0.5 and length 6, necked (radius
  // x 0.7) at z = 2.4; a hand of capsules with two necks per digit (capsule_hand_necks); a
  // four-legged animal with known leg bases and knees.
  if (o.kind == "capsule") return make_capsule(0.5, 6.0, 8 * r, 3 * r);
  if (o.kind == "necked-capsule") return make_necked_capsule(0.5, 6.0, 2.4, 0.3, 0.35, 8 * r, 3 * r);
  if (o.kind == "hand") {
    // 46k faces at cell 0.035; faces grow as 1 / cell²; the cell is at most 0.1 (about 5.6k faces).
    const double faces = o.faces > 0 ? static_cast<double>(o.faces) : 46000.0;
    if (faces < 6000 || faces > 2e7) throw InputError("hand: --faces must be in 6000..20000000");
    return make_capsule_hand(0.035 * std::sqrt(46000.0 / faces));
  }
  // A four-legged animal: body, four legs with a knee each, neck and head, tail (four_legged_truth).
  if (o.kind == "fourleg") {
    // 60k faces at cell 0.035; the cell is at most 0.1 (about 7k faces).
    const double faces = o.faces > 0 ? static_cast<double>(o.faces) : 60000.0;
    if (faces < 8000 || faces > 2e7) throw InputError("fourleg: --faces must be in 8000..20000000");
    return make_four_legged(0.035 * std::sqrt(60000.0 / faces));
  }
  // Shapes of known parts for segmentation (PartShape): a chair, a cup, an octopus, a bracket.
  for (const auto& [name, shape] :
       {std::pair{"chair", chair_shape()}, std::pair{"cup", cup_shape()},
        std::pair{"octopus", octopus_shape()}, std::pair{"bracket", bracket_shape()}})
    if (o.kind == name)
      return make_part_shape(shape, std::min(0.1, 0.4 / r));  // cell 0.025 at the default 16
  throw InputError("unknown surface kind '" + o.kind + "'");
}

}  // namespace

Runner add_generate_command(CLI::App& app, const Context&) {
  auto o = std::make_shared<GenerateOptions>();
  app.add_option(
         "KIND", o->kind,
         "sphere, torus, genus, cylinder, disk, mobius, bowtie, nonmanifold-edge, components, capsule, "
         "necked-capsule, hand, fourleg, chair, cup, octopus, bracket")
      ->required();
  app.add_option("-o,--output", o->output, "output mesh (.off .obj .ply)")->required();
  app.add_option("--resolution", o->resolution, "resolution (faces grow with its square)");
  app.add_option("--genus", o->genus, "genus of the `genus` surface");
  app.add_option("--faces", o->faces, "approximate number of faces (sphere, torus, hand, fourleg)");
  return [o]() {
    write_mesh(o->output, generate(*o));
    return 0;
  };
}

}  // namespace reebshape::cli
