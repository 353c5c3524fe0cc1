#include "reebshape/eval/retrieval_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <string_view>
#include <unordered_map>

#include <fmt/format.h>

#include "reebshape/common/error.hpp"
#include "reebshape/common/parallel.hpp"

namespace reebshape {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// The DCG weight of a relevant item at 1-based rank r: 1 at rank 1, 1/log2(r) after (psbTable).
double dcg_weight(std::size_t rank) {
  return rank <= 1 ? 1.0 : 1.0 / std::log2(static_cast<double>(rank));
}

RetrievalScores nan_scores() {
  return {kNaN, kNaN, kNaN, kNaN, kNaN};
}

void accumulate(RetrievalScores& sum, const RetrievalScores& x) {
  sum.nn += x.nn, sum.ft += x.ft, sum.st += x.st, sum.e += x.e, sum.dcg += x.dcg;
}

RetrievalScores divided(const RetrievalScores& s, std::size_t n) {
  if (n == 0) return nan_scores();
  const double d = static_cast<double>(n);
  return {s.nn / d, s.ft / d, s.st / d, s.e / d, s.dcg / d};
}

void check_matrix(const DistanceMatrix& matrix) {
  const std::size_t n = matrix.size();
  if (matrix.values.size() != n * n)
    throw InputError(fmt::format("distance matrix: {} ids but {} distances (expected {} x {})", n,
                                 matrix.values.size(), n, n));
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j) {
      const double v = matrix.values[i * n + j];
      // NaN would break the sort's ordering; negative distances are a sign of a wrong matrix.
      if (std::isnan(v) || v < 0)
        throw InputError(fmt::format("distance matrix: row {} (id {}), column {} (id {}): {} distance", i + 1,
                                     matrix.ids[i], j + 1, matrix.ids[j],
                                     std::isnan(v) ? "NaN" : "negative"));
    }
}

}  // namespace

std::vector<std::size_t> rank_models(const DistanceMatrix& matrix, std::size_t query) {
  const std::size_t n = matrix.size();
  if (query >= n || matrix.values.size() != n * n)
    throw Error(fmt::format("rank_models: query {} of a matrix of {} ids and {} distances", query, n,
                            matrix.values.size()));
  std::vector<std::size_t> order;
  order.reserve(n > 0 ? n - 1 : 0);
  for (std::size_t j = 0; j < n; ++j)
    if (j != query) order.push_back(j);
  const double* row = matrix.values.data() + query * n;
  // Ties broken by matrix order: the same list as psbTable's qsort with its index comparison.
  std::sort(order.begin(), order.end(),
            [row](std::size_t a, std::size_t b) { return row[a] < row[b] || (row[a] == row[b] && a < b); });
  return order;
}

RetrievalScores score_ranked_list(std::span<const char> relevant, std::size_t relevant_count,
                                  const RetrievalParams& params) {
  RetrievalScores s;
  const std::size_t n = relevant.size(), r = relevant_count;
  if (r == 0 || n == 0) return s;  // nothing to retrieve: 0 everywhere, as psbTable's tiers
  const std::size_t first = std::min(r, n), second = std::min(2 * r, n), k = std::min(params.e_cutoff, n);
  std::size_t in_first = 0, in_second = 0, in_k = 0;
  double dcg = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!relevant[i]) continue;
    in_first += i < first;
    in_second += i < second;
    in_k += i < k;
    dcg += dcg_weight(i + 1);
  }
  double ideal = 0;
  for (std::size_t rank = 1; rank <= r; ++rank) ideal += dcg_weight(rank);
  const double rd = static_cast<double>(r);
  s.nn = relevant[0] ? 1.0 : 0.0;
  s.ft = static_cast<double>(in_first) / rd;
  s.st = static_cast<double>(in_second) / rd;
  if (in_k > 0) {
    const double precision = static_cast<double>(in_k) / static_cast<double>(k),
                 recall = static_cast<double>(in_k) / rd;
    s.e = 2.0 / (1.0 / precision + 1.0 / recall);
  }
  s.dcg = dcg / ideal;
  return s;
}

std::vector<double> interpolated_precision(std::span<const char> relevant, std::size_t relevant_count,
                                           const RetrievalParams& params) {
  const std::size_t levels = params.pr_points, r = relevant_count;
  std::vector<double> out(levels, 0.0);
  if (r == 0 || levels == 0) return out;
  // best[k] = max over k' >= k of the precision k' / rank(k') at the k'-th relevant item.
  std::vector<double> best(r + 2, 0.0);
  std::vector<std::size_t> rank_of;  // 1-based rank of the k-th relevant item
  for (std::size_t i = 0; i < relevant.size() && rank_of.size() < r; ++i)
    if (relevant[i]) rank_of.push_back(i + 1);
  for (std::size_t k = rank_of.size(); k >= 1; --k)
    best[k] = std::max(best[k + 1], static_cast<double>(k) / static_cast<double>(rank_of[k - 1]));
  for (std::size_t j = 1; j <= levels; ++j) {
    const std::size_t k = (j * r + levels - 1) / levels;  // the fewest hits with k / R >= j / levels
    out[j - 1] = best[std::max<std::size_t>(k, 1)];
  }
  return out;
}

