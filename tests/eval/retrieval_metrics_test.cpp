// The Princeton Shape Benchmark's retrieval statistics (retrieval_metrics.hpp) against a brute-force
// oracle written from the definitions, on random matrices with random class sizes and many ties;
// perfect, worst and random rankings with their exact values; the E-measure caps; query subsets and
// refusals.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include "reebshape/common/error.hpp"
#include "reebshape/eval/retrieval_metrics.hpp"

namespace {

using namespace reebshape;

struct Dataset {
  DistanceMatrix matrix;
  std::vector<ModelClass> classes;
  std::vector<int> cls;  // per row
};

/// `sizes[c]` models of class c, in the order given by `cls_of_row` (or class after class).
Dataset make_dataset(const std::vector<int>& cls_of_row) {
  Dataset d;
  d.cls = cls_of_row;
  const std::size_t n = cls_of_row.size();
  for (std::size_t i = 0; i < n; ++i) {
    d.matrix.ids.push_back("m" + std::to_string(i));
    d.classes.push_back({d.matrix.ids.back(), "class" + std::to_string(cls_of_row[i])});
  }
  d.matrix.values.assign(n * n, 0.0);
  return d;
}

std::vector<int> blocks(int classes, int per_class) {
  std::vector<int> cls;
  for (int c = 0; c < classes; ++c)
    for (int k = 0; k < per_class; ++k) cls.push_back(c);
  return cls;
}

// ---- The oracle: each statistic recomputed from its definition, nothing shared with the library.

struct Oracle {
  double nn, ft, st, e, dcg, e_cap;
  std::vector<double> pr;
};

double weight(int rank) {
  return rank == 1 ? 1.0 : 1.0 / std::log2(static_cast<double>(rank));
}

Oracle oracle_query(const Dataset& d, int q, int e_cutoff = 32, int pr_points = 20) {
  const int n = static_cast<int>(d.matrix.size());
  std::vector<int> list;
  for (int j = 0; j < n; ++j)
    if (j != q) list.push_back(j);
  std::stable_sort(list.begin(), list.end(),
                   [&](int a, int b) { return d.matrix.at(q, a) < d.matrix.at(q, b); });
  std::vector<int> rel;
  for (int j : list) rel.push_back(d.cls[j] == d.cls[q] ? 1 : 0);
  const int r = std::accumulate(rel.begin(), rel.end(), 0);
  const int m = n - 1;
  auto hits = [&](int top) { return std::accumulate(rel.begin(), rel.begin() + std::min(top, m), 0); };
  Oracle o{};
  o.nn = rel[0];
  o.ft = static_cast<double>(hits(r)) / r;
  o.st = static_cast<double>(hits(2 * r)) / r;
  const int k = std::min(e_cutoff, m);
  const double p = static_cast<double>(hits(k)) / k, rc = static_cast<double>(hits(k)) / r;
  o.e = hits(k) == 0 ? 0.0 : 2.0 * p * rc / (p + rc);
  double dcg = 0, ideal = 0;
  for (int i = 0; i < m; ++i) dcg += rel[i] * weight(i + 1);
  for (int i = 0; i < r; ++i) ideal += weight(i + 1);
  o.dcg = dcg / ideal;
  const double best_p = static_cast<double>(std::min(r, k)) / k,
               best_r = static_cast<double>(std::min(r, k)) / r;
  o.e_cap = 2.0 * best_p * best_r / (best_p + best_r);
  // Interpolated precision: the best precision at any recall at or beyond the level.
  std::vector<double> precision_at;  // precision at the k-th relevant item
  int found = 0;
  for (int i = 0; i < m; ++i)
    if (rel[i]) precision_at.push_back(static_cast<double>(++found) / (i + 1));
  for (int j = 1; j <= pr_points; ++j) {
    double best = 0;
    for (int kk = 1; kk <= r; ++kk)
      if (static_cast<double>(kk) / r >= static_cast<double>(j) / pr_points - 1e-12)
        best = std::max(best, precision_at[kk - 1]);
    o.pr.push_back(best);
  }
  return o;
}

void expect_scores(const RetrievalScores& s, double nn, double ft, double st, double e, double dcg,
                   const std::string& what) {
  EXPECT_NEAR(s.nn, nn, 1e-12) << what;
  EXPECT_NEAR(s.ft, ft, 1e-12) << what;
  EXPECT_NEAR(s.st, st, 1e-12) << what;
  EXPECT_NEAR(s.e, e, 1e-12) << what;
  EXPECT_NEAR(s.dcg, dcg, 1e-12) << what;
}

/// The whole evaluation against the oracle: per query, per class, micro, macro, caps and curve.
void check_against_oracle(const Dataset& d, const RetrievalParams& params, const std::string& what) {
  const RetrievalEvaluation ev = evaluate_retrieval(d.matrix, d.classes, params);
  const int n = static_cast<int>(d.matrix.size());
  std::map<int, int> size;
  for (int c : d.cls) ++size[c];
  std::vector<char> asked(n, params.queries.empty());
  for (const std::string& id : params.queries) asked[std::stoi(id.substr(1))] = 1;
  std::vector<int> expected_rows, expected_skipped;
  for (int i = 0; i < n; ++i)
    if (asked[i])
      (size[d.cls[i]] >= std::max<int>(2, static_cast<int>(params.min_class_size)) ? expected_rows
                                                                                   : expected_skipped)
          .push_back(i);
  ASSERT_EQ(ev.per_query.size(), expected_rows.size()) << what;
  ASSERT_EQ(ev.skipped.size(), expected_skipped.size()) << what;
  for (std::size_t i = 0; i < expected_skipped.size(); ++i)
    EXPECT_EQ(ev.skipped[i], static_cast<std::size_t>(expected_skipped[i]));

  Oracle micro{0, 0, 0, 0, 0, 0, std::vector<double>(params.pr_points, 0.0)};
  std::map<int, Oracle> per_class;
  std::map<int, int> class_queries;
  for (std::size_t k = 0; k < expected_rows.size(); ++k) {
    const int q = expected_rows[k];
    const QueryRetrieval& got = ev.per_query[k];
    ASSERT_EQ(got.model, static_cast<std::size_t>(q)) << what;
    EXPECT_EQ(ev.per_class[got.cls].name, "class" + std::to_string(d.cls[q])) << what;
    const Oracle o =
        oracle_query(d, q, static_cast<int>(params.e_cutoff), static_cast<int>(params.pr_points));
    expect_scores(got.scores, o.nn, o.ft, o.st, o.e, o.dcg, what + ", query " + std::to_string(q));
    EXPECT_NEAR(got.e_cap, o.e_cap, 1e-12) << what;
    Oracle& c = per_class.try_emplace(d.cls[q], Oracle{0, 0, 0, 0, 0, 0, {}}).first->second;
    ++class_queries[d.cls[q]];
    for (Oracle* t : {&micro, &c}) {
      t->nn += o.nn, t->ft += o.ft, t->st += o.st, t->e += o.e, t->dcg += o.dcg, t->e_cap += o.e_cap;
    }
    for (std::size_t j = 0; j < o.pr.size(); ++j) micro.pr[j] += o.pr[j];
  }
  const double nq = static_cast<double>(expected_rows.size());
  expect_scores(ev.overall, micro.nn / nq, micro.ft / nq, micro.st / nq, micro.e / nq, micro.dcg / nq,
                what + ", micro");
  EXPECT_NEAR(ev.e_cap, micro.e_cap / nq, 1e-12) << what;
  for (std::size_t j = 0; j < micro.pr.size(); ++j) {
    EXPECT_NEAR(ev.pr_curve.precision[j], micro.pr[j] / nq, 1e-12) << what << ", PR " << j;
    EXPECT_DOUBLE_EQ(ev.pr_curve.recall[j], static_cast<double>(j + 1) / params.pr_points);
  }
  Oracle macro{0, 0, 0, 0, 0, 0, {}};
  for (auto& [c, o] : per_class) {
    const double k = class_queries[c];
    macro.nn += o.nn / k, macro.ft += o.ft / k, macro.st += o.st / k, macro.e += o.e / k,
        macro.dcg += o.dcg / k;
    macro.e_cap += o.e_cap / k;
    const auto it = std::find_if(ev.per_class.begin(), ev.per_class.end(), [&](const ClassRetrieval& x) {
      return x.name == "class" + std::to_string(c);
    });
    ASSERT_NE(it, ev.per_class.end());
    EXPECT_EQ(it->queries, static_cast<std::size_t>(class_queries[c]));
    EXPECT_EQ(it->count, static_cast<std::size_t>(size[c]));
    expect_scores(it->scores, o.nn / k, o.ft / k, o.st / k, o.e / k, o.dcg / k, what + ", class");
  }
  const double nc = static_cast<double>(per_class.size());
  expect_scores(ev.macro, macro.nn / nc, macro.ft / nc, macro.st / nc, macro.e / nc, macro.dcg / nc,
                what + ", macro");
  EXPECT_NEAR(ev.e_cap_macro, macro.e_cap / nc, 1e-12) << what;
  // Classes without scored queries (singletons, outside the subset) have NaN means.
  for (const ClassRetrieval& c : ev.per_class)
    if (c.queries == 0) {
      EXPECT_TRUE(std::isnan(c.scores.nn) && std::isnan(c.e_cap)) << c.name;
    }
}

TEST(RetrievalMetrics, MatchBruteForceOnRandomMatrices) {
  std::mt19937 rng(20040607);
  int checked = 0;
  for (int trial = 0; trial < 60; ++trial) {
    // Random class sizes (singletons included), shuffled rows, N from 3 to about 90 (past K = 32).
    const int classes = std::uniform_int_distribution<int>(1, 8)(rng);
    std::vector<int> cls;
    for (int c = 0; c < classes; ++c) {
      const int size = std::uniform_int_distribution<int>(1, trial % 3 == 0 ? 14 : 6)(rng);
      for (int k = 0; k < size; ++k) cls.push_back(c);
    }
    if (cls.size() < 3) cls.push_back(0), cls.push_back(0);
    std::shuffle(cls.begin(), cls.end(), rng);
    Dataset d = make_dataset(cls);
    // Few distinct values, so that ties are everywhere (they keep matrix order), and +inf sometimes.
    const int levels = trial % 2 == 0 ? 4 : 1000;
    std::uniform_int_distribution<int> value(0, levels);
    for (double& v : d.matrix.values)
      v = value(rng) == levels && trial % 5 == 0 ? INFINITY : value(rng) * 0.25;
    RetrievalParams params;
    if (trial % 4 == 1) params.e_cutoff = 5;
    if (trial % 4 == 2) params.pr_points = 7;
    if (trial % 6 == 3) params.min_class_size = 3;
    if (trial % 3 == 2) {  // a random subset of queries, one repeated
      for (std::size_t i = 0; i < cls.size(); ++i)
        if (rng() % 2) params.queries.push_back(d.matrix.ids[i]);
      if (params.queries.empty()) params.queries.push_back(d.matrix.ids[0]);
      params.queries.push_back(params.queries.front());
    }
    const bool any_scored = std::any_of(cls.begin(), cls.end(), [&](int c) {
      return std::count(cls.begin(), cls.end(), c) >=
             std::max<int>(2, static_cast<int>(params.min_class_size));
    });
    if (!any_scored) continue;
    bool subset_scored = params.queries.empty();
    for (const std::string& id : params.queries) {
      const int c = cls[std::stoi(id.substr(1))];
      subset_scored |=
          std::count(cls.begin(), cls.end(), c) >= std::max<int>(2, static_cast<int>(params.min_class_size));
    }
    if (!subset_scored) continue;
    check_against_oracle(d, params, "trial " + std::to_string(trial));
    ++checked;
  }
  EXPECT_GE(checked, 45);
}

TEST(RetrievalMetrics, RankModelsIsStableAndLeavesTheQueryOut) {
  Dataset d = make_dataset({0, 0, 1, 1, 2});
  // Row 2: ties between 0, 3 and 4 at 1.0, model 1 nearest, the query itself at 0.
  d.matrix.values = {0, 1,   1, 1, 1,  //
                     1, 0,   1, 1, 1,  //
                     1, 0.5, 0, 1, 1,  //
                     1, 1,   1, 0, 1,  //
                     1, 1,   1, 1, 0};
  EXPECT_EQ(rank_models(d.matrix, 2), (std::vector<std::size_t>{1, 0, 3, 4}));
  EXPECT_EQ(rank_models(d.matrix, 0), (std::vector<std::size_t>{1, 2, 3, 4}));
}

TEST(RetrievalMetrics, TiesKeepMatrixOrder) {
  // All distances equal: every list is the matrix order. Query 0 (class a: 0, 3) finds 1, 2, 3:
  // NN 0, FT 0 (top 1), ST 0 (top 2), DCG = (1/log2 3) / 1.
  Dataset d = make_dataset({0, 1, 1, 0});
  std::fill(d.matrix.values.begin(), d.matrix.values.end(), 1.0);
  RetrievalParams params;
  params.queries = {"m0", "m1"};
  const RetrievalEvaluation ev = evaluate_retrieval(d.matrix, d.classes, params);
  ASSERT_EQ(ev.per_query.size(), 2u);
  expect_scores(ev.per_query[0].scores, 0, 0, 0, 2.0 * 1 / (3 + 1), 1 / std::log2(3.0), "m0");
  // Query 1 (class b: 1, 2) finds 0, 2, 3: 2 at rank 2.
  expect_scores(ev.per_query[1].scores, 0, 0, 1, 2.0 * 1 / (3 + 1), 1.0, "m1");
  // Moving m2's tie ahead by a hair changes m1's NN: the order, not only the values, matters.
  d.matrix.values[1 * 4 + 2] = std::nextafter(1.0, 0.0);
  const RetrievalEvaluation ev2 = evaluate_retrieval(d.matrix, d.classes, params);
  EXPECT_EQ(ev2.per_query[1].scores.nn, 1.0);
}

/// Distances 0 inside a class, 1 across (`inverted`: the other way round).
void set_by_class(Dataset& d, bool inverted) {
  const std::size_t n = d.matrix.size();
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j)
      d.matrix.values[i * n + j] = (d.cls[i] == d.cls[j]) != inverted ? 0.0 : 1.0;
}

