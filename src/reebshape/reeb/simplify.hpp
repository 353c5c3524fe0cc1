/// \file
/// Simplification of a Reeb graph by persistence and by area, the augmentation following (leaf
/// pruning after Carr, Snoeyink, van de Panne, 2004).
///
/// Inputs: a Reeb graph, its field, ReebSimplifyParams (persistence and area thresholds as
/// fractions of each component's range and area; loops on request).
/// Outputs: ReebSimplification (the simplified graph, augmentation included, and where every old
/// arc went).
/// Throws: InputError when a threshold is negative or not a number.
/// Cost: O(V + F + arcs log arcs).
#pragma once

#include <cstdint>
#include <vector>

#include "reebshape/fields/scalar_field.hpp"
#include "reebshape/reeb/reeb_graph.hpp"

namespace reebshape {

struct ReebSimplifyParams {
  /// Remove leaf branches whose persistence |f(saddle) - f(extremum)| is below this fraction of
  /// f's range (per graph component; on a component where f is constant every branch has
  /// persistence 0 and goes for any value > 0). 0 keeps every branch.
  double persistence = 0;
  /// Remove leaf branches whose region is below this fraction of the component's area.
  double min_area = 0;
  /// Also cancel loops (two arcs between the same split and join saddles) whose persistence
  /// f(join) - f(split) is below `persistence`: the smaller arc is absorbed by the other.
  bool simplify_loops = false;
};

/// Result: the simplified graph (augmentation included) and where every old arc went.
struct ReebSimplification {
  ReebGraph graph;
  /// Per arc of the input graph: the arc of `graph` that now holds its vertices and faces.
  std::vector<std::uint32_t> arc_map;
  std::size_t removed_branches = 0;
  std::size_t removed_loops = 0;
};

/// Leaf branches are removed in increasing order of persistence (or area), one at a time, so a
/// branch that becomes a leaf is considered in its turn; nodes left with one arc below and one
/// above are merged away. Branches and loops of zero-length inner arcs are never removed.
/// Leaf pruning is not the persistence pairing: when a leaf is not attached to a saddle of its
/// kind (a minimum hanging from a split), the pair that pruning can cancel may include the
/// component's lowest minimum or highest maximum, which is then removed in its turn.
ReebSimplification simplify_reeb_graph(const ReebGraph& graph, const ScalarField& field,
                                       const ReebSimplifyParams& params);

}  // namespace reebshape
