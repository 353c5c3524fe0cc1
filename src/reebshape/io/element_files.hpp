/// \file
/// Per-vertex scalar files (one value per line) and per-face label files (.seg, one integer per line).
///
/// Inputs: a path (or bytes and a name) and the expected count; for the writers the values.
/// Outputs: the values read, or the file written atomically (write_file_atomically).
/// Throws: InputError ("file:line: what") on a malformed line, a non-finite value or a count other
/// than the expected one; Error when a write fails.
/// Cost: linear in the file.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace reebshape {

/// One finite double per line, exactly `expected_count` of them (blank lines and '#' comments skipped).
std::vector<double> read_vertex_scalar(const std::filesystem::path& path, std::size_t expected_count);
/// One integer label per line (Princeton .seg), exactly `expected_count` of them.
std::vector<std::int32_t> read_face_labels(const std::filesystem::path& path, std::size_t expected_count);

/// The parsers behind the readers, over a buffer; `name` is used in error messages.
std::vector<double> parse_vertex_scalar(std::string_view bytes, const std::string& name,
                                        std::size_t expected_count);
std::vector<std::int32_t> parse_face_labels(std::string_view bytes, const std::string& name,
                                            std::size_t expected_count);

/// Atomic writes (write_file_atomically), one value per line; doubles in shortest round-trip form.
void write_vertex_scalar(const std::filesystem::path& path, const std::vector<double>& values);
void write_face_labels(const std::filesystem::path& path, const std::vector<std::int32_t>& labels);

}  // namespace reebshape
