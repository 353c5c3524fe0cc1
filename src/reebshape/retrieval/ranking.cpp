#include "reebshape/retrieval/ranking.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "reebshape/common/parallel.hpp"

namespace reebshape {
namespace {

/// Nearest first, NaN last, ties by id then by index (ids of a library are unique; of arbitrary
/// entries maybe not), so the order is total and the same on any schedule.
struct NearestFirst {
  std::span<const ShapeEntry> entries;
  const std::vector<double>& distance;  // per entry
  bool operator()(std::size_t a, std::size_t b) const {
    const double da = distance[a], db = distance[b];
    const bool na = std::isnan(da), nb = std::isnan(db);
    if (na != nb) return nb;
    if (!na && da != db) return da < db;
    if (entries[a].id != entries[b].id) return entries[a].id < entries[b].id;
    return a < b;
  }
};

}  // namespace

std::vector<std::size_t> d2_prefilter(const ShapeSignature& query, std::span<const ShapeEntry> entries,
                                      std::size_t keep) {
  std::vector<double> d(entries.size());
  detail::parallel_blocks(entries.size(), 256, [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) d[i] = d2_distance(query, entries[i].signature);
  });
  std::vector<std::size_t> order(entries.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  const NearestFirst less{entries, d};
  if (keep > 0 && keep < order.size()) {
    std::nth_element(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(keep), order.end(), less);
    order.resize(keep);
  }
  std::sort(order.begin(), order.end(), less);
  return order;
}

Ranking rank_shapes(const ShapeSignature& query, std::span<const ShapeEntry> entries, const RankParams& params) {
  Ranking ranking;
  ranking.candidates = entries.size();
  std::vector<std::size_t> candidates;
  if (params.prefilter > 0 && params.prefilter < entries.size()) {
    candidates = d2_prefilter(query, entries, params.prefilter);
  } else {
    candidates.resize(entries.size());
    std::iota(candidates.begin(), candidates.end(), std::size_t{0});
  }
  ranking.matched = candidates.size();

  // Distances alone first (no pairs kept), then the pairs of the results kept only.
  const MatchParams& match = params.match;
  std::vector<double> distance(entries.size(), std::nan(""));
  detail::parallel_blocks(candidates.size(), 4, [&](std::size_t begin, std::size_t end) {
    for (std::size_t k = begin; k < end; ++k)
      distance[candidates[k]] = shape_distance(query, entries[candidates[k]].signature, match);
  });
  const NearestFirst less{entries, distance};
  const std::size_t top = params.top == 0 ? candidates.size() : std::min(params.top, candidates.size());
  std::partial_sort(candidates.begin(), candidates.begin() + static_cast<std::ptrdiff_t>(top), candidates.end(),
                    less);

  ranking.results.resize(top);
  detail::parallel_blocks(top, 1, [&](std::size_t begin, std::size_t end) {
    for (std::size_t k = begin; k < end; ++k) {
      RankedShape& r = ranking.results[k];
      r.entry = candidates[k];
      r.distance = distance[r.entry];
      if (params.match.method != MatchMethod::d2)
        r.pairs = match_shapes(query, entries[r.entry].signature, match).pairs;
    }
  });
  return ranking;
}

DistanceMatrix distance_matrix(std::span<const ShapeEntry> entries, const MatchParams& params) {
  DistanceMatrix m;
  const std::size_t n = entries.size();
  m.ids.reserve(n);
  for (const ShapeEntry& e : entries) m.ids.push_back(e.id);
  m.values.assign(n * n, 0.0);
  detail::parallel_blocks(n, 1, [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i)
      for (std::size_t j = 0; j < n; ++j)
        m.values[i * n + j] = shape_distance(entries[i].signature, entries[j].signature, params);
  });
  return m;
}

}  // namespace reebshape