RetrievalEvaluation evaluate_retrieval(const DistanceMatrix& matrix, std::span<const ModelClass> classes,
                                       const RetrievalParams& params) {
  check_matrix(matrix);
  if (params.e_cutoff == 0) throw InputError("retrieval: the E-measure's cut-off must be at least 1");
  if (params.pr_points == 0) throw InputError("retrieval: the precision-recall curve needs at least 1 point");
  const std::size_t n = matrix.size();
  std::unordered_map<std::string_view, std::size_t> row_of;
  for (std::size_t i = 0; i < n; ++i) {
    const auto [it, inserted] = row_of.try_emplace(matrix.ids[i], i);
    if (!inserted)
      throw InputError(fmt::format("distance matrix: id {} appears twice (rows {} and {})", matrix.ids[i],
                                   it->second + 1, i + 1));
  }
  std::unordered_map<std::string_view, std::string_view> class_of;
  for (const ModelClass& m : classes) {
    const auto [it, inserted] = class_of.try_emplace(m.id, m.cls);
    if (!inserted && it->second != m.cls)
      throw InputError(
          fmt::format("classification: model {} has two classes, {} and {}", m.id, it->second, m.cls));
  }

  RetrievalEvaluation ev;
  std::vector<std::size_t> class_index(n);
  std::unordered_map<std::string_view, std::size_t> index_of_class;
  for (std::size_t i = 0; i < n; ++i) {
    const auto c = class_of.find(matrix.ids[i]);
    if (c == class_of.end())
      throw InputError(
          fmt::format("classification: no class for model {} of the distance matrix", matrix.ids[i]));
    const auto [it, inserted] = index_of_class.try_emplace(c->second, ev.per_class.size());
    if (inserted) ev.per_class.push_back(ClassRetrieval{std::string(c->second), 0, 0, nan_scores(), kNaN});
    class_index[i] = it->second;
    ++ev.per_class[it->second].count;
  }

  std::vector<char> asked(n, params.queries.empty() ? 1 : 0);
  for (const std::string& id : params.queries) {
    const auto it = row_of.find(id);
    if (it == row_of.end()) throw InputError(fmt::format("query {}: not in the distance matrix", id));
    asked[it->second] = 1;
  }
  // A class of one model has nothing to retrieve: its queries are always skipped.
  const std::size_t min_size = std::max<std::size_t>(params.min_class_size, 2);
  std::vector<std::size_t> rows;
  for (std::size_t i = 0; i < n; ++i) {
    if (!asked[i]) continue;
    if (ev.per_class[class_index[i]].count < min_size)
      ev.skipped.push_back(i);
    else
      rows.push_back(i);
  }

  ev.e_cutoff = std::min(params.e_cutoff, n > 0 ? n - 1 : 0);
  ev.per_query.resize(rows.size());
  std::vector<std::vector<double>> precision(rows.size());
  detail::parallel_blocks(rows.size(), 8, [&](std::size_t begin, std::size_t end) {
    std::vector<char> relevant(n - 1), perfect(n - 1);
    for (std::size_t q = begin; q < end; ++q) {
      const std::size_t row = rows[q], cls = class_index[row];
      const std::vector<std::size_t> order = rank_models(matrix, row);
      for (std::size_t i = 0; i < order.size(); ++i) relevant[i] = class_index[order[i]] == cls;
      const std::size_t r = ev.per_class[cls].count - 1;
      std::fill(perfect.begin(), perfect.end(), 0);
      std::fill(perfect.begin(), perfect.begin() + static_cast<std::ptrdiff_t>(r), 1);
      QueryRetrieval& out = ev.per_query[q];
      out.model = row;
      out.cls = cls;
      out.scores = score_ranked_list(relevant, r, params);
      // The cap is the metric itself on the best list there is, so it follows any change to it.
      out.e_cap = score_ranked_list(perfect, r, params).e;
      precision[q] = interpolated_precision(relevant, r, params);
    }
  });

  // Means, summed in query order (the same bits whatever the threads).
  RetrievalScores sum;
  double cap_sum = 0;
  std::vector<RetrievalScores> class_sum(ev.per_class.size());
  std::vector<double> class_cap(ev.per_class.size(), 0.0);
  ev.pr_curve.recall.resize(params.pr_points);
  ev.pr_curve.precision.assign(params.pr_points, 0.0);
  for (std::size_t j = 0; j < params.pr_points; ++j)
    ev.pr_curve.recall[j] = static_cast<double>(j + 1) / static_cast<double>(params.pr_points);
  for (std::size_t q = 0; q < ev.per_query.size(); ++q) {
    const QueryRetrieval& x = ev.per_query[q];
    accumulate(sum, x.scores);
    cap_sum += x.e_cap;
    accumulate(class_sum[x.cls], x.scores);
    class_cap[x.cls] += x.e_cap;
    ++ev.per_class[x.cls].queries;
    for (std::size_t j = 0; j < params.pr_points; ++j) ev.pr_curve.precision[j] += precision[q][j];
  }
  const std::size_t scored = ev.per_query.size();
  ev.overall = divided(sum, scored);
  ev.e_cap = scored ? cap_sum / static_cast<double>(scored) : kNaN;
  for (double& p : ev.pr_curve.precision) p = scored ? p / static_cast<double>(scored) : kNaN;

  RetrievalScores macro_sum;
  double macro_cap = 0;
  std::size_t macro_classes = 0;
  for (std::size_t c = 0; c < ev.per_class.size(); ++c) {
    ClassRetrieval& cr = ev.per_class[c];
    if (cr.queries == 0) continue;
    cr.scores = divided(class_sum[c], cr.queries);
    cr.e_cap = class_cap[c] / static_cast<double>(cr.queries);
    accumulate(macro_sum, cr.scores);
    macro_cap += cr.e_cap;
    ++macro_classes;
  }
  ev.macro = divided(macro_sum, macro_classes);
  ev.e_cap_macro = macro_classes ? macro_cap / static_cast<double>(macro_classes) : kNaN;
  return ev;
}

}  // namespace reebshape
