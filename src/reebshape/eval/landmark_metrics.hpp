/// \file
/// Tips and articulations against hand-placed landmarks: how many extremity landmarks a feature
/// point falls near, and how many articulation landmarks a skeleton's articulation contour passes near.
///
/// The landmarks are the BIM correspondence benchmark's (Kim, Lipman, Funkhouser, "Blended Intrinsic
/// Maps", SIGGRAPH 2011) on the SHREC 2007 watertight meshes, sorted into tips and joints by the
/// research data's kinds.csv; the rule is that of its README (method and numbers: docs/landmarks.md).
/// With r = LandmarkParams::radius × the mesh's bounding-box diagonal:
/// - a tip landmark is found when a feature point lies within r of it (distances <= r count);
///   tip recall = tips found / tips; tip precision = feature points within r of some tip landmark /
///   feature points (only meaningful where every extremity of the class is a tip landmark:
///   LandmarkClass::tips_complete; several feature points near one tip all count as precise);
/// - a joint landmark is found when an articulation contour (a constriction or junction joint's
///   contour, EnhancedSkeleton::joints) passes within r of it: the Euclidean distance from the
///   landmark to the polyline's segments (the closing segment too when the contour is closed);
/// - per shape, the number of articulation contours; per class its mean over the shapes over the
///   articulations a shape of the class has (LandmarkClass::articulations; the target is <= 1.5,
///   kArticulationRatioTarget: few contours besides those at the articulations).
/// The scorer reads only Joint::kind, Joint::contour and Joint::closed: not how they were found.
///
/// Inputs: per shape ShapeLandmarks (positions of its tip and joint landmarks) and ShapeDetections
/// (feature points, articulation contours, the bounding-box diagonal), LandmarkParams; for the
/// summary the scores and the classes' LandmarkClass (landmark_dev_classes()).
/// Outputs: ShapeLandmarkScore (per landmark: found, the distance to the nearest detection and which
/// one), LandmarkSummary (per class, micro over landmarks and feature points, macro over classes).
/// Throws: InputError when the radius is not a positive finite number, the diagonal not a positive
/// finite number, or a landmark, feature point or contour point is not finite.
/// Cost: O(tips × feature points + joints × contour points) per shape.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "reebshape/mesh/vec3.hpp"
#include "reebshape/skeleton/skeleton.hpp"

