#include "reebshape/io/mesh_vtk.hpp"

#include <cmath>
#include <iterator>
#include <limits>

#include <fmt/format.h>

#include "reebshape/common/error.hpp"
#include "reebshape/common/xml.hpp"
#include "reebshape/mesh/topology.hpp"

namespace reebshape {
namespace {

double finite(double v) {
  if (std::isfinite(v)) return v;
  return std::isnan(v) || v > 0 ? std::numeric_limits<double>::max() : std::numeric_limits<double>::lowest();
}

void check_size(const std::string& name, std::size_t size, std::size_t expected, const char* what) {
  if (size != expected)
    throw Error(
        fmt::format("encode_mesh_vtp: array \"{}\" has {} values for {} {}", name, size, expected, what));
}

/// Values on lines of 9, indented.
template <class T, class Format>
void append_values(std::string& s, const std::vector<T>& values, Format format) {
  auto out = std::back_inserter(s);
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i % 9 == 0)
      s += i ? "\n          " : "          ";
    else
      s += ' ';
    format(out, values[i]);
  }
  s += '\n';
}

void append_arrays(std::string& s, const char* section, const std::vector<VtkScalars>& scalars,
                   const std::vector<VtkLabels>& labels, std::size_t count, const char* what) {
  if (scalars.empty() && labels.empty()) return;
  const std::string& active = scalars.empty() ? labels.front().name : scalars.front().name;
  s += fmt::format("      <{} Scalars=\"{}\">\n", section, xml_escape(active));
  for (const VtkScalars& a : scalars) {
    check_size(a.name, a.values.size(), count, what);
    s += fmt::format("        <DataArray type=\"Float64\" Name=\"{}\" format=\"ascii\">\n",
                     xml_escape(a.name));
    append_values(s, a.values, [](auto out, double v) { fmt::format_to(out, "{}", finite(v)); });
    s += "        </DataArray>\n";
  }
  for (const VtkLabels& a : labels) {
    check_size(a.name, a.values.size(), count, what);
    s += fmt::format("        <DataArray type=\"Int32\" Name=\"{}\" format=\"ascii\">\n",
                     xml_escape(a.name));
    append_values(s, a.values, [](auto out, std::int32_t v) { fmt::format_to(out, "{}", v); });
    s += "        </DataArray>\n";
  }
  s += fmt::format("      </{}>\n", section);
}

}  // namespace

std::string encode_mesh_vtp(const Mesh& mesh, const VtkMeshData& data) {
  const std::size_t n = mesh.vertex_count(), m = mesh.face_count();
  std::string s = "<?xml version=\"1.0\"?>\n";
  s += "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n";
  s += "  <PolyData>\n";
  s += fmt::format(
      "    <Piece NumberOfPoints=\"{}\" NumberOfVerts=\"0\" NumberOfLines=\"0\" NumberOfStrips=\"0\" "
      "NumberOfPolys=\"{}\">\n",
      n, m);
  append_arrays(s, "PointData", data.point_scalars, data.point_labels, n, "vertices");
  append_arrays(s, "CellData", data.cell_scalars, data.cell_labels, m, "triangles");
  s += "      <Points>\n";
  s += "        <DataArray type=\"Float64\" Name=\"Points\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  auto out = std::back_inserter(s);
  for (const Vec3& p : mesh.positions) fmt::format_to(out, "          {} {} {}\n", p.x, p.y, p.z);
  s += "        </DataArray>\n      </Points>\n      <Polys>\n";
  s += "        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
  for (const Triangle& t : mesh.triangles) fmt::format_to(out, "          {} {} {}\n", t[0], t[1], t[2]);
  s += "        </DataArray>\n";
  s += "        <DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  std::vector<std::uint64_t> offsets(m);
  for (std::size_t t = 0; t < m; ++t) offsets[t] = 3 * (t + 1);
  append_values(s, offsets, [](auto o, std::uint64_t v) { fmt::format_to(o, "{}", v); });
  s += "        </DataArray>\n      </Polys>\n    </Piece>\n  </PolyData>\n</VTKFile>\n";
  return s;
}

std::vector<std::int32_t> id_labels(const std::vector<std::uint32_t>& ids) {
  std::vector<std::int32_t> out(ids.size());
  for (std::size_t i = 0; i < ids.size(); ++i)
    out[i] = ids[i] == kInvalid ? -1 : static_cast<std::int32_t>(ids[i]);
  return out;
}

VtkMeshData reeb_graph_mesh_data(const std::vector<double>& f, const ReebGraph& graph) {
  VtkMeshData data;
  data.point_scalars.push_back({"f", f});
  data.point_labels.push_back({"arc", id_labels(graph.vertex_arc)});
  data.point_labels.push_back({"node", id_labels(graph.vertex_node)});
  data.cell_labels.push_back({"arc", id_labels(graph.face_arc)});
  return data;
}

VtkMeshData segmentation_mesh_data(const PipelineResult& result, const std::vector<std::int32_t>& labels) {
  if (!result.segmentation)
    throw Error("segmentation_mesh_data: the pipeline did not reach the segmentation stage");
  const Segmentation& s = *result.segmentation;
  VtkMeshData data;
  data.point_scalars.push_back({"f", result.field.field.values});
  data.cell_labels.push_back({"segment", labels});
  for (std::size_t l = 0; l < s.levels.size(); ++l)
    data.cell_labels.push_back({fmt::format("level_{}", l), s.levels[l].face_label});
  data.cell_labels.push_back({"raw", s.raw_label});
  data.cell_labels.push_back({"arc", id_labels(result.final_graph().face_arc)});
  return data;
}

}  // namespace reebshape
