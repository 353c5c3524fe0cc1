#include "reebshape/io/csv.hpp"

#include <algorithm>

#include <fmt/format.h>

#include "reebshape/common/error.hpp"
#include "reebshape/io/read_mesh.hpp"

namespace reebshape {

std::size_t CsvTable::column(std::string_view column) const {
  if (!rows.empty()) {
    const auto& header = rows.front().cells;
    const auto it = std::find(header.begin(), header.end(), column);
    if (it != header.end()) return static_cast<std::size_t>(it - header.begin());
  }
  throw InputError(fmt::format("{}:1: no column named {}", name, column));
}

CsvTable parse_csv(std::string_view text, const std::string& name) {
  CsvTable table;
  table.name = name;
  std::size_t pos = 0, line = 0;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    std::string_view l = text.substr(pos, end - pos);
    pos = end + 1;
    ++line;
    while (!l.empty() && (l.back() == '\r' || l.back() == ' ')) l.remove_suffix(1);
    if (l.empty() || l.front() == '#') continue;
    CsvRow row{line, {}};
    std::size_t start = 0;
    while (true) {
      const std::size_t comma = std::min(l.find(',', start), l.size());
      std::string_view cell = l.substr(start, comma - start);
      while (!cell.empty() && cell.back() == ' ') cell.remove_suffix(1);
      while (!cell.empty() && cell.front() == ' ') cell.remove_prefix(1);
      row.cells.emplace_back(cell);
      if (comma == l.size()) break;
      start = comma + 1;
    }
    table.rows.push_back(std::move(row));
  }
  return table;
}

CsvTable read_csv(const std::filesystem::path& path) {
  return parse_csv(read_file_bytes(path), path.string());
}

}  // namespace reebshape
