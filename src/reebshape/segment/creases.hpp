/// \file
/// Concave creases: a watershed on a concavity measured at a scale cuts the shapes that have no limbs
/// (Mangan and Whitaker, 1999; minima rule: Hoffman and Richards, 1984).
///
/// Where people cut shapes that have no limbs: a mechanical part's boss off its base, a vase's
/// handle, a fish's fin. The minima rule of Hoffman and Richards ("Parts of recognition", Cognition
/// 1984) puts part boundaries on lines of negative curvature; here they are found by a watershed on
/// a concavity measured at a scale, after Mangan and Whitaker ("Partitioning 3D surface meshes using
/// watershed segmentation", TVCG 1999), who flood a curvature over the faces. Departures: the
/// concavity is the most concave principal curvature of the curvature tensor integrated over a ball
/// from the edges' dihedral angles (Cohen-Steiner and Morvan, "Restricted Delaunay triangulations
/// and normal cycle", SoCG 2003): robust on the slivers of CAD exports, where per-vertex cotan
/// curvature is not, it sees a rounded fillet as the same crease as a sharp edge, and a limb's root
/// (concave along the limb, convex around it) as concave, which the mean curvature does not; and
/// only the patches a band of strong concavity separates seed the flood (no over-segmentation by
/// noise).
///
/// Inputs: a mesh, its topology, CreaseParams.
/// Outputs: CreasePatches (per face its patch, the patch count, the concavity per face).
/// Throws: Error when the ball's radius is not positive (face_concavity).
/// Cost: O(F log F) for the flood, plus face_concavity's balls.
#pragma once

#include <cstdint>
#include <vector>

#include "reebshape/fields/concavity.hpp"
#include "reebshape/mesh/mesh.hpp"
#include "reebshape/mesh/topology.hpp"

namespace reebshape {

struct CreaseParams {
  ConcavityParams concavity;  ///< the ball of face_concavity (fields/concavity.hpp)
  /// A face is in a crease band when its concavity (see face_concavity) exceeds this. A sharp
  /// right-angled concave edge through the ball's centre scores 1/2, a 30-degree one 1/6; the
  /// inside of a cylinder of radius R scores r / 2R (r the ball's radius), a convex tube 0.
  double threshold = 0.05;
  /// Patches between crease bands seed the flood only when they hold this fraction of their
  /// component's area.
  double min_area = 0.01;
  /// ... and only when they bulge: their integrated mean curvature (from their own edges) over
  /// their boundary's length is at least this (pi/4 for a boss with a sharp rim; 0 for the flat
  /// floor of a cavity, which a concave ring encloses too but nobody calls a part).
  double min_convexity = 0.25;
};

struct CreasePatches {
  /// Per face: its patch, in [0, patch_count). A component with fewer than two seed patches is
  /// one patch.
  std::vector<std::uint32_t> face_patch;
  std::size_t patch_count = 0;
  std::vector<double> concavity;  ///< face_concavity
};

/// The surface cut along its concave creases: the patches of faces below the threshold that hold
/// at least min_area of their component and bulge (min_convexity) seed a priority flood in increasing
/// concavity (the watershed), so patches meet on the crease's ridge of concavity. O(F log F) plus the balls.
CreasePatches crease_patches(const Mesh& mesh, const Topology& topology, const CreaseParams& params = {});

}  // namespace reebshape
