// The readers of reebshape.reebgraph/1, skeleton/1 and segmentation/1: documents of pipeline runs on
// generated surfaces read back equal to the run's results and written back byte for byte; bad input
// refused with one-line messages naming the file and the JSON path. And the .vtp mesh writer.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include <fmt/format.h>

#include "io_test_util.hpp"
#include "reebshape/io/gzip.hpp"
#include "reebshape/io/json_formats.hpp"
#include "reebshape/io/json_readers.hpp"
#include "reebshape/io/mesh_vtk.hpp"
#include "reebshape/mesh/generators.hpp"
#include "reebshape/pipeline/pipeline.hpp"

namespace reebshape::test {
namespace {

using nlohmann::json;

struct Computed {
  Mesh mesh;
  PipelineParams params;
  PipelineResult result;
};

Computed run(Mesh mesh, FieldSpec field, Stage last, double persistence = 0) {
  Computed r{std::move(mesh), {}, {}};
  r.params.field = std::move(field);
  r.params.simplify.persistence = persistence;
  r.result = run_pipeline(r.mesh, r.params, last);
  return r;
}

FieldSpec height(Vec3 axis) {
  FieldSpec f;
  f.kind = FieldKind::height;
  f.axis = axis;
  return f;
}

MeshSource source(const char* file) {
  MeshSource s;
  s.file = file;
  s.read_seconds = 0.125;
  return s;
}

void expect_same_nodes(const ReebGraphDocument& d, const Mesh& mesh, const ReebGraph& g) {
  ASSERT_EQ(d.nodes.size(), g.nodes.size());
  for (std::size_t i = 0; i < g.nodes.size(); ++i) {
    EXPECT_EQ(d.nodes[i].vertex, g.nodes[i].vertex) << i;
    EXPECT_EQ(d.nodes[i].value, g.nodes[i].value) << i;
    EXPECT_EQ(d.nodes[i].type, g.nodes[i].type) << i;
    EXPECT_EQ(d.nodes[i].position, mesh.positions[g.nodes[i].vertex]) << i;
    EXPECT_EQ(d.nodes[i].component, g.node_component[i]) << i;
  }
  ASSERT_EQ(d.arcs.size(), g.arcs.size());
  for (std::size_t a = 0; a < g.arcs.size(); ++a) {
    EXPECT_EQ(d.arcs[a].from, g.arcs[a].lower) << a;
    EXPECT_EQ(d.arcs[a].to, g.arcs[a].upper) << a;
    EXPECT_EQ(d.arcs[a].vertex_count, g.arc_vertices.row(a).size()) << a;
    EXPECT_EQ(d.arcs[a].area, g.arc_area[a]) << a;
  }
  EXPECT_EQ(d.loops, g.loop_count());
  EXPECT_EQ(d.components, g.component_count);
}

/// Reads the text the writer made and writes it back: the same bytes.
ReebGraphDocument reread_graph(const Computed& r, const MeshSource& src = source("m.off")) {
  const std::string text = json_text(reeb_graph_document(r.mesh, src, r.params, r.result));
  ReebGraphDocument d = parse_reeb_graph_document(text, "g.json");
  EXPECT_EQ(json_text(to_json(d)), text);
  return d;
}

TEST(JsonReaders, ReebGraphOfClosedSurfacesHasGenusLoops) {
  struct Case {
    const char* name;
    Mesh mesh;
    std::int64_t genus;
  };
  const Case cases[] = {{"sphere", make_sphere(2), 0},
                        {"torus", make_torus(24, 12), 1},
                        {"genus 2", make_genus_surface(2, 2), 2},
                        {"capsule", make_capsule(0.5, 6, 24, 12), 0}};
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const Computed r = run(c.mesh, height({0.3, 0.2, 1}), Stage::graph);
    const ReebGraphDocument d = reread_graph(r);
    expect_same_nodes(d, r.mesh, r.result.graph);
    EXPECT_EQ(d.loops, c.genus);
    EXPECT_EQ(d.components, 1u);
    EXPECT_EQ(d.mesh.file, "m.off");
    EXPECT_EQ(d.mesh.vertices, r.mesh.vertex_count());
    EXPECT_EQ(d.mesh.faces, r.mesh.face_count());
    EXPECT_FALSE(d.mesh.repairs);
    EXPECT_EQ(d.field.name, "height");
    EXPECT_EQ(d.field.parameters, json({{"axis", {0.3, 0.2, 1.0}}}));
    ASSERT_TRUE(d.field.range);
    EXPECT_LT(d.field.range->at(0), d.field.range->at(1));
    EXPECT_FALSE(d.field.feature_points);
    EXPECT_FALSE(d.simplification);
    std::size_t minima = 0, maxima = 0;
    for (const auto& n : d.nodes) {
      minima += n.type == ReebNodeType::minimum;
      maxima += n.type == ReebNodeType::maximum;
    }
    EXPECT_EQ(d.critical_points.minima, minima);
    EXPECT_EQ(d.critical_points.maxima, maxima);
    EXPECT_EQ(d.critical_points.boundary, 0u);
    EXPECT_EQ(d.seconds.read, 0.125);
    EXPECT_EQ(d.seconds.total, 0.125 + r.result.seconds.total);
  }
}

TEST(JsonReaders, ReebGraphWithBoundaryComponentsAndRepairs) {
  // A cylinder (two boundary loops) beside a torus: two components, boundary critical points.
  const Mesh m = merge_meshes({make_cylinder(16, 6), translated(make_torus(16, 8), {4, 0, 0})});
  const Computed r = run(m, height({0, 0, 1}), Stage::graph);
  RepairReport repairs;
  repairs.welded_vertices = 3;
  repairs.flipped_faces = 1;
  MeshSource src = source("two.obj");
  src.repairs = &repairs;
  const ReebGraphDocument d = reread_graph(r, src);
  expect_same_nodes(d, r.mesh, r.result.graph);
  EXPECT_EQ(d.components, 2u);
  EXPECT_EQ(d.loops, 1);  // the torus's; the cylinder's graph is a tree
  EXPECT_GT(d.critical_points.boundary, 0u);
  ASSERT_TRUE(d.mesh.repairs);
  EXPECT_EQ(d.mesh.repairs->welded_vertices, 3u);
  EXPECT_EQ(d.mesh.repairs->flipped_faces, 1u);
}

TEST(JsonReaders, ReebGraphSimplifiedFeaturesField) {
  const Computed r = run(make_necked_capsule(0.5, 6, 2.4, 0.3, 0.4, 40, 16), FieldSpec{}, Stage::graph, 0.02);
  ASSERT_TRUE(r.result.simplified);
  const ReebGraphDocument d = reread_graph(r);
  expect_same_nodes(d, r.mesh, r.result.final_graph());
  ASSERT_TRUE(d.simplification);
  EXPECT_EQ(d.simplification->parameters.persistence, 0.02);
  EXPECT_EQ(d.simplification->nodes_before, r.result.graph.nodes.size());
  EXPECT_EQ(d.simplification->arcs_before, r.result.graph.arcs.size());
  EXPECT_EQ(d.simplification->removed_branches, r.result.simplified->removed_branches);
  EXPECT_EQ(d.field.name, "features");
  ASSERT_TRUE(d.field.feature_points);
  EXPECT_EQ(*d.field.feature_points, r.result.field.feature_vertices);
  const FeaturePointParams& fp = r.params.field.features;
  EXPECT_EQ(d.field.parameters, json({{"neighbourhood", fp.neighbourhood},
                                      {"tolerance", fp.tolerance},
                                      {"merge", fp.merge_radius},
                                      {"refine", fp.refine},
                                      {"time_step", r.params.field.heat.time_step_factor},
                                      {"intrinsic_delaunay", r.params.field.heat.intrinsic_delaunay}}));
  EXPECT_EQ(d.loops, 0);
}

TEST(JsonReaders, InfiniteValuesAreNullAndReadBackAsInfinity) {
  // Geodesic distance from a vertex of the sphere: the torus beside it is never reached.
  const Mesh m = merge_meshes({make_sphere(1), translated(make_torus(12, 6), {4, 0, 0})});
  FieldSpec f;
  f.kind = FieldKind::dijkstra;
  f.sources = {0};
  const Computed r = run(m, f, Stage::skeleton);
  const std::string text = json_text(reeb_graph_document(r.mesh, source("m.off"), r.params, r.result));
  EXPECT_NE(text.find("\"value\": null"), std::string::npos);
  const ReebGraphDocument d = parse_reeb_graph_document(text, "g.json");
  expect_same_nodes(d, r.mesh, r.result.final_graph());
  std::size_t infinite = 0;
  for (const auto& n : d.nodes) infinite += std::isinf(n.value) && n.value > 0;
  EXPECT_GT(infinite, 0u);
  ASSERT_TRUE(d.field.range);  // of the finite values
  EXPECT_TRUE(std::isfinite(d.field.range->at(1)));
  EXPECT_EQ(json_text(to_json(d)), text);

  const std::string sk_text = json_text(skeleton_document(r.mesh, source("m.off"), r.params, r.result));
  EXPECT_EQ(json_text(to_json(parse_skeleton_document(sk_text, "s.json"))), sk_text);
}

TEST(JsonReaders, FieldWithoutFiniteValueHasNullRange) {
  FieldInfo info;
  info.name = "given";
  ReebGraphDocument d;
  d.field = info;
  const std::string text = json_text(to_json(d));
  EXPECT_NE(text.find("\"range\": null"), std::string::npos);
  const ReebGraphDocument back = parse_reeb_graph_document(text, "g.json");
  EXPECT_FALSE(back.field.range);
  EXPECT_EQ(json_text(to_json(back)), text);
}

/// The document's joints and junctions are the skeleton's, every field.
void expect_same_joints(const SkeletonDocument& d, const EnhancedSkeleton& sk) {
  ASSERT_EQ(d.junctions.size(), sk.junctions.size());
  for (std::size_t c = 0; c < sk.junctions.size(); ++c) {
    const Junction& k = sk.junctions[c];
    EXPECT_EQ(d.junctions[c].arc, k.arc) << c;
    EXPECT_EQ(d.junctions[c].node, k.node) << c;
    EXPECT_EQ(d.junctions[c].f, k.f) << c;
    EXPECT_EQ(d.junctions[c].perimeter, k.perimeter) << c;
    EXPECT_EQ(d.junctions[c].share, k.share) << c;
    EXPECT_EQ(d.junctions[c].centroid, k.centroid) << c;
    EXPECT_EQ(d.junctions[c].closed, k.closed) << c;
    EXPECT_EQ(d.junctions[c].contour, k.contour) << c;
  }
  ASSERT_EQ(d.joints.size(), sk.joints.size());
  for (std::size_t j = 0; j < sk.joints.size(); ++j) {
    const Joint& joint = sk.joints[j];
    EXPECT_EQ(d.joints[j].kind, joint.kind) << j;
    EXPECT_EQ(d.joints[j].position, joint.position) << j;
    EXPECT_EQ(d.joints[j].f, joint.f) << j;
    EXPECT_EQ(d.joints[j].node.value_or(kInvalid), joint.node) << j;
    EXPECT_EQ(d.joints[j].constriction.value_or(kInvalid), joint.constriction) << j;
    EXPECT_EQ(d.joints[j].junction.value_or(kInvalid), joint.junction) << j;
    EXPECT_EQ(d.joints[j].arc.value_or(kInvalid), joint.arc) << j;
    EXPECT_EQ(d.joints[j].contour, joint.contour) << j;
    EXPECT_EQ(d.joints[j].closed, joint.closed) << j;
  }
}

TEST(JsonReaders, SkeletonOfNeckedCapsule) {
  const Computed r =
      run(make_necked_capsule(0.5, 6, 2.4, 0.3, 0.4, 60, 20), FieldSpec{}, Stage::skeleton, 0.02);
  const EnhancedSkeleton& sk = *r.result.skeleton;
  json doc = skeleton_document(r.mesh, source("capsule.off"), r.params, r.result);
  doc["inside"] = {{"points", 40}, {"inside", 39}};  // as `skeleton --check-inside` adds
  const std::string text = json_text(doc);
  const SkeletonDocument d = parse_skeleton_document(text, "s.json");
  EXPECT_EQ(json_text(to_json(d)), text);

  EXPECT_GE(sk.constrictions.size(), 1u);  // the neck
  ASSERT_EQ(d.constrictions.size(), sk.constrictions.size());
  for (std::size_t c = 0; c < sk.constrictions.size(); ++c) {
    EXPECT_EQ(d.constrictions[c].arc, sk.constrictions[c].arc);
    EXPECT_EQ(d.constrictions[c].f, sk.constrictions[c].f);
    EXPECT_EQ(d.constrictions[c].perimeter, sk.constrictions[c].perimeter);
    EXPECT_EQ(d.constrictions[c].contour, sk.constrictions[c].contour);
    EXPECT_NEAR(d.constrictions[c].centroid.z, 2.4, 0.5);
  }
  ASSERT_EQ(d.nodes.size(), sk.nodes.size());
  for (std::size_t i = 0; i < sk.nodes.size(); ++i) {
    EXPECT_EQ(d.nodes[i].type, sk.nodes[i].type);
    EXPECT_EQ(d.nodes[i].vertex, sk.nodes[i].vertex);
    EXPECT_EQ(d.nodes[i].position, sk.nodes[i].position);
  }
  ASSERT_EQ(d.arcs.size(), sk.arcs.size());
  for (std::size_t a = 0; a < sk.arcs.size(); ++a) {
    EXPECT_EQ(d.arcs[a].from, sk.arcs[a].from);
    EXPECT_EQ(d.arcs[a].polyline, sk.arcs[a].polyline);
    ASSERT_EQ(d.arcs[a].samples.size(), sk.arcs[a].samples.size());
    for (std::size_t i = 0; i < sk.arcs[a].samples.size(); ++i) {
      EXPECT_EQ(d.arcs[a].samples[i].f, sk.arcs[a].samples[i].f);
      EXPECT_EQ(d.arcs[a].samples[i].g.perimeter, sk.arcs[a].measures[i].perimeter);
      EXPECT_EQ(d.arcs[a].samples[i].g.curvature, sk.arcs[a].measures[i].curvature);
      EXPECT_EQ(d.arcs[a].samples[i].closed, sk.arcs[a].samples[i].closed);
    }
  }
  expect_same_joints(d, sk);
  ASSERT_EQ(d.bones.size(), sk.bones.size());
  // Each constriction or junction joint splits its arc's bone in two.
  EXPECT_EQ(d.bones.size(), d.arcs.size() + d.constrictions.size() + d.junctions.size());
  EXPECT_EQ(d.parameters.constriction_measure, MeasureKind::curvature);
  EXPECT_EQ(d.parameters.constrictions.min_prominence, r.params.skeleton.constrictions.min_prominence);
  EXPECT_EQ(d.loops, 0);
  ASSERT_TRUE(d.inside);
  EXPECT_EQ(d.inside->inside, 39u);
  ASSERT_TRUE(d.simplification);
}

TEST(JsonReaders, SkeletonJunctionsAndJointKinds) {
  // A genus-2 surface along a tilted height, junctions looked for on every branch of its saddles
  // (a format test: not how many the defaults find, but that whatever is found comes back).
  Computed r{make_genus_surface(2, 12), {}, {}};
  r.params.field = height({0.3, 0.2, 1});
  r.params.simplify.persistence = 0;
  r.params.skeleton.junctions = {
      .enabled = true, .splits = true, .max_share = 1, .core_share = 1, .offset = 0, .max_widening = 1e9, .min_length = 0};
  r.result = run_pipeline(r.mesh, r.params, Stage::skeleton);
  const EnhancedSkeleton& sk = *r.result.skeleton;
  ASSERT_GE(sk.junctions.size(), 1u);
  const std::string text = json_text(skeleton_document(r.mesh, source("g2.off"), r.params, r.result));
  const SkeletonDocument d = parse_skeleton_document(text, "s.json");
  EXPECT_EQ(json_text(to_json(d)), text);
  expect_same_joints(d, sk);
  std::size_t roots = 0;
  for (const SkeletonDocument::Joint& j : d.joints) roots += j.kind == JointKind::root;
  EXPECT_EQ(roots, 1u);                                   // one graph component
  const SkeletonDocument::Joint& last = d.joints.back();  // an articulation: joints past the nodes
  ASSERT_TRUE(last.arc);
  EXPECT_FALSE(last.contour.empty());
  EXPECT_TRUE(d.parameters.junctions.enabled);
  EXPECT_EQ(d.parameters.junctions.max_share, r.params.skeleton.junctions.max_share);
  EXPECT_EQ(d.parameters.junctions.offset, r.params.skeleton.junctions.offset);
  EXPECT_EQ(d.parameters.junctions.splits, r.params.skeleton.junctions.splits);
  EXPECT_EQ(d.parameters.junctions.core_share, 1.0);
  EXPECT_EQ(d.parameters.junctions.max_widening, 1e9);
  EXPECT_EQ(d.parameters.junctions.min_length, 0.0);
}

TEST(JsonReaders, SkeletonJunctionFlareParameters) {
  // core_share, max_widening and min_length at values of their own come back from both documents.
  Computed r{make_necked_capsule(0.5, 6, 2.4, 0.3, 0.4, 60, 20), {}, {}};
  r.params.simplify.persistence = 0.02;
  JunctionParams& j = r.params.skeleton.junctions;
  j.core_share = 0.45, j.max_widening = 3.5, j.min_length = 0.75;
  r.result = run_pipeline(r.mesh, r.params, Stage::skeleton);
  const std::string text = json_text(skeleton_document(r.mesh, source("capsule.off"), r.params, r.result));
  const SkeletonDocument d = parse_skeleton_document(text, "s.json");
  EXPECT_EQ(json_text(to_json(d)), text);
  EXPECT_EQ(d.parameters.junctions.core_share, 0.45);
  EXPECT_EQ(d.parameters.junctions.max_widening, 3.5);
  EXPECT_EQ(d.parameters.junctions.min_length, 0.75);

  r.result = run_pipeline(r.mesh, r.params, Stage::segmentation);
  const SegmentationDocument s = segmentation_document_from_json(
      segmentation_document(r.mesh, source("capsule.off"), r.params, r.result), "h.json");
  EXPECT_EQ(s.skeleton.junctions.core_share, 0.45);
  EXPECT_EQ(s.skeleton.junctions.max_widening, 3.5);
  EXPECT_EQ(s.skeleton.junctions.min_length, 0.75);

  // Written with junctions but before these three keys: the library's defaults (no finite
  // widening reproduces that run's missing flare test), the other junction keys as written.
  json between = json::parse(text);
  for (const char* key : {"junction_core_share", "junction_widening", "junction_min_length"})
    between["parameters"].erase(key);
  const SkeletonDocument b = skeleton_document_from_json(between, "between.json");
  const JunctionParams defaults;
  EXPECT_TRUE(b.parameters.junctions.enabled);
  EXPECT_EQ(b.parameters.junctions.max_share, defaults.max_share);
  EXPECT_EQ(b.parameters.junctions.core_share, defaults.core_share);
  EXPECT_EQ(b.parameters.junctions.max_widening, defaults.max_widening);
  EXPECT_EQ(b.parameters.junctions.min_length, defaults.min_length);
}

TEST(JsonReaders, SkeletonConstrictionParametersAndFineScale) {
  // Every constriction parameter at a value of its own, the second curvature scale on, and a
  // constriction marked fine (a format test: whether the capsule has one at that scale is not).
  Computed r{make_necked_capsule(0.5, 6, 2.4, 0.3, 0.4, 60, 20), {}, {}};
  r.params.simplify.persistence = 0.02;
  SkeletonParams& p = r.params.skeleton;
  p.constrictions.min_rise = 0.0015;
  p.constrictions.taper_prominence = 0.07;
  p.constrictions.perimeter_tolerance = 0.3;
  p.fine_curvature_radius = 0.5;
  r.result = run_pipeline(r.mesh, r.params, Stage::skeleton);
  ASSERT_GE(r.result.skeleton->constrictions.size(), 1u);
  r.result.skeleton->constrictions.back().fine = true;
  r.result.skeleton->constrictions.back().neck = !r.result.skeleton->constrictions.back().neck;
  const std::string text = json_text(skeleton_document(r.mesh, source("capsule.off"), r.params, r.result));
  const SkeletonDocument d = parse_skeleton_document(text, "s.json");
  EXPECT_EQ(json_text(to_json(d)), text);
  EXPECT_EQ(d.parameters.constrictions.min_rise, 0.0015);
  EXPECT_EQ(d.parameters.constrictions.taper_prominence, 0.07);
  EXPECT_EQ(d.parameters.constrictions.perimeter_tolerance, 0.3);
  EXPECT_EQ(d.parameters.fine_curvature_radius, 0.5);
  const auto& sk = r.result.skeleton->constrictions;
  ASSERT_EQ(d.constrictions.size(), sk.size());
  for (std::size_t c = 0; c < sk.size(); ++c) {
    EXPECT_EQ(d.constrictions[c].fine, sk[c].fine) << c;
    EXPECT_EQ(d.constrictions[c].neck, sk[c].neck) << c;
  }
  EXPECT_TRUE(d.constrictions.back().fine);

  // The segmentation document's skeleton parameters likewise.
  r.result = run_pipeline(r.mesh, r.params, Stage::segmentation);
  const SegmentationDocument s = segmentation_document_from_json(
      segmentation_document(r.mesh, source("capsule.off"), r.params, r.result), "h.json");
  EXPECT_EQ(s.skeleton.constrictions.min_rise, 0.0015);
  EXPECT_EQ(s.skeleton.constrictions.taper_prominence, 0.07);
  EXPECT_EQ(s.skeleton.fine_curvature_radius, 0.5);
}

/// `doc` as a skeleton/1 writer before min_rise, taper_prominence, the fine curvature scale and
/// the constrictions' `fine` and `neck` wrote it.
json without_constriction_keys(json doc) {
  for (json& k : doc["constrictions"]) k.erase("fine"), k.erase("neck");
  for (const char* key : {"min_rise", "taper_prominence", "fine_curvature_radius"})
    doc["parameters"].erase(key);
  return doc;
}

/// `doc` as a skeleton/1 writer before limb junctions and joint kinds wrote it.
json without_junction_keys(json doc) {
  for (json& joint : doc["joints"])
    for (const char* key : {"kind", "f", "arc", "contour", "closed", "junction"}) joint.erase(key);
  doc.erase("junctions");
  for (const char* key : {"junctions", "junction_splits", "junction_share", "junction_offset",
                          "junction_core_share", "junction_widening", "junction_min_length"})
    doc["parameters"].erase(key);
  return doc;
}

TEST(JsonReaders, SkeletonWrittenBeforeJunctionsReadsAsNow) {
  // A run without junctions is what an older writer saw: its document read without the new keys
  // gives the same document, the joint kinds (the root too), f, arcs and contours found again.
  Computed r{make_necked_capsule(0.5, 6, 2.4, 0.3, 0.4, 60, 20), {}, {}};
  r.params.simplify.persistence = 0.02;
  r.params.skeleton.junctions.enabled = false;
  r.result = run_pipeline(r.mesh, r.params, Stage::skeleton);
  ASSERT_GE(r.result.skeleton->constrictions.size(), 1u);
  const json doc = skeleton_document(r.mesh, source("capsule.off"), r.params, r.result);
  const json old = without_constriction_keys(without_junction_keys(doc));
  ASSERT_FALSE(old["joints"][0].contains("kind"));
  const SkeletonDocument d = skeleton_document_from_json(old, "old.json");
  // This run had the library's defaults, which the missing constriction and junction keys read
  // as; a constriction without `neck` reads as none.
  json expected = doc;
  for (json& k : expected["constrictions"]) k["neck"] = false;
  EXPECT_EQ(json_text(to_json(d)), json_text(expected));
  expect_same_joints(d, *r.result.skeleton);
  EXPECT_FALSE(d.parameters.junctions.enabled);
  const SkeletonParams defaults;
  EXPECT_EQ(d.parameters.constrictions.min_rise, defaults.constrictions.min_rise);
  EXPECT_EQ(d.parameters.constrictions.taper_prominence, defaults.constrictions.taper_prominence);
  EXPECT_EQ(d.parameters.fine_curvature_radius, defaults.fine_curvature_radius);
  for (const SkeletonDocument::Constriction& k : d.constrictions) EXPECT_FALSE(k.fine || k.neck);
  EXPECT_EQ(d.parameters.junctions.core_share, defaults.junctions.core_share);
  EXPECT_EQ(d.parameters.junctions.max_widening, defaults.junctions.max_widening);
  EXPECT_EQ(d.parameters.junctions.min_length, defaults.junctions.min_length);

  // The segmentation document's skeleton parameters likewise.
  r.result = run_pipeline(r.mesh, r.params, Stage::segmentation);
  json seg = segmentation_document(r.mesh, source("capsule.off"), r.params, r.result);
  for (const char* key :
       {"junctions", "junction_splits", "junction_share", "junction_offset", "min_rise", "taper_prominence",
        "fine_curvature_radius", "junction_core_share", "junction_widening", "junction_min_length"})
    seg["skeleton"].erase(key);
  const SegmentationDocument s = segmentation_document_from_json(seg, "old.json");
  EXPECT_FALSE(s.skeleton.junctions.enabled);
  EXPECT_EQ(s.skeleton.constrictions.min_rise, defaults.constrictions.min_rise);
  EXPECT_EQ(s.skeleton.constrictions.taper_prominence, defaults.constrictions.taper_prominence);
  EXPECT_EQ(s.skeleton.fine_curvature_radius, defaults.fine_curvature_radius);
  EXPECT_EQ(s.skeleton.junctions.core_share, defaults.junctions.core_share);
  EXPECT_EQ(s.skeleton.junctions.max_widening, defaults.junctions.max_widening);
  EXPECT_EQ(s.skeleton.junctions.min_length, defaults.junctions.min_length);
}

TEST(JsonReaders, SegmentationHierarchy) {
  for (const int k : {0, 2}) {
    SCOPED_TRACE(k);
    Computed r{make_necked_capsule(0.5, 6, 2.4, 0.3, 0.4, 60, 20), {}, {}};
    r.params.segmentation.segments = k;
    r.result = run_pipeline(r.mesh, r.params, Stage::segmentation);
    const Segmentation& s = *r.result.segmentation;
    const std::string text =
        json_text(segmentation_document(r.mesh, source("capsule.off"), r.params, r.result));
    const SegmentationDocument d = parse_segmentation_document(text, "h.json");
    EXPECT_EQ(json_text(to_json(d)), text);

    EXPECT_EQ(d.mesh_faces, r.mesh.face_count());
    EXPECT_EQ(d.constrictions, r.result.skeleton->constrictions.size());
    ASSERT_EQ(d.levels.size(), s.levels.size());
    for (std::size_t l = 0; l < s.levels.size(); ++l) EXPECT_EQ(d.levels[l].segments, s.levels[l].segments);
    ASSERT_EQ(d.segments.size(), s.segments.size());
    std::size_t faces_level0 = 0;
    for (std::size_t i = 0; i < s.segments.size(); ++i) {
      EXPECT_EQ(d.segments[i].level, s.segments[i].level);
      EXPECT_EQ(d.segments[i].parent, s.segments[i].parent);
      EXPECT_EQ(d.segments[i].children, s.segments[i].children);
      EXPECT_EQ(d.segments[i].faces, s.segments[i].faces);
      EXPECT_EQ(d.segments[i].core, s.segments[i].core);
      EXPECT_EQ(d.segments[i].bounding_constrictions.size(), s.segments[i].constrictions.size());
      if (d.segments[i].level == 0) faces_level0 += d.segments[i].faces;
    }
    EXPECT_EQ(faces_level0, r.mesh.face_count());
    EXPECT_GE(d.levels.back().segments.size(), 2u);  // cut at the neck
    EXPECT_EQ(d.junction_cuts.size(), s.junctions.size());
    EXPECT_EQ(d.notes, s.notes);
    EXPECT_EQ(d.parameters.segments, k);
    EXPECT_EQ(d.requested_segments.has_value(), k > 0);
    if (k > 0) EXPECT_EQ(*d.requested_segments, 2u);
  }
}

TEST(JsonReaders, ReadsFilesAndGzip) {
  TempDir dir;
  const Computed r = run(make_torus(12, 6), height({0, 0, 1}), Stage::graph);
  const std::string text = json_text(reeb_graph_document(r.mesh, source("t.off"), r.params, r.result));
  write_file(dir / "g.json", text);
  write_file(dir / "g.json.gz", gzip(text));
  EXPECT_EQ(json_text(to_json(read_reeb_graph_document(dir / "g.json"))), text);
  EXPECT_EQ(json_text(to_json(read_reeb_graph_document(dir / "g.json.gz"))), text);
  expect_input_error([&] { read_reeb_graph_document(dir / "missing.json"); }, {"missing.json"});
  expect_input_error([&] { read_skeleton_document(dir / "g.json"); },
                     {"g.json: format: \"reebshape.reebgraph/1\", expected \"reebshape.skeleton/1\""});
}

// ---- bad input ----

json graph_json_of_torus() {
  const Computed r = run(make_torus(12, 6), height({0, 0, 1}), Stage::graph);
  return reeb_graph_document(r.mesh, source("t.off"), r.params, r.result);
}

void expect_graph_error(const json& doc, std::initializer_list<std::string_view> parts) {
  expect_input_error([&] { reeb_graph_document_from_json(doc, "g.json"); }, parts);
}

TEST(JsonReadersErrors, NotJsonNamesTheByte) {
  expect_input_error(
      [] { parse_reeb_graph_document("{\"format\": nul}", "g.json"); },
      {"g.json: byte 14: not JSON (line 1, column 15): syntax error while parsing value - invalid literal"});
  expect_input_error(
      [] { parse_reeb_graph_document("{\"format\": \"x\",\n  \"nodes\": [1, 2,]}", "g.json"); },
      {"g.json: byte 33: not JSON (line 2, column 18): syntax error while parsing value - unexpected ']'"});
  expect_input_error([] { parse_skeleton_document("", "s.json"); }, {"s.json: byte 0: not JSON"});
  expect_input_error([] { parse_segmentation_document("[1, 2]", "h.json"); },
                     {"h.json: expected an object, got array"});
}

TEST(JsonReadersErrors, FormatNameAndVersion) {
  json doc = graph_json_of_torus();
  doc["format"] = "reebshape.reebgraph/2";
  expect_graph_error(doc, {"g.json: format: \"reebshape.reebgraph/2\": this reader reads version 1 only"});
  doc["format"] = "something/1";
  expect_graph_error(doc, {"g.json: format: \"something/1\", expected \"reebshape.reebgraph/1\""});
  doc["format"] = 1;
  expect_graph_error(doc, {"g.json: format: expected a string, got the integer 1"});
  doc.erase("format");
  expect_graph_error(doc, {"g.json: missing key \"format\""});
}

TEST(JsonReadersErrors, MissingKeysAndWrongTypes) {
  const json good = graph_json_of_torus();
  json doc = good;
  doc["arcs"][3].erase("from");
  expect_graph_error(doc, {"g.json: arcs[3]: missing key \"from\""});
  doc = good;
  doc["nodes"][2]["value"] = "high";
  expect_graph_error(doc, {"g.json: nodes[2].value: expected a number, got the string \"high\""});
  doc = good;
  doc["nodes"][1]["position"] = {1, 2};
  expect_graph_error(doc, {"g.json: nodes[1].position: expected [x, y, z], got [1,2]"});
  doc = good;
  doc["arcs"][0]["vertex_count"] = -4;
  expect_graph_error(doc, {"g.json: arcs[0].vertex_count: expected a non-negative integer, got -4"});
  doc = good;
  doc["arcs"][0]["vertex_count"] = 2.5;
  expect_graph_error(doc,
                     {"g.json: arcs[0].vertex_count: expected a non-negative integer, got the number 2.5"});
  doc = good;
  doc["mesh"]["repairs"] = json::object();
  expect_graph_error(doc, {"g.json: mesh.repairs: missing key \"welded_vertices\""});
  doc = good;
  doc["nodes"] = json::object();
  expect_graph_error(doc, {"g.json: nodes: expected an array, got object"});
  doc = good;
  doc["nodes"][0]["type"] = "peak";
  expect_graph_error(doc, {"g.json: nodes[0].type: unknown node type \"peak\""});
  doc = good;
  doc["field"]["range"] = {3};
  expect_graph_error(doc, {"g.json: field.range: expected null or [lo, hi]"});
  doc = good;
  doc["simplification"] = {{"parameters", {{"persistence", 0.1}, {"min_area", 0}}}};
  expect_graph_error(doc, {"g.json: simplification.parameters: missing key \"simplify_loops\""});
}

TEST(JsonReadersErrors, ReferencesOutOfRange) {
  const json good = graph_json_of_torus();
  const std::size_t nodes = good["nodes"].size();
  json doc = good;
  doc["arcs"][3]["from"] = 17;
  expect_graph_error(doc, {fmt::format("g.json: arcs[3].from: node 17 out of range ({} nodes)", nodes)});
  doc = good;
  doc["nodes"][0]["vertex"] = good["mesh"]["vertices"];
  expect_graph_error(doc, {"g.json: nodes[0].vertex: vertex 72 out of range (72 vertices)"});
  doc = good;
  doc["nodes"][1]["id"] = 0;
  expect_graph_error(doc, {"g.json: nodes[1].id: expected 1 (ids are indices), got 0"});
  doc = good;
  doc["loops"] = 2;
  expect_graph_error(doc, {fmt::format("g.json: loops: 2, but arcs - nodes + components = {} - {} + 1 = 1",
                                       good["arcs"].size(), nodes)});
}

TEST(JsonReadersErrors, SkeletonAndSegmentationReferences) {
  const Computed r =
      run(make_necked_capsule(0.5, 6, 2.4, 0.3, 0.4, 40, 16), FieldSpec{}, Stage::segmentation, 0.02);
  const json sk = skeleton_document(r.mesh, source("c.off"), r.params, r.result);
  ASSERT_GE(sk["bones"].size(), 1u);
  ASSERT_GE(sk["constrictions"].size(), 1u);
  json doc = sk;
  doc["bones"][0]["to"] = 99;
  expect_input_error(
      [&] { skeleton_document_from_json(doc, "s.json"); },
      {fmt::format("s.json: bones[0].to: joint 99 out of range ({} joints)", sk["joints"].size())});
  doc = sk;
  doc["constrictions"][0]["arc"] = sk["arcs"].size();
  expect_input_error([&] { skeleton_document_from_json(doc, "s.json"); },
                     {"s.json: constrictions[0].arc: arc", "out of range"});
  doc = sk;
  doc["arcs"][0]["samples"][1]["g"].erase("swept_area");
  expect_input_error([&] { skeleton_document_from_json(doc, "s.json"); },
                     {"s.json: arcs[0].samples[1].g: missing key \"swept_area\""});
  doc = sk;
  doc["measure"] = "area";
  expect_input_error([&] { skeleton_document_from_json(doc, "s.json"); },
                     {"s.json: measure: \"area\", but parameters.measure is \"curvature\""});
  doc = sk;
  doc["parameters"]["measure"] = "girth";
  expect_input_error([&] { skeleton_document_from_json(doc, "s.json"); },
                     {"s.json: parameters.measure: unknown measure \"girth\""});
  doc = sk;
  doc["parameters"].erase("junction_share");
  expect_input_error([&] { skeleton_document_from_json(doc, "s.json"); },
                     {"s.json: parameters: missing key \"junction_share\""});
  doc = sk;  // the three constriction keys come together
  doc["parameters"].erase("taper_prominence");
  expect_input_error([&] { skeleton_document_from_json(doc, "s.json"); },
                     {"s.json: parameters: missing key \"taper_prominence\""});
  doc = sk;
  doc["parameters"].erase("min_rise");
  expect_input_error([&] { skeleton_document_from_json(doc, "s.json"); },
                     {"s.json: parameters: missing key \"min_rise\""});
  doc = sk;
  doc["parameters"]["fine_curvature_radius"] = "half";
  expect_input_error(
      [&] { skeleton_document_from_json(doc, "s.json"); },
      {"s.json: parameters.fine_curvature_radius: expected a number, got the string \"half\""});
  doc = sk;  // the three junction flare keys come together
  doc["parameters"].erase("junction_widening");
  expect_input_error([&] { skeleton_document_from_json(doc, "s.json"); },
                     {"s.json: parameters: missing key \"junction_widening\""});
  doc = sk;
  doc["parameters"].erase("junction_core_share");
  expect_input_error([&] { skeleton_document_from_json(doc, "s.json"); },
                     {"s.json: parameters: missing key \"junction_core_share\""});
  doc = sk;
  doc["parameters"]["junction_min_length"] = "long";
  expect_input_error([&] { skeleton_document_from_json(doc, "s.json"); },
                     {"s.json: parameters.junction_min_length: expected a number, got the string \"long\""});
  doc = sk;
  doc["constrictions"][0]["neck"] = 0;
  expect_input_error([&] { skeleton_document_from_json(doc, "s.json"); },
                     {"s.json: constrictions[0].neck: expected true or false, got the integer 0"});
  doc = sk;
  doc["constrictions"][0]["fine"] = 1;
  expect_input_error([&] { skeleton_document_from_json(doc, "s.json"); },
                     {"s.json: constrictions[0].fine: expected true or false, got the integer 1"});
  doc = sk;
  doc["joints"][0]["kind"] = "knuckle";
  expect_input_error(
      [&] { skeleton_document_from_json(doc, "s.json"); },
      {"s.json: joints[0].kind: unknown joint kind \"knuckle\" (node, root, constriction or junction)"});
  doc = sk;
  doc["joints"][0].erase("f");
  expect_input_error([&] { skeleton_document_from_json(doc, "s.json"); },
                     {"s.json: joints[0]: missing key \"f\""});
  std::size_t articulation = 0;  // a constriction's joint
  while (articulation < sk["joints"].size() && sk["joints"][articulation]["kind"] != "constriction")
    ++articulation;
  ASSERT_LT(articulation, sk["joints"].size());
  doc = sk;
  doc["joints"][articulation].erase("constriction");
  expect_input_error(
      [&] { skeleton_document_from_json(doc, "s.json"); },
      {fmt::format("s.json: joints[{}]: missing key \"constriction\" (a constriction joint)", articulation)});
  doc = sk;
  doc["joints"][articulation].erase("contour");
  expect_input_error([&] { skeleton_document_from_json(doc, "s.json"); },
                     {fmt::format("s.json: joints[{}]: missing key \"contour\"", articulation)});
  doc = sk;
  doc["joints"][0]["junction"] = sk["junctions"].size();
  expect_input_error([&] { skeleton_document_from_json(doc, "s.json"); },
                     {"s.json: joints[0].junction: junction", "out of range"});
  doc = without_junction_keys(sk);
  doc["joints"][0].erase("node");
  expect_input_error([&] { skeleton_document_from_json(doc, "s.json"); },
                     {"s.json: joints[0]: missing key \"kind\""});

  const json seg = segmentation_document(r.mesh, source("c.off"), r.params, r.result);
  const std::size_t segments = seg["segments"].size();
  doc = seg;
  doc["segments"][1]["parent"] = segments;
  expect_input_error([&] { segmentation_document_from_json(doc, "h.json"); },
                     {fmt::format("h.json: segments[1].parent: segment {} out of range", segments)});
  doc = seg;
  doc["levels"][0]["segments"][0] = -1;
  expect_input_error([&] { segmentation_document_from_json(doc, "h.json"); },
                     {"h.json: levels[0].segments[0]: expected a non-negative integer, got -1"});
  doc = seg;
  doc["segments"][0]["label"] = 5;
  expect_input_error([&] { segmentation_document_from_json(doc, "h.json"); },
                     {"h.json: segments[0].label: segment 0 is not at position 5 of levels[0].segments"});
  doc = seg;
  doc["notes"] = {1};
  expect_input_error([&] { segmentation_document_from_json(doc, "h.json"); },
                     {"h.json: notes[0]: expected a string"});
}

// ---- the mesh as VTK XML PolyData ----

TEST(MeshVtp, PointsCellsAndArrays) {
  Mesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0.5}};
  m.triangles = {{0, 1, 2}, {1, 3, 2}};
  VtkMeshData data;
  data.point_scalars.push_back({"f", {0, 0.5, std::numeric_limits<double>::infinity(), -1.25}});
  data.point_labels.push_back({"arc", {-1, 0, 0, 1}});
  data.cell_labels.push_back({"a<b>&\"c\"", {3, -1}});
  const std::string s = encode_mesh_vtp(m, data);
  EXPECT_EQ(s.rfind("<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\"", 0), 0u);
  EXPECT_NE(s.find("NumberOfPoints=\"4\""), std::string::npos);
  EXPECT_NE(s.find("NumberOfPolys=\"2\""), std::string::npos);
  EXPECT_NE(s.find("<PointData Scalars=\"f\">"), std::string::npos);
  EXPECT_NE(s.find("0 0.5 1.7976931348623157e+308 -1.25\n"), std::string::npos) << s;
  EXPECT_NE(s.find("Name=\"a&lt;b&gt;&amp;&quot;c&quot;\""), std::string::npos);
  EXPECT_NE(s.find("          0 1 2\n          1 3 2\n"), std::string::npos);
  EXPECT_NE(s.find("          3 6\n"), std::string::npos);  // offsets
  EXPECT_EQ(s.find("<CellData Scalars=\"f\""), std::string::npos);

  data.cell_labels[0].values.push_back(0);
  try {
    encode_mesh_vtp(m, data);
    ADD_FAILURE() << "no throw";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("has 3 values for 2 triangles"), std::string::npos) << e.what();
  }
}

TEST(MeshVtp, IdLabels) {
  EXPECT_EQ(id_labels({0, kInvalid, 7}), (std::vector<std::int32_t>{0, -1, 7}));
}

}  // namespace
}  // namespace reebshape::test
