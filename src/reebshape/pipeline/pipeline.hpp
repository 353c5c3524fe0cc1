/// \file
/// The pipeline of reebshape, with one set of defaults: mesh → topology → field f → critical
/// points → Reeb graph → simplification → enhanced skeleton E(f, g) → segmentation. The CLI, the
/// Python module and the viewer call this and only parse, call and print.
///
/// Inputs: a triangle mesh (any: boundaries, non-manifold, several components), PipelineParams,
/// the last stage wanted.
/// Outputs: PipelineResult, which keeps every stage's result (the graph the skeleton was built on,
/// the skeleton the segmentation was cut from), so callers query one run.
/// Throws: InputError on bad input (a mesh with no usable face, bad field parameters); Error on
/// an internal failure (e.g. a factorization that fails).
/// Cost: dominated by the field (the heat method's factorizations for `features`), then the
/// skeleton's contour measures; the Reeb graph is O(n log n).
#pragma once

#include <functional>
#include <optional>
#include <string_view>
#include <vector>

#include "reebshape/mesh/mesh.hpp"
#include "reebshape/mesh/topology.hpp"
#include "reebshape/pipeline/field_spec.hpp"
#include "reebshape/reeb/reeb_graph.hpp"
#include "reebshape/reeb/simplify.hpp"
#include "reebshape/segment/segmentation.hpp"
#include "reebshape/skeleton/skeleton.hpp"

namespace reebshape {

/// The stages, in order; a run computes every stage up to the one asked for.
enum class Stage : std::uint8_t { topology, field, graph, skeleton, segmentation };
std::string_view stage_name(Stage stage);

/// The default persistence of the skeleton and segmentation stages: the features field has many
/// small bumps (noise, folds) whose branches are not parts; 2 % of f's range removes them on the
/// development models without losing a finger (docs/skeleton.md). The Reeb graph stage alone
/// (`reebshape reeb`, `reeb_graph()` in Python) keeps the exact graph unless asked.
inline constexpr double kSkeletonSimplifyPersistence = 0.02;

/// ReebSimplifyParams as the skeleton and segmentation stages use them by default.
ReebSimplifyParams default_skeleton_simplification();

struct PipelineParams {
  FieldSpec field;
  /// Simplification of the Reeb graph; applied when persistence or min_area is above 0.
  ReebSimplifyParams simplify = default_skeleton_simplification();
  SkeletonParams skeleton;
  SegmentationParams segmentation;
};

struct PipelineSeconds {
  double topology = 0, field = 0, critical_points = 0, reeb = 0, simplify = 0, skeleton = 0, segment = 0,
         total = 0;
};

/// Called after each step with its name ("topology", "field", "critical points", "reeb graph",
/// "simplify", "skeleton", "segment") and its seconds; for logs and progress bars.
using StepObserver = std::function<void(std::string_view step, double seconds)>;

struct PipelineResult {
  Stage last = Stage::topology;  ///< the last stage computed
  Topology topology;
  ComputedField field;                            ///< Stage::field
  std::vector<CriticalPoint> critical_points;     ///< Stage::graph: of the PL field
  ReebGraph graph;                                ///< Stage::graph: the exact graph
  std::optional<ReebSimplification> simplified;   ///< when the parameters ask for it
  std::optional<EnhancedSkeleton> skeleton;       ///< Stage::skeleton
  std::optional<Segmentation> segmentation;       ///< Stage::segmentation
  PipelineSeconds seconds;

  /// The graph later stages stand on: the simplified one if any, else the exact one.
  const ReebGraph& final_graph() const { return simplified ? simplified->graph : graph; }
  const ReebSimplification* simplification() const { return simplified ? &*simplified : nullptr; }
};

/// Runs every stage up to `last`. Throws InputError when the mesh has no face with three distinct
/// vertices (nothing to build a graph on) and a graph stage is asked for.
PipelineResult run_pipeline(const Mesh& mesh, const PipelineParams& params, Stage last = Stage::segmentation,
                            const StepObserver& observer = {});

/// The face labels a segmentation run asked for: the K-segment labels when
/// SegmentationParams::segments > 0, else the given level's (0..3, clamped).
const std::vector<std::int32_t>& requested_labels(const Segmentation& segmentation, int level);

/// The number of segments of a labelling: 1 + the largest label (0 for none).
std::size_t segment_count(const std::vector<std::int32_t>& labels);

}  // namespace reebshape
