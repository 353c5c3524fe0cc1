/// \file
/// Mesh writers (OFF, OBJ, binary PLY) and the atomic file write every output goes through.
///
/// Inputs: a path (the format is chosen by extension, optionally .gz), a mesh and optional
/// per-vertex and per-face attributes.
/// Outputs: the file, written atomically (it appears complete or not at all), or its bytes
/// (encode_off, encode_obj, encode_ply).
/// Throws: Error if an attribute's size does not match the mesh, an index is out of range, a value
/// is not finite or the write fails; InputError for an unknown extension.
/// Cost: linear in the mesh.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "reebshape/mesh/color.hpp"
#include "reebshape/mesh/mesh.hpp"

namespace reebshape {

/// Optional per-element data; an empty vector means absent. Sizes must match the mesh.
struct MeshAttributes {
  std::vector<Color> vertex_colors;
  std::vector<double> vertex_scalar;  ///< written as PLY property "value"
  std::vector<Color> face_colors;
  std::vector<std::int32_t> face_labels;  ///< written as PLY property "label"
};

/// Writes by extension: .off (vertex colours as COFF), .obj, .ply (binary little endian, with
/// every attribute), each optionally followed by .gz. Atomic: the file appears complete or not at all.
/// Polygons are written as polygons when the triangle_polygon map describes fans (as the readers
/// make them) and the face attributes are constant over each polygon; otherwise as triangles.
/// Throws Error if an attribute's size does not match the mesh, an index is out of range or a
/// value is not finite; InputError for an unknown extension.
void write_mesh(const std::filesystem::path& path, const Mesh& mesh, const MeshAttributes& attributes = {});

/// The file contents write_mesh writes, per format. OFF carries vertex and face colours, OBJ
/// vertex colours (as "v x y z r g b" with r, g, b in [0, 1]), PLY everything.
std::string encode_off(const Mesh& mesh, const MeshAttributes& attributes = {});
std::string encode_obj(const Mesh& mesh, const MeshAttributes& attributes = {});
std::string encode_ply(const Mesh& mesh, const MeshAttributes& attributes = {});

/// Writes bytes to a temporary file in the same folder, then renames it over `path`.
/// Throws Error on failure, leaving no partial file behind.
void write_file_atomically(const std::filesystem::path& path, std::string_view bytes);

}  // namespace reebshape
