// The same input gives the same bits whatever the number of threads and the schedule (issue 12,
// item 9): the capsule hand through field -> Reeb graph -> simplification -> skeleton ->
// segmentation, as the CLI runs them, repeated with 1, 2 and 4 threads; every output compared
// exactly. A race in a parallel loop shows here only when the schedule happens to expose it; the
// ThreadSanitizer run of this test (.ci/run, tests/tsan/) reports it on every run.
#include <gtest/gtest.h>

#include <tbb/global_control.h>
#include <tbb/task_arena.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "reebshape/eval/part_shapes.hpp"
#include "reebshape/fields/feature_points.hpp"
#include "reebshape/fields/geodesic_heat.hpp"
#include "reebshape/fields/laplacian.hpp"
#include "reebshape/segment/segmentation.hpp"
#include "reebshape/skeleton/skeleton.hpp"

namespace reebshape {
namespace {

/// Runs f with at most n threads (an arena of n, allowed even above the core count).
template <class F>
auto with_threads(int n, F&& f) {
  const tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(n));
  tbb::task_arena arena(n);
  return arena.execute(std::forward<F>(f));
}

/// The exact bits of a result, field by field.
class Bytes {
 public:
  template <class T>
  void add(const T& x) {
    if constexpr (std::is_same_v<T, double>) {
      put(std::bit_cast<std::uint64_t>(x));
    } else if constexpr (std::is_enum_v<T> || std::is_integral_v<T>) {
      put(static_cast<std::uint64_t>(x));
    } else if constexpr (std::is_same_v<T, Vec3>) {
      add(x.x), add(x.y), add(x.z);
    } else if constexpr (std::is_same_v<T, std::string>) {
      put(x.size());
      bytes_ += x;
    } else {  // a vector
      put(x.size());
      for (const auto& e : x) add(e);
    }
  }
  const std::string& str() const { return bytes_; }

