// Options shared by the subcommands that load a mesh: the explicit repairs.
#pragma once

#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "context.hpp"
#include "reebshape/io/read_mesh.hpp"
#include "reebshape/mesh/repair.hpp"

namespace reebshape::cli {

struct RepairOptions {
  std::optional<double> weld;
  bool drop_degenerate = false;
  bool drop_duplicates = false;
  bool orient = false;
  bool drop_unreferenced = false;

  bool any() const { return weld || drop_degenerate || drop_duplicates || orient || drop_unreferenced; }
  RepairParams params() const;
};

void add_repair_options(CLI::App& app, RepairOptions& options);

/// Reads a mesh, logging the time; then applies the repairs asked for (if any).
struct PreparedMesh {
  LoadedMesh loaded;
  std::optional<RepairReport> repairs;
  double read_seconds = 0;
};
PreparedMesh load_mesh(const Context& ctx, const std::string& path, const RepairOptions& repairs);

}  // namespace reebshape::cli
