/// \file
/// Internal to the io module: which mesh format a path's extension names (".off", ".ply.gz", ...).
#pragma once

#include <filesystem>
#include <string>

namespace reebshape::io_detail {

enum class MeshKind { unknown, off, obj, ply, stl };

struct MeshExtension {
  MeshKind kind = MeshKind::unknown;
  bool gzip = false;
  std::string text;  ///< the extension as written, e.g. ".off.gz", for messages
};

inline std::string lowercase(std::string s) {
  for (char& c : s) {
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  }
  return s;
}

inline bool has_gz_extension(const std::filesystem::path& path) {
  return lowercase(path.extension().string()) == ".gz";
}

inline MeshExtension mesh_extension(const std::filesystem::path& path) {
  MeshExtension e;
  std::string ext = path.extension().string();
  e.text = ext;
  if (lowercase(ext) == ".gz") {
    e.gzip = true;
    ext = path.stem().extension().string();
    e.text = ext + e.text;
  }
  ext = lowercase(ext);
  if (ext == ".off") e.kind = MeshKind::off;
  if (ext == ".obj") e.kind = MeshKind::obj;
  if (ext == ".ply") e.kind = MeshKind::ply;
  if (ext == ".stl") e.kind = MeshKind::stl;
  return e;
}

}  // namespace reebshape::io_detail
