// The input stage shared by the commands built on a Reeb graph (reeb, skeleton, segment,
// segment-all): the mesh and its repairs, the field, the simplification; and the run of the
// library's pipeline (run_pipeline) with those options, logging each step (-v).
#pragma once

#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "context.hpp"
#include "field_options.hpp"
#include "mesh_options.hpp"
#include "reebshape/io/json_formats.hpp"
#include "reebshape/pipeline/pipeline.hpp"

namespace reebshape::cli {

struct GraphOptions {
  std::string mesh, field = std::string(field_kind_name(FieldSpec{}.kind));
  FieldOptions parameters;
  std::optional<double> persistence, min_area;
  bool simplify_loops = false;
  RepairOptions repairs;
};

/// Registers MESH, --field and its parameters, --simplify, --min-area, --simplify-loops and the
/// repair flags. `default_persistence`: the --simplify of this command when not given (nullopt:
/// no simplification).
void add_graph_options(CLI::App& app, GraphOptions& options, std::optional<double> default_persistence);

/// Refuses, before any work, option combinations that cannot be honoured (--field FILE with
/// repairs that renumber vertices).
void check_graph_options(const GraphOptions& options);

/// A pipeline run from the command line: the mesh as read (and repaired), the parameters used,
/// every stage's result.
struct PipelineRun {
  std::string file;  ///< the mesh's path as given
  PreparedMesh prepared;
  PipelineParams params;
  PipelineResult result;

  const Mesh& mesh() const { return prepared.loaded.mesh; }
  MeshSource source() const;
};

/// Reads and repairs options.mesh, then runs the pipeline up to `last` with `params` (its field
/// and simplification replaced by the options'). InputErrors of the pipeline name the file.
PipelineRun run_pipeline(const Context& ctx, const GraphOptions& options, PipelineParams params, Stage last);

/// "1 arc", "3 arcs".
std::string plural(std::size_t n, const char* one, const char* many);

/// Throws InputError when the folder of an output path does not exist (checked before the work).
void check_output_dir(const std::string& path);

/// "2 minima, 1 maximum, 1 split": the node counts by type.
std::string node_type_summary(const ReebGraph& graph);

}  // namespace reebshape::cli
