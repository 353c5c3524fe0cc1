// The landmark scorer (landmark_metrics.hpp) on hand-made inputs with known answers: distances to
// open and closed polylines, a contour just inside and just outside the radius, tip precision with
// extra feature points, the articulations of a skeleton, the aggregation per class, micro and macro.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "reebshape/common/error.hpp"
#include "reebshape/eval/landmark_metrics.hpp"

namespace {

using namespace reebshape;

constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(LandmarkMetrics, DistanceToPolyline) {
  const std::vector<Vec3> l = {{0, 0, 0}, {2, 0, 0}, {2, 2, 0}, {0, 2, 0}};
  EXPECT_DOUBLE_EQ(distance_to_polyline({1, -0.5, 0}, l, false), 0.5);  // inside a segment
  EXPECT_DOUBLE_EQ(distance_to_polyline({-3, -4, 0}, l, false), 5.0);   // beyond an end
  EXPECT_DOUBLE_EQ(distance_to_polyline({1, 1, 3}, l, false), std::sqrt(10.0));
  // Near the closing segment (0,2)-(0,0) only: counted when closed.
  EXPECT_DOUBLE_EQ(distance_to_polyline({-0.25, 1, 0}, l, true), 0.25);
  EXPECT_DOUBLE_EQ(distance_to_polyline({-0.25, 1, 0}, l, false), std::hypot(0.25, 1.0));
  const std::vector<Vec3> one = {{1, 1, 1}};
  EXPECT_DOUBLE_EQ(distance_to_polyline({1, 1, 4}, one, true), 3.0);
  EXPECT_EQ(distance_to_polyline({0, 0, 0}, {}, true), kInf);
  const std::vector<Vec3> repeated = {{1, 0, 0}, {1, 0, 0}};  // a segment of length 0
  EXPECT_DOUBLE_EQ(distance_to_polyline({1, 2, 0}, repeated, false), 2.0);
}

/// A contour along the x axis (y = 0, x in [-1, 1]) and a joint landmark at height d above it.
ShapeDetections contour_at(double diagonal) {
  ShapeDetections d;
  d.diagonal = diagonal;
  d.articulations.push_back({{{-1, 0, 0}, {0, 0, 0}, {1, 0, 0}}, false, 7, JointKind::constriction});
  return d;
}

TEST(LandmarkMetrics, JointJustInsideAndOutsideTheRadius) {
  const ShapeDetections det = contour_at(10.0);  // radius 0.05 x 10 = 0.5
  for (const auto& [d, found] : std::vector<std::pair<double, bool>>{
           {0.0, true}, {0.49, true}, {0.4999, true}, {0.5001, false}, {0.51, false}, {3, false}}) {
    ShapeLandmarks lm;
    lm.id = "s";
    lm.joints.push_back({4, {0.3, d, 0}});
    const ShapeLandmarkScore s = score_shape_landmarks(lm, det);
    EXPECT_DOUBLE_EQ(s.radius, 0.5);
    ASSERT_EQ(s.joints.size(), 1u);
    EXPECT_EQ(s.joints[0].index, 4u);
    EXPECT_EQ(s.joints[0].found, found) << "d = " << d;
    EXPECT_NEAR(s.joints[0].distance, d, 1e-15);
    EXPECT_EQ(s.joints[0].nearest, 0u);
    EXPECT_EQ(s.joints_found, found ? 1u : 0u);
    EXPECT_EQ(s.articulations, 1u);
  }
  // Exactly at the radius counts (0.25 x 2 = 0.5 exactly).
  ShapeLandmarks lm;
  lm.joints.push_back({0, {0, 0.5, 0}});
  ShapeDetections det2 = contour_at(2.0);
  EXPECT_TRUE(score_shape_landmarks(lm, det2, {0.25}).joints[0].found);
  // Beyond the end of the open contour: the distance is to its end point.
  lm.joints[0].position = {1.4, 0.4, 0};
  EXPECT_FALSE(score_shape_landmarks(lm, det2, {0.25}).joints[0].found);
  EXPECT_NEAR(score_shape_landmarks(lm, det2, {0.25}).joints[0].distance, std::hypot(0.4, 0.4), 1e-12);
  lm.joints[0].position = {1.2, 0.4, 0};
  EXPECT_TRUE(score_shape_landmarks(lm, det2, {0.25}).joints[0].found);
  EXPECT_NEAR(score_shape_landmarks(lm, det2, {0.25}).joints[0].distance, std::hypot(0.2, 0.4), 1e-12);
}

TEST(LandmarkMetrics, ClosedContoursAndTheNearestOfSeveral) {
  ShapeDetections det;
  det.diagonal = 4.0;  // radius 0.2
  // A square ring, open (the side x = 0 missing) and, farther, a closed copy of it.
  const std::vector<Vec3> square = {{0, 0, 0}, {2, 0, 0}, {2, 2, 0}, {0, 2, 0}};
  det.articulations.push_back({square, false, 3, JointKind::junction});
  std::vector<Vec3> shifted = square;
  for (Vec3& p : shifted) p.z = 0.15;
  det.articulations.push_back({shifted, true, 9, JointKind::constriction});
  ShapeLandmarks lm;
  lm.joints.push_back({0, {0, 1, 0}});     // on the missing side: 0.15 from the closed copy
  lm.joints.push_back({1, {1, -0.1, 0}});  // 0.1 from the open square's first side
  lm.joints.push_back({2, {-0.5, 1, 0}});  // too far from both
  const ShapeLandmarkScore s = score_shape_landmarks(lm, det);
  EXPECT_TRUE(s.joints[0].found);
  EXPECT_EQ(s.joints[0].nearest, 1u);
  EXPECT_NEAR(s.joints[0].distance, 0.15, 1e-12);
  EXPECT_TRUE(s.joints[1].found);
  EXPECT_EQ(s.joints[1].nearest, 0u);
  EXPECT_FALSE(s.joints[2].found);
  EXPECT_EQ(s.joints_found, 2u);
  EXPECT_EQ(s.articulations, 2u);
}

TEST(LandmarkMetrics, TipRecallAndPrecisionWithExtraFeaturePoints) {
  ShapeDetections det;
  det.diagonal = 20.0;  // radius 1
  // Two near tip 0 (both count as precise), one near tip 1, one far from every tip.
  det.feature_points = {{0.5, 0, 0}, {0, 0.9, 0}, {10.2, 0, 0}, {5, 5, 5}};
  ShapeLandmarks lm;
  lm.tips = {{3, {0, 0, 0}}, {8, {10, 0, 0}}, {9, {-10, 0, 0}}};
  const ShapeLandmarkScore s = score_shape_landmarks(lm, det);
  ASSERT_EQ(s.tips.size(), 3u);
  EXPECT_TRUE(s.tips[0].found);
  EXPECT_EQ(s.tips[0].nearest, 0u);
  EXPECT_DOUBLE_EQ(s.tips[0].distance, 0.5);
  EXPECT_TRUE(s.tips[1].found);
  EXPECT_EQ(s.tips[1].nearest, 2u);
  EXPECT_FALSE(s.tips[2].found);
  EXPECT_EQ(s.tips[2].index, 9u);
  EXPECT_EQ(s.tips_found, 2u);
  EXPECT_EQ(s.feature_points, 4u);
  EXPECT_EQ(s.feature_points_near_tip, 3u);
  ASSERT_EQ(s.feature_point_distance.size(), 4u);
  EXPECT_DOUBLE_EQ(s.feature_point_distance[1], 0.9);
  EXPECT_NEAR(s.feature_point_distance[3], std::sqrt(75.0), 1e-12);
  EXPECT_EQ(s.articulations, 0u);

  // No feature point: every tip missed, no nearest; no tip landmark: no feature point near one.
  ShapeDetections none;
  none.diagonal = 1;
  const ShapeLandmarkScore empty = score_shape_landmarks(lm, none);
  EXPECT_EQ(empty.tips_found, 0u);
  EXPECT_EQ(empty.tips[0].distance, kInf);
  EXPECT_EQ(empty.tips[0].nearest, kNoDetection);
  const ShapeLandmarkScore no_tips = score_shape_landmarks(ShapeLandmarks{}, det);
  EXPECT_EQ(no_tips.feature_points, 4u);
  EXPECT_EQ(no_tips.feature_points_near_tip, 0u);
  EXPECT_EQ(no_tips.feature_point_distance[0], kInf);
}

TEST(LandmarkMetrics, RefusesBadInput) {
  ShapeDetections det = contour_at(1.0);
  ShapeLandmarks lm;
  lm.id = "12";
  EXPECT_THROW(score_shape_landmarks(lm, det, {0.0}), InputError);
  EXPECT_THROW(score_shape_landmarks(lm, det, {std::nan("")}), InputError);
  det.diagonal = 0;
  EXPECT_THROW(score_shape_landmarks(lm, det), InputError);
  det.diagonal = 1;
  lm.tips.push_back({0, {std::nan(""), 0, 0}});
  try {
    score_shape_landmarks(lm, det);
    ADD_FAILURE() << "no throw";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("shape 12: tip landmark 0"), std::string::npos) << e.what();
  }
  lm.tips.clear();
  det.feature_points.push_back({0, kInf, 0});
  EXPECT_THROW(score_shape_landmarks(lm, det), InputError);
}