 private:
  void put(std::uint64_t v) { bytes_.append(reinterpret_cast<const char*>(&v), sizeof v); }
  std::string bytes_;
};

void add_graph(Bytes& b, const ReebGraph& g) {
  for (const ReebNode& n : g.nodes) b.add(n.vertex), b.add(n.value), b.add(n.type);
  for (const ReebArc& a : g.arcs) b.add(a.lower), b.add(a.upper);
  b.add(g.vertex_arc), b.add(g.vertex_node), b.add(g.arc_vertices.offsets), b.add(g.arc_vertices.values);
  b.add(g.face_arc), b.add(g.arc_area), b.add(g.node_component), b.add(g.component_count);
}

/// Every output of one run, by stage (compared stage by stage to say which one differs).
struct Outputs {
  std::string field, graph, skeleton, segmentation;
};

Outputs run_pipeline_on(const Mesh& mesh) {
  Outputs out;
  const Topology topology = compute_topology(mesh);
  const HeatGeodesicSolver heat(mesh, topology);
  const FeaturePoints features = find_feature_points(mesh, topology, heat);
  const ScalarField field = feature_distance_field(topology, heat, features);
  Bytes f;
  f.add(features.vertices), f.add(field.values), f.add(field.rank);
  out.field = f.str();

  const ReebGraph graph = compute_reeb_graph(mesh, topology, field);
  const ReebSimplification simplified = simplify_reeb_graph(graph, field, {.persistence = 0.02});
  Bytes g;
  add_graph(g, graph);
  add_graph(g, simplified.graph);
  g.add(simplified.arc_map), g.add(simplified.removed_branches), g.add(simplified.removed_loops);
  out.graph = g.str();

  const EnhancedSkeleton sk = compute_enhanced_skeleton(mesh, topology, field, graph, &simplified);
  Bytes s;
  for (const SkeletonNode& n : sk.nodes) s.add(n.vertex), s.add(n.value), s.add(n.type), s.add(n.position);
  for (const SkeletonArc& a : sk.arcs) {
    s.add(a.from), s.add(a.to), s.add(a.polyline);
    for (const ContourSample& c : a.samples) {
      s.add(c.f), s.add(c.perimeter), s.add(c.area), s.add(c.centroid), s.add(c.closed), s.add(c.branching);
      s.add(c.polyline), s.add(c.edges);
    }
    for (const ContourMeasures& m : a.measures) {
      s.add(m.perimeter), s.add(m.scaled_perimeter), s.add(m.curvature), s.add(m.enclosed_area);
      s.add(m.swept_area);
    }
  }
  for (const Constriction& c : sk.constrictions) {
    s.add(c.arc), s.add(c.sample), s.add(c.f), s.add(c.g), s.add(c.prominence), s.add(c.perimeter);
    s.add(c.centroid), s.add(c.contour), s.add(c.closed);
  }
  for (const Junction& j : sk.junctions) {
    s.add(j.arc), s.add(j.sample), s.add(j.node), s.add(j.f), s.add(j.perimeter), s.add(j.share);
    s.add(j.centroid), s.add(j.contour), s.add(j.closed);
  }
  for (const Joint& j : sk.joints) {
    s.add(j.position), s.add(j.kind), s.add(j.node), s.add(j.constriction), s.add(j.junction), s.add(j.arc);
    s.add(j.f), s.add(j.contour), s.add(j.closed);
  }
  for (const Bone& bone : sk.bones) s.add(bone.from), s.add(bone.to), s.add(bone.arc), s.add(bone.polyline);
  out.skeleton = s.str();

  const Segmentation seg = segment_mesh(mesh, topology, field, graph, &simplified, sk);
  Bytes l;
  for (const SegmentationLevel& level : seg.levels) l.add(level.face_label), l.add(level.segments);
  for (const Segment& x : seg.segments) {
    l.add(x.level), l.add(x.parent), l.add(x.children), l.add(x.faces), l.add(x.area), l.add(x.component);
    l.add(x.core), l.add(x.constrictions), l.add(x.boundary_length);
  }
  l.add(seg.raw_label), l.add(seg.raw_pieces), l.add(seg.merged_small), l.add(seg.merged_caps);
  l.add(seg.merged_flat), l.add(seg.requested_label), l.add(seg.crease_patches), l.add(seg.notes);
  for (const JunctionCut& j : seg.junctions) {
    l.add(j.arc), l.add(j.sample), l.add(j.f), l.add(j.perimeter), l.add(j.contour), l.add(j.closed);
  }
  out.segmentation = l.str();
  return out;
}

void expect_same(const Outputs& a, const Outputs& b, const std::string& what) {
  EXPECT_TRUE(a.field == b.field) << what << ": the field differs";
  EXPECT_TRUE(a.graph == b.graph) << what << ": the Reeb graph differs";
  EXPECT_TRUE(a.skeleton == b.skeleton) << what << ": the skeleton differs";
  EXPECT_TRUE(a.segmentation == b.segmentation) << what << ": the segmentation differs";
}

// About 15k faces (as `reebshape generate hand --faces 15000`): several blocks in every parallel
// loop (faces by 2048, vertices by 256, contours by 16), nine arcs, ten constrictions.
const Mesh& hand() {
  static const Mesh mesh = make_capsule_hand(0.035 * std::sqrt(46000.0 / 15000));
  return mesh;
}

TEST(Determinism, PipelineIsTheSameAtOneTwoAndFourThreads) {
  const Mesh& mesh = hand();
  const Outputs reference = with_threads(1, [&] { return run_pipeline_on(mesh); });
  // The run exercises what it should: a branched skeleton with constrictions and junctions, several
  // segments.
  ASSERT_GT(reference.skeleton.size(), 100000u);
  for (int repeat = 0; repeat < 3; ++repeat)
    expect_same(reference, with_threads(2, [&] { return run_pipeline_on(mesh); }),
                "2 threads, run " + std::to_string(repeat + 1));
  expect_same(reference, with_threads(4, [&] { return run_pipeline_on(mesh); }), "4 threads");
  expect_same(reference, with_threads(1, [&] { return run_pipeline_on(mesh); }), "1 thread again");
}

TEST(Determinism, PipelineExercisesEveryStage) {
  const Mesh& mesh = hand();
  const Topology topology = compute_topology(mesh);
  const HeatGeodesicSolver heat(mesh, topology);
  const ScalarField field = feature_distance_field(topology, heat, find_feature_points(mesh, topology, heat));
  const ReebGraph graph = compute_reeb_graph(mesh, topology, field);
  const ReebSimplification simplified = simplify_reeb_graph(graph, field, {.persistence = 0.02});
  const EnhancedSkeleton sk = compute_enhanced_skeleton(mesh, topology, field, graph, &simplified);
  const Segmentation seg = segment_mesh(mesh, topology, field, graph, &simplified, sk);
  EXPECT_GE(simplified.graph.arcs.size(), 9u);  // a palm and five digits
  EXPECT_GE(sk.constrictions.size(), 5u);
  EXPECT_GE(sk.junctions.size(), 1u);  // digits joining the palm: their joints are compared too
  EXPECT_GE(seg.levels[3].segments.size(), 6u);
  EXPECT_GT(seg.crease_patches, 1u);
}

// The stiffness, mass and face flags of the cotangent operators (built in parallel, face by face)
// are the serial ones on every run, at 2, 3 and 4 threads: a lost write (as with flags packed in a
// std::vector<bool>) drops a face from the mass and the gradient.
TEST(Determinism, CotanOperatorsAreTheSameOnEveryRun) {
  const LengthTriangulation tri = length_triangulation(hand());
  const CotanOperators serial = with_threads(1, [&] { return assemble_cotan_operators(tri); });
  ASSERT_EQ(serial.face_used.size(), hand().face_count());
  for (int repeat = 0; repeat < 50; ++repeat) {
    const CotanOperators ops = with_threads(2 + repeat % 3, [&] { return assemble_cotan_operators(tri); });
    ASSERT_EQ(ops.face_used, serial.face_used) << "run " << repeat;
    ASSERT_TRUE(ops.mass == serial.mass) << "run " << repeat;
    ASSERT_EQ(ops.stiffness.nonZeros(), serial.stiffness.nonZeros());
    for (Eigen::Index k = 0; k < ops.stiffness.nonZeros(); ++k)
      ASSERT_EQ(std::bit_cast<std::uint64_t>(ops.stiffness.valuePtr()[k]),
                std::bit_cast<std::uint64_t>(serial.stiffness.valuePtr()[k]))
          << "run " << repeat << ", entry " << k;
  }
}

}  // namespace
}  // namespace reebshape
