#include "reebshape/io/graph_export.hpp"

#include <cmath>
#include <limits>

#include <fmt/format.h>

namespace reebshape {
namespace {

std::string hex_color(std::array<std::uint8_t, 3> c) {
  return fmt::format("#{:02x}{:02x}{:02x}", c[0], c[1], c[2]);
}

std::string format_value(double v) {
  return std::isfinite(v) ? fmt::format("{:.6g}", v) : std::string(v > 0 ? "inf" : "-inf");
}

/// A DOT quoted string's contents.
std::string dot_escape(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    out += c;
  }
  return out;
}

int node_type_code(ReebNodeType t) {
  return static_cast<int>(t);
}

}  // namespace

std::array<std::uint8_t, 3> node_type_rgb(ReebNodeType type) {
  switch (type) {
    case ReebNodeType::minimum:
      return {40, 80, 230};
    case ReebNodeType::maximum:
      return {225, 35, 35};
    default:
      return {30, 160, 60};
  }
}

std::string reeb_graph_dot(const ReebGraph& g, const std::string& title) {
  std::string s = "digraph reeb {\n";
  s += fmt::format("  label=\"{}\";\n  rankdir=BT;\n", dot_escape(title));
  s += "  node [shape=ellipse, style=filled, fontname=\"Helvetica\", fontsize=10];\n";
  s += "  edge [fontname=\"Helvetica\", fontsize=9, arrowsize=0.5];\n";
  for (std::size_t i = 0; i < g.nodes.size(); ++i) {
    const ReebNode& n = g.nodes[i];
    std::array<std::uint8_t, 3> c = node_type_rgb(n.type);
    for (auto& x : c) x = static_cast<std::uint8_t>(255 - (255 - x) / 2);  // lighter fill, text readable
    s += fmt::format("  n{} [label=\"{}\\n{}\\n{}\", fillcolor=\"{}\"];\n", i, i, reeb_node_type_name(n.type),
                     format_value(n.value), hex_color(c));
  }
  for (std::size_t a = 0; a < g.arcs.size(); ++a)
    s += fmt::format("  n{} -> n{} [label=\"{}\"];\n", g.arcs[a].lower, g.arcs[a].upper,
                     g.arc_vertices.row(a).size());
  s += "}\n";
  return s;
}

std::string reeb_graph_vtk(const ReebGraph& g, const Mesh& mesh, const std::vector<EmbeddedArc>& embedded) {
  const auto finite = [](double v) {
    return std::isfinite(v)
               ? v
               : (v > 0 ? std::numeric_limits<double>::max() : std::numeric_limits<double>::lowest());
  };
  std::vector<Vec3> points;
  std::vector<double> values;
  std::vector<int> types, ids;
  for (std::size_t i = 0; i < g.nodes.size(); ++i) {
    points.push_back(mesh.positions[g.nodes[i].vertex]);
    values.push_back(finite(g.nodes[i].value));
    types.push_back(node_type_code(g.nodes[i].type));
    ids.push_back(static_cast<int>(i));
  }
  std::vector<std::vector<std::size_t>> lines(g.arcs.size());
  std::size_t line_size = 0;
  for (std::size_t a = 0; a < g.arcs.size(); ++a) {
    const EmbeddedArc& e = embedded[a];
    lines[a].push_back(g.arcs[a].lower);
    for (std::size_t k = 1; k + 1 < e.points.size(); ++k) {
      lines[a].push_back(points.size());
      points.push_back(e.points[k]);
      values.push_back(finite(e.values[k]));
      types.push_back(-1);
      ids.push_back(-1);
    }
    lines[a].push_back(g.arcs[a].upper);
    line_size += lines[a].size() + 1;
  }
  std::string s = "# vtk DataFile Version 3.0\nreebshape Reeb graph\nASCII\nDATASET POLYDATA\n";
  s += fmt::format("POINTS {} double\n", points.size());
  for (const Vec3& p : points) s += fmt::format("{} {} {}\n", p.x, p.y, p.z);
  s += fmt::format("VERTICES {} {}\n", g.nodes.size(), 2 * g.nodes.size());
  for (std::size_t i = 0; i < g.nodes.size(); ++i) s += fmt::format("1 {}\n", i);
  s += fmt::format("LINES {} {}\n", lines.size(), line_size);
  for (const auto& l : lines) {
    s += fmt::format("{}", l.size());
    for (std::size_t p : l) s += fmt::format(" {}", p);
    s += '\n';
  }
  s += fmt::format("POINT_DATA {}\n", points.size());
  s += "SCALARS node_type int 1\nLOOKUP_TABLE default\n";
  for (int t : types) s += fmt::format("{}\n", t);
  // Further arrays as a FIELD: readers load every FIELD array, but only the first SCALARS by default.
  s += fmt::format("FIELD point_arrays 2\nnode_id 1 {} int\n", points.size());
  for (int i : ids) s += fmt::format("{}\n", i);
  s += fmt::format("value 1 {} double\n", points.size());
  for (double v : values) s += fmt::format("{}\n", v);
  s += fmt::format("CELL_DATA {}\n", g.nodes.size() + g.arcs.size());
  s += "SCALARS arc_id int 1\nLOOKUP_TABLE default\n";
  for (std::size_t i = 0; i < g.nodes.size(); ++i) s += "-1\n";
  for (std::size_t a = 0; a < g.arcs.size(); ++a) s += fmt::format("{}\n", a);
  return s;
}

}  // namespace reebshape
