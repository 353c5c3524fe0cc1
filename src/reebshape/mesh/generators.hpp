/// \file
/// Test surfaces with exactly known invariants, at any resolution (spheres, tori, genus-g plates,
/// cylinders, disks, Möbius strips, non-manifold fans, surfaces of revolution with known necks).
///
/// Orientable ones are oriented outward (counter-clockwise seen from outside; the disk faces +z).
///
/// Inputs: resolutions and sizes.
/// Outputs: meshes whose counts, Euler characteristic, genus, area and volume are stated per
/// function.
/// Throws: Error on invalid parameters.
/// Cost: linear in the faces made.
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

}  // namespace reebshape
