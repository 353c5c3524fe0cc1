/// \file
/// Comma-separated tables (the benchmark's nseg.csv, classes.csv): the one CSV reader of reebshape.
///
/// Cells are split at commas (no quoting: these files have none), trailing spaces and CRs trimmed;
/// blank lines and lines starting with '#' are skipped.
///
/// Inputs: a file, or text and a name for messages.
/// Outputs: CsvTable (rows with their line numbers).
/// Throws: InputError("file: cannot open"), and InputError("file:1: no column named ...") from
/// CsvTable::column.
/// Cost: linear in the text.
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace reebshape {

struct CsvRow {
  std::size_t line = 0;  ///< 1-based line number in the file, for messages
  std::vector<std::string> cells;
};

struct CsvTable {
  std::string name;  ///< the file, for messages
  std::vector<CsvRow> rows;
  /// The index of the column named `column` in the first row, or throws InputError("file:1: no
  /// column named ...").
  std::size_t column(std::string_view column) const;
};

CsvTable parse_csv(std::string_view text, const std::string& name);
CsvTable read_csv(const std::filesystem::path& path);

}  // namespace reebshape