TEST(RetrievalMetrics, PerfectRankingReachesOneAndTheCap) {
  for (const int per_class : {10, 20}) {
    Dataset d = make_dataset(blocks(200 / per_class, per_class));
    set_by_class(d, false);
    const RetrievalEvaluation ev = evaluate_retrieval(d.matrix, d.classes);
    const double cap = per_class == 10 ? 18.0 / 41.0 : 38.0 / 51.0;  // 2 R / (32 + R)
    expect_scores(ev.overall, 1, 1, 1, cap, 1, "perfect");
    expect_scores(ev.macro, 1, 1, 1, cap, 1, "perfect, macro");
    EXPECT_NEAR(ev.e_cap, per_class == 10 ? 0.439 : 0.745, 0.001);
    EXPECT_DOUBLE_EQ(ev.e_cap, ev.overall.e);
    EXPECT_EQ(ev.e_cutoff, 32u);
    for (const double p : ev.pr_curve.precision) EXPECT_DOUBLE_EQ(p, 1.0);
  }
  // A class larger than K: the cap is 1 (32 hits in the top 32, recall 32/R).
  Dataset d = make_dataset(blocks(2, 40));
  set_by_class(d, false);
  const RetrievalEvaluation ev = evaluate_retrieval(d.matrix, d.classes);
  EXPECT_NEAR(ev.e_cap, 2.0 * 32 / (32 + 39), 1e-12);
  // A small benchmark (N - 1 < 32): K = N - 1 (psbTable), so the cap is 2 R / (N - 1 + R).
  Dataset s = make_dataset(blocks(3, 4));
  set_by_class(s, false);
  const RetrievalEvaluation small = evaluate_retrieval(s.matrix, s.classes);
  EXPECT_EQ(small.e_cutoff, 11u);
  EXPECT_NEAR(small.e_cap, 2.0 * 3 / (11 + 3), 1e-12);
}

