/// \file
/// Limb junctions: where a limb meets the body (a shoulder, a hip, a leg base of a four-legged
/// animal, a finger base), the contour of the limb's arc next to the saddle where it joins.
///
/// The enhanced skeleton of Tierny, Vandeborre and Daoudi (2008) cuts arcs only at constrictions;
/// a limb that meets the body without narrowing (a teddy's arm, a dog's leg) has none there. Here a
/// limb is a branch of a join saddle (one of the two or more arcs coming up into it: f rises from
/// the extremities to the core for the features, geodesic and integral fields) that carries at most
/// `max_share` of the branches' total girth next to the saddle (two legs meeting are both limbs,
/// 1/2 each; a torso meeting an arm is not, the arm is). Its junction is the closed contour nearest
/// to `offset` contour radii below the saddle's level (distance along the arc's centroids), in the
/// arc's half next to the saddle: the limb's last whole contour before it merges into the body. On
/// the development landmarks the marked junctions (outer limb-body points) lie 0 to 1 contour
/// radius from the saddle end (docs/landmarks.md).
///
/// Inputs: per arc, its contour samples; the graph's arcs and node types; JunctionParams.
/// Outputs: the junctions (arc, sample, saddle, girth share), by arc then sample.
/// Throws: nothing.
/// Cost: O(total samples).
#pragma once

#include <cstdint>
#include <vector>

#include "reebshape/reeb/reeb_graph.hpp"
#include "reebshape/skeleton/contour_samples.hpp"

namespace reebshape {

struct JunctionParams {
  bool enabled = true;
  /// Also the branches above split saddles (for fields whose core is not their maximum, e.g. a
  /// height function, where limbs may hang above a split).
  bool splits = false;
  /// A limb carries at most this share of its saddle's branches' girth (perimeter).
  double max_share = 0.6;
  /// The same for a branch that does not end at an extremum, at a core saddle (whose arc on the
  /// other side ends at an extremum: the body's centre, for the features field): there the body's
  /// halves meet, of about equal girth.
  double core_share = 1.0 / 3;
  /// The junction contour's distance below the saddle's level, in contour radii (P/2π) along the arc.
  double offset = 0.25;
  /// Where the contours there are still the saddle's flare (radius above `max_widening` times the
  /// limb's own: the median over the arc's far half), the junction is the first past it; none when
  /// no contour of the arc is that thin.
  double max_widening = 2.5;
  /// A limb is at least this many of its radii long from the junction to the arc's far end (0: not
  /// tested). It removes the loops across a palm between two saddles, but on the development
  /// four-legged animals the leg junctions the landmarks mark lie on such short arcs (recall 0.65
  /// to 0.22 at 1), so it is off by default.
  double min_length = 0;
};

struct ArcJunction {
  std::uint32_t arc = 0, sample = 0;
  std::uint32_t node = 0;  ///< the saddle
  double share = 0;        ///< the limb's share of the branches' girth
};

/// The limb junctions of `graph` from the contour samples of its arcs (`samples[a]` in increasing f).
std::vector<ArcJunction> find_junctions(const ReebGraph& graph,
                                        const std::vector<std::vector<ContourSample>>& samples,
                                        const JunctionParams& params = {});

}  // namespace reebshape
