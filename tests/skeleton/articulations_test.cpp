// The articulations of the deformation skeleton (its constriction and junction joints) with the
// pipeline's defaults, on shapes whose articulations are known from their primitives: the
// four-legged animal (leg bases, knees, neck base, tail base) and the capsule hand (finger joints and
// bases). Each true one has an articulation next to it, there are not many more, and they stay put
// under a rotation, a scaling and a 1-to-4 subdivision.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "reebshape/eval/part_shapes.hpp"
#include "reebshape/eval/shape_variants.hpp"
#include "reebshape/pipeline/pipeline.hpp"
#include "support/skeleton_checks.hpp"

namespace reebshape {
namespace {

/// The grid spacing of both shapes here (the capsule hand's usual one: 46k and 60k faces).
constexpr double kCell = 0.035;

EnhancedSkeleton default_skeleton(const Mesh& mesh) {
  PipelineResult r = run_pipeline(mesh, PipelineParams{}, Stage::skeleton);
  EXPECT_EQ(testing::skeleton_joint_error(*r.skeleton), "");
  return std::move(*r.skeleton);
}

/// The constriction and junction joints.
std::vector<Joint> articulations(const EnhancedSkeleton& sk) {
  return {sk.joints.begin() + static_cast<std::ptrdiff_t>(sk.nodes.size()), sk.joints.end()};
}

/// The distance from `p` to the nearest articulation (its contour's centroid; the contour itself
/// lies about a radius from the axis), of kind `kind` only if given.
double nearest(const std::vector<Joint>& joints, Vec3 p, std::optional<JointKind> kind = std::nullopt) {
  double best = INFINITY;
  for (const Joint& j : joints)
    if (!kind || j.kind == *kind) best = std::min(best, norm(j.position - p));
  return best;
}

std::string describe(const std::vector<Joint>& joints) {
  std::string s;
  char line[160];
  for (const Joint& j : joints) {
    std::snprintf(line, sizeof line, "  %s on arc %u at (%.3f, %.3f, %.3f)\n",
                  std::string(joint_kind_name(j.kind)).c_str(), j.arc, j.position.x, j.position.y,
                  j.position.z);
    s += line;
  }
  return s;
}

double bbox_diagonal(const Mesh& mesh) {
  Vec3 lo = mesh.positions.front(), hi = lo;
  for (const Vec3& p : mesh.positions)
    for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], p[a]), hi[a] = std::max(hi[a], p[a]);
  return norm(hi - lo);
}

TEST(Articulations, FourLeggedHasOneAtEveryLegBaseKneeNeckBaseAndTailBase) {
  const Mesh mesh = make_four_legged(kCell);
  const FourLeggedTruth truth = four_legged_truth();
  const std::vector<Joint> found = articulations(default_skeleton(mesh));
  const double tolerance = truth.leg_radius;
  for (std::size_t leg = 0; leg < 4; ++leg) {
    SCOPED_TRACE("leg " + std::to_string(leg));
    // A leg meets the body without narrowing: a junction, or a constriction if the blend makes one.
    EXPECT_LT(nearest(found, truth.leg_bases[leg]), tolerance) << describe(found);
    EXPECT_LT(nearest(found, truth.knees[leg], JointKind::constriction), tolerance) << describe(found);
  }
  EXPECT_LT(nearest(found, truth.neck_base), tolerance) << describe(found);
  EXPECT_LT(nearest(found, truth.tail_base), truth.tail_radius) << describe(found);
  // Few others: at most half again as many as the 11 true ones (4 leg bases, 4 knees, the neck's
  // base, the head on the neck, the tail's base).
  EXPECT_EQ(truth.articulation_count(), 11u);
  EXPECT_LE(2 * found.size(), 3 * truth.articulation_count()) << describe(found);
}

TEST(Articulations, CapsuleHandHasOneAtEveryFingerBaseAndFewOthers) {
  const Mesh mesh = make_capsule_hand(kCell);
  const std::vector<Joint> found = articulations(default_skeleton(mesh));
  const std::vector<Vec3> bases = capsule_hand_finger_bases(), necks = capsule_hand_necks();
  ASSERT_EQ(bases.size(), 5u);
  for (std::size_t d = 0; d < bases.size(); ++d)
    EXPECT_LT(nearest(found, bases[d]), 0.12) << "digit " << d << "\n"
                                              << describe(found);  // the finger radius
  for (std::size_t n = 0; n < necks.size(); ++n)
    EXPECT_LT(nearest(found, necks[n], JointKind::constriction), 0.12) << "neck " << n << "\n"
                                                                       << describe(found);
  // Ten necks and five finger bases; the hand has no forearm, so no wrist.
  EXPECT_LE(2 * found.size(), 3 * (necks.size() + bases.size())) << describe(found);
}

Vec3 rotated(Vec3 p, Vec3 axis, double angle) {  // Rodrigues' formula, axis of unit length
  return std::cos(angle) * p + std::sin(angle) * cross(axis, p) + (1 - std::cos(angle)) * dot(axis, p) * axis;
}

/// The articulations of `variant` (the base mesh moved), mapped back onto the base by `back`, are
/// as many as the base's and each within 2 % of the base's bounding-box diagonal of one of the
/// base's, and the other way round.
template <class Map>
void expect_same_articulations(const Mesh& base, const Mesh& variant, const Map& back) {
  std::vector<Joint> a = articulations(default_skeleton(base));
  std::vector<Joint> b = articulations(default_skeleton(variant));
  for (Joint& j : b) j.position = back(j.position);
  ASSERT_EQ(b.size(), a.size()) << "base:\n" << describe(a) << "variant, mapped back:\n" << describe(b);
  const double tolerance = 0.02 * bbox_diagonal(base);
  for (const auto& [from, to] : {std::pair{&a, &b}, std::pair{&b, &a}})
    for (const Joint& j : *from)
      EXPECT_LT(nearest(*to, j.position), tolerance) << "base:\n"
                                                     << describe(a) << "variant, mapped back:\n"
                                                     << describe(b);
}

void expect_invariant_under_rotation_and_scaling(const Mesh& base) {
  const Vec3 axis = normalized(Vec3{0.3, -0.5, 0.8});
  const double angle = 1.1, scale = 3.7;
  Mesh moved = base;
  for (Vec3& p : moved.positions) p = scale * rotated(p, axis, angle);
  expect_same_articulations(base, moved, [&](Vec3 p) { return rotated(p / scale, axis, -angle); });
}

void expect_invariant_under_subdivision(const Mesh& base) {
  expect_same_articulations(base, subdivide_midpoint(base), [](Vec3 p) { return p; });
}

TEST(Articulations, FourLeggedInvariantUnderRotationAndScaling) {
  expect_invariant_under_rotation_and_scaling(make_four_legged(kCell));
}

TEST(Articulations, FourLeggedInvariantUnderSubdivision) {
  expect_invariant_under_subdivision(make_four_legged(kCell));
}

TEST(Articulations, CapsuleHandInvariantUnderRotationAndScaling) {
  expect_invariant_under_rotation_and_scaling(make_capsule_hand(kCell));
}

TEST(Articulations, CapsuleHandInvariantUnderSubdivision) {
  expect_invariant_under_subdivision(make_capsule_hand(kCell));
}

}  // namespace
}  // namespace reebshape
