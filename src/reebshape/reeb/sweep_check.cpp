#include <fmt/format.h>

#include "reebshape/common/error.hpp"
#include "reebshape/reeb/reeb_graph.hpp"

namespace reebshape {
namespace {

[[noreturn]] void mismatch(std::string_view who, const std::string& what) {
  throw Error(fmt::format("{}: the graph does not come from this mesh and field: {}", who, what));
}

}  // namespace

void check_same_sweep(const ReebGraph& graph, const ReebGraph& swept, std::span<const std::uint32_t> arc_map,
                      std::string_view who) {
  if (swept.vertex_arc.size() != graph.vertex_arc.size() || swept.face_arc.size() != graph.face_arc.size())
    mismatch(who, fmt::format("{} vertices and {} faces, not {} and {}", graph.vertex_arc.size(),
                              graph.face_arc.size(), swept.vertex_arc.size(), swept.face_arc.size()));
  const auto mapped = [&](std::uint32_t a) {
    return a == kInvalid || arc_map.empty() ? a : arc_map[a];
  };
  if (arc_map.empty()) {
    if (swept.nodes.size() != graph.nodes.size() || swept.arcs.size() != graph.arcs.size())
      mismatch(who, fmt::format("{} nodes and {} arcs, not {} and {}", graph.nodes.size(), graph.arcs.size(),
                                swept.nodes.size(), swept.arcs.size()));
    for (std::size_t i = 0; i < graph.nodes.size(); ++i)
      if (swept.nodes[i].vertex != graph.nodes[i].vertex || swept.nodes[i].type != graph.nodes[i].type)
        mismatch(who, fmt::format("node {} differs", i));
    for (std::size_t a = 0; a < graph.arcs.size(); ++a)
      if (swept.arcs[a].lower != graph.arcs[a].lower || swept.arcs[a].upper != graph.arcs[a].upper)
        mismatch(who, fmt::format("arc {} differs", a));
  } else if (arc_map.size() != swept.arcs.size()) {
    mismatch(who, fmt::format("arc_map has {} arcs, the sweep {}", arc_map.size(), swept.arcs.size()));
  }
  for (std::size_t v = 0; v < swept.vertex_arc.size(); ++v) {
    const std::uint32_t a = swept.vertex_arc[v];
    if (arc_map.empty() ? a != graph.vertex_arc[v] : (a != kInvalid && mapped(a) != graph.vertex_arc[v]))
      mismatch(who, fmt::format("vertex {} lies on another arc", v));
  }
  for (std::size_t t = 0; t < swept.face_arc.size(); ++t)
    if (mapped(swept.face_arc[t]) != graph.face_arc[t]) mismatch(who, fmt::format("face {} lies on another arc", t));
}

}  // namespace reebshape