TEST(LandmarkMetrics, ArticulationContoursOfASkeleton) {
  EnhancedSkeleton sk;
  sk.joints.resize(5);
  sk.joints[0].kind = JointKind::node;
  sk.joints[1].kind = JointKind::root;
  sk.joints[2].kind = JointKind::constriction;
  sk.joints[2].contour = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}};
  sk.joints[2].closed = true;
  sk.joints[3].kind = JointKind::node;
  sk.joints[4].kind = JointKind::junction;
  sk.joints[4].contour = {{5, 5, 5}};
  const std::vector<ArticulationContour> a = articulation_contours(sk);
  ASSERT_EQ(a.size(), 2u);
  EXPECT_EQ(a[0].joint, 2u);
  EXPECT_EQ(a[0].kind, JointKind::constriction);
  EXPECT_TRUE(a[0].closed);
  EXPECT_EQ(a[0].polyline.size(), 3u);
  EXPECT_EQ(a[1].joint, 4u);
  EXPECT_EQ(a[1].kind, JointKind::junction);
  EXPECT_FALSE(a[1].closed);
}

TEST(LandmarkMetrics, DevClassesFromTheReadme) {
  const std::vector<LandmarkClass> c = landmark_dev_classes();
  const auto get = [&](const char* name) {
    for (const LandmarkClass& x : c)
      if (x.name == name) return x;
    ADD_FAILURE() << name;
    return LandmarkClass{};
  };
  EXPECT_EQ(get("Human").articulations, 13u);
  EXPECT_EQ(get("Teddy").articulations, 7u);
  EXPECT_EQ(get("Hand").articulations, 15u);
  EXPECT_EQ(get("Armadillo").articulations, 16u);
  EXPECT_EQ(get("Fourleg").articulations, 15u);
  EXPECT_TRUE(get("Human").tips_complete);
  EXPECT_TRUE(get("Octopus").tips_complete);
  EXPECT_FALSE(get("Hand").tips_complete);
}

