#include "reebshape/index/library_query.hpp"

#include <algorithm>
#include <chrono>

#include <fmt/format.h>

#include "reebshape/common/error.hpp"
#include "reebshape/io/read_mesh.hpp"

namespace reebshape {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

}  // namespace

LibraryQuery query_from_mesh(const ShapeLibrary& library, const std::filesystem::path& mesh,
                             const SignatureParams& params) {
  require_same_params(library, params);
  const Clock::time_point start = Clock::now();
  LibraryQuery q;
  q.id = mesh_stem(mesh);
  q.path = std::filesystem::absolute(mesh).lexically_normal().string();
  const Mesh m = read_mesh(mesh).mesh;
  try {
    q.signature = compute_shape_signature(m, params);
  } catch (const InputError& e) {
    const std::string what = e.what();
    throw InputError(what.starts_with(mesh.string()) ? what : fmt::format("{}: {}", mesh.string(), what));
  }
  q.seconds = seconds_since(start);
  return q;
}

LibraryQuery query_from_library(const ShapeLibrary& library, std::string_view id) {
  const std::string key(id);
  std::vector<ShapeEntry> found = library.load_signatures(std::span<const std::string>(&key, 1));
  const std::optional<ShapeRecord> record = library.find(id);
  if (found.empty() || !record) throw InputError(fmt::format("{}: no shape {}", library.path(), id));
  LibraryQuery q;
  q.id = key;
  q.path = record->path;
  q.in_library = true;
  q.signature = std::move(found.front().signature);
  return q;
}

QueryResult query_library(const ShapeLibrary& library, LibraryQuery query, const RankParams& params) {
  QueryResult result;
  result.params = params;
  const auto not_query = [&](const ShapeEntry& e) { return query.in_library && e.id == query.id; };

  Clock::time_point start = Clock::now();
  std::vector<ShapeEntry> entries;
  std::size_t library_size = 0;
  if (params.prefilter > 0) {
    // D2 blobs of everyone, then the full signatures of the nearest only.
    std::vector<ShapeEntry> d2 = library.load_d2();
    std::erase_if(d2, not_query);
    library_size = d2.size();
    if (params.prefilter < d2.size()) {
      std::vector<std::string> keep;
      for (const std::size_t i : d2_prefilter(query.signature, d2, params.prefilter)) keep.push_back(d2[i].id);
      entries = library.load_signatures(keep);
    } else {
      entries = library.load_signatures();
      std::erase_if(entries, not_query);
    }
  } else {
    entries = library.load_signatures();
    std::erase_if(entries, not_query);
    library_size = entries.size();
  }
  result.load_seconds = seconds_since(start);

  start = Clock::now();
  RankParams exact = params;
  exact.prefilter = 0;  // already applied
  Ranking ranking = rank_shapes(query.signature, entries, exact);
  result.rank_seconds = seconds_since(start);
  result.candidates = library_size;
  result.matched = ranking.matched;

  for (RankedShape& r : ranking.results) {
    QueryHit hit;
    hit.id = entries[r.entry].id;
    hit.cls = entries[r.entry].cls;
    if (const std::optional<ShapeRecord> record = library.find(hit.id)) hit.path = record->path;
    hit.distance = r.distance;
    hit.pairs = std::move(r.pairs);
    result.hits.push_back(std::move(hit));
  }
  result.query = std::move(query);
  return result;
}

}  // namespace reebshape
