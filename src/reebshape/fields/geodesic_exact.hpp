/// \file
/// Exact polyhedral geodesic distance from vertex sources (Xin and Wang, 2009): window propagation
/// after the improved Chen-Han algorithm (ICH), the accuracy reference for the approximate fields.
///
/// Inputs: a mesh (any triangle soup; vertex ids in range), source vertex ids, ExactGeodesicParams.
/// Outputs: per vertex, the length of the shortest path on the piecewise-flat surface to the nearest
/// source; +infinity where no source is connected.
/// Throws: InputError naming the id and the vertex count if a source is out of range; Error when more
/// than max_windows windows are created (a numerical failure).
/// Cost: O(n^1.5 log n) in practice (measured: about 0.35 sqrt(n) to 0.5 sqrt(n) windows per face).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "reebshape/mesh/mesh.hpp"
#include "reebshape/mesh/topology.hpp"

namespace reebshape {

struct ExactGeodesicParams {
  /// Slack of every comparison, relative to the bounding-box diagonal (and of the degenerate-face
  /// test: doubled area against the longest side squared).
  double relative_tolerance = 1e-10;
  /// Safety cap on windows created per query; 0 means 20 * F * sqrt(F) + 10^6 for F faces, 40
  /// times the measured 0.5 sqrt(F) per face. Exceeding it throws Error (a numerical failure).
  std::size_t max_windows = 0;
};

/// Counters of one query (for benchmarks and tests).
struct ExactGeodesicStats {
  std::size_t windows_created = 0;     ///< pushed on the queue (after trimming)
  std::size_t windows_propagated = 0;  ///< popped and still alive after re-trimming
  std::size_t pseudo_sources = 0;      ///< vertices that emitted windows (sources included)
  std::size_t peak_queue = 0;          ///< largest queue size
};

/// Holds the topology and per-edge lengths of a mesh for repeated queries. The mesh must outlive
/// the solver.
class ExactGeodesicSolver {
 public:
  /// Inputs: mesh (any triangle soup; vertex ids in range), params.
  explicit ExactGeodesicSolver(const Mesh& mesh, const ExactGeodesicParams& params = {});

  /// Inputs: sources, vertex ids (duplicates allowed; empty gives all +infinity).
  /// Output: per vertex, the exact geodesic distance to the nearest source; +infinity for vertices
  /// in components without a source and for vertices in no face (unless they are sources).
  /// Throws InputError naming the id and the vertex count if a source id is out of range, and Error
  /// if more than params.max_windows windows are created.
  std::vector<double> distance(std::span<const std::uint32_t> sources,
                               ExactGeodesicStats* stats = nullptr) const;

  const Topology& topology() const { return topology_; }

 private:
  const Mesh* mesh_;
  ExactGeodesicParams params_;
  Topology topology_;
  std::vector<double> edge_length_;          ///< per edge of topology_
  std::vector<std::uint8_t> face_usable_;    ///< proper and not degenerate
  std::vector<double> twice_area_;           ///< per usable face
  std::vector<std::uint8_t> pseudo_source_;  ///< per vertex: may bend geodesics
  double tolerance_ = 0;                     ///< absolute slack of distance comparisons
};

/// Exact geodesic distance from a set of source vertices (one-shot ExactGeodesicSolver).
/// Inputs: mesh, sources (vertex ids), params. Output: per-vertex distances (see distance()).
std::vector<double> exact_geodesic_distance(const Mesh& mesh, std::span<const std::uint32_t> sources,
                                            const ExactGeodesicParams& params = {});

}  // namespace reebshape
