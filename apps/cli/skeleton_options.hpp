// The parameters of the enhanced skeleton (contours, measures, constrictions, junctions), shared
// by the commands built on it (skeleton, segment, segment-all).
#pragma once

#include <string>

#include <CLI/CLI.hpp>

#include "reebshape/skeleton/skeleton.hpp"

namespace reebshape::cli {

struct SkeletonOptions {
  std::string measure = "curvature";
  bool every_vertex = false;
  SkeletonParams params;

  /// The parameters with the measure and --every-vertex applied (InputError on a bad --g).
  SkeletonParams resolved() const;
};

/// Registers --g, --samples, --every-vertex, the curvature, constriction and junction parameters.
void add_skeleton_options(CLI::App& app, SkeletonOptions& o);

}  // namespace reebshape::cli
