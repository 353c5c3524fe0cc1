// rank_shapes and distance_matrix (retrieval/ranking.hpp) on synthetic signatures: order, ties by
// id, the prefilter, and the same results on one thread as on many.
#include <gtest/gtest.h>

#include <tbb/task_arena.h>

#include <algorithm>

#include "index_test_util.hpp"
#include "reebshape/retrieval/ranking.hpp"

namespace reebshape::test {
namespace {

std::vector<ShapeEntry> entries(int n) {
  std::vector<ShapeEntry> out;
  for (int i = 0; i < n; ++i)
    out.push_back({"e" + std::to_string(100 + (i * 37) % n), i % 2 ? "odd" : "even",
                   synthetic_signature(static_cast<std::uint64_t>(i), 3 + i % 4)});
  return out;
}

TEST(Ranking, NearestFirstWithPairsAndTop) {
  const std::vector<ShapeEntry> e = entries(30);
  const ShapeSignature query = synthetic_signature(1000, 4);
  RankParams p;
  p.top = 7;
  const Ranking r = rank_shapes(query, e, p);
  EXPECT_EQ(r.candidates, 30u);
  EXPECT_EQ(r.matched, 30u);
  ASSERT_EQ(r.results.size(), 7u);
  std::vector<double> all;
  for (const ShapeEntry& x : e) all.push_back(shape_distance(query, x.signature));
  std::sort(all.begin(), all.end());
  for (std::size_t k = 0; k < 7; ++k) {
    EXPECT_DOUBLE_EQ(r.results[k].distance, all[k]);
    const ShapeMatch m = match_shapes(query, e[r.results[k].entry].signature);
    EXPECT_DOUBLE_EQ(m.distance, r.results[k].distance);
    EXPECT_EQ(m.pairs.size(), r.results[k].pairs.size());
  }
  p.top = 0;
  EXPECT_EQ(rank_shapes(query, e, p).results.size(), 30u);
  p.match.method = MatchMethod::d2;
  for (const RankedShape& x : rank_shapes(query, e, p).results) EXPECT_TRUE(x.pairs.empty());
}

TEST(Ranking, TiesAreBrokenById) {
  // The same signature under several ids: equal distances, listed by id whatever the input order.
  std::vector<ShapeEntry> e;
  for (const char* id : {"delta", "alpha", "charlie", "bravo"}) e.push_back({id, "", synthetic_signature(5)});
  const Ranking r = rank_shapes(synthetic_signature(6), e, RankParams{0, {.method = MatchMethod::hungarian}, 0});
  ASSERT_EQ(r.results.size(), 4u);
  const char* expected[] = {"alpha", "bravo", "charlie", "delta"};
  for (std::size_t k = 0; k < 4; ++k) EXPECT_EQ(e[r.results[k].entry].id, expected[k]);
}

TEST(Ranking, PrefilterKeepsTheD2Nearest) {
  const std::vector<ShapeEntry> e = entries(40);
  const ShapeSignature query = synthetic_signature(77, 5);
  const std::vector<std::size_t> kept = d2_prefilter(query, e, 10);
  ASSERT_EQ(kept.size(), 10u);
  std::vector<double> d2;
  for (const ShapeEntry& x : e) d2.push_back(d2_distance(query, x.signature));
  std::vector<double> sorted = d2;
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t k = 0; k < 10; ++k) EXPECT_DOUBLE_EQ(d2[kept[k]], sorted[k]);
  EXPECT_EQ(d2_prefilter(query, e, 0).size(), 40u);

  RankParams p;
  p.top = 0;
  p.prefilter = 10;
  const Ranking r = rank_shapes(query, e, p);
  EXPECT_EQ(r.matched, 10u);
  ASSERT_EQ(r.results.size(), 10u);
  for (const RankedShape& x : r.results) EXPECT_NE(std::find(kept.begin(), kept.end(), x.entry), kept.end());
}

TEST(Ranking, SameResultsOnOneThreadAndMany) {
  const std::vector<ShapeEntry> e = entries(25);
  const ShapeSignature query = synthetic_signature(9, 6);
  const auto run = [&](int threads) {
    tbb::task_arena arena(threads);
    return arena.execute([&] {
      const Ranking r = rank_shapes(query, e, RankParams{0, {.method = MatchMethod::reeb_pattern, .partial = true}, 0});
      const DistanceMatrix m = distance_matrix(e, MatchParams{MatchMethod::hba, false});
      std::vector<double> out = m.values;
      for (const RankedShape& x : r.results) {
        out.push_back(static_cast<double>(x.entry));
        out.push_back(x.distance);
        for (const ChartPair& pair : x.pairs) out.push_back(pair.query_chart * 1000.0 + pair.target_chart);
      }
      return out;
    });
  };
  EXPECT_EQ(run(1), run(4));
}

TEST(DistanceMatrix, RowIsTheQuery) {
  const std::vector<ShapeEntry> e = entries(6);
  const MatchParams partial{MatchMethod::reeb_pattern, true};
  const DistanceMatrix m = distance_matrix(e, partial);
  ASSERT_EQ(m.size(), 6u);
  ASSERT_EQ(m.values.size(), 36u);
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_EQ(m.ids[i], e[i].id);
    for (std::size_t j = 0; j < 6; ++j)
      EXPECT_DOUBLE_EQ(m.at(i, j), shape_distance(e[i].signature, e[j].signature, partial));
  }
  const DistanceMatrix d2 = distance_matrix(e, MatchParams{MatchMethod::d2, false});
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_DOUBLE_EQ(d2.at(i, i), 0.0);
    for (std::size_t j = 0; j < 6; ++j) EXPECT_DOUBLE_EQ(d2.at(i, j), d2.at(j, i));
  }
}

}  // namespace
}  // namespace reebshape::test
