/// \file
/// The sub-mesh made of a subset of the faces: what a segment, a band or a chart is cut out as.
///
/// Inputs: a mesh and face ids.
/// Outputs: a mesh over the vertices those faces use (in increasing id), optionally each vertex's
/// id in the input.
/// Throws: Error on a face id out of range.
/// Cost: O(V + faces).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "reebshape/mesh/mesh.hpp"

namespace reebshape {

/// The faces `faces` of `mesh` (in the given order; a face listed twice is copied twice) over a
/// compact set of vertices: the vertices they use, in increasing order of their id in `mesh`.
///   faces          face ids of `mesh`
///   vertex_origin  if not null, receives per vertex of the result its id in `mesh`
/// The result's triangle_polygon names each triangle's source polygon of `mesh` (polygon_count is
/// kept), so writers still know where every face came from. O(V + faces).
/// Throws Error on a face id out of range.
Mesh extract_submesh(const Mesh& mesh, std::span<const std::uint32_t> faces,
                     std::vector<std::uint32_t>* vertex_origin = nullptr);

}  // namespace reebshape
