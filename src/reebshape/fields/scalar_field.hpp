/// \file
/// A per-vertex scalar field with the total order later steps rely on (simulation of simplicity:
/// Edelsbrunner and Mücke, 1990).
///
/// Inputs: a name and one value per vertex.
/// Outputs: ScalarField (values and ranks; no two vertices compare equal).
/// Throws: Error if a value is NaN.
/// Cost: O(n log n).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace reebshape {

/// Values per vertex plus a strict total order on vertices (simulation of simplicity: by value,
/// then by vertex index), so that no two vertices ever compare equal. +infinity (no source in a
/// component) sorts after every finite value; NaN is not allowed.
struct ScalarField {
  std::string name;                 ///< e.g. "height", "geodesic", "features"
  std::vector<double> values;       ///< per vertex
  std::vector<std::uint32_t> rank;  ///< per vertex: its position in the total order, 0 = lowest

  std::size_t size() const { return values.size(); }
  /// Strict order: a before b.
  bool lower(std::uint32_t a, std::uint32_t b) const { return rank[a] < rank[b]; }
};

/// Builds the field and its order in O(n log n). Throws Error if a value is NaN.
ScalarField make_scalar_field(std::string name, std::vector<double> values);

}  // namespace reebshape
