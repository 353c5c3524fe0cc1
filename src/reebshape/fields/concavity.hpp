/// \file
/// Concavity at a scale, per face: the most concave principal curvature of the curvature tensor
/// integrated over a ball (Cohen-Steiner and Morvan, 2003).
///
/// From the edges' dihedral angles ("Restricted Delaunay triangulations and normal cycle", SoCG
/// 2003). Robust on the slivers of CAD exports, where per-vertex cotan curvature is not; it reads a
/// rounded fillet as the same crease as a sharp edge, and a limb's root (concave along the limb,
/// convex around it) as concave, which the mean curvature does not. The segmentation's crease cuts
/// (segment/creases.hpp) flood it.
///
/// Inputs: mesh, topology, the ball's radius.
/// Outputs: one value per face (and optionally the dihedral angle per edge).
/// Throws: Error when the radius is not positive.
/// Cost: O(F x faces in a ball), in parallel over the vertices.
#pragma once

#include <vector>

#include "reebshape/mesh/mesh.hpp"
#include "reebshape/mesh/topology.hpp"

namespace reebshape {

struct ConcavityParams {
  /// The ball's radius as a fraction of each component's size sqrt(area / 4 pi) (the radius of
  /// the sphere of the same area).
  double radius = 0.07;
};

/// Per face: the mean over its corners of 1/(2 pi r) times the largest eigenvalue, in the vertex's
/// tangent plane, of the integrated curvature tensor sum_e theta_e |e ∩ ball| e e^T / |e|^2 over
/// the edges reached from the vertex inside the ball of radius r around it (theta_e the signed dihedral
/// angle, positive where the surface folds inward): r/2 times the most concave principal curvature, averaged
/// over the ball. Scale-free: -r/2R on a sphere of radius R, 0 on a convex tube, r/2R inside a cylinder, 1/2
/// on a right-angled concave crease. Outward is told by each closed component's signed volume; open
/// components trust their winding. Edges that are boundary, non-manifold or between inconsistently wound
/// faces count 0. `edge_angle`, when given, receives theta_e per topology edge.
std::vector<double> face_concavity(const Mesh& mesh, const Topology& topology, const ConcavityParams& params,
                                   std::vector<double>* edge_angle = nullptr);

}  // namespace reebshape
