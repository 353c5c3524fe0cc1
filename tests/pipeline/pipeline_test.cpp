// run_pipeline: every stage up to the one asked for and no further, each stage's result present and
// consistent with the next, clear InputErrors on unusable meshes and bad sources, and the inputs the
// pipeline fuzzer (fuzz/fuzz_pipeline.cpp) found crashing, as regressions (the suite runs under
// ASan+UBSan in CI, which is what made most of them findings).
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "reebshape/common/error.hpp"
#include "reebshape/mesh/generators.hpp"
#include "reebshape/pipeline/pipeline.hpp"

namespace reebshape {
namespace {

PipelineParams height_params() {
  PipelineParams p;
  p.field.kind = FieldKind::height;
  p.field.axis = {0, 0, 1};
  return p;
}

// Runs to the segmentation and checks what every stage left: the field on every vertex, a graph,
// a skeleton on the final graph's arcs, a label for every face at every level.
PipelineResult run_all(const Mesh& mesh, const PipelineParams& params) {
  PipelineResult r = run_pipeline(mesh, params, Stage::segmentation);
  EXPECT_EQ(r.last, Stage::segmentation);
  EXPECT_EQ(r.field.field.values.size(), mesh.vertex_count());
  EXPECT_FALSE(r.final_graph().arcs.empty());
  EXPECT_TRUE(r.skeleton.has_value());
  EXPECT_TRUE(r.segmentation.has_value());
  if (!r.skeleton || !r.segmentation) return r;
  EXPECT_EQ(r.skeleton->arcs.size(), r.final_graph().arcs.size());
  EXPECT_FALSE(r.segmentation->levels.empty());
  for (const SegmentationLevel& level : r.segmentation->levels) {
    EXPECT_EQ(level.face_label.size(), mesh.face_count());
    const std::size_t k = segment_count(level.face_label);
    for (const std::int32_t l : level.face_label) {
      EXPECT_GE(l, 0);
      EXPECT_LT(static_cast<std::size_t>(l), k);
    }
  }
  return r;
}

TEST(Pipeline, StopsAtTheStageAskedFor) {
  const Mesh mesh = make_capsule(0.5, 2.0, 12, 12);
  const PipelineParams params = height_params();
  for (const Stage stage :
       {Stage::topology, Stage::field, Stage::graph, Stage::skeleton, Stage::segmentation}) {
    SCOPED_TRACE(std::string(stage_name(stage)));
    std::vector<std::string> steps;
    const PipelineResult r =
        run_pipeline(mesh, params, stage, [&](std::string_view step, double) { steps.emplace_back(step); });
    EXPECT_EQ(r.last, stage);
    EXPECT_EQ(r.topology.vertex_faces.row(0).empty(), false);
    EXPECT_EQ(r.field.field.values.size(), stage >= Stage::field ? mesh.vertex_count() : 0u);
    EXPECT_EQ(r.graph.arcs.empty(), stage < Stage::graph);
    EXPECT_EQ(r.simplified.has_value(), stage >= Stage::graph);  // default persistence 0.02
    EXPECT_EQ(r.skeleton.has_value(), stage >= Stage::skeleton);
    EXPECT_EQ(r.segmentation.has_value(), stage == Stage::segmentation);
    // One observer call per step run, in order.
    std::vector<std::string> expected{"topology"};
    if (stage >= Stage::field) expected.emplace_back("field");
    if (stage >= Stage::graph) expected.insert(expected.end(), {"critical points", "reeb graph", "simplify"});
    if (stage >= Stage::skeleton) expected.emplace_back("skeleton");
    if (stage == Stage::segmentation) expected.emplace_back("segment");
    EXPECT_EQ(steps, expected);
  }
}

TEST(Pipeline, EveryStageHasItsResult) {
  // A capsule along z under its height: one arc from the bottom to the top, one segment at least,
  // the same on the exact graph when simplification is off.
  const Mesh mesh = make_capsule(0.5, 2.0, 16, 16);
  PipelineParams params = height_params();
  const PipelineResult r = run_all(mesh, params);
  EXPECT_EQ(r.critical_points.size(), 2u);
  EXPECT_EQ(r.final_graph().arcs.size(), 1u);
  EXPECT_EQ(r.skeleton->nodes.size(), 2u);
  EXPECT_GE(segment_count(requested_labels(*r.segmentation, 3)), 1u);

  params.simplify.persistence = 0;
  const PipelineResult exact = run_all(mesh, params);
  EXPECT_FALSE(exact.simplified.has_value());
  EXPECT_EQ(&exact.final_graph(), &exact.graph);

  params.segmentation.segments = 2;
  const PipelineResult k = run_all(mesh, params);
  EXPECT_EQ(k.segmentation->requested_label.size(), mesh.face_count());
  EXPECT_EQ(&requested_labels(*k.segmentation, 0), &k.segmentation->requested_label);
}

TEST(Pipeline, FeaturesFieldOnTwoComponents) {
  // The default field: feature points on each component, f in [0, 1] per component.
  const Mesh mesh = merge_meshes({make_capsule(0.3, 2.0, 12, 12), translated(make_sphere(2), {5, 0, 0})});
  const PipelineResult r = run_all(mesh, PipelineParams{});
  EXPECT_FALSE(r.field.feature_vertices.empty());
  EXPECT_EQ(r.final_graph().component_count, 2u);
  for (const double v : r.field.field.values) {
    EXPECT_GE(v, 0.0);
    EXPECT_LE(v, 1.0);
  }
}

void expect_input_error(const Mesh& mesh, const PipelineParams& params, const std::string& message) {
  try {
    run_pipeline(mesh, params, Stage::segmentation);
    ADD_FAILURE() << "no InputError; expected: " << message;
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), message);
  }
}

