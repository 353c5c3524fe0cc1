/// \file
/// Benchmark fixtures with a known answer: a capsule hand whose necks and finger bases are known and
/// a four-legged animal whose leg bases, knees, neck, head and tail bases are known (constriction and
/// junction detection), and shapes of named parts whose true part per face is known (segmentation).
///
/// Built by marching tetrahedra from signed distances (mesh/marching_tetrahedra.hpp).
///
/// Inputs: a grid spacing.
/// Outputs: meshes, and the truth (articulation positions, part per face).
/// Throws: Error on bad parameters.
/// Cost: that of make_implicit_surface (0.15 to 0.3 s at 46k to 142k faces).
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "reebshape/mesh/mesh.hpp"

namespace reebshape {

/// A hand (palm in the z = 0 plane, fingers toward +y, thumb toward -x), genus 0, one piece: the
/// smooth union (polynomial smooth-min, k = 0.3 finger radius) of a palm, the points within 0.15 of
/// the rectangle [-0.48, 0.48] x [-0.4, 0.4] (1.26 x 1.1 x 0.3), and five straight digits of radius
/// 0.12, each a chain of three capsule segments (phalanges) from a base inside the palm; the radius
/// dips by 25 % at the two joints between segments (a Gaussian of width 0.05 along the digit, like
/// make_necked_capsule), so each joint is a neck of radius 0.09. Fingers fan out by -12, -4, 4 and
/// 12 degrees; lengths 0.8 to 1 from their bases. Extent about [-1.24, 0.77] x [-0.55, 1.52] x [-0.15,
/// 0.15]. Signed "distance" (not exact near the necks and blends): negative inside.
double capsule_hand_sdf(Vec3 p);
/// make_implicit_surface of capsule_hand_sdf over its bounding box. cell 0.035 gives ~46k faces,
/// 0.02 ~142k (0.15 to 0.3 s on one core).
Mesh make_capsule_hand(double cell);
/// The ten necks of capsule_hand_sdf, on the digits' axes at the joints: for each digit (thumb,
/// index, middle, ring, little) its two joints, base first, so necks[2d + 1] - necks[2d] points
/// along digit d toward its tip.
std::vector<Vec3> capsule_hand_necks();
/// The five finger bases of capsule_hand_sdf: where each digit's axis leaves the palm (thumb, index,
/// middle, ring, little). With the ten necks, the hand's articulations (it has no forearm, so no wrist).
std::vector<Vec3> capsule_hand_finger_bases();

/// The articulations of the four-legged animal (four_legged_sdf: body along x, head toward +x, up
/// +z, legs down), from its primitives (not from a mesh).
struct FourLeggedTruth {
  /// Where each leg's axis leaves the body's ellipsoid (front left, front right, hind left, hind
  /// right; left is +y): the leg-body junctions.
  std::vector<Vec3> leg_bases;
  /// Per leg (same order), the knee: the neck of the leg's radius, on its axis.
  std::vector<Vec3> knees;
  /// The feet: the leg axes' lower ends (the caps' centres).
  std::vector<Vec3> feet;
  Vec3 neck_base{};  ///< where the neck's axis leaves the body's ellipsoid
  Vec3 head_base{};  ///< where the neck's axis enters the head's ellipsoid (the neck meets the head)
  Vec3 tail_base{};  ///< where the tail's axis leaves the body's ellipsoid
  Vec3 head_tip{}, tail_tip{};  ///< the head's front (+x) and the tail axis' end
  double leg_radius = 0, knee_radius = 0, neck_radius = 0, tail_radius = 0;
  /// The articulations: 4 leg bases, 4 knees, neck base, head base, tail base.
  std::size_t articulation_count() const { return leg_bases.size() + knees.size() + 3; }
};

/// A four-legged animal, genus 0, one piece: the smooth union (polynomial smooth-min, k = 0.3 of
/// the thinner part's radius) of
/// - a body: the ellipsoid of semi-axes 1 x 0.42 x 0.38 around the origin (its length along x);
/// - four legs of radius 0.12 (under a third of the body's smallest semi-axis), capsules from
///   (+-0.62, +-0.22, 0) inside the body, under its four corners, 1.2 long, splayed outward by
///   atan(0.12) = 6.8 degrees from -z; each leg's radius dips by 25 % at its knee, 0.72 along its
///   axis (a Gaussian of width 0.05 along the leg, like the capsule hand's joints: a neck of radius
///   0.09, about 0.5 below the body's surface; the foot's end is another 0.6 down);
/// - a neck of radius 0.13, a capsule from (0.72, 0, 0.08) inside the body, 0.72 long up and forward
///   (direction (1, 0, 1.2)), and a head: the ellipsoid of semi-axes 0.28 x 0.17 x 0.18 around the
///   neck's end + (0.1, 0, 0.03), wider than the neck, so the neck narrows the shape at both ends;
/// - a thin tail of radius 0.05, a capsule from (-0.85, 0, 0.08) inside the body to (-1.6, 0, 0.42).
/// Extent about [-1.65, 1.56] x [-0.48, 0.48] x [-1.33, 0.84]; bounding-box diagonal about 4.
/// Signed "distance" (not exact near the knees, the blends and the ellipsoids): negative inside.
double four_legged_sdf(Vec3 p);
/// make_implicit_surface of four_legged_sdf over its bounding box (in 0 < cell <= 0.1). cell 0.035
/// gives ~60k faces.
Mesh make_four_legged(double cell);
/// The articulations of four_legged_sdf.
FourLeggedTruth four_legged_truth();

/// A shape of named parts, each a signed distance (negative inside), for segmentation tests with a
/// known answer: the surface is the zero set of the plain union (min), so parts meet at creases,
/// and each face's true part is the one whose distance is smallest at its centroid.
struct PartShape {
  std::vector<std::function<double(Vec3)>> parts;
  std::vector<std::string> names;
  Vec3 lo, hi;  ///< a box holding the shape
};
/// A chair: seat, back and four cylindrical legs (6 parts), about 0.5 x 0.5 x 1.
PartShape chair_shape();
/// A machined bracket: a base plate, a block and a cylindrical boss on it (3 parts meeting at concave
/// right-angled creases, no narrowing), about 1 x 0.7 x 0.6.
PartShape bracket_shape();
/// A cup: an open cylinder with a bottom and a half-torus handle (2 parts; genus 1), about 1.1 x 0.8 x 0.8.
PartShape cup_shape();
/// An "octopus": an ellipsoid head and eight capsule tentacles (9 parts), about 2 x 2 x 0.8.
PartShape octopus_shape();
/// make_implicit_surface of the union at grid spacing `cell` (in 0..0.1).
Mesh make_part_shape(const PartShape& shape, double cell);
/// Per face, the index of its true part (see PartShape).
std::vector<std::int32_t> part_labels(const PartShape& shape, const Mesh& mesh);

}  // namespace reebshape
