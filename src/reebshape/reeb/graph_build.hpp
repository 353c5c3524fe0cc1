/// \file
/// Internal to the reeb module: derived parts of a ReebGraph shared by its construction and its
/// simplification.
#pragma once

#include "reebshape/fields/scalar_field.hpp"
#include "reebshape/reeb/reeb_graph.hpp"

namespace reebshape::detail {

/// Sets node types from the arcs, node_component and component_count, and arc_vertices from
/// vertex_arc (in the field's order). nodes, arcs and vertex_arc must be final.
void finish_reeb_graph(ReebGraph& graph, const ScalarField& field);

}  // namespace reebshape::detail
