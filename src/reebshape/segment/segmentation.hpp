/// \file
/// Topology-driven hierarchical segmentation on the enhanced topological skeleton (Tierny,
/// Vandeborre, Daoudi, 2007).
///
/// After "Topology driven 3D mesh hierarchical segmentation" (SMI 2007): cut the surface along the
/// Reeb graph's arc boundaries and along the constriction contours, merge the pieces by perceptual
/// rules, and order what is left in a hierarchy from the shape's core.
/// Method, rules and departures: docs/segmentation.md.
///
/// Inputs: a mesh, its topology, the field, its Reeb graph (and simplification), the enhanced
/// skeleton built on them, SegmentationParams.
/// Outputs: Segmentation (four levels of face labels, their segments, the raw pieces, the
/// K-segment labels when asked for, junction cuts, notes).
/// Throws: InputError when the graph has no arc (no face with three distinct vertices: nothing to
/// cut); Error when the inputs do not belong together.
/// Cost: O(n log n) plus the refinement along the cut levels (cut_at_levels) and its re-sweep.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "reebshape/segment/creases.hpp"
#include "reebshape/skeleton/skeleton.hpp"

namespace reebshape {

struct SegmentationParams {
  /// A piece below this fraction of its component's area merges into the neighbour it shares
  /// the longest boundary with (bands left between a saddle and a nearby constriction, bumps).
  double min_area = 0.005;
  /// A piece that holds a maximum of f and no minimum (where the distance fronts from the feature
  /// points collide: not a part a person names) merges into its longest-boundary neighbour, unless
  /// a constriction bounds it.
  bool merge_collision_caps = false;
  /// A cut at a Reeb node (not at a constriction) is kept only where it separates a protrusion:
  /// when border length^2 / (area of the smaller side) exceeds this, the smaller side is merged
  /// into the other. An elongated part of girth P and length L scores about P / L; a cap of a
  /// sphere 2 pi to 4 pi; a cut across a smooth body more. 0 keeps every node cut.
  double flat_cut = 12.0;
  /// Score a region by all its node-cut borders together (true) or each border alone (false).
  bool flat_cut_whole_border = false;
  /// Junction cuts: walking an arc from its extremum (a tip), past the tip's cap, the first
  /// contour whose perimeter grows by this factor within `junction_window` contour radii of
  /// centroid travel is where a limb meets a body without narrowing (a table's leg meeting its
  /// top, a finger the palm): the arc is cut there. 0: no junction cuts.
  double junction_growth = 1.5;
  double junction_window = 2.0;
  /// Also cut along concave creases (creases.hpp): the raw pieces are split by the crease
  /// patches, and crease borders are strong (kept by the merging rules, like constrictions).
  bool crease_cuts = true;
  CreaseParams creases;
  /// 0: the method chooses (the finest level); K > 0: the finest level merged down to K segments
  /// per mesh (smallest segment into its longest-boundary neighbour first).
  int segments = 0;
};

/// A cut where a limb meets a body (see SegmentationParams::junction_growth).
struct JunctionCut {
  std::uint32_t arc = 0, sample = 0;
  double f = 0, perimeter = 0;
  std::vector<Vec3> contour;
  bool closed = false;
};

/// Why two segments are separate.
enum class CutKind : std::uint8_t {
  node,         ///< a Reeb graph node's level (a topological transition)
  constriction  ///< a constriction contour
};

/// One segment of one level of the hierarchy.
struct Segment {
  std::int32_t level = 0;
  std::int32_t parent = -1;  ///< the segment of the level above that contains it; -1 at level 0
  std::vector<std::int32_t> children;
  std::size_t faces = 0;
  double area = 0;
  std::uint32_t component = 0;  ///< the graph component (mesh piece) it lies in
  bool core = false;            ///< the core of its component (level >= 1)
  /// The constrictions (indices into EnhancedSkeleton::constrictions) on its boundary.
  std::vector<std::uint32_t> constrictions;
  /// Length of its boundary with other segments of the same level.
  double boundary_length = 0;
};

struct SegmentationLevel {
  std::vector<std::int32_t> face_label;  ///< per input face: an id in [0, segment_count), file order
  std::vector<std::int32_t> segments;    ///< the ids in `Segmentation::segments` of its segments
};

/// Levels: 0 = one segment per component; 1 = core and limbs; 2 = limbs cut at their topological
/// transitions (Reeb nodes); 3 = every remaining constriction and crease. Every level partitions the same
/// faces; a level's segments are unions of the next level's.
struct Segmentation {
  std::vector<SegmentationLevel> levels;
  std::vector<Segment> segments;  ///< all levels, level by level
  /// Per input face: the raw piece (an (arc, band between constrictions) of the skeleton) holding
  /// most of its area, before any merging.
  std::vector<std::int32_t> raw_label;
  std::size_t raw_pieces = 0;
  std::size_t merged_small = 0, merged_caps = 0, merged_flat = 0;
  /// The level `SegmentationParams::segments` asked for (K segments), when it was given.
  std::vector<std::int32_t> requested_label;
  std::vector<JunctionCut> junctions;  ///< the junction cuts made
  std::size_t crease_patches = 0;      ///< patches the concave creases cut the surface into
  std::vector<std::string> notes;      ///< e.g. "no constriction and no Reeb node cut: one segment"
};

/// Segments `mesh` from its enhanced skeleton `sk` = compute_enhanced_skeleton(mesh, topology,
/// field, graph, simplified, ...). `graph` is the unsimplified graph of (mesh, field);
/// `simplified` its simplification if the skeleton was built on it.
/// The cut is exact: the mesh is refined along every node level and every constriction level
/// (cut_at_levels), each refined face gets its arc (the contour through its barycentre) and its
/// band between the arc's constrictions, and each input face the piece holding most of its area.
/// O(n log n) plus the refinement; no mesh is ever left unlabelled (faces with a repeated vertex
/// id take a neighbour's label, or 0). Throws InputError when the graph has no arc (no face with
/// three distinct vertices: nothing to cut), Error when the inputs do not belong together.
Segmentation segment_mesh(const Mesh& mesh, const Topology& topology, const ScalarField& field,
                          const ReebGraph& graph, const ReebSimplification* simplified,
                          const EnhancedSkeleton& sk, const SegmentationParams& params = {});

}  // namespace reebshape
