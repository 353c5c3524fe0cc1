/// \file
/// Benchmark fixtures with a known answer: a capsule hand whose necks are known (constriction
/// detection) and shapes of named parts whose true part per face is known (segmentation).
///
/// Built by marching tetrahedra from signed distances (mesh/marching_tetrahedra.hpp).
///
/// Inputs: a grid spacing.
/// Outputs: meshes, and the truth (neck positions, part per face).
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