namespace reebshape {

struct LandmarkParams {
  /// The radius of "near", a fraction of the mesh's bounding-box diagonal (5 %: the landmarks' README).
  double radius = 0.05;
};

/// At most this mean number of articulation contours per shape over the class's articulations.
inline constexpr double kArticulationRatioTarget = 1.5;

/// One hand-placed landmark at its mesh position.
struct Landmark {
  std::uint32_t index = 0;  ///< landmark k of its class (line k of the .vts, 0-based)
  Vec3 position{};
};

struct ShapeLandmarks {
  std::string id, class_name;
  std::vector<Landmark> tips;    ///< landmarks that mark an extremity
  std::vector<Landmark> joints;  ///< landmarks that mark an articulation
};

/// The contour of an articulation of the skeleton (a constriction or junction joint).
struct ArticulationContour {
  std::vector<Vec3> polyline;
  bool closed = false;      ///< the last point joins the first
  std::uint32_t joint = 0;  ///< its index in EnhancedSkeleton::joints (for reports)
  JointKind kind = JointKind::constriction;
};

/// What the pipeline found on one shape.
struct ShapeDetections {
  std::vector<Vec3> feature_points;  ///< the features field's feature points (their vertices' positions)
  std::vector<ArticulationContour> articulations;
  double diagonal = 0;  ///< the mesh's bounding-box diagonal (referenced_bounds)
};

/// The joints of kind constriction or junction, in joint order, with their contours (possibly
/// empty: such a contour is never near anything but still counts as an articulation).
std::vector<ArticulationContour> articulation_contours(const EnhancedSkeleton& skeleton);

/// The Euclidean distance from `p` to the polyline's segments (and the segment from the last point
/// to the first when `closed`); the distance to the point when it has one; +inf when empty.
double distance_to_polyline(Vec3 p, std::span<const Vec3> polyline, bool closed);

/// "No detection" in LandmarkMatch::nearest.
inline constexpr std::size_t kNoDetection = std::numeric_limits<std::size_t>::max();

struct LandmarkMatch {
  std::uint32_t index = 0;  ///< Landmark::index
  bool found = false;       ///< distance <= the radius
  /// To the nearest feature point (tips) or articulation contour (joints); +inf when there is none.
  double distance = std::numeric_limits<double>::infinity();
  std::size_t nearest = kNoDetection;  ///< that detection's index in ShapeDetections, or kNoDetection
};

struct ShapeLandmarkScore {
  std::string id, class_name;
  double diagonal = 0;
  double radius = 0;                        ///< in mesh units: LandmarkParams::radius × diagonal
  std::vector<LandmarkMatch> tips, joints;  ///< in the order of ShapeLandmarks
  std::size_t tips_found = 0, joints_found = 0;
  std::size_t feature_points = 0;
  /// Feature points within the radius of some tip landmark (0 when the shape has no tip landmark).
  std::size_t feature_points_near_tip = 0;
  /// Per feature point, the distance to the nearest tip landmark (+inf without tip landmarks).
  std::vector<double> feature_point_distance;
  std::size_t articulations = 0;  ///< articulation contours
};

/// Scores one shape. Throws InputError as the file comment says.
ShapeLandmarkScore score_shape_landmarks(const ShapeLandmarks& landmarks, const ShapeDetections& detections,
                                         const LandmarkParams& params = {});

/// What the scorer needs to know of a class beyond its landmarks.
struct LandmarkClass {
  std::string name;
  /// The articulations a shape of the class has (0: not given: no articulation ratio).
  std::size_t articulations = 0;
  /// Every extremity of the class is a tip landmark: tip precision is meaningful (it counts).
  bool tips_complete = false;
};

/// The classes of the research landmarks (landmarks-dev.tar.xz, named as in shapes/classes.csv),
/// from its README.md: articulations of Human 13, Teddy 7, Hand 15, Armadillo 16 and Fourleg 15
/// (the README's "Four-legged"); every extremity a tip landmark on Human and Octopus.
std::vector<LandmarkClass> landmark_dev_classes();

/// A row of the summary: one class, or all of them (micro or macro).
struct LandmarkSummaryRow {
  std::string name;  ///< the class, "micro" or "macro"
  std::size_t shapes = 0;
  std::size_t tips = 0, tips_found = 0, joints = 0, joints_found = 0;
  /// Feature points of the shapes that have tip landmarks, and of them those near a tip landmark
  /// (overall rows: of the classes whose tip precision counts).
  std::size_t feature_points = 0, feature_points_near_tip = 0;
  std::size_t articulations = 0;  ///< articulation contours of the row's shapes
  /// Class rows: LandmarkClass::articulations (0: not given); micro: the sum over the shapes of
  /// classes that give it; macro: 0.
  std::size_t class_articulations = 0;
  bool precision_counts = false;  ///< class rows: LandmarkClass::tips_complete; overall rows: true
  /// NaN where undefined (no tip, no joint, no feature point, no class count, no shape).
  double tip_recall = 0, tip_precision = 0, joint_recall = 0;
  /// Overall rows: tip precision over every class with tip landmarks (informative); class rows:
  /// tip_precision.
  double tip_precision_all = 0;
  double articulations_per_shape = 0;  ///< mean over the row's shapes (macro: over classes)
  /// articulations_per_shape / class_articulations (micro: articulations of the shapes of classes
  /// with a count over the sum of their counts; macro: mean of the classes' ratios).
  double articulation_ratio = 0;
  /// Medians over the row's landmarks of the distance to the nearest detection / the diagonal
  /// (+inf where a shape has no detection; macro: mean of the classes' medians).
  double tip_distance_median = 0, joint_distance_median = 0;
};

struct LandmarkSummary {
  std::vector<LandmarkSummaryRow> classes;  ///< in order of their first shape
  LandmarkSummaryRow micro;                 ///< over landmarks (recall), feature points (precision), shapes
  LandmarkSummaryRow macro;                 ///< mean over the classes where the value is defined
};

/// Per class and overall. A class missing from `classes` has no articulation count and its
/// precision does not count.
LandmarkSummary summarize_landmark_scores(std::span<const ShapeLandmarkScore> scores,
                                          std::span<const LandmarkClass> classes);

}  // namespace reebshape
