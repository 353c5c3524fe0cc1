/// \file
/// Limb junctions: where a limb meets the body, the first contour past the widening that joins it
/// to the saddle (the articulation at a shoulder, a hip, a leg base of a four-legged animal).
///
/// The enhanced skeleton of Tierny, Vandeborre and Daoudi (2008) cuts arcs only at constrictions;
/// a limb that meets the body without narrowing (a teddy's arm, a dog's leg) has none there. Its
/// articulation is where the flare of contours toward the saddle ends: walking from the saddle
/// into the limb, the first contour where the contour radius r changes slowly along the arc's
/// centroids (|dr/ds| at most `max_slope`) after a widening of at least `min_widening`.
///
/// Inputs: one arc's profile (constrictions.hpp's ArcProfile), which end is the saddle, JunctionParams.
/// Outputs: the junction's sample and its widening, if the arc has one.
/// Throws: Error when the profile's arrays differ in size.
/// Cost: O(n) in the number of samples.
#pragma once

#include <cstdint>
#include <optional>

#include "reebshape/skeleton/constrictions.hpp"

namespace reebshape {

struct JunctionParams {
  bool enabled = true;
  /// The widening is over where |dr/ds| ≤ max_slope (r = P/2π, s the length along the smoothed
  /// centroids): tan 30°, a surface within 30° of the limb's axis.
  double max_slope = 0.577;
  /// Only where the contour next to the saddle is this many times wider (in radius) than the
  /// junction's contour: a limb that really flares into the body, not a trunk going on.
  double min_widening = 1.3;
  /// The junction lies in the half of the arc next to the saddle (a limb's base, not its tip).
  double max_fraction = 0.5;
};

struct ProfileJunction {
  std::uint32_t sample = 0;  ///< index into the profile
  double widening = 0;       ///< r at the saddle end over r at the junction
};

/// The junction of an arc whose saddle is its upper end (`saddle_at_upper`) or its lower end.
std::optional<ProfileJunction> find_junction(const ArcProfile& profile, bool saddle_at_upper,
                                             const JunctionParams& params = {});

}  // namespace reebshape
