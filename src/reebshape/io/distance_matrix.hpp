/// \file
/// Distance matrices as CSV (`distances.csv`) and the classification that goes with them
/// (`classes.csv`): what `reebshape eval-retrieval` reads and `reebshape index matrix` writes.
///
/// distances.csv: a header row `id,<id1>,<id2>,...,<idN>`, then one row per shape,
/// `<id>,<d1>,...,<dN>`, the distances from that shape (the query) to the shapes of the header in
/// its order. Rows may come in any order but must cover the header's ids, once each; distances are
/// numbers >= 0 (`inf` allowed: retrieved last). The writer writes the rows in the header's order,
/// each number in its shortest form that reads back to the same double.
/// classes.csv: `model_id,class` lines under an optional header `model_id,class` (the SHREC data).
/// Both go through read_csv: blank lines and lines starting with '#' are skipped, cells trimmed.
///
/// Inputs: a file (or text and a name for messages); for the writer ids and an N x N row-major matrix.
/// Outputs: a DistanceMatrix (rows in the header's order), a list of ModelClass; the file, written
/// atomically.
/// Throws: InputError "file:line: what" on a malformed header, a row of the wrong length, an unknown
/// or repeated row id, an empty, non-numeric, NaN or negative cell; "file: no row for id X"; for
/// classes, a line that is not two cells or a model listed twice. The writer throws Error when the
/// sizes differ, an id could not be read back (empty, repeated, a comma or line break, a leading
/// '#', spaces at its ends) or a distance is NaN or negative, and when the write fails.
/// Cost: linear in the text (read_csv keeps every cell as a string first: about 64 bytes a cell).
#pragma once

#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "reebshape/common/distance_matrix.hpp"

namespace reebshape {

DistanceMatrix parse_distance_matrix(std::string_view text, const std::string& name);
DistanceMatrix read_distance_matrix(const std::filesystem::path& path);

/// The CSV text of the matrix (what write_distance_matrix writes). `matrix` is row-major,
/// ids.size() x ids.size(). Throws Error as write_distance_matrix.
std::string encode_distance_matrix(std::span<const std::string> ids, std::span<const double> matrix);

/// Writes the matrix as distances.csv, atomically (write_file_atomically: complete or not at all).
void write_distance_matrix(const std::filesystem::path& path, std::span<const std::string> ids,
                           std::span<const double> matrix);
void write_distance_matrix(const std::filesystem::path& path, const DistanceMatrix& matrix);

/// classes.csv in file order.
std::vector<ModelClass> parse_model_classes(std::string_view text, const std::string& name);
std::vector<ModelClass> read_model_classes(const std::filesystem::path& path);

}  // namespace reebshape
