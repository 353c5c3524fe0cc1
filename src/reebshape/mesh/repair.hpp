/// \file
/// Explicit, opt-in repairs of a mesh: weld, drop degenerate and duplicate faces, orient, drop
/// unreferenced vertices. Each is reported with counts; none runs unless asked.
///
/// Inputs: a mesh and RepairParams.
/// Outputs: the repaired mesh (the input is untouched) and a RepairReport (counts, per face its
/// origin, per input vertex its new id).
/// Throws: Error on an out-of-range vertex id or a negative / non-finite weld_epsilon.
/// Cost: O(n log n) (welding and the duplicate test sort; orientation computes a topology).
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "reebshape/mesh/mesh.hpp"

namespace reebshape {

/// Steps run in the order weld, degenerate, duplicate, orient, unreferenced (each on the result
/// of the previous one). The bounding-box diagonal is that of the input's referenced vertices.
struct RepairParams {
  /// Merge vertices closer than weld_epsilon * bbox_diagonal (deterministic: the lowest id wins).
  /// Precisely: clusters are the transitive closure of "distance <= tolerance" (a chain of close
  /// points merges even if its ends are far apart); each cluster becomes its lowest vertex id,
  /// whose position is kept. 0 merges exactly coincident points only. Non-finite positions are
  /// never merged. The merged-away vertices are removed (the others keep their order); other
  /// unreferenced vertices stay unless dropped below.
  std::optional<double> weld_epsilon;
  /// Repeated vertex id, or (after welding) area <= 1e-14 * diagonal^2, as analyze_mesh.
  bool drop_degenerate_faces = false;
  bool drop_duplicate_faces = false;  ///< same vertex set as an earlier face
  /// Make each orientable component's faces consistent: each patch (faces connected through
  /// manifold edges, see orient_patches) follows its lowest face, and a closed patch is turned
  /// outward (positive signed volume). Components that cannot be oriented are left untouched.
  bool orient_components = false;
  bool drop_unreferenced_vertices = false;
};

struct RepairReport {
  std::size_t welded_vertices = 0;  ///< vertices merged into another
  std::size_t dropped_degenerate_faces = 0;
  std::size_t dropped_duplicate_faces = 0;
  std::size_t flipped_faces = 0;
  std::size_t non_orientable_components = 0;      ///< left as they were
  std::size_t dropped_unreferenced_vertices = 0;  ///< not counting the welded-away ones
  /// For each face of the result, its index in the input (face order is preserved).
  std::vector<std::uint32_t> face_origin;
  /// For each vertex of the input, its index in the result (kInvalid if dropped). A welded vertex
  /// maps to the vertex it was merged into, so per-vertex data follows the faces.
  std::vector<std::uint32_t> vertex_map;
};

/// Returns the repaired mesh; the input is untouched. triangle_polygon is carried along (made
/// explicit when faces were dropped); polygon_count is kept. Throws Error on an out-of-range
/// vertex id or a negative / non-finite weld_epsilon.
Mesh repair_mesh(const Mesh& mesh, const RepairParams& params, RepairReport* report = nullptr);

}  // namespace reebshape
