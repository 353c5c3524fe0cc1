/// \file
/// Ranking a collection of shape signatures against a query, and the matrix of all pairwise
/// distances, for retrieval (Tierny, Vandeborre, Daoudi, CGF 2009: a query against a library;
/// the Princeton Shape Benchmark's evaluation reads the matrix, Shilane et al. 2004).
///
/// An optional prefilter keeps the `prefilter` candidates nearest to the query by the D2 distance
/// (Osada et al. 2002; a few hundred floats per shape) and matches only those exactly; 0 matches
/// every candidate. Ties are broken by id, so a ranking is the same on any number of threads.
///
/// Inputs: a query ShapeSignature, entries (id, class, signature), RankParams / MatchParams.
/// Outputs: Ranking (results nearest first, with the matched chart pairs of each result);
/// DistanceMatrix (row = query, column = target).
/// Throws: nothing of its own (what match_shapes throws).
/// Cost: rank_shapes: N d2 distances when prefiltering, then min(N, prefilter) shape distances and
/// `top` matches with pairs, in parallel over candidates; distance_matrix: N² shape distances,
/// in parallel over rows.
#pragma once

#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "reebshape/common/distance_matrix.hpp"
#include "reebshape/retrieval/matching.hpp"
#include "reebshape/retrieval/signature.hpp"

namespace reebshape {

/// A shape of a collection: its id (the file stem in a shape library), class ("" for none) and
/// signature. A prefilter needs only signature.d2.
struct ShapeEntry {
  std::string id;
  std::string cls;
  ShapeSignature signature;
};

struct RankParams {
  std::size_t top = 10;  ///< results kept; 0 = all candidates
  MatchParams match;     ///< the method, partial similarity and the chart cost's weights
  std::size_t prefilter = 0;  ///< D2-nearest candidates kept for exact matching; 0 = all
};

struct RankedShape {
  std::size_t entry = 0;  ///< index into the entries ranked
  double distance = 0;    ///< the shape distance (a NaN distance ranks last)
  std::vector<ChartPair> pairs;  ///< the matched charts (none for MatchMethod::d2)
};

struct Ranking {
  std::vector<RankedShape> results;  ///< nearest first, ties by id
  std::size_t candidates = 0;        ///< entries ranked
  std::size_t matched = 0;           ///< entries matched exactly (after the prefilter)
};

/// The `keep` entries nearest to the query by d2_distance, nearest first (ties by id); all of
/// them, in that order, when keep is 0 or not below the entry count.
std::vector<std::size_t> d2_prefilter(const ShapeSignature& query, std::span<const ShapeEntry> entries,
                                      std::size_t keep);

/// The entries ranked by their distance from the query (the query is not excluded: leave it out of
/// `entries` when it is one of them).
Ranking rank_shapes(const ShapeSignature& query, std::span<const ShapeEntry> entries, const RankParams& params = {});

/// All pairwise distances: at(i, j) = distance from entry i (the query) to entry j (diagonal
/// included); ids in the entries' order.
DistanceMatrix distance_matrix(std::span<const ShapeEntry> entries, const MatchParams& params = {});

}  // namespace reebshape
