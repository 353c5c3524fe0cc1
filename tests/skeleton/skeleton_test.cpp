// The enhanced skeleton on shapes of known geometry: necks where the radius dips, none on plain
// capsules and cones, every finger joint of a hand of capsules; invariance; exact perimeters.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "reebshape/fields/feature_points.hpp"
#include "reebshape/fields/geodesic_heat.hpp"
#include "reebshape/fields/height.hpp"
#include "reebshape/mesh/analysis.hpp"
#include "reebshape/eval/part_shapes.hpp"
#include "reebshape/mesh/generators.hpp"
#include "reebshape/skeleton/skeleton.hpp"
#include "support/skeleton_checks.hpp"

namespace reebshape {
namespace {

struct Result {
  ReebGraph graph;
  std::optional<ReebSimplification> simplified;
  EnhancedSkeleton skeleton;
};

Result skeleton_of(const Mesh& mesh, const ScalarField& field, double persistence = 0,
                   const SkeletonParams& params = {}) {
  const Topology topology = compute_topology(mesh);
  Result r;
  r.graph = compute_reeb_graph(mesh, topology, field);
  if (persistence > 0) r.simplified = simplify_reeb_graph(r.graph, field, {.persistence = persistence});
  r.skeleton = compute_enhanced_skeleton(mesh, topology, field, r.graph,
                                         r.simplified ? &*r.simplified : nullptr, params);
  EXPECT_EQ(testing::skeleton_joint_error(r.skeleton), "");  // every skeleton here
  return r;
}

ScalarField feature_field(const Mesh& mesh) {
  const Topology topology = compute_topology(mesh);
  const HeatGeodesicSolver heat(mesh, topology);
  return feature_distance_field(topology, heat, find_feature_points(mesh, topology, heat));
}

ScalarField height(const Mesh& mesh, Vec3 direction) {
  return make_scalar_field("height", height_field(mesh, direction));
}

std::string describe(const EnhancedSkeleton& sk) {
  std::string s;
  for (const Constriction& c : sk.constrictions)
    s += "  arc " + std::to_string(c.arc) + " f " + std::to_string(c.f) + " g " + std::to_string(c.g) +
         " at (" + std::to_string(c.centroid.x) + ", " + std::to_string(c.centroid.y) + ", " +
         std::to_string(c.centroid.z) + ") prominence " + std::to_string(c.prominence) + "\n";
  return s;
}

constexpr double kRadius = 0.5, kLength = 6.0;

TEST(Skeleton, NeckedCapsuleHasOneConstrictionAtTheNeck) {
  for (double neck : {1.6, 2.4, 4.1}) {
    const Mesh mesh = make_necked_capsule(kRadius, kLength, neck, 0.3, 0.35, 160, 48);
    for (const bool features : {false, true}) {
      const ScalarField f = features ? feature_field(mesh) : height(mesh, {0.0003, 0.0002, 1});
      const Result r = skeleton_of(mesh, f, features ? 0.02 : 0);
      ASSERT_EQ(r.skeleton.constrictions.size(), 1u)
          << "neck " << neck << (features ? " features" : " height") << "\n"
          << describe(r.skeleton);
      const Constriction& c = r.skeleton.constrictions[0];
      EXPECT_NEAR(c.centroid.z, neck, 0.02 * kLength) << "neck " << neck;
      EXPECT_NEAR(c.perimeter, 2 * std::numbers::pi * kRadius * 0.7, 0.05 * 2 * std::numbers::pi * kRadius);
      EXPECT_TRUE(c.closed);
      EXPECT_LT(c.g, 0);
      // Joints: the nodes, the constriction and any junctions; bones: the arcs cut at them.
      EXPECT_EQ(r.skeleton.joints.size(), r.skeleton.nodes.size() + 1 + r.skeleton.junctions.size());
      EXPECT_EQ(r.skeleton.bones.size(), r.skeleton.arcs.size() + 1 + r.skeleton.junctions.size());
    }
  }
}

TEST(Skeleton, PlainCapsuleAndConeHaveNone) {
  const Mesh capsule = make_capsule(kRadius, kLength, 160, 48);
  const Mesh cone = make_cone(0.8, kLength, 160, 48);
  for (const Mesh* mesh : {&capsule, &cone}) {
    for (const bool features : {false, true}) {
      const ScalarField f = features ? feature_field(*mesh) : height(*mesh, {0.0003, 0.0002, 1});
      const Result r = skeleton_of(*mesh, f, features ? 0.02 : 0);
      EXPECT_TRUE(r.skeleton.constrictions.empty())
          << (mesh == &cone ? "cone" : "capsule") << (features ? " features" : " height") << "\n"
          << describe(r.skeleton);
    }
  }
}

TEST(Skeleton, CapsuleHandFindsEveryFingerJoint) {
  const Mesh hand = make_capsule_hand(0.035);
  const Result r = skeleton_of(hand, feature_field(hand), 0.02);
  const std::vector<Vec3> necks = capsule_hand_necks();
  std::size_t found = 0;
  for (const Vec3& neck : necks) {
    double best = INFINITY;
    for (const Constriction& c : r.skeleton.constrictions) best = std::min(best, norm(c.centroid - neck));
    found += best < 0.12;  // within the finger's radius
  }
  EXPECT_EQ(found, necks.size()) << describe(r.skeleton);
  // Few elsewhere.
  EXPECT_LE(r.skeleton.constrictions.size(), necks.size() + 2) << describe(r.skeleton);
}

TEST(Skeleton, EmbeddingStaysInsideClosedShapes) {
  const Mesh hand = make_capsule_hand(0.035);
  const Result r = skeleton_of(hand, feature_field(hand), 0.02);
  std::size_t total = 0, inside = 0;
  for (const SkeletonArc& arc : r.skeleton.arcs) {
    for (const Vec3& p : arc.polyline) {
      ++total;
      inside += winding_number(hand, p) > 0.5;
    }
  }
  EXPECT_EQ(inside, total);
  for (const Joint& j : r.skeleton.joints) EXPECT_GT(winding_number(hand, j.position), 0.5);
}

TEST(Skeleton, InvariantUnderRotationScalingAndSubdivision) {
  const Mesh base = make_necked_capsule(kRadius, kLength, 2.3, 0.3, 0.35, 120, 36);
  const Mesh fine = make_necked_capsule(kRadius, kLength, 2.3, 0.3, 0.35, 240, 72);
  // Rotation about the x axis by 0.7 rad, then scaling by 3.
  const double a = 0.7, s = 3.0;
  Mesh moved = base;
  for (Vec3& p : moved.positions)
    p = s * Vec3{p.x, std::cos(a) * p.y - std::sin(a) * p.z, std::sin(a) * p.y + std::cos(a) * p.z};
  const Vec3 axis = {0.0003, 0.0002, 1};
  const Vec3 moved_axis = {axis.x, std::cos(a) * axis.y - std::sin(a) * axis.z,
                           std::sin(a) * axis.y + std::cos(a) * axis.z};
  const Result r0 = skeleton_of(base, height(base, axis));
  const Result r1 = skeleton_of(moved, height(moved, moved_axis));
  const Result r2 = skeleton_of(fine, height(fine, axis));
  for (const Result* r : {&r1, &r2}) {
    ASSERT_EQ(r->skeleton.nodes.size(), r0.skeleton.nodes.size());
    ASSERT_EQ(r->skeleton.arcs.size(), r0.skeleton.arcs.size());
    ASSERT_EQ(r->skeleton.constrictions.size(), r0.skeleton.constrictions.size());
  }
  ASSERT_EQ(r0.skeleton.constrictions.size(), 1u);
  const Vec3 c0 = r0.skeleton.constrictions[0].centroid;
  const Vec3 c1 = r1.skeleton.constrictions[0].centroid / s;
  const Vec3 back = {c1.x, std::cos(a) * c1.y + std::sin(a) * c1.z, -std::sin(a) * c1.y + std::cos(a) * c1.z};
  EXPECT_LT(norm(back - c0), 0.01 * kLength);
  EXPECT_LT(norm(r2.skeleton.constrictions[0].centroid - c0), 0.02 * kLength);
  EXPECT_NEAR(r1.skeleton.constrictions[0].g, r0.skeleton.constrictions[0].g, 0.02);
}

TEST(Skeleton, SampledPerimetersMatchTheExactLevelSetLength) {
  // Σ over arcs of the contour lengths at a level = the exact length of the whole level set.
  const Mesh mesh = make_genus_surface(2, 12);
  const ScalarField f = height(mesh, {0.2, 0.9, 0.3});
  const Topology topology = compute_topology(mesh);
  const ReebGraph graph = compute_reeb_graph(mesh, topology, f);
  ContourSamplingParams params;
  const auto [lo, hi] = std::minmax_element(f.values.begin(), f.values.end());
  for (int i = 1; i < 40; ++i) params.levels.push_back(*lo + (*hi - *lo) * (i + 0.37) / 41);
  const auto samples = sample_arc_contours(mesh, topology, f, graph, params);
  const std::vector<double> exact = level_set_length(mesh, f, params.levels);
  for (std::size_t i = 0; i < params.levels.size(); ++i) {
    double sum = 0;
    for (const auto& arc : samples)
      for (const ContourSample& s : arc)
        if (s.f == params.levels[i]) sum += s.perimeter;
    EXPECT_NEAR(sum, exact[i], 1e-9 * (1 + exact[i])) << "level " << params.levels[i];
  }
}

TEST(Skeleton, CurvatureOfContoursHasTheExpectedSign) {
  // On a sphere, contours are on a convex surface: g > 0; on a cylinder's middle, g ≈ 0 (slightly
  // negative); at the neck of a catenoid-like neck, g < 0 and below the cylinder's.
  const Mesh sphere = make_sphere(5);
  const Result rs = skeleton_of(sphere, height(sphere, {0.001, 0.002, 1}));
  for (const ContourMeasures& m : rs.skeleton.arcs[0].measures) EXPECT_GT(m.curvature, 0);
  const Mesh capsule = make_capsule(kRadius, kLength, 160, 48);
  const Result rc = skeleton_of(capsule, height(capsule, {0.0003, 0.0002, 1}));
  const Mesh necked = make_necked_capsule(kRadius, kLength, 3.0, 0.3, 0.35, 160, 48);
  const Result rn = skeleton_of(necked, height(necked, {0.0003, 0.0002, 1}));
  double cylinder = 0, neck = INFINITY;
  for (std::size_t i = 0; i < rc.skeleton.arcs[0].samples.size(); ++i)
    if (std::abs(rc.skeleton.arcs[0].samples[i].f - 3.0) < 0.3)
      cylinder = rc.skeleton.arcs[0].measures[i].curvature;
  for (const ContourMeasures& m : rn.skeleton.arcs[0].measures) neck = std::min(neck, m.curvature);
  EXPECT_LT(std::abs(cylinder), 0.02);
  EXPECT_LT(neck, cylinder - 0.02);
}

}  // namespace
}  // namespace reebshape
