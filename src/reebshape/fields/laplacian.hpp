/// \file
/// Cotangent Laplacian, lumped mass and the per-face gradient data of a triangulation given by edge
/// lengths (Pinkall and Polthier, 1993), so the same code serves the mesh and its intrinsic
/// Delaunay triangulation.
///
/// Inputs: a LengthTriangulation (a mesh's own metric, or intrinsic_delaunay's) and CotanParams.
/// Outputs: CotanOperators (stiffness, mass, used faces, gradient data).
/// Throws: nothing (degenerate faces are skipped, not clamped).
/// Cost: O(V + F).
#pragma once

#include <Eigen/SparseCore>
#include <array>
#include <cstdint>
#include <vector>

#include "reebshape/mesh/mesh.hpp"

namespace reebshape {

/// Connectivity plus a metric given by edge lengths only (Fisher, Springborn, Schröder,
/// Bobenko, "An algorithm for the construction of intrinsic Delaunay triangulations with
/// applications to digital geometry processing", SGP 2007).
///   triangles  F triples of vertex ids (< vertex_count)
///   lengths    F triples: lengths[f][k] is the length of side (v_k, v_{k+1 mod 3}) of face f
struct LengthTriangulation {
  std::size_t vertex_count = 0;
  std::vector<Triangle> triangles;
  std::vector<std::array<double, 3>> lengths;
};

/// The mesh's own metric: Euclidean lengths of the sides of every face (faces in mesh order).
LengthTriangulation length_triangulation(const Mesh& mesh);

/// Area of a triangle with side lengths a, b, c by Kahan's stable form of Heron's formula
/// (accurate for slivers); 0 when the lengths violate the triangle inequality, NaN if one is NaN.
double area_from_lengths(double a, double b, double c);

struct CotanParams {
  /// A face is skipped (no stiffness, no mass, no gradient) when its area is at most
  /// degenerate_epsilon * (longest side)^2, i.e. its height is below 2 * epsilon times its
  /// longest side, or when a length is not finite. Cotangents are not clamped: clamping would
  /// make the stiffness matrix indefinite; skipping keeps it positive semidefinite.
  double degenerate_epsilon = 1e-8;
};

/// Linear finite elements on the triangulation (Pinkall & Polthier 1993; MacNeal 1949).
///   stiffness    V x V, lower triangle only (column-major), K = -L: K_ij = -(cot a + cot b)/2 on
///                edges, K_ii = -sum of the row; positive semidefinite, constant null space per
///                face-connected component. Every diagonal entry is structurally present.
///   mass         V, barycentric lumped mass (a third of the area of each incident used face)
///   face_used    F, false for skipped (degenerate) faces
///   half_grad    F x 3 pairs: for a used face laid out in the plane (v0 at the origin, v1 on
///                +x, v2 above), half_grad[f][i] = A_f * grad(hat function of v_i); they sum
///                to 0. grad u on face f = sum_i u_i half_grad[f][i] / A_f.
struct CotanOperators {
  Eigen::SparseMatrix<double> stiffness;
  Eigen::VectorXd mass;
  std::vector<bool> face_used;
  std::vector<std::array<std::array<double, 2>, 3>> half_grad;
  double area = 0;  ///< total area of the used faces
};

CotanOperators assemble_cotan_operators(const LengthTriangulation& tri, const CotanParams& params = {});

}  // namespace reebshape
