/// \file
/// Writers of the versioned JSON formats of reebshape's results, from the pipeline's results.
///
/// - reebshape.reebgraph/1: the Reeb graph (nodes, arcs, loops, critical points, simplification);
/// - reebshape.skeleton/1: the enhanced skeleton (arcs with contour samples and g, constrictions,
///   joints, bones);
/// - reebshape.segmentation/1: the segmentation hierarchy (levels, segments, cuts).
///
/// Schemas: `docs/formats/*.schema.json`. The CLI's -o/--hierarchy files and the Python module's
/// to_json() are these documents, byte for byte (dump(1)).
///
/// Inputs: the mesh, where it came from (MeshSource), the parameters and the result of a pipeline
/// run that reached the format's stage.
/// Outputs: a JSON document.
/// Throws: Error when the result lacks the stage.
/// Cost: linear in the result's size.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "reebshape/mesh/repair.hpp"
#include "reebshape/pipeline/pipeline.hpp"

namespace reebshape {

/// Where a mesh came from, for the `mesh` object of every document.
struct MeshSource {
  std::string file;
  const RepairReport* repairs = nullptr;  ///< the repairs applied after reading, if any
  double read_seconds = 0;                ///< read (and repair) time, reported in `seconds`
};

nlohmann::json vec3_json(Vec3 p);
nlohmann::json polyline_json(const std::vector<Vec3>& points);
/// {file, vertices, faces, source_polygons[, repairs]}.
nlohmann::json mesh_json(const Mesh& mesh, const MeshSource& source);
nlohmann::json repair_report_json(const RepairReport& report);
/// The parameters that apply to the spec's kind, e.g. {"axis": [0, 1, 0]}.
nlohmann::json field_parameters_json(const FieldSpec& spec);
/// {name, parameters, range[, feature_points]}; range is null when f has no finite value.
nlohmann::json field_json(const FieldSpec& spec, const ComputedField& field);
/// {minima, maxima, saddles (with multiplicity), saddle_vertices, boundary, non_manifold}.
nlohmann::json critical_points_json(const std::vector<CriticalPoint>& points);
/// {parameters, removed_branches, removed_loops, nodes_before, arcs_before, loops_before}.
nlohmann::json simplification_json(const ReebSimplifyParams& params, const PipelineResult& result);
nlohmann::json skeleton_params_json(const SkeletonParams& params);
nlohmann::json segmentation_params_json(const SegmentationParams& params);

/// reebshape.reebgraph/1 of result.final_graph().
nlohmann::json reeb_graph_document(const Mesh& mesh, const MeshSource& source, const PipelineParams& params,
                                   const PipelineResult& result);
/// reebshape.skeleton/1 (needs Stage::skeleton).
nlohmann::json skeleton_document(const Mesh& mesh, const MeshSource& source, const PipelineParams& params,
                                 const PipelineResult& result);
/// reebshape.segmentation/1 (needs Stage::segmentation).
nlohmann::json segmentation_document(const Mesh& mesh, const MeshSource& source, const PipelineParams& params,
                                     const PipelineResult& result);

/// The text the CLI writes: dump(1) and a newline.
std::string json_text(const nlohmann::json& document);

}  // namespace reebshape
