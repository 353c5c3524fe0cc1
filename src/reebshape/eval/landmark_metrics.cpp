#include "reebshape/eval/landmark_metrics.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "reebshape/common/error.hpp"

namespace reebshape {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

double distance_to_segment(Vec3 p, Vec3 a, Vec3 b) {
  const Vec3 ab = b - a;
  const double len2 = dot(ab, ab);
  const double t = len2 > 0 ? std::clamp(dot(p - a, ab) / len2, 0.0, 1.0) : 0.0;
  return norm(p - (a + t * ab));
}

void check_finite(Vec3 p, const std::string& shape, const char* what, std::size_t index) {
  if (!is_finite(p))
    throw InputError(fmt::format("shape {}: {} {} is not a finite point", shape, what, index));
}

double ratio(std::size_t a, std::size_t b) {
  return b > 0 ? static_cast<double>(a) / static_cast<double>(b) : kNaN;
}

double median(std::vector<double> v) {
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/// The mean of the defined (not NaN) values; NaN when there is none.
double mean_defined(const std::vector<double>& v) {
  double sum = 0;
  std::size_t n = 0;
  for (double x : v)
    if (!std::isnan(x)) sum += x, ++n;
  return n ? sum / static_cast<double>(n) : kNaN;
}

const LandmarkClass* find_class(std::span<const LandmarkClass> classes, const std::string& name) {
  for (const LandmarkClass& c : classes)
    if (c.name == name) return &c;
  return nullptr;
}

}  // namespace

std::vector<ArticulationContour> articulation_contours(const EnhancedSkeleton& skeleton) {
  std::vector<ArticulationContour> out;
  for (std::size_t j = 0; j < skeleton.joints.size(); ++j) {
    const Joint& joint = skeleton.joints[j];
    if (joint.kind != JointKind::constriction && joint.kind != JointKind::junction) continue;
    out.push_back({joint.contour, joint.closed, static_cast<std::uint32_t>(j), joint.kind});
  }
  return out;
}

double distance_to_polyline(Vec3 p, std::span<const Vec3> polyline, bool closed) {
  if (polyline.empty()) return kInf;
  if (polyline.size() == 1) return norm(p - polyline[0]);
  double best = kInf;
  for (std::size_t i = 0; i + 1 < polyline.size(); ++i)
    best = std::min(best, distance_to_segment(p, polyline[i], polyline[i + 1]));
  if (closed && polyline.size() > 2)
    best = std::min(best, distance_to_segment(p, polyline.back(), polyline[0]));
  return best;
}

ShapeLandmarkScore score_shape_landmarks(const ShapeLandmarks& landmarks, const ShapeDetections& detections,
                                         const LandmarkParams& params) {
  const std::string& id = landmarks.id;
  if (!std::isfinite(params.radius) || params.radius <= 0)
    throw InputError(
        fmt::format("landmark radius {}: expected a positive fraction of the diagonal", params.radius));
  if (!std::isfinite(detections.diagonal) || detections.diagonal <= 0)
    throw InputError(
        fmt::format("shape {}: bounding-box diagonal {} is not positive", id, detections.diagonal));
  for (std::size_t i = 0; i < landmarks.tips.size(); ++i)
    check_finite(landmarks.tips[i].position, id, "tip landmark", i);
  for (std::size_t i = 0; i < landmarks.joints.size(); ++i)
    check_finite(landmarks.joints[i].position, id, "joint landmark", i);
  for (std::size_t i = 0; i < detections.feature_points.size(); ++i)
    check_finite(detections.feature_points[i], id, "feature point", i);
  for (std::size_t c = 0; c < detections.articulations.size(); ++c)
    for (const Vec3& p : detections.articulations[c].polyline)
      check_finite(p, id, "point of articulation contour", c);

  ShapeLandmarkScore s;
  s.id = id;
  s.class_name = landmarks.class_name;
  s.diagonal = detections.diagonal;
  s.radius = params.radius * detections.diagonal;
  s.feature_points = detections.feature_points.size();
  s.articulations = detections.articulations.size();

  for (const Landmark& tip : landmarks.tips) {
    LandmarkMatch m;
    m.index = tip.index;
    for (std::size_t f = 0; f < detections.feature_points.size(); ++f) {
      const double d = norm(detections.feature_points[f] - tip.position);
      if (d < m.distance) m.distance = d, m.nearest = f;
    }
    m.found = m.distance <= s.radius;
    s.tips_found += m.found;
    s.tips.push_back(m);
  }
  for (const Landmark& joint : landmarks.joints) {
    LandmarkMatch m;
    m.index = joint.index;
    for (std::size_t c = 0; c < detections.articulations.size(); ++c) {
      const ArticulationContour& contour = detections.articulations[c];
      const double d = distance_to_polyline(joint.position, contour.polyline, contour.closed);
      if (d < m.distance) m.distance = d, m.nearest = c;
    }
    m.found = m.distance <= s.radius;
    s.joints_found += m.found;
    s.joints.push_back(m);
  }
  for (const Vec3& f : detections.feature_points) {
    double best = kInf;
    for (const Landmark& tip : landmarks.tips) best = std::min(best, norm(f - tip.position));
    s.feature_point_distance.push_back(best);
    s.feature_points_near_tip += !landmarks.tips.empty() && best <= s.radius;
  }
  return s;
}

std::vector<LandmarkClass> landmark_dev_classes() {
  // landmarks-dev.tar.xz, landmarks/README.md: "Articulations each class has (for bounding how many
  // articulation contours a shape may get; the landmarks mark only some of them)": Human 13 (neck,
  // 2 shoulders, 2 elbows, 2 wrists, 2 hips, 2 knees, 2 ankles), Teddy 7 (neck, 2 shoulders, 2 hips,
  // 2 ears), Hand 15 (wrist, 5 finger bases, 9 finger joints), Armadillo 16 (neck, 2 shoulders,
  // 2 elbows, 2 wrists, 2 hips, 2 knees, 2 ankles, tail, 2 ears), Four-legged 15 (head-neck,
  // neck-body, 4 leg bases, 8 lower-leg joints, tail; "Fourleg" in classes.csv and kinds.csv).
  // And "precision on classes whose every extremity is a tip landmark: Human and Octopus".
  return {{"Human", 13, true},      {"Teddy", 7, false},    {"Hand", 15, false},
          {"Armadillo", 16, false}, {"Fourleg", 15, false}, {"Octopus", 0, true}};
}

LandmarkSummary summarize_landmark_scores(std::span<const ShapeLandmarkScore> scores,
                                          std::span<const LandmarkClass> classes) {
  LandmarkSummary out;
  std::vector<std::string> names;
  for (const ShapeLandmarkScore& s : scores)
    if (std::find(names.begin(), names.end(), s.class_name) == names.end()) names.push_back(s.class_name);

  std::vector<double> all_tip_d, all_joint_d;
  LandmarkSummaryRow& micro = out.micro;
  micro.name = "micro";
  micro.precision_counts = true;
  std::size_t fp_all = 0, fp_all_near = 0, ratio_articulations = 0;
  for (const std::string& name : names) {
    const LandmarkClass* info = find_class(classes, name);
    LandmarkSummaryRow row;
    row.name = name;
    row.class_articulations = info ? info->articulations : 0;
    row.precision_counts = info && info->tips_complete;
    std::vector<double> tip_d, joint_d;
    for (const ShapeLandmarkScore& s : scores) {
      if (s.class_name != name) continue;
      ++row.shapes;
      row.tips += s.tips.size();
      row.tips_found += s.tips_found;
      row.joints += s.joints.size();
      row.joints_found += s.joints_found;
      if (!s.tips.empty()) {
        row.feature_points += s.feature_points;
        row.feature_points_near_tip += s.feature_points_near_tip;
      }
      row.articulations += s.articulations;
      for (const LandmarkMatch& m : s.tips) tip_d.push_back(m.distance / s.diagonal);
      for (const LandmarkMatch& m : s.joints) joint_d.push_back(m.distance / s.diagonal);
    }
    row.tip_recall = ratio(row.tips_found, row.tips);
    row.tip_precision = row.tip_precision_all = ratio(row.feature_points_near_tip, row.feature_points);
    row.joint_recall = ratio(row.joints_found, row.joints);
    row.articulations_per_shape = ratio(row.articulations, row.shapes);
    row.articulation_ratio = row.class_articulations > 0
                                 ? row.articulations_per_shape / static_cast<double>(row.class_articulations)
                                 : kNaN;
    row.tip_distance_median = median(tip_d);
    row.joint_distance_median = median(joint_d);

    micro.shapes += row.shapes;
    micro.tips += row.tips;
    micro.tips_found += row.tips_found;
    micro.joints += row.joints;
    micro.joints_found += row.joints_found;
    micro.articulations += row.articulations;
    fp_all += row.feature_points;
    fp_all_near += row.feature_points_near_tip;
    if (row.precision_counts) {
      micro.feature_points += row.feature_points;
      micro.feature_points_near_tip += row.feature_points_near_tip;
    }
    if (row.class_articulations > 0) {
      micro.class_articulations += row.class_articulations * row.shapes;
      ratio_articulations += row.articulations;
    }
    all_tip_d.insert(all_tip_d.end(), tip_d.begin(), tip_d.end());
    all_joint_d.insert(all_joint_d.end(), joint_d.begin(), joint_d.end());
    out.classes.push_back(std::move(row));
  }
  micro.tip_recall = ratio(micro.tips_found, micro.tips);
  micro.tip_precision = ratio(micro.feature_points_near_tip, micro.feature_points);
  micro.tip_precision_all = ratio(fp_all_near, fp_all);
  micro.joint_recall = ratio(micro.joints_found, micro.joints);
  micro.articulations_per_shape = ratio(micro.articulations, micro.shapes);
  micro.articulation_ratio = ratio(ratio_articulations, micro.class_articulations);
  micro.tip_distance_median = median(all_tip_d);
  micro.joint_distance_median = median(all_joint_d);

  // Macro: each class once, over the classes where the value is defined.
  LandmarkSummaryRow& macro = out.macro;
  macro.name = "macro";
  macro.precision_counts = true;
  std::vector<double> tip_recall, precision, precision_all, joint_recall, per_shape, ratios, tip_med,
      joint_med;
  for (const LandmarkSummaryRow& row : out.classes) {
    macro.shapes += row.shapes;
    macro.tips += row.tips;
    macro.tips_found += row.tips_found;
    macro.joints += row.joints;
    macro.joints_found += row.joints_found;
    macro.articulations += row.articulations;
    tip_recall.push_back(row.tip_recall);
    precision.push_back(row.precision_counts ? row.tip_precision : kNaN);
    if (row.precision_counts) {
      macro.feature_points += row.feature_points;
      macro.feature_points_near_tip += row.feature_points_near_tip;
    }
    precision_all.push_back(row.tip_precision);
    joint_recall.push_back(row.joint_recall);
    per_shape.push_back(row.articulations_per_shape);
    ratios.push_back(row.articulation_ratio);
    tip_med.push_back(row.tip_distance_median);
    joint_med.push_back(row.joint_distance_median);
  }
  macro.tip_recall = mean_defined(tip_recall);
  macro.tip_precision = mean_defined(precision);
  macro.tip_precision_all = mean_defined(precision_all);
  macro.joint_recall = mean_defined(joint_recall);
  macro.articulations_per_shape = mean_defined(per_shape);
  macro.articulation_ratio = mean_defined(ratios);
  macro.tip_distance_median = mean_defined(tip_med);
  macro.joint_distance_median = mean_defined(joint_med);
  return out;
}

}  // namespace reebshape