TEST(RetrievalMetrics, WorstRankingPutsTheClassLast) {
  Dataset d = make_dataset(blocks(20, 10));
  set_by_class(d, true);
  const RetrievalEvaluation ev = evaluate_retrieval(d.matrix, d.classes);
  // The 9 relevant ones at ranks 191..199 of 199.
  double dcg = 0, ideal = 0;
  for (int r = 191; r <= 199; ++r) dcg += 1 / std::log2(static_cast<double>(r));
  for (int r = 1; r <= 9; ++r) ideal += weight(r);
  expect_scores(ev.overall, 0, 0, 0, 0, dcg / ideal, "worst");
  for (const double p : ev.pr_curve.precision) EXPECT_LT(p, 9.0 / 191.0 + 1e-12);
  EXPECT_NEAR(ev.pr_curve.precision.back(), 9.0 / 199.0, 1e-12);
}

TEST(RetrievalMetrics, RandomRankingsMeetTheirExpectations) {
  // Exact expectations over a uniformly random order, R = |C| - 1 of M = N - 1: NN and FT R/M,
  // ST min(2R, M)/M, E 2 K R / (M (K + R)) (E is linear in the hits), DCG (R/M) W(M) / W(R) with
  // W(m) the sum of the first m weights. SHREC'07's 20 classes of 20: NN 0.048, DCG 0.377.
  for (const int per_class : {20, 10}) {
    const int classes = 20, n = classes * per_class, r = per_class - 1, m = n - 1, k = 32;
    std::mt19937 rng(per_class);
    std::uniform_real_distribution<double> u(0, 1);
    RetrievalScores mean;
    const int trials = 4;
    for (int t = 0; t < trials; ++t) {
      Dataset d = make_dataset(blocks(classes, per_class));
      for (double& v : d.matrix.values) v = u(rng);
      const RetrievalEvaluation ev = evaluate_retrieval(d.matrix, d.classes);
      mean.nn += ev.overall.nn / trials, mean.ft += ev.overall.ft / trials, mean.st += ev.overall.st / trials;
      mean.e += ev.overall.e / trials, mean.dcg += ev.overall.dcg / trials;
    }
    double wm = 0, wr = 0;
    for (int i = 1; i <= m; ++i) wm += weight(i);
    for (int i = 1; i <= r; ++i) wr += weight(i);
    const double p = static_cast<double>(r) / m;
    // Tolerances: about 4 standard errors over the trials x N queries.
    EXPECT_NEAR(mean.nn, p, 0.02) << per_class;
    EXPECT_NEAR(mean.ft, p, 0.01) << per_class;
    EXPECT_NEAR(mean.st, std::min(2.0 * r, 1.0 * m) / m, 0.01) << per_class;
    EXPECT_NEAR(mean.e, 2.0 * k * r / (m * (k + r)), 0.01) << per_class;
    EXPECT_NEAR(mean.dcg, p * wm / wr, 0.01) << per_class;
    if (per_class == 20) {
      EXPECT_NEAR(p * wm / wr, 0.377, 0.001);  // the methods note's "about 0.375"
      EXPECT_NEAR(p, 0.048, 0.001);
    }
  }
}

