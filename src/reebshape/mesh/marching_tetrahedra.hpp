/// \file
/// A polygonizer of implicit surfaces (marching tetrahedra), for test shapes built from signed
/// distances (the part shapes of eval/part_shapes.hpp, the capsule hand).
///
/// Inputs: a signed distance (negative inside), a box and a grid spacing.
/// Outputs: a closed edge-manifold triangle mesh.
/// Throws: Error on bad parameters or a non-finite sdf.
/// Cost: one sdf evaluation per grid point, O(grid points) memory for one slab of values.
#pragma once

#include <functional>

#include "reebshape/mesh/mesh.hpp"

namespace reebshape {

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

}  // namespace reebshape