/// A score made by hand: `tips` of which `tips_found`, and so on.
ShapeLandmarkScore score(const char* cls, std::size_t tips, std::size_t tips_found, std::size_t joints,
                         std::size_t joints_found, std::size_t fp, std::size_t fp_near,
                         std::size_t articulations, double tip_distance = 0.01,
                         double joint_distance = 0.02) {
  ShapeLandmarkScore s;
  s.class_name = cls;
  s.diagonal = 2.0;
  s.radius = 0.1;
  for (std::size_t i = 0; i < tips; ++i)
    s.tips.push_back({static_cast<std::uint32_t>(i), i < tips_found, 2.0 * tip_distance, 0});
  for (std::size_t i = 0; i < joints; ++i)
    s.joints.push_back({static_cast<std::uint32_t>(i), i < joints_found, 2.0 * joint_distance, 0});
  s.tips_found = tips_found;
  s.joints_found = joints_found;
  s.feature_points = fp;
  s.feature_points_near_tip = fp_near;
  s.articulations = articulations;
  return s;
}

TEST(LandmarkMetrics, SummaryPerClassMicroAndMacro) {
  const std::vector<ShapeLandmarkScore> scores = {
      score("A", 4, 4, 2, 1, 5, 4, 6, 0.01, 0.02),  // A: articulations 4 per shape, precision counts
      score("B", 2, 1, 0, 0, 3, 1, 1, 0.03),        // B: no count, no joints
      score("A", 4, 2, 2, 2, 5, 2, 10, 0.05, 0.04),
      score("C", 0, 0, 3, 0, 7, 0, 3, 0,
            0.1),  // C: not in the list; no tips (its feature points not counted)
  };
  const std::vector<LandmarkClass> classes = {{"A", 4, true}, {"B", 0, false}};
  const LandmarkSummary s = summarize_landmark_scores(scores, classes);
  ASSERT_EQ(s.classes.size(), 3u);
  const LandmarkSummaryRow& a = s.classes[0];
  EXPECT_EQ(a.name, "A");
  EXPECT_EQ(a.shapes, 2u);
  EXPECT_EQ(a.tips, 8u);
  EXPECT_EQ(a.tips_found, 6u);
  EXPECT_DOUBLE_EQ(a.tip_recall, 0.75);
  EXPECT_EQ(a.feature_points, 10u);
  EXPECT_DOUBLE_EQ(a.tip_precision, 0.6);
  EXPECT_TRUE(a.precision_counts);
  EXPECT_DOUBLE_EQ(a.joint_recall, 0.75);
  EXPECT_DOUBLE_EQ(a.articulations_per_shape, 8.0);
  EXPECT_EQ(a.class_articulations, 4u);
  EXPECT_DOUBLE_EQ(a.articulation_ratio, 2.0);
  EXPECT_DOUBLE_EQ(a.tip_distance_median, 0.03);  // four at 0.01, four at 0.05
  EXPECT_DOUBLE_EQ(a.joint_distance_median, 0.03);
  const LandmarkSummaryRow& b = s.classes[1];
  EXPECT_EQ(b.name, "B");
  EXPECT_DOUBLE_EQ(b.tip_recall, 0.5);
  EXPECT_DOUBLE_EQ(b.tip_precision, 1.0 / 3);
  EXPECT_FALSE(b.precision_counts);
  EXPECT_TRUE(std::isnan(b.joint_recall));
  EXPECT_TRUE(std::isnan(b.articulation_ratio));
  EXPECT_TRUE(std::isnan(b.joint_distance_median));
  const LandmarkSummaryRow& c = s.classes[2];
  EXPECT_TRUE(std::isnan(c.tip_recall));
  EXPECT_TRUE(std::isnan(c.tip_precision));
  EXPECT_EQ(c.feature_points, 0u);
  EXPECT_DOUBLE_EQ(c.joint_recall, 0.0);
  EXPECT_FALSE(c.precision_counts);

  // Micro: over landmarks; precision over the feature points of A only (B's do not count).
  const LandmarkSummaryRow& m = s.micro;
  EXPECT_EQ(m.shapes, 4u);
  EXPECT_EQ(m.tips, 10u);
  EXPECT_DOUBLE_EQ(m.tip_recall, 0.7);
  EXPECT_DOUBLE_EQ(m.tip_precision, 0.6);
  EXPECT_DOUBLE_EQ(m.tip_precision_all, 7.0 / 13);
  EXPECT_DOUBLE_EQ(m.joint_recall, 3.0 / 7);
  EXPECT_DOUBLE_EQ(m.articulations_per_shape, 20.0 / 4);
  EXPECT_EQ(m.class_articulations, 8u);  // only A gives a count: 2 shapes x 4
  EXPECT_DOUBLE_EQ(m.articulation_ratio, 16.0 / 8);
  // Macro: each class once where defined.
  const LandmarkSummaryRow& x = s.macro;
  EXPECT_DOUBLE_EQ(x.tip_recall, (0.75 + 0.5) / 2);
  EXPECT_DOUBLE_EQ(x.tip_precision, 0.6);
  EXPECT_DOUBLE_EQ(x.tip_precision_all, (0.6 + 1.0 / 3) / 2);
  EXPECT_DOUBLE_EQ(x.joint_recall, (0.75 + 0.0) / 2);
  EXPECT_DOUBLE_EQ(x.articulations_per_shape, (8.0 + 1.0 + 3.0) / 3);
  EXPECT_DOUBLE_EQ(x.articulation_ratio, 2.0);

  // Nothing to summarize: NaN, no class.
  const LandmarkSummary none = summarize_landmark_scores({}, classes);
  EXPECT_TRUE(none.classes.empty());
  EXPECT_TRUE(std::isnan(none.micro.tip_recall));
  EXPECT_TRUE(std::isnan(none.macro.joint_recall));
}

}  // namespace
