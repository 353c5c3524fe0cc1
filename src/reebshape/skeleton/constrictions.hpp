/// \file
/// Constrictions: the contours where the shape narrows, minima of a contour measure along each arc
/// (Tierny, Vandeborre, Daoudi, 2008).
///
/// Inputs: one arc's profile (levels, the measure g, perimeters, centroids) and ConstrictionParams.
/// Outputs: the constrictions of the arc (sample, smoothed g, prominence), in increasing f.
/// Throws: Error when the profile's arrays differ in size.
/// Cost: O(n log n) in the number of samples.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "reebshape/mesh/vec3.hpp"

namespace reebshape {

/// The curves of one arc, in increasing f (one entry per contour sample).
struct ArcProfile {
  std::span<const double> f;          ///< levels
  std::span<const double> g;          ///< the measure the constrictions are minima of
  std::span<const double> perimeter;  ///< contour lengths
  std::span<const Vec3> centroid;     ///< contour centroids (distances along the arc)
  double lo = 0, hi = 0;              ///< the arc's f-range (its end nodes' values)
};

struct ConstrictionParams {
  /// Gaussian smoothing of g(f) and P(f) before looking for minima, sigma in samples (0: none).
  double smoothing = 1.0;
  /// True for the curvature g: only negative minima count (a neck is hyperbolic, Tierny et al.),
  /// and prominence is absolute (g is a dimensionless index). False (perimeter, area): any local
  /// minimum, with prominence relative to the minimum's value.
  bool negative_only = true;
  /// Smallest prominence: how far g rises on the lower of its two sides before reaching a value
  /// below the minimum (or the arc's end); or, if larger, its depth below the line joining those
  /// two peaks (a joint on a slope of g, e.g. a knee above a foot whose contours are more negative).
  double min_prominence = 0.005;
  /// Smallest rise of g on the lower side of the minimum (the topographic prominence), in g's
  /// units (relative to the minimum for perimeter and area).
  double min_rise = 0.002;
  /// Minima in the first or last `end_margin` of the arc's f-range are dropped: contours next to a
  /// node are shaped by the junction, not by the limb.
  double end_margin = 0.05;
  /// The girth supports a minimum of g rather than vetoing it: from the narrowest contour next to
  /// the minimum (downhill in perimeter, at most half the window away), each side within
  /// `neck_window` contour radii either rises to (1 + girth_rise) times its perimeter, falls to
  /// 1/(1 + girth_rise) of it, or neither. Falling on both sides (a bulge) rejects the minimum;
  /// falling on one (a tentacle's taper, a tube closing into its cap) asks `taper_prominence`.
  /// ProfileMinimum::neck is the stricter test: the girth rises by the factor on both sides of
  /// the narrowest contour next to the minimum, no contour on the way `perimeter_tolerance` thinner.
  double neck_window = 3.0;
  double girth_rise = 0.025;
  double perimeter_tolerance = 0.1;
  double taper_prominence = 0.05;
  /// Non-maximum suppression: of two minima closer than `suppression` times the smaller of their
  /// contour radii along the arc, the deeper is kept.
  double suppression = 1.5;
};

/// One constriction found on an arc profile.
struct ProfileMinimum {
  std::uint32_t sample = 0;  ///< index into the profile
  double g = 0;              ///< smoothed g at it
  double prominence = 0;
  bool neck = false;  ///< a narrowing: see ConstrictionParams (girth_rise, perimeter_tolerance)
};

/// The constrictions of one arc, in increasing f. O(n log n) in the number of samples.
std::vector<ProfileMinimum> find_constrictions(const ArcProfile& profile,
                                               const ConstrictionParams& params = {});

/// Gaussian smoothing with sigma in samples, truncated at 3 sigma, renormalized at the ends.
std::vector<double> smooth_profile(std::span<const double> values, double sigma);

}  // namespace reebshape