TEST(Pipeline, InputErrorWhenEveryFaceIsDegenerate) {
  // An OFF whose faces are all `3 0 0 0`: nothing to build a graph on.
  Mesh mesh;
  mesh.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  mesh.triangles = {{0, 0, 0}, {0, 0, 0}};
  mesh.polygon_count = 2;
  expect_input_error(mesh, PipelineParams{}, "the mesh has no face with three distinct vertices");
  expect_input_error(mesh, height_params(), "the mesh has no face with three distinct vertices");
  // The topology alone is fine.
  EXPECT_EQ(run_pipeline(mesh, PipelineParams{}, Stage::topology).last, Stage::topology);

  Mesh empty;
  empty.positions = {{0, 0, 0}};
  expect_input_error(empty, PipelineParams{}, "the mesh has no faces");
}

TEST(Pipeline, InputErrorForBadSources) {
  const Mesh mesh = make_sphere(1);
  const std::size_t n = mesh.vertex_count();
  for (const FieldKind kind : {FieldKind::geodesic, FieldKind::dijkstra, FieldKind::exact}) {
    SCOPED_TRACE(std::string(field_kind_name(kind)));
    PipelineParams params;
    params.field.kind = kind;
    params.field.sources = {0, static_cast<std::uint32_t>(n)};
    expect_input_error(mesh, params,
                       "--sources: vertex " + std::to_string(n) + " out of range (the mesh has " +
                           std::to_string(n) + " vertices)");
    params.field.sources.clear();
    expect_input_error(mesh, params, "--sources: give at least one vertex id");
  }
  EXPECT_THROW(parse_sources("1,x", n), InputError);
}

// ---- Regressions found by fuzz/fuzz_pipeline.cpp ----

TEST(PipelineFuzzRegression, IsolatedFirstVertex) {
  // compute_topology sorted vertex 0's empty edge bucket as [nullptr, nullptr + 1): undefined
  // behaviour (UBSan: "applying non-zero offset 8 to null pointer"). The fuzzer's empty input.
  Mesh mesh;
  mesh.positions = {{9, 9, 9}, {0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  mesh.triangles = {{1, 3, 2}, {1, 2, 4}, {1, 4, 3}, {2, 3, 4}};
  mesh.polygon_count = 4;
  run_all(mesh, height_params());
  Mesh lone;
  lone.positions = {{0, 0, 0}};
  EXPECT_EQ(run_pipeline(lone, PipelineParams{}, Stage::topology).topology.edges.size(), 0u);
}

}  // namespace
}  // namespace reebshape
