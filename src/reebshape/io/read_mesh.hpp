/// \file
/// Mesh readers: OFF, OBJ, PLY (ascii, binary little/big endian), STL (ascii, binary); .gz transparent.
///
/// Inputs: a path (the reader is chosen by extension), or bytes and a name for messages.
/// Outputs: LoadedMesh (the mesh, polygons fan-triangulated in file order, its format, whether it
/// was gzipped).
/// Throws: InputError ("file:line: what" or "file: byte N: what") on any malformed input.
/// Cost: linear in the file (one pass; buffers reserved up front).
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include "reebshape/mesh/mesh.hpp"

namespace reebshape {

enum class MeshFormat {
  off,
  obj,
  ply_ascii,
  ply_binary_little_endian,
  ply_binary_big_endian,
  stl_ascii,
  stl_binary
};

/// "off", "obj", "ply-ascii", "ply-binary-le", "ply-binary-be", "stl-ascii", "stl-binary".
std::string_view format_name(MeshFormat format);

struct LoadedMesh {
  Mesh mesh;
  MeshFormat format = MeshFormat::off;
  bool gzip = false;
};

/// Reads a mesh, choosing the reader by extension (.off .obj .ply .stl, each optionally .gz).
/// Throws InputError ("file:line: what" or "file: byte N: what") on any malformed input.
LoadedMesh read_mesh(const std::filesystem::path& path);

/// Whether the path's extension names a mesh format read_mesh reads (.off .obj .ply .stl, each
/// optionally .gz; any case).
bool is_mesh_path(const std::filesystem::path& path);
/// The file name without its mesh extensions: "human/12.off.gz" -> "12".
std::string mesh_stem(const std::filesystem::path& path);

/// The whole file in memory, gunzipped when it ends in .gz. Throws InputError if unreadable.
std::string read_file_bytes(const std::filesystem::path& path);

/// Parsers over an in-memory buffer; `name` is used in error messages. The fuzz targets call these.
///@{
Mesh parse_off(std::string_view bytes, const std::string& name);
Mesh parse_obj(std::string_view bytes, const std::string& name);
Mesh parse_ply(std::string_view bytes, const std::string& name, MeshFormat* format = nullptr);
Mesh parse_stl(std::string_view bytes, const std::string& name, MeshFormat* format = nullptr);
///@}

}  // namespace reebshape
