/// \file
/// A square matrix of distances between shapes and the classification that goes with it: what
/// retrieval is scored on (eval's evaluate_retrieval), read and written by io (distance_matrix.hpp),
/// and produced by the shape library. Here, below every module, so that each of them can use it.
///
/// Inputs: none (plain value types).
/// Outputs: none.
/// Throws: nothing.
/// Cost: N^2 doubles.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace reebshape {

/// Distances between N shapes: row i holds the distances from shape i (the query) to every shape.
/// Not necessarily symmetric; the diagonal is not used by the metrics.
struct DistanceMatrix {
  std::vector<std::string> ids;  ///< one per row and per column, in the same order
  std::vector<double> values;    ///< row-major, ids.size() x ids.size()

  std::size_t size() const { return ids.size(); }
  double at(std::size_t row, std::size_t column) const { return values[row * ids.size() + column]; }
};

/// One line of a classification (the benchmark's classes.csv: `model_id,class`).
struct ModelClass {
  std::string id, cls;
};

}  // namespace reebshape