TEST(RetrievalMetrics, QuerySubsetAndSkippedSingletons) {
  // Classes: a = {0, 1, 2}, b = {3, 4}, c = {5} (a singleton).
  Dataset d = make_dataset({0, 0, 0, 1, 1, 2});
  std::mt19937 rng(3);
  for (double& v : d.matrix.values) v = std::uniform_real_distribution<double>(0, 1)(rng);
  RetrievalEvaluation ev = evaluate_retrieval(d.matrix, d.classes);
  EXPECT_EQ(ev.per_query.size(), 5u);
  EXPECT_EQ(ev.skipped, (std::vector<std::size_t>{5}));
  ASSERT_EQ(ev.per_class.size(), 3u);
  EXPECT_EQ(ev.per_class[2].queries, 0u);
  EXPECT_EQ(ev.per_class[2].count, 1u);

  RetrievalParams params;
  params.min_class_size = 3;  // psbTable's means leave classes of 1 or 2 out
  ev = evaluate_retrieval(d.matrix, d.classes, params);
  EXPECT_EQ(ev.per_query.size(), 3u);
  EXPECT_EQ(ev.skipped, (std::vector<std::size_t>{3, 4, 5}));

  // A subset: the ranked lists still hold every model and class sizes count every model.
  params = {};
  params.queries = {"m4", "m1", "m5"};
  ev = evaluate_retrieval(d.matrix, d.classes, params);
  ASSERT_EQ(ev.per_query.size(), 2u);
  EXPECT_EQ(ev.per_query[0].model, 1u);  // matrix order, not the order asked
  EXPECT_EQ(ev.per_query[1].model, 4u);
  EXPECT_EQ(ev.skipped, (std::vector<std::size_t>{5}));
  const RetrievalEvaluation all = evaluate_retrieval(d.matrix, d.classes);
  expect_scores(ev.per_query[0].scores, all.per_query[1].scores.nn, all.per_query[1].scores.ft,
                all.per_query[1].scores.st, all.per_query[1].scores.e, all.per_query[1].scores.dcg, "m1");
  EXPECT_EQ(ev.per_class[0].count, 3u);
  EXPECT_EQ(ev.per_class[0].queries, 1u);
  check_against_oracle(d, params, "subset");
}

