/// \file
/// The enhanced topological skeleton E(f, g) (Tierny, Vandeborre, Daoudi, 2008).
///
/// "Enhancing 3D mesh topological skeletons with discrete contour constrictions", Visual Computer
/// 24(3), 2008: the Reeb graph of f with, along every arc, the geometric measures g of its contours,
/// the constrictions (negative minima of contour curvature), an embedding in space, and the
/// deformation skeleton (arcs cut at constrictions: joints and bones). Method, departures and
/// measurements: docs/skeleton.md.
///
/// Inputs: a mesh, its topology, the field, its Reeb graph and optionally its simplification,
/// SkeletonParams.
/// Outputs: EnhancedSkeleton (nodes, arcs with samples, measures and polylines, constrictions,
/// joints, bones, seconds per step).
/// Throws: InputError on bad parameters; Error when the graph or its simplification do not come from
/// this mesh and field.
/// Cost: one more sweep (O(n)), plus O(Σ |contours|) to trace them, plus the curvature index queries
/// (each O(faces inside its ball); MeasureParams::curvature_points per contour).
#pragma once

#include <cstdint>
#include <string_view>
#include <vector>

#include "reebshape/reeb/simplify.hpp"
#include "reebshape/skeleton/constrictions.hpp"
#include "reebshape/skeleton/contour_samples.hpp"
#include "reebshape/skeleton/junctions.hpp"
#include "reebshape/skeleton/measures.hpp"

namespace reebshape {

struct SkeletonParams {
  ContourSamplingParams sampling;
  MeasureParams measures;
  /// The g whose minima are the constrictions (curvature, as in the paper; perimeter or area
  /// look for plain minima of girth, with relative prominence).
  MeasureKind constriction_measure = MeasureKind::curvature;
  ConstrictionParams constrictions;
  /// For the curvature measure: constrictions are also looked for in g at this sphere radius
  /// (fraction of the contour radius, like MeasureParams::curvature_radius), kept where none of
  /// the main scale is close; 0 looks at one scale only. Costs a second set of index queries.
  double fine_curvature_radius = 0;
  JunctionParams junctions;
  /// Umbrella smoothing passes (weight 1/2) of each arc's polyline, ends fixed.
  int embedding_smoothing = 2;
  /// On a closed, edge-manifold, orientable mesh, a node whose position falls outside the surface
  /// (winding number below 1/2; e.g. the centroid of a small contour around an extremum on a
  /// concave patch) is moved inward along its vertex normal. O(F) per node tested.
  bool keep_nodes_inside = true;
};

struct SkeletonNode {
  std::uint32_t vertex = 0;  ///< the critical vertex of the Reeb node
  double value = 0;
  ReebNodeType type = ReebNodeType::minimum;
  Vec3 position{};  ///< mean centroid of the nearest contour of each incident arc
};

struct SkeletonArc {
  std::uint32_t from = 0, to = 0;         ///< lower and upper node
  std::vector<ContourSample> samples;     ///< in increasing f
  std::vector<ContourMeasures> measures;  ///< per sample
  std::vector<Vec3> polyline;             ///< from's position, the centroids (smoothed), to's position
};

struct Constriction {
  std::uint32_t arc = 0, sample = 0;
  double f = 0;
  double g = 0;           ///< the (smoothed) measure at the minimum
  double prominence = 0;  ///< see ConstrictionParams::min_prominence
  double perimeter = 0;
  bool fine = false;  ///< found at SkeletonParams::fine_curvature_radius only
  bool neck = false;  ///< the girth rises on both sides (a narrowing, not a bend of even girth)
  Vec3 centroid{};
  std::vector<Vec3> contour;  ///< the constriction's polyline on the surface
  bool closed = false;
};

/// Where a limb meets the body: the limb's contour next to the saddle where it joins (junctions.hpp).
struct Junction {
  std::uint32_t arc = 0, sample = 0;
  std::uint32_t node = 0;  ///< the saddle
  double f = 0;
  double perimeter = 0;
  double share = 0;  ///< the limb's share of its saddle's branches' girth
  Vec3 centroid{};
  std::vector<Vec3> contour;
  bool closed = false;
};

/// What a joint of the deformation skeleton stands at.
enum class JointKind : std::uint8_t {
  node,          ///< a Reeb node
  root,          ///< the Reeb node of highest f of its graph component (the core, for features)
  constriction,  ///< a constriction
  junction,      ///< a limb junction
};
/// "node", "root", "constriction" or "junction".
std::string_view joint_kind_name(JointKind kind);

/// A joint of the deformation skeleton: a Reeb node, a constriction or a junction.
struct Joint {
  Vec3 position{};
  JointKind kind = JointKind::node;
  std::uint32_t node = kInvalid;          ///< the Reeb node, or kInvalid
  std::uint32_t constriction = kInvalid;  ///< the constriction, or kInvalid
  std::uint32_t junction = kInvalid;      ///< the junction, or kInvalid
  std::uint32_t arc = kInvalid;           ///< the arc a constriction or junction cuts, else kInvalid
  double f = 0;                           ///< the node's value, or the contour's level
  std::vector<Vec3> contour;              ///< constriction and junction: the contour on the surface
  bool closed = false;                    ///< the contour is a cycle
};

/// A bone: the part of an arc between two consecutive joints along it.
struct Bone {
  std::uint32_t from = 0, to = 0;  ///< joints, from lower f to higher
  std::uint32_t arc = 0;
  std::vector<Vec3> polyline;
};

struct SkeletonSeconds {
  double contours = 0, measures = 0, constrictions = 0, embedding = 0;
};

struct EnhancedSkeleton {
  std::vector<SkeletonNode> nodes;  ///< the Reeb graph's (simplified if asked) nodes, same ids
  std::vector<SkeletonArc> arcs;    ///< the graph's arcs, same ids
  std::vector<Constriction> constrictions;
  std::vector<Junction> junctions;
  /// The nodes first (joint i = node i), then the articulations (constrictions and junctions)
  /// arc by arc, in increasing f along each arc.
  std::vector<Joint> joints;
  std::vector<Bone> bones;
  SkeletonSeconds seconds;
};

/// Builds E(f, g) on `graph` = compute_reeb_graph(mesh, topology, field), or on its
/// simplification when `simplified` is given (simplify_reeb_graph(graph, ...)).
/// Cost: one more sweep (O(n)), plus O(Σ |contours|) to trace them, plus the curvature index
/// queries (each O(faces inside its ball); MeasureParams::curvature_points per contour).
EnhancedSkeleton compute_enhanced_skeleton(const Mesh& mesh, const Topology& topology,
                                           const ScalarField& field, const ReebGraph& graph,
                                           const ReebSimplification* simplified,
                                           const SkeletonParams& params = {});

/// The value of measure `kind` in `m` (curvature, perimeter or enclosed area).
double measure_value(const ContourMeasures& m, MeasureKind kind);

}  // namespace reebshape
