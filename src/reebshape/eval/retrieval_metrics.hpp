/// \file
/// The retrieval statistics of the Princeton Shape Benchmark (Shilane, Min, Kazhdan, Funkhouser 2004)
/// as its psbTable program computes them: Nearest Neighbour, First and Second Tier, E-measure and
/// Discounted Cumulative Gain, per query, per class and averaged; and a precision-recall curve.
///
/// "The Princeton Shape Benchmark", Shape Modeling International 2004 (section 4). For a query of
/// class C the ranked list holds the N - 1 other models, sorted by distance (ties in matrix order);
/// the |C| - 1 other members of C are the relevant ones (R = |C| - 1):
/// - NN: 1 when the first of the list is relevant.
/// - FT: relevant items in the top R, over R. ST: in the top min(2R, N - 1), over R.
/// - E: over the top K = min(32, N - 1) (psbTable's cut-off; K = 32 whenever N > 32), P = hits / K,
///   R' = hits / R, E = 2 / (1/P + 1/R') = 2 hits / (K + R), 0 without hits. A perfect ranking
///   reaches only 2 min(R, K) / (K + R) (0.439 with 10 per class, 0.745 with 20): e_cap.
/// - DCG: sum over the list of the relevant ranks' weights (rank 1: 1, rank r >= 2: 1/log2 r), over
///   the same sum for the ideal list (the R relevant ones first).
/// Departures from psbTable: doubles, not floats; classes of two models count (psbTable leaves
/// classes of one or two models out of its means: min_class_size = 3 does the same); no
/// "miscellaneous" class is special (leave its models out of the queries instead). Definitions and
/// how the numbers compare: docs/retrieval.md.
///
/// Inputs: a DistanceMatrix (row = query), a classification (a class per id), RetrievalParams.
/// Outputs: RetrievalEvaluation: per query, per class (mean over its queries), micro and macro
/// means, the E-measure cap and the precision-recall curve.
/// Throws: InputError when the matrix is not N x N, an id repeats, a distance is NaN or negative
/// (naming the row and the column), a model has no class (or two), or a query is not a model.
/// Cost: O(N log N) per query (a sort of its row), O(N^2 log N) for all; queries run in parallel.
#pragma once

#include <cstddef>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "reebshape/common/distance_matrix.hpp"

namespace reebshape {

struct RetrievalParams {
  std::size_t e_cutoff = 32;  ///< K of the E-measure (psbTable's); min(K, N - 1) is used
  /// Points of the precision-recall curve: recall 1/n, 2/n, ..., 1.
  std::size_t pr_points = 20;
  /// Queries of classes with fewer models are skipped (listed in `skipped`, left out of every
  /// mean). 2: only classes of one model, which have nothing to retrieve; psbTable's means: 3.
  std::size_t min_class_size = 2;
  /// The ids of the queries; empty: every model. The ranked lists always hold every model, and
  /// class sizes count every model of the matrix. A repeated id counts once.
  std::vector<std::string> queries;
};

/// The five statistics of psbTable, each in [0, 1], higher is better.
struct RetrievalScores {
  double nn = 0, ft = 0, st = 0, e = 0, dcg = 0;
};

struct QueryRetrieval {
  std::size_t model = 0;  ///< the query's row in the matrix
  std::size_t cls = 0;    ///< index in RetrievalEvaluation::per_class
  RetrievalScores scores;
  double e_cap = 0;  ///< the E of a perfect ranking for this query
};

struct ClassRetrieval {
  std::string name;
  std::size_t count = 0;    ///< models of the class in the matrix (|C|)
  std::size_t queries = 0;  ///< of them, queries scored
  RetrievalScores scores;   ///< means over the class's scored queries; NaN when it has none
  double e_cap = std::numeric_limits<double>::quiet_NaN();
};

/// Interpolated precision at fixed recall levels, averaged over the queries.
struct PrecisionRecallCurve {
  std::vector<double> recall;     ///< 1/n, 2/n, ..., 1
  std::vector<double> precision;  ///< NaN when no query was scored
};

struct RetrievalEvaluation {
  RetrievalScores overall;   ///< micro average: the mean over the scored queries (psbTable's default)
  RetrievalScores macro;     ///< the mean over the classes with scored queries of their means
  double e_cap = 0;          ///< mean over the scored queries of their E cap (compare with overall.e)
  double e_cap_macro = 0;    ///< the same, as macro averages
  std::size_t e_cutoff = 0;  ///< the K used: min(params.e_cutoff, N - 1)
  std::vector<ClassRetrieval> per_class;  ///< every class of the matrix, in order of first model
  std::vector<QueryRetrieval> per_query;  ///< the scored queries, in matrix order
  std::vector<std::size_t> skipped;       ///< rows of the queries skipped (class too small)
  PrecisionRecallCurve pr_curve;
};

/// The other models in the order a query retrieves them: by distance in the query's row, ties in
/// matrix order (a stable sort, as psbTable's). N - 1 rows, the query left out. Throws Error when
/// `query` is not a row or the matrix is not N x N.
std::vector<std::size_t> rank_models(const DistanceMatrix& matrix, std::size_t query);

/// The scores of one ranked list given as relevance flags (1: in the query's class), with
/// `relevant_count` (R) relevant items in all. `list_size` = N - 1 = relevant.size().
RetrievalScores score_ranked_list(std::span<const char> relevant, std::size_t relevant_count,
                                  const RetrievalParams& params);

/// Interpolated precision at recall j/n, j = 1..n (n = params.pr_points), of one ranked list: at
/// each level, the best precision k / rank_k over the relevant items k with recall k/R >= j/n (the
/// usual "maximum precision at any recall at or beyond" rule, which makes the curve monotone).
std::vector<double> interpolated_precision(std::span<const char> relevant, std::size_t relevant_count,
                                           const RetrievalParams& params);

/// Every query (or those of params.queries) scored, per class and averaged. `classes` must give one
/// class to every id of the matrix; it may hold other ids too (ignored: class sizes count the
/// matrix's models). When no query is scored, `overall`, `macro`, the caps and the curve are NaN.
RetrievalEvaluation evaluate_retrieval(const DistanceMatrix& matrix, std::span<const ModelClass> classes,
                                       const RetrievalParams& params = {});

}  // namespace reebshape
