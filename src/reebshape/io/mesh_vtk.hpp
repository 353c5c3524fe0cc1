/// \file
/// The mesh with data on it for ParaView: VTK XML PolyData (.vtp), ASCII.
///
/// Inputs: the triangle mesh (the triangles, not the source polygons: per-face data is per
/// triangle) and named arrays, one value per vertex (point data) or per triangle (cell data).
/// Outputs: the file's text; the first array of each kind is the active one (Scalars=).
/// Non-finite values are written as +-DBL_MAX (VTK's ASCII parser reads no inf or nan), as in
/// reeb_graph_vtk.
/// Throws: Error when an array's size is not the vertex or triangle count.
/// Cost: linear in the mesh and the arrays.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "reebshape/mesh/mesh.hpp"
#include "reebshape/pipeline/pipeline.hpp"
#include "reebshape/reeb/reeb_graph.hpp"

namespace reebshape {

struct VtkScalars {
  std::string name;
  std::vector<double> values;  ///< Float64
};

struct VtkLabels {
  std::string name;
  std::vector<std::int32_t> values;  ///< Int32; -1 for "none" by convention
};

struct VtkMeshData {
  std::vector<VtkScalars> point_scalars;
  std::vector<VtkLabels> point_labels;
  std::vector<VtkScalars> cell_scalars;
  std::vector<VtkLabels> cell_labels;
};

/// `<VTKFile type="PolyData">`: Points (Float64 x 3), Polys (Int64 connectivity and offsets),
/// PointData (point_scalars then point_labels), CellData (cell_scalars then cell_labels).
std::string encode_mesh_vtp(const Mesh& mesh, const VtkMeshData& data);

/// What `reebshape reeb --vtk-mesh` writes: point data f (the field's values), arc (the arc holding
/// the vertex, -1 at a node's vertex), node (-1 at a regular vertex); cell data arc (-1 for a face
/// with a repeated vertex). `f` has one value per vertex.
VtkMeshData reeb_graph_mesh_data(const std::vector<double>& f, const ReebGraph& graph);

/// What `reebshape segment --vtk` writes: cell data segment (`labels`, the labels asked for),
/// level_0 .. level_3, raw (the pieces before merging), arc (of the graph the skeleton stands on);
/// point data f. Needs Stage::segmentation.
VtkMeshData segmentation_mesh_data(const PipelineResult& result, const std::vector<std::int32_t>& labels);

/// kInvalid -> -1, other ids as they are (arc and node ids of a Reeb graph, for VtkLabels).
std::vector<std::int32_t> id_labels(const std::vector<std::uint32_t>& ids);

}  // namespace reebshape
