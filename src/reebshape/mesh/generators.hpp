// Test surfaces with exactly known invariants, at any resolution. Orientable ones are oriented
// outward (counter-clockwise seen from outside; the disk faces +z). Invalid parameters throw Error.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "reebshape/mesh/mesh.hpp"

namespace reebshape {

/// Unit sphere: a subdivided icosahedron (subdivisions 0..10), 20 * 4^subdivisions faces,
/// 10 * 4^subdivisions + 2 shared vertices on the unit sphere. chi = 2.
Mesh make_sphere(int subdivisions);
/// Torus with major radius R, minor r, n x m quads split in two. chi = 0, genus 1.
Mesh make_torus(int n, int m, double R = 1.0, double r = 0.35);
/// Closed orientable surface of genus g >= 0: the boundary of a plate of (2g+1) x 3 x 1 unit
/// voxels with the g voxels (2k+1, 1) removed (holes separated by solid columns, so no edge or
/// vertex is pinched). Each voxel face is split into resolution x resolution quads:
/// (36g + 28) * resolution^2 faces, area 18g + 14, volume 5g + 3, chi = 2 - 2g.
Mesh make_genus_surface(int genus, int resolution);
/// Open cylinder, radius 1, height 2, n around, m along: two boundary loops, chi = 0.
Mesh make_cylinder(int n, int m);
/// Unit disk with n rings of `sectors` vertices around a centre: one boundary loop, chi = 1.
Mesh make_disk(int rings, int sectors);
/// Möbius strip, n quads along (n >= 3) and m across (m >= 1): one boundary loop of 2n edges,
/// chi = 0, non-orientable.
Mesh make_mobius(int n, int m);
/// Two triangle fans (two triangles each) sharing one vertex only (a bow-tie): vertex 0 is the
/// one non-manifold vertex; one boundary loop of 8 edges passing through it twice, chi = 1.
Mesh make_bowtie();
/// Three triangles sharing one edge (0, 1): one non-manifold edge, two non-manifold vertices.
Mesh make_nonmanifold_edge();
/// Concatenation of meshes (several components), faces in order; polygon maps are carried.
Mesh merge_meshes(const std::vector<Mesh>& parts);
/// Translates a mesh (for placing parts side by side).
Mesh translated(Mesh mesh, Vec3 offset);

// ---- Shapes of known geometry for constriction (neck) detection ----

/// Closed genus-0 surface of revolution around the z axis: the profile r = radius(z) for z in
/// [0, length], with one pole vertex at (0, 0, 0) and one at (0, 0, length) and `rings` rings of
/// `sectors` vertices between them (rings * sectors + 2 vertices, 2 * rings * sectors faces,
/// chi = 2), outward. Rings are evenly spaced in arc length along the profile curve (from pole to
/// pole), so rounded caps are sampled as finely as the sides. Precondition: radius(z) > 0 and
/// finite strictly inside (0, length), checked at the samples (throws Error). radius(0) and
/// radius(length) are never evaluated (the ends are the poles); profiles should close on the axis
/// there (radius -> 0), otherwise the flat end disk gets almost no rings.
/// Needs rings >= 1, sectors >= 3, length > 0.
Mesh make_revolution(const std::function<double(double)>& radius, double length, int rings, int sectors);

/// Profile of a capsule along z in [0, length]: a cylinder of `radius` with hemispherical caps;
/// total length `length` >= 2 * radius (== is a sphere). Volume pi r^2 (length - 2r) + 4/3 pi r^3.
std::function<double(double)> capsule_profile(double radius, double length);
/// Capsule profile times (1 - neck_depth * exp(-((z - neck_z) / neck_width)^2)): a smooth neck
/// at height neck_z. Needs 0 <= neck_depth < 1 and neck_width > 0.
std::function<double(double)> necked_capsule_profile(double radius, double length, double neck_z,
                                                     double neck_depth, double neck_width);
/// Rounded cone ("ice-cream cone"): the convex hull of a ball of `radius` resting on z = 0 (centre
/// (0, 0, radius)) and the apex (0, 0, length). The profile is the ball's arc up to the tangency
/// height radius * (1 + sin a), then a straight line to the apex, with sin a = radius / (length -
/// radius) the half-angle. Needs length > 2 * radius > 0.
std::function<double(double)> cone_profile(double radius, double length);

/// make_revolution of the profiles above.
Mesh make_capsule(double radius, double length, int rings, int sectors);
Mesh make_necked_capsule(double radius, double length, double neck_z, double neck_depth, double neck_width,
                         int rings, int sectors);
Mesh make_cone(double radius, double length, int rings, int sectors);

/// Polygonizes the zero level set of `sdf` (negative inside) by marching tetrahedra on the grid
/// lo + cell * (i, j, k) covering [lo, hi] (hi rounded up to a whole number of cells); each cube is
/// split into the 6 tetrahedra around its main diagonal (the same split in every cube, so
/// neighbours agree). One vertex per crossed grid edge, shared by all its tetrahedra; faces point
/// toward increasing sdf; no face repeats a vertex. Grid values exactly 0 count as tiny positive
/// and grid points on the box's faces as outside, so the result is always a closed edge-manifold
/// surface (clipped to the box if the set is not inside it); vertices are kept at least 1e-3 cell
/// from grid points so no face collapses. Needs hi > lo, cell > 0, at most 2^28 grid points and a
/// finite sdf at every grid point (throws Error).
Mesh make_implicit_surface(const std::function<double(Vec3)>& sdf, Vec3 lo, Vec3 hi, double cell);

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
