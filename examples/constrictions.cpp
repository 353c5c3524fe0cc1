// The example consumer of the installed package: reads the mesh named by its first argument,
// computes its enhanced topological skeleton with the CLI's defaults (`reebshape skeleton MESH`:
// the features field, leaf branches of persistence below 2 % removed) and prints the constrictions.
#include <cstdio>
#include <exception>

#include "reebshape/io/read_mesh.hpp"
#include "reebshape/pipeline/pipeline.hpp"

int main(int argc, char** argv) try {
  using namespace reebshape;
  if (argc != 2) return std::fprintf(stderr, "usage: %s MESH\n", argv[0]), 2;
  const Mesh mesh = read_mesh(argv[1]).mesh;
  const PipelineResult r = run_pipeline(mesh, PipelineParams{}, Stage::skeleton);
  std::printf("%zu constrictions\n", r.skeleton->constrictions.size());
  for (const Constriction& c : r.skeleton->constrictions)
    std::printf("arc %u: f %.3f, perimeter %.4f, at (%.4f, %.4f, %.4f)\n", c.arc, c.f, c.perimeter,
                c.centroid.x, c.centroid.y, c.centroid.z);
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "error: %s\n", e.what());
  return 1;
}
