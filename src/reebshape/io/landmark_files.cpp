#include "reebshape/io/landmark_files.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <utility>

#include <fmt/format.h>

#include "reebshape/common/error.hpp"
#include "reebshape/io/csv.hpp"
#include "reebshape/io/read_mesh.hpp"
#include "reebshape/io/text_scanner.hpp"
#include "reebshape/mesh/analysis.hpp"

namespace reebshape {
namespace {

using io_detail::quote;
using io_detail::TextScanner;
using Status = TextScanner::Status;

/// A non-negative integer that fits in uint32 (the whole cell); false otherwise.
bool parse_index(const std::string& cell, std::uint32_t& out) {
  if (cell.empty() || cell.size() > 10) return false;
  std::uint64_t v = 0;
  for (char c : cell) {
    if (!io_detail::is_digit(c)) return false;
    v = v * 10 + static_cast<std::uint64_t>(c - '0');
  }
  if (v > std::numeric_limits<std::uint32_t>::max()) return false;
  out = static_cast<std::uint32_t>(v);
  return true;
}

/// The offset of the start of every line of `text` (line l starts at starts[l - 1]).
std::vector<std::size_t> line_starts(std::string_view text) {
  std::vector<std::size_t> starts{0};
  for (std::size_t i = 0; i < text.size(); ++i)
    if (text[i] == '\n') starts.push_back(i + 1);
  return starts;
}

/// Line `line` (1-based) of `text`, without its terminator.
std::string_view line_text(std::string_view text, const std::vector<std::size_t>& starts,
                           std::uint64_t line) {
  const std::string_view rest = text.substr(starts[line - 1]);
  return rest.substr(0, std::min(rest.find('\n'), rest.size()));
}

/// What follows the `commas`-th comma of `line`, trimmed of spaces and CRs.
std::string rest_after_commas(std::string_view line, std::size_t commas) {
  std::size_t pos = 0;
  for (std::size_t c = 0; c < commas; ++c) pos = line.find(',', pos) + 1;
  std::string_view rest = line.substr(pos);
  while (!rest.empty() && (rest.back() == ' ' || rest.back() == '\r')) rest.remove_suffix(1);
  while (!rest.empty() && rest.front() == ' ') rest.remove_prefix(1);
  return std::string(rest);
}

}  // namespace

std::vector<VtsLandmark> parse_vts(std::string_view text, const std::string& name) {
  TextScanner s(text, name);
  std::vector<VtsLandmark> out;
  std::uint64_t first_blank = 0;  // the first empty line since the last landmark
  while (!s.eof()) {
    if (s.at_line_end()) {
      if (first_blank == 0) first_blank = s.raw_line();
      s.next_line();
      continue;
    }
    if (first_blank != 0)
      throw_at_line(name, first_blank,
                    "empty line before the last landmark (line k is landmark k: remove it)");
    VtsLandmark l;
    l.line = s.raw_line();
    std::int64_t id = 0;
    if (s.read_int(id) != Status::ok)
      s.fail(fmt::format("vertex id {} is not an integer (expected \"vertex x y z\")", quote(s.bad_token())));
    if (id < 0 || id >= static_cast<std::int64_t>(std::numeric_limits<std::uint32_t>::max()))
      s.fail(fmt::format("vertex id {} is out of range", id));
    l.vertex = static_cast<std::uint32_t>(id);
    if (!s.at_line_end()) {
      for (int k = 0; k < 3; ++k) {
        double v = 0;
        const Status st = s.read_double(v);
        if (st == Status::end_of_line)
          s.fail(fmt::format("{} of the 3 coordinates after the vertex id (expected \"vertex x y z\")", k));
        if (st != Status::ok) s.fail(fmt::format("coordinate {} is not a number", quote(s.bad_token())));
        if (!std::isfinite(v)) s.fail(fmt::format("coordinate {} is not finite", v));
        l.position[k] = v;
      }
      l.has_position = true;
      if (!s.at_line_end())
        s.fail(fmt::format("{} after \"vertex x y z\" (expected 4 numbers per line)", quote(s.token())));
    }
    out.push_back(l);
    s.next_line();
  }
  if (out.empty()) throw_input(name, "no landmarks (expected lines \"vertex x y z\")");
  return out;
}

std::vector<VtsLandmark> read_vts(const std::filesystem::path& path) {
  return parse_vts(read_file_bytes(path), path.string());
}

std::vector<Vec3> landmark_positions(std::span<const VtsLandmark> landmarks, const Mesh& mesh,
                                     const std::string& name, double tolerance) {
  const double diagonal = referenced_bounds(mesh).diagonal();
  const double slack = tolerance * diagonal;
  std::vector<Vec3> out;
  out.reserve(landmarks.size());
  for (const VtsLandmark& l : landmarks) {
    if (l.vertex >= mesh.vertex_count())
      throw_at_line(
          name, l.line,
          fmt::format("vertex {} is out of range: the mesh has {} vertices", l.vertex, mesh.vertex_count()));
    const Vec3 p = mesh.positions[l.vertex];
    if (l.has_position) {
      const Vec3 d = p - l.position;
      const double worst = std::max({std::abs(d.x), std::abs(d.y), std::abs(d.z)});
      if (!(worst <= slack))
        throw_at_line(
            name, l.line,
            fmt::format("vertex {} is at ({} {} {}) in the mesh, not at ({} {} {}) as the file says "
                        "(off by {:.3g} of the diagonal: not this mesh's landmarks?)",
                        l.vertex, p.x, p.y, p.z, l.position.x, l.position.y, l.position.z,
                        diagonal > 0 ? worst / diagonal : worst));
    }
    out.push_back(p);
  }
  return out;
}

std::vector<LandmarkKindRow> parse_landmark_kinds(std::string_view text, const std::string& name) {
  const CsvTable table = parse_csv(text, name);
  if (table.rows.empty())
    throw_input(name, "empty (expected the header class_index,class_name,landmark,kind,description)");
  const std::size_t c_index = table.column("class_index"), c_name = table.column("class_name"),
                    c_landmark = table.column("landmark"), c_kind = table.column("kind"),
                    c_description = table.column("description");
  const std::size_t width = table.rows.front().cells.size();
  const std::size_t needed = std::max({c_index, c_name, c_landmark, c_kind, c_description}) + 1;
  std::vector<LandmarkKindRow> out;
  std::map<std::pair<std::string, std::uint32_t>, std::uint64_t> seen;
  const std::vector<std::size_t> starts = line_starts(text);
  for (std::size_t r = 1; r < table.rows.size(); ++r) {
    const CsvRow& row = table.rows[r];
    if (row.cells.size() < needed)
      throw_at_line(name, row.line,
                    fmt::format("{} cells, expected {} as in the header", row.cells.size(), width));
    LandmarkKindRow k;
    k.line = row.line;
    if (!parse_index(row.cells[c_index], k.class_index))
      throw_at_line(name, row.line,
                    fmt::format("class_index {} is not a non-negative integer", quote(row.cells[c_index])));
    k.class_name = row.cells[c_name];
    if (k.class_name.empty()) throw_at_line(name, row.line, "empty class_name");
    if (!parse_index(row.cells[c_landmark], k.landmark))
      throw_at_line(name, row.line,
                    fmt::format("landmark {} is not a non-negative integer", quote(row.cells[c_landmark])));
    const std::string& kind = row.cells[c_kind];
    if (kind == "tip") {
      k.kind = LandmarkKind::tip;
    } else if (kind == "joint") {
      k.kind = LandmarkKind::joint;
    } else {
      throw_at_line(name, row.line, fmt::format("kind {}: expected tip or joint", quote(kind)));
    }
    // The description is free text: when it is the last column, commas inside it split nothing
    // (the rest of the line as written, trimmed).
    k.description = row.cells[c_description];
    if (c_description + 1 == width && row.cells.size() > width)
      k.description = rest_after_commas(line_text(text, starts, row.line), c_description);
    const auto [it, inserted] = seen.emplace(std::pair(k.class_name, k.landmark), row.line);
    if (!inserted)
      throw_at_line(name, row.line,
                    fmt::format("landmark {} of class {} is already listed on line {}", k.landmark,
                                quote(k.class_name), it->second));
    out.push_back(std::move(k));
  }
  return out;
}

std::vector<LandmarkKindRow> read_landmark_kinds(const std::filesystem::path& path) {
  return parse_landmark_kinds(read_file_bytes(path), path.string());
}

}  // namespace reebshape