TEST(RetrievalMetrics, InterpolatedPrecisionByHand) {
  // Relevant at ranks 2 and 3 of 5, R = 2: precision 1/2 at recall 1/2, 2/3 at recall 1;
  // interpolated: 2/3 at both levels (the best at or beyond).
  const std::vector<char> rel{0, 1, 1, 0, 0};
  RetrievalParams params;
  params.pr_points = 4;
  EXPECT_EQ(interpolated_precision(rel, 2, params),
            (std::vector<double>{2.0 / 3, 2.0 / 3, 2.0 / 3, 2.0 / 3}));
  // Relevant at ranks 1 and 4: 1 at recall 1/2, 1/2 at recall 1.
  const std::vector<char> rel2{1, 0, 0, 1, 0};
  EXPECT_EQ(interpolated_precision(rel2, 2, params), (std::vector<double>{1.0, 1.0, 0.5, 0.5}));
  const RetrievalScores s = score_ranked_list(rel2, 2, params);
  expect_scores(s, 1, 0.5, 1, 2.0 * 2 / (5 + 2), (1 + 1 / std::log2(4.0)) / (1 + 1), "by hand");
}

TEST(RetrievalMetrics, RefusesBadInput) {
  Dataset d = make_dataset({0, 0, 1, 1});
  const auto message = [&](const DistanceMatrix& m, const std::vector<ModelClass>& c,
                           const RetrievalParams& p) {
    try {
      evaluate_retrieval(m, c, p);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  DistanceMatrix m = d.matrix;
  m.values[1 * 4 + 2] = NAN;
  EXPECT_EQ(message(m, d.classes, {}), "distance matrix: row 2 (id m1), column 3 (id m2): NaN distance");
  m.values[1 * 4 + 2] = -1;
  EXPECT_EQ(message(m, d.classes, {}), "distance matrix: row 2 (id m1), column 3 (id m2): negative distance");
  m = d.matrix;
  m.values.pop_back();
  EXPECT_NE(message(m, d.classes, {}).find("4 ids but 15 distances"), std::string::npos);
  m = d.matrix;
  m.ids[3] = "m0";
  EXPECT_NE(message(m, d.classes, {}).find("id m0 appears twice (rows 1 and 4)"), std::string::npos);
  std::vector<ModelClass> c = d.classes;
  c.pop_back();
  EXPECT_EQ(message(d.matrix, c, {}), "classification: no class for model m3 of the distance matrix");
  c = d.classes;
  c.push_back({"m0", "class1"});
  EXPECT_NE(message(d.matrix, c, {}).find("model m0 has two classes"), std::string::npos);
  c = d.classes;
  c.push_back({"m0", "class0"});  // a repeat that agrees, and ids the matrix does not have: fine
  c.push_back({"other", "class9"});
  EXPECT_EQ(message(d.matrix, c, {}), "no error");
  RetrievalParams p;
  p.queries = {"m1", "nope"};
  EXPECT_EQ(message(d.matrix, d.classes, p), "query nope: not in the distance matrix");
  p = {};
  p.e_cutoff = 0;
  EXPECT_NE(message(d.matrix, d.classes, p), "no error");
}

TEST(RetrievalMetrics, NothingToScore) {
  // Only singletons, and the empty matrix: no query, NaN means, no exception.
  Dataset d = make_dataset({0, 1, 2});
  RetrievalEvaluation ev = evaluate_retrieval(d.matrix, d.classes);
  EXPECT_TRUE(ev.per_query.empty());
  EXPECT_EQ(ev.skipped.size(), 3u);
  EXPECT_TRUE(std::isnan(ev.overall.dcg) && std::isnan(ev.macro.nn) && std::isnan(ev.e_cap));
  EXPECT_TRUE(std::isnan(ev.pr_curve.precision[0]));
  ev = evaluate_retrieval(DistanceMatrix{}, {});
  EXPECT_TRUE(ev.per_query.empty());
  EXPECT_TRUE(ev.per_class.empty());
}

}  // namespace
