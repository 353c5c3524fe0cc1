/// \file
/// A query against a shape library (`reebshape index query`): a mesh file (its signature computed
/// with the library's parameters) or a shape of the library (its stored signature; it is left out
/// of the results), ranked by rank_shapes over the library's signatures. With a prefilter, only the
/// D2 blobs of the whole library are read, then the full signatures of the D2-nearest.
///
/// The result carries what a picture of the matches needs: the query's mesh path and signature,
/// each result's mesh path and chart pairs (chart indices of the signatures; compute_shape_charts
/// on the same files gives the faces of each chart, deterministically).
///
/// Inputs: a library, a mesh path or an id, RankParams.
/// Outputs: QueryResult.
/// Throws: InputError for a bad mesh, an unknown id, a library computed with other parameters
/// (a mesh query), a corrupt database or blob.
/// Cost: the query's signature (a mesh), loading the signatures (all, or D2 then `prefilter`), and
/// rank_shapes.
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "reebshape/index/shape_library.hpp"
#include "reebshape/retrieval/ranking.hpp"

namespace reebshape {

struct LibraryQuery {
  std::string id;           ///< the mesh's stem, or the library id
  std::string path;         ///< its mesh file (absolute for a file; the recorded path for an id)
  bool in_library = false;  ///< an id of the library: excluded from the results
  ShapeSignature signature;
  double seconds = 0;  ///< reading the mesh and computing its signature (0 for an id)
};

/// Reads the mesh and computes its signature with `params`, which must be the library's.
LibraryQuery query_from_mesh(const ShapeLibrary& library, const std::filesystem::path& mesh,
                             const SignatureParams& params = {});
/// The stored signature of shape `id`; InputError "DB: no shape ID" when absent.
LibraryQuery query_from_library(const ShapeLibrary& library, std::string_view id);

struct QueryHit {
  std::string id, cls, path;
  double distance = 0;
  std::vector<ChartPair> pairs;  ///< query chart → this shape's chart
};

struct QueryResult {
  LibraryQuery query;
  RankParams params;
  std::vector<QueryHit> hits;  ///< nearest first
  std::size_t candidates = 0;  ///< shapes ranked (the library, less the query when it is in it)
  std::size_t matched = 0;     ///< shapes matched exactly (after the prefilter)
  double load_seconds = 0, rank_seconds = 0;
};

QueryResult query_library(const ShapeLibrary& library, LibraryQuery query, const RankParams& params);

}  // namespace reebshape
