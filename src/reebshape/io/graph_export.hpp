/// \file
/// The Reeb graph for other tools: Graphviz DOT (`dot -Tpng`) and legacy VTK POLYDATA (ParaView).
///
/// Inputs: the graph, and for VTK the mesh and the graph's embedding (embed_reeb_graph).
/// Outputs: the file's text.
/// Throws: nothing.
/// Cost: linear in the graph (and its embedding).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "reebshape/reeb/embedding.hpp"
#include "reebshape/reeb/reeb_graph.hpp"

namespace reebshape {

/// The colour of a node type in pictures and DOT files: minima blue, maxima red, saddles green.
std::array<std::uint8_t, 3> node_type_rgb(ReebNodeType type);

/// Nodes labelled id, type and value (filled with a lighter node_type_rgb), arcs by vertex count.
std::string reeb_graph_dot(const ReebGraph& graph, const std::string& title);

/// Nodes first (a VERTICES cell each), then the arcs' inner points; one polyline per arc from its
/// lower to its upper node. Point data: node_type (0 minimum, 1 maximum, 2 join, 3 split, 4 saddle;
/// -1 inside arcs) as SCALARS, node_id (-1 inside arcs) and value as FIELD arrays. Cell data:
/// arc_id (-1 for the nodes' vertex cells). Infinite values are written as +-DBL_MAX.
std::string reeb_graph_vtk(const ReebGraph& graph, const Mesh& mesh, const std::vector<EmbeddedArc>& embedded);

}  // namespace reebshape
