/// \file
/// Distances between shape signatures: charts matched part by part.
///
/// Methods (MatchMethod):
/// - reeb_pattern: charts matched respecting the graph's structure, a variant of the Reeb pattern
///   matching of Tierny, Vandeborre, Daoudi (CGF 2009): the graph is rooted at its central node and
///   the subtrees hanging from matched nodes are matched recursively (an assignment at every node),
///   so that two charts only pair when their ancestors pair; unmatched subtrees cost their area.
/// - hungarian: one area-weighted optimal assignment of all charts (Kuhn–Munkres), no structure.
/// - hba: the reeb_pattern matching with the seed paper's ablation attributes (area ratio and Morse
///   interval length) instead of the unfolding signatures.
/// - d2: L1 between the D2 distributions (a global descriptor; no chart pairs).
///
/// Inputs: two ShapeSignature values and MatchParams.
/// Outputs: ShapeMatch (a distance in [0, 1]-ish units and the matched chart pairs).
/// Throws: nothing on valid signatures.
/// Cost: reeb_pattern O(Σ over node pairs of an assignment of their children), typically well
/// under a millisecond for the ~10–50 charts of a shape; hungarian O(n³); d2 O(bins).
#pragma once

#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

#include "reebshape/retrieval/signature.hpp"

namespace reebshape {

enum class MatchMethod : std::uint8_t { reeb_pattern, hungarian, hba, d2 };
std::string_view match_method_name(MatchMethod method);
/// "reeb-pattern", "hungarian", "hba", "d2"; nullopt otherwise.
std::optional<MatchMethod> parse_match_method(std::string_view name);

struct MatchParams {
  MatchMethod method = MatchMethod::reeb_pattern;
  /// Partial similarity: the query may be a part of the target, so target charts left unmatched
  /// cost nothing and the distance is normalized by the query's area only. The query's charts on
  /// its boundary (ChartSignature::on_boundary: where it was cut off) weigh nothing, and only the
  /// unfolding signatures compare (attribute_weight and global_weight are not used).
  bool partial = false;
  /// Chart signature distances (mean |Δ log2 λ| over the bins) are bounded as 1 − exp(−d / scale),
  /// so that one very different chart cannot outweigh the rest of the shape. This and the two
  /// weights below were chosen by a sweep on the 200 development shapes (docs/retrieval.md);
  /// neighbouring values score within 0.02 of them.
  double signature_scale = 4.0;
  /// Weight of the HBA attributes (area ratio, Morse interval) in the chart cost of reeb_pattern
  /// and hungarian, against 1 − attribute_weight for the unfolding signature.
  double attribute_weight = 0.3;
  /// Weight of the D2 distance added to the part distance (reeb_pattern, hungarian, hba):
  /// d = (1 − w) d_parts + w d_D2. 0: parts alone. Ignored when partial (D2 is global).
  double global_weight = 0.4;
};

struct ChartPair {
  std::uint32_t query_chart = 0;   ///< index into the query's charts
  std::uint32_t target_chart = 0;  ///< index into the target's charts
  double distance = 0;             ///< the chart distance
};

struct ShapeMatch {
  double distance = 0;
  std::vector<ChartPair> pairs;
};

/// The distance between a query and a target (not symmetric when partial).
ShapeMatch match_shapes(const ShapeSignature& query, const ShapeSignature& target, const MatchParams& params = {});

/// The distance alone (no pairs kept): for matrices and ranking.
double shape_distance(const ShapeSignature& query, const ShapeSignature& target, const MatchParams& params = {});

/// Chart distance of the unfolding signatures: mean absolute difference over the bins (L1 / bins).
double chart_signature_distance(const ChartSignature& a, const ChartSignature& b);

/// A cheap lower-quality distance for prefiltering large libraries: L1 between D2 distributions.
double d2_distance(const ShapeSignature& a, const ShapeSignature& b);

}  // namespace reebshape
