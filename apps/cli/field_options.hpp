// The field options shared by every command that computes one (field, reeb, skeleton, segment):
// they fill a FieldSpec of the library (which holds every default) from the command line.
#pragma once

#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "reebshape/mesh/mesh.hpp"
#include "reebshape/pipeline/field_spec.hpp"

namespace reebshape::cli {

/// The options as given: the numeric ones are bound to `spec` directly, the two lists are parsed
/// once the mesh is known.
struct FieldOptions {
  FieldSpec spec;
  std::optional<std::string> axis;     ///< height: x, y, z or "a,b,c"
  std::optional<std::string> sources;  ///< geodesic, dijkstra, exact: "i,j,..."
};

/// Registers --axis, --sources, --radius, --intrinsic-delaunay, --time-step, --base-vertices,
/// --neighbourhood, --tolerance, --merge.
void add_field_parameter_options(CLI::App& app, FieldOptions& options);

/// The spec of field `type_or_file` on `mesh`: a type of field_kind_names(), or a file of one
/// value per vertex (read here; InputError naming the file and line when it is bad).
FieldSpec resolve_field_spec(const std::string& type_or_file, const FieldOptions& options, const Mesh& mesh);

}  // namespace reebshape::cli
