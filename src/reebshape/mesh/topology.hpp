/// \file
/// Combinatorial topology of a triangle mesh: edges, adjacency, boundary loops, components,
/// non-manifold elements and orientation, robust to non-manifold input.
///
/// Inputs: a triangle mesh (any: degenerate faces, non-manifold edges and vertices, several
/// components).
/// Outputs: Topology (conventions: see the struct).
/// Throws: Error when a vertex id is out of range (the readers check, so this is a bug guard).
/// Cost: O(n log n) (the edges are sorted).
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "reebshape/mesh/mesh.hpp"

namespace reebshape {

/// Compressed sparse rows: row i is values[offsets[i] .. offsets[i+1]).
struct Csr {
  std::vector<std::uint32_t> offsets{0};
  std::vector<std::uint32_t> values;

  std::size_t rows() const { return offsets.size() - 1; }
  std::span<const std::uint32_t> row(std::size_t i) const {
    return {values.data() + offsets[i], values.data() + offsets[i + 1]};
  }
};

inline constexpr std::uint32_t kInvalid = 0xffffffffu;

/// A consistent orientation of each patch: a maximal set of proper faces connected through
/// manifold edges. Breadth-first from the patch's lowest face id, which keeps its orientation.
struct PatchOrientation {
  std::vector<std::uint32_t> face_patch;        ///< per face; kInvalid for a face with a repeated id
  std::vector<std::uint8_t> flip;               ///< 1 if the face must be reversed to agree with its patch
  std::vector<bool> patch_orientable;           ///< false if some manifold edge could not be made to agree
  std::vector<std::uint32_t> patch_first_face;  ///< lowest face id of each patch
};

/// Every face of the mesh is kept, in order; nothing is assumed manifold. Degenerate faces
/// (a repeated vertex id) contribute only their distinct edges.
///
/// Conventions (see topology.cpp for the reasons):
/// - A "proper" face has three distinct vertex ids. Faces with a repeated id count in
///   edge_faces (so they can make an edge non-manifold) but are in no vertex link and carry no
///   orientation.
/// - Non-manifold vertex (as CGAL / libigl): a referenced vertex whose link (the opposite sides
///   of its proper faces) is not a single cycle or a single path. Every endpoint of a
///   non-manifold edge is therefore non-manifold (its link has a node of degree > 2). A vertex
///   used only by faces with repeated ids has an empty link and is not reported.
/// - Orientation propagates only across manifold edges (two faces, both proper); non-manifold
///   edges neither propagate nor contradict it.
/// - Boundary loops: see boundary_loops.
struct Topology {
  std::size_t vertex_count = 0;
  std::size_t face_count = 0;
  /// Undirected edges (a < b), sorted lexicographically.
  std::vector<std::array<std::uint32_t, 2>> edges;
  /// Per face, the edge ids of (v0,v1), (v1,v2), (v2,v0); kInvalid for a collapsed side.
  std::vector<std::array<std::uint32_t, 3>> face_edges;
  Csr vertex_faces;     ///< faces around each vertex, ascending
  Csr vertex_vertices;  ///< neighbours of each vertex, ascending
  Csr edge_faces;       ///< faces on each edge, ascending (1 = boundary, 2 = manifold, >2 non-manifold)
  /// Per half-edge h = 3 * face + side: the half-edge of the other face on the same edge when
  /// the edge has exactly two faces, both proper; kInvalid otherwise. Lets code walk around a
  /// vertex or across the surface without touching edge_faces.
  std::vector<std::uint32_t> half_edge_twin;

  /// Boundary loops as closed vertex sequences (first vertex not repeated). Where a boundary is
  /// not a simple cycle (a vertex on several boundary edges), loops are cut at such vertices
  /// deterministically so that every boundary edge lies on exactly one loop.
  ///
  /// At a vertex with more than two boundary edges, the edges are paired across the gaps
  /// between the fans of faces around it: the edge entering the vertex at the end of one fan
  /// continues with the edge leaving it at the start of the next fan (fans ordered by lowest
  /// face id). With two fans this is exact: a bow-tie has one loop (a figure eight) and two
  /// holes touching at a vertex give two loops, so (2 - chi - loops) / 2 stays the genus.
  /// With three or more fans the true cyclic order of the fans is geometric, so the split into
  /// loops is deterministic but may differ from the geometry (every edge is still on one loop).
  /// A vertex with an odd number of boundary edges (only possible next to a non-manifold edge
  /// or a face with a repeated id) leaves an open chain: it is listed with both end vertices
  /// (one more vertex than edges) and boundary_loop_closed is false for it. Open chains come
  /// first (from their lower unpaired end), then closed loops, each starting at its lowest
  /// boundary edge id in that edge's face direction.
  std::vector<std::vector<std::uint32_t>> boundary_loops;
  std::vector<bool> boundary_loop_closed;     ///< per loop; false for an open chain
  std::vector<std::uint32_t> boundary_edges;  ///< edge ids with exactly one face, ascending

  /// Connected components through shared vertices (so a bow-tie is one component).
  std::vector<std::uint32_t> face_component;    ///< per face
  std::vector<std::uint32_t> vertex_component;  ///< per vertex; kInvalid if unreferenced
  std::size_t component_count = 0;

  std::vector<std::uint32_t> non_manifold_edges;  ///< edge ids with more than two faces
  /// Vertex ids whose star is not one fan (disk or half-disk); see the conventions above.
  std::vector<std::uint32_t> non_manifold_vertices;
  /// Per component: consistently orientable across its manifold edges.
  std::vector<bool> component_orientable;
  /// Consistent orientation of each patch (what component_orientable is derived from).
  PatchOrientation orientation;

  std::size_t boundary_edge_count() const;
  /// Edge id of {a, b}, or kInvalid.
  std::uint32_t find_edge(std::uint32_t a, std::uint32_t b) const;
};

/// Builds the topology in O(n log n). Vertex ids must be < mesh.vertex_count() (readers check;
/// an out-of-range id throws Error rather than reading out of bounds).
Topology compute_topology(const Mesh& mesh);

/// Recomputes Topology::orientation (compute_topology already fills it).
PatchOrientation orient_patches(const Mesh& mesh, const Topology& topology);

}  // namespace reebshape
