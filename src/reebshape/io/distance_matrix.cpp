#include "reebshape/io/distance_matrix.hpp"

#include <cmath>
#include <limits>
#include <system_error>
#include <unordered_map>

#include <fast_float/fast_float.h>
#include <fmt/format.h>

#include "reebshape/common/error.hpp"
#include "reebshape/io/csv.hpp"
#include "reebshape/io/out_buffer.hpp"
#include "reebshape/io/read_mesh.hpp"
#include "reebshape/io/text_scanner.hpp"
#include "reebshape/io/write_mesh.hpp"

namespace reebshape {
namespace {

using io_detail::quote;

constexpr const char* kHeader = "expected the header \"id,<id1>,<id2>,...\"";

/// Why an id could not be read back from the CSV, or nullptr when it can.
const char* unreadable_id(std::string_view id) {
  if (id.empty()) return "an empty id";
  if (id.find_first_of(",\r\n") != std::string_view::npos) return "a comma or a line break";
  if (id.front() == '#') return "a leading '#' (a comment line)";
  if (id.front() == ' ' || id.back() == ' ') return "spaces at its ends (trimmed when read)";
  return nullptr;
}

}  // namespace

DistanceMatrix parse_distance_matrix(std::string_view text, const std::string& name) {
  const CsvTable table = parse_csv(text, name);
  if (table.rows.empty()) throw_input(name, std::string("no rows: ") + kHeader);
  const CsvRow& header = table.rows.front();
  if (header.cells.front() != "id")
    throw_at_line(name, header.line, fmt::format("{}, found {}", kHeader, quote(header.cells.front())));

  DistanceMatrix m;
  m.ids.assign(header.cells.begin() + 1, header.cells.end());
  const std::size_t n = m.ids.size();
  std::unordered_map<std::string_view, std::size_t> column_of;
  for (std::size_t j = 0; j < n; ++j) {
    if (m.ids[j].empty()) throw_at_line(name, header.line, fmt::format("empty id in column {}", j + 2));
    const auto [it, inserted] = column_of.try_emplace(m.ids[j], j);
    if (!inserted)
      throw_at_line(
          name, header.line,
          fmt::format("id {} appears twice (columns {} and {})", quote(m.ids[j]), it->second + 2, j + 2));
  }

  m.values.assign(n * n, std::numeric_limits<double>::quiet_NaN());
  std::vector<std::size_t> line_of_row(n, 0);
  for (std::size_t k = 1; k < table.rows.size(); ++k) {
    const CsvRow& row = table.rows[k];
    if (row.cells.size() != n + 1)
      throw_at_line(
          name, row.line,
          fmt::format("{} cells, expected {} (the id and {} distances)", row.cells.size(), n + 1, n));
    const auto it = column_of.find(row.cells.front());
    if (it == column_of.end())
      throw_at_line(name, row.line, fmt::format("row id {} is not in the header", quote(row.cells.front())));
    const std::size_t r = it->second;
    if (line_of_row[r] != 0)
      throw_at_line(
          name, row.line,
          fmt::format("a second row for id {} (the first is on line {})", quote(m.ids[r]), line_of_row[r]));
    line_of_row[r] = row.line;
    for (std::size_t j = 0; j < n; ++j) {
      const std::string& cell = row.cells[j + 1];
      const auto where = [&] { return fmt::format("column {} (id {})", j + 2, quote(m.ids[j])); };
      if (cell.empty()) throw_at_line(name, row.line, where() + ": missing distance");
      double v = 0;
      const auto res = fast_float::from_chars(cell.data(), cell.data() + cell.size(), v);
      if (res.ec != std::errc() || res.ptr != cell.data() + cell.size())
        throw_at_line(name, row.line, where() + ": not a number: " + quote(cell));
      if (std::isnan(v)) throw_at_line(name, row.line, where() + ": NaN distance");
      if (v < 0) throw_at_line(name, row.line, where() + ": negative distance " + cell);
      m.values[r * n + j] = v;
    }
  }
  for (std::size_t r = 0; r < n; ++r)
    if (line_of_row[r] == 0)
      throw_input(name, fmt::format("no row for id {} (every id of the header needs one)", quote(m.ids[r])));
  return m;
}

DistanceMatrix read_distance_matrix(const std::filesystem::path& path) {
  return parse_distance_matrix(read_file_bytes(path), path.string());
}

std::string encode_distance_matrix(std::span<const std::string> ids, std::span<const double> matrix) {
  const std::size_t n = ids.size();
  if (matrix.size() != n * n)
    throw Error(
        fmt::format("distance matrix: {} ids but {} distances (expected {} x {})", n, matrix.size(), n, n));
  std::unordered_map<std::string_view, std::size_t> seen;
  for (std::size_t j = 0; j < n; ++j) {
    if (const char* why = unreadable_id(ids[j]))
      throw Error(fmt::format("distance matrix: id {} cannot be written: {}", quote(ids[j]), why));
    if (!seen.try_emplace(ids[j], j).second)
      throw Error(fmt::format("distance matrix: id {} appears twice", quote(ids[j])));
  }
  io_detail::OutBuffer out(n * n * 20 + 64);
  out.put("id");
  for (const std::string& id : ids) {
    out.put(',');
    out.put(id);
  }
  out.put('\n');
  for (std::size_t i = 0; i < n; ++i) {
    out.put(ids[i]);
    for (std::size_t j = 0; j < n; ++j) {
      const double v = matrix[i * n + j];
      if (std::isnan(v) || v < 0)  // the reader refuses them: refuse to write a file it cannot read
        throw Error(fmt::format("distance matrix: row {}, column {}: {} distance", quote(ids[i]),
                                quote(ids[j]), std::isnan(v) ? "NaN" : "negative"));
      out.put(',');
      out.put_double(v + 0.0);  // -0.0 written as 0
    }
    out.put('\n');
  }
  return std::string(out.view());
}

void write_distance_matrix(const std::filesystem::path& path, std::span<const std::string> ids,
                           std::span<const double> matrix) {
  write_file_atomically(path, encode_distance_matrix(ids, matrix));
}

void write_distance_matrix(const std::filesystem::path& path, const DistanceMatrix& matrix) {
  write_distance_matrix(path, matrix.ids, matrix.values);
}

std::vector<ModelClass> parse_model_classes(std::string_view text, const std::string& name) {
  const CsvTable table = parse_csv(text, name);
  std::vector<ModelClass> out;
  std::unordered_map<std::string, std::size_t> line_of;
  for (std::size_t k = 0; k < table.rows.size(); ++k) {
    const CsvRow& row = table.rows[k];
    if (k == 0 && row.cells.front() == "model_id") continue;  // the header
    if (row.cells.size() != 2 || row.cells[0].empty() || row.cells[1].empty())
      throw_at_line(name, row.line, "expected \"model_id,class\"");
    const auto [it, inserted] = line_of.try_emplace(row.cells[0], row.line);
    if (!inserted)
      throw_at_line(name, row.line,
                    fmt::format("model {} listed twice (first on line {})", quote(row.cells[0]), it->second));
    out.push_back({row.cells[0], row.cells[1]});
  }
  return out;
}

std::vector<ModelClass> read_model_classes(const std::filesystem::path& path) {
  return parse_model_classes(read_file_bytes(path), path.string());
}

}  // namespace reebshape
