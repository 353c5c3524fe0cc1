/// \file
/// Hand-placed landmarks on meshes: `.vts` files (one landmark per line) and the `kinds.csv` table
/// that says which landmarks of a class mark a tip or a joint (the research data's
/// landmarks-dev.tar.xz, from the BIM correspondence benchmark, Kim, Lipman, Funkhouser 2011).
///
/// `.vts`: line k is landmark k of the shape's class: `vertex x y z` (the 0-based vertex id into the
/// mesh, then its position as written by the benchmark) or `vertex` alone. No line may be empty
/// before the last landmark (that would renumber them); blank lines at the end are ignored.
/// `kinds.csv`: a header naming the columns `class_index,class_name,landmark,kind,description`
/// (any order; the description may hold commas when it is the last column), then one row per
/// landmark with a kind: `tip` (an extremity) or `joint` (an articulation). Through read_csv: blank
/// lines and lines starting with '#' skipped, cells trimmed.
///
/// Inputs: a file, or text and a name for messages; for landmark_positions the landmarks read and
/// the mesh they index.
/// Outputs: VtsLandmark per line; LandmarkKindRow per row; the mesh positions of the landmarks.
/// Throws: InputError "file:line: what": a .vts line that is not an id (an integer in
/// [0, 2^32 - 2]) with nothing or three finite numbers after it, an empty line before the last
/// landmark, no landmark at all; a vertex id out of the mesh's range, or a position that is not the
/// mesh's; kinds.csv without one of the columns, a row too short, a class index or landmark that is
/// not a non-negative integer, a kind other than tip or joint, an empty class name, a (class,
/// landmark) listed twice. InputError "file: cannot open" from the readers.
/// Cost: linear in the text.
#pragma once

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "reebshape/mesh/mesh.hpp"

namespace reebshape {

/// One line of a .vts file.
struct VtsLandmark {
  std::uint32_t vertex = 0;   ///< 0-based vertex id into the mesh
  Vec3 position{};            ///< the x y z of the line (0 when it has none)
  bool has_position = false;  ///< the line gave x y z
  std::uint64_t line = 0;     ///< 1-based; landmark index = line - 1
};

std::vector<VtsLandmark> parse_vts(std::string_view text, const std::string& name);
std::vector<VtsLandmark> read_vts(const std::filesystem::path& path);

/// The mesh's positions of the landmarks (mesh.positions[vertex]). Throws InputError
/// "name:line: ..." when a vertex id is out of range, or when a landmark's x y z differ from its
/// vertex's position by more than `tolerance` × the bounding-box diagonal of the mesh's vertices in
/// some coordinate (the file and the mesh do not go together).
std::vector<Vec3> landmark_positions(std::span<const VtsLandmark> landmarks, const Mesh& mesh,
                                     const std::string& name, double tolerance = 1e-5);

enum class LandmarkKind : std::uint8_t { tip, joint };

/// One row of kinds.csv.
struct LandmarkKindRow {
  std::uint32_t class_index = 0;
  std::string class_name;
  std::uint32_t landmark = 0;  ///< landmark k of the class: line k (0-based) of its .vts files
  LandmarkKind kind = LandmarkKind::tip;
  std::string description;
  std::uint64_t line = 0;  ///< in the file, for messages
};

/// The rows in file order.
std::vector<LandmarkKindRow> parse_landmark_kinds(std::string_view text, const std::string& name);
std::vector<LandmarkKindRow> read_landmark_kinds(const std::filesystem::path& path);

}  // namespace reebshape
