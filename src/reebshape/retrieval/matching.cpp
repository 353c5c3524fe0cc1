#include "reebshape/retrieval/matching.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numeric>

#include "reebshape/mesh/topology.hpp"

namespace reebshape {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// Minimum-cost assignment with the option of leaving rows and columns unmatched at a price
/// (Kuhn–Munkres on the (n + m) square matrix [C, diag(row); diag(col), 0], the potentials form
/// of Jonker–Volgenant). Returns the cost; `pairs` gets the matched (row, col) pairs.
/// Written by hand: no Debian library offers a small dense assignment solver.
double assign(std::size_t n, std::size_t m, const std::function<double(std::size_t, std::size_t)>& cost,
              const std::vector<double>& row_unmatched, const std::vector<double>& col_unmatched,
              std::vector<std::pair<std::size_t, std::size_t>>* pairs) {
  const std::size_t size = n + m;
  if (size == 0) return 0;
  std::vector<double> c(size * size, 0.0);
  for (std::size_t i = 0; i < size; ++i)
    for (std::size_t j = 0; j < size; ++j) {
      double v = 0;
      if (i < n && j < m) v = cost(i, j);
      else if (i < n) v = (j - m == i) ? row_unmatched[i] : kInf;
      else if (j < m) v = (i - n == j) ? col_unmatched[j] : kInf;
      c[i * size + j] = v;
    }
  // Hungarian algorithm, O(size³), 1-based with a virtual column 0.
  std::vector<double> u(size + 1, 0.0), v(size + 1, 0.0);
  std::vector<std::size_t> p(size + 1, 0), way(size + 1, 0);
  for (std::size_t i = 1; i <= size; ++i) {
    p[0] = i;
    std::size_t j0 = 0;
    std::vector<double> minv(size + 1, kInf);
    std::vector<bool> used(size + 1, false);
    do {
      used[j0] = true;
      const std::size_t i0 = p[j0];
      double delta = kInf;
      std::size_t j1 = 0;
      for (std::size_t j = 1; j <= size; ++j) {
        if (used[j]) continue;
        const double cur = c[(i0 - 1) * size + (j - 1)] - u[i0] - v[j];
        if (cur < minv[j]) minv[j] = cur, way[j] = j0;
        if (minv[j] < delta) delta = minv[j], j1 = j;
      }
      for (std::size_t j = 0; j <= size; ++j) {
        if (used[j]) {
          u[p[j]] += delta;
          v[j] -= delta;
        } else {
          minv[j] -= delta;
        }
      }
      j0 = j1;
    } while (p[j0] != 0);
    do {
      const std::size_t j1 = way[j0];
      p[j0] = p[j1];
      j0 = j1;
    } while (j0);
  }
  double total = 0;
  for (std::size_t j = 1; j <= size; ++j) {
    const std::size_t i = p[j] - 1, col = j - 1;
    total += c[i * size + col];
    if (pairs && i < n && col < m) pairs->emplace_back(i, col);
  }
  return total;
}

/// The seed paper's ablation attributes: the relative differences of the area ratio and of the
/// Morse interval's length, in [0, 1].
double attribute_cost(const ChartSignature& a, const ChartSignature& b) {
  const double ia = std::abs(a.f_upper - a.f_lower), ib = std::abs(b.f_upper - b.f_lower);
  const double da = a.area_ratio + b.area_ratio > 0 ? std::abs(a.area_ratio - b.area_ratio) / (a.area_ratio + b.area_ratio) : 0;
  const double di = ia + ib > 0 ? std::abs(ia - ib) / (ia + ib) : 0;
  return 0.5 * (da + di);
}

/// A chart cost in [0, 1] (MatchParams says how the terms are weighed).
double chart_cost(const ChartSignature& a, const ChartSignature& b, MatchMethod method, const MatchParams& params) {
  if (method == MatchMethod::hba) return attribute_cost(a, b);
  // A disk paired with an annulus is a pair of different parts, whatever their distortion.
  if ((a.kind == ChartKind::disk && b.kind == ChartKind::annulus) ||
      (a.kind == ChartKind::annulus && b.kind == ChartKind::disk))
    return 1.0;
  const double signature = 1.0 - std::exp(-chart_signature_distance(a, b) / params.signature_scale);
  const double w = params.attribute_weight;
  return w > 0 ? (1 - w) * signature + w * attribute_cost(a, b) : signature;
}

/// The cost of pairing chart a (area share x) with chart b (area share y): the common share at
/// the chart cost, the rest as unmatched. Partial: only the query's share counts.
double pair_cost(double x, double y, double c, bool partial) {
  if (partial) return x * c;
  return 2.0 * std::min(x, y) * c + std::abs(x - y);
}

/// The charts as a tree rooted at the graph's highest node (f = geodesic distance to the feature
/// points, so its maximum is the centre of the shape): a breadth-first walk over the arcs; an arc
/// that closes a loop is a leaf.
struct ChartTree {
  std::vector<std::vector<std::uint32_t>> children;  ///< per chart
  std::vector<std::uint32_t> roots;                  ///< charts at the root node
  std::vector<double> subtree_area;                  ///< per chart: its area and its descendants'
};

ChartTree chart_tree(const ShapeSignature& s) {
  ChartTree tree;
  const std::size_t nc = s.charts.size();
  tree.children.resize(nc);
  tree.subtree_area.assign(nc, 0.0);
  if (nc == 0) return tree;
  std::vector<std::vector<std::uint32_t>> node_charts(s.node_count);
  for (std::uint32_t c = 0; c < nc; ++c) {
    const ChartSignature& ch = s.charts[c];
    if (ch.lower_node < s.node_count) node_charts[ch.lower_node].push_back(c);
    if (ch.upper_node < s.node_count && ch.upper_node != ch.lower_node) node_charts[ch.upper_node].push_back(c);
  }
  // Root: the highest node holding a chart; further components get their own roots below.
  std::uint32_t root = kInvalid;
  for (std::uint32_t n = 0; n < s.node_count; ++n)
    if (!node_charts[n].empty() && (root == kInvalid || s.node_f[n] > s.node_f[root])) root = n;
  std::vector<bool> chart_seen(nc, false), node_seen(s.node_count, false);
  std::vector<std::uint32_t> order;  // charts in BFS order
  std::vector<std::pair<std::uint32_t, std::uint32_t>> queue;  // (node, parent chart)
  const auto visit_component = [&](std::uint32_t start) {
    queue.clear();
    queue.emplace_back(start, kInvalid);
    node_seen[start] = true;
    for (std::size_t q = 0; q < queue.size(); ++q) {
      const auto [node, parent] = queue[q];
      for (std::uint32_t c : node_charts[node]) {
        if (chart_seen[c]) continue;
        chart_seen[c] = true;
        order.push_back(c);
        if (parent == kInvalid) {
          tree.roots.push_back(c);
        } else {
          tree.children[parent].push_back(c);
        }
        const ChartSignature& ch = s.charts[c];
        const std::uint32_t other = ch.lower_node == node ? ch.upper_node : ch.lower_node;
        if (other < s.node_count && !node_seen[other]) {
          node_seen[other] = true;
          queue.emplace_back(other, c);
        }
      }
    }
  };
  if (root != kInvalid) visit_component(root);
  // Other components (several pieces): their highest nodes become further roots.
  for (;;) {
    std::uint32_t next = kInvalid;
    for (std::uint32_t n = 0; n < s.node_count; ++n)
      if (!node_seen[n] && !node_charts[n].empty() &&
          std::any_of(node_charts[n].begin(), node_charts[n].end(), [&](std::uint32_t c) { return !chart_seen[c]; }) &&
          (next == kInvalid || s.node_f[n] > s.node_f[next]))
        next = n;
    if (next == kInvalid) break;
    visit_component(next);
  }
  for (auto it = order.rbegin(); it != order.rend(); ++it) {
    double a = s.charts[*it].area_ratio;
    for (std::uint32_t child : tree.children[*it]) a += tree.subtree_area[child];
    tree.subtree_area[*it] = a;
  }
  return tree;
}

/// Reeb pattern matching: the cost of matching the subtree of query chart a with that of target
/// chart b is the cheapest of
///   - pairing a with b, plus the best assignment of their child subtrees (unmatched subtrees at
///     their area);
///   - skipping b (an extra part in the target: its area unmatched) and matching a's subtree with
///     one of b's child subtrees, the other children unmatched; or skipping a likewise.
/// The skips make the matching tolerant of a branch that one graph has and the other lacks (a
/// small bump splits an annulus in two), which otherwise shifts the whole chain below it.
/// Memoized over chart pairs: O(n m) entries, each an assignment of the children.
class PatternMatcher {
 public:
  PatternMatcher(const ShapeSignature& q, const ShapeSignature& t, const MatchParams& params)
      : q_(q), t_(t), qt_(chart_tree(q)), tt_(chart_tree(t)), params_(params), partial_(params.partial),
        memo_(q.charts.size() * t.charts.size()) {}

  double match(std::vector<ChartPair>* pairs) { return match_lists(qt_.roots, tt_.roots, pairs); }

 private:
  enum class Choice : std::uint8_t { unknown, pair, skip_target, skip_query };
  struct Entry {
    double cost = 0;
    Choice choice = Choice::unknown;
    std::uint32_t child = 0;  // the child kept by a skip
  };

  double unmatched_query(std::uint32_t a) const { return qt_.subtree_area[a]; }
  double unmatched_target(std::uint32_t b) const { return partial_ ? 0.0 : tt_.subtree_area[b]; }

  const Entry& subtree(std::uint32_t a, std::uint32_t b) {
    Entry& e = memo_[a * t_.charts.size() + b];
    if (e.choice != Choice::unknown) return e;
    const double c = chart_cost(q_.charts[a], t_.charts[b], params_.method, params_);
    Entry best{pair_cost(q_.charts[a].area_ratio, t_.charts[b].area_ratio, c, partial_) +
                   match_lists(qt_.children[a], tt_.children[b], nullptr),
               Choice::pair, 0};
    const auto& tb = tt_.children[b];
    if (!tb.empty()) {
      double others = partial_ ? 0.0 : t_.charts[b].area_ratio;
      for (std::uint32_t child : tb) others += unmatched_target(child);
      for (std::uint32_t child : tb) {
        const double cost = others - unmatched_target(child) + subtree(a, child).cost;
        if (cost < best.cost) best = {cost, Choice::skip_target, child};
      }
    }
    const auto& qa = qt_.children[a];
    if (!qa.empty()) {
      double others = q_.charts[a].area_ratio;
      for (std::uint32_t child : qa) others += unmatched_query(child);
      for (std::uint32_t child : qa) {
        const double cost = others - unmatched_query(child) + subtree(child, b).cost;
        if (cost < best.cost) best = {cost, Choice::skip_query, child};
      }
    }
    // memo_ is never resized, so `e` is still valid after the recursive calls.
    e = best;
    return e;
  }

  void collect(std::uint32_t a, std::uint32_t b, std::vector<ChartPair>& pairs) {
    const Entry e = subtree(a, b);
    switch (e.choice) {
      case Choice::pair:
        pairs.push_back({a, b, chart_cost(q_.charts[a], t_.charts[b], params_.method, params_)});
        match_lists(qt_.children[a], tt_.children[b], &pairs);
        break;
      case Choice::skip_target: collect(a, e.child, pairs); break;
      case Choice::skip_query: collect(e.child, b, pairs); break;
      case Choice::unknown: break;
    }
  }

  double match_lists(const std::vector<std::uint32_t>& qa, const std::vector<std::uint32_t>& tb,
                     std::vector<ChartPair>* pairs) {
    std::vector<double> row(qa.size()), col(tb.size());
    for (std::size_t i = 0; i < qa.size(); ++i) row[i] = unmatched_query(qa[i]);
    for (std::size_t j = 0; j < tb.size(); ++j) col[j] = unmatched_target(tb[j]);
    std::vector<std::pair<std::size_t, std::size_t>> matched;
    const double cost = assign(
        qa.size(), tb.size(), [&](std::size_t i, std::size_t j) { return subtree(qa[i], tb[j]).cost; }, row, col,
        pairs ? &matched : nullptr);
    if (pairs)
      for (const auto& [i, j] : matched) collect(qa[i], tb[j], *pairs);
    return cost;
  }

  const ShapeSignature& q_;
  const ShapeSignature& t_;
  ChartTree qt_, tt_;
  const MatchParams& params_;
  bool partial_;
  std::vector<Entry> memo_;
};

double hungarian_match(const ShapeSignature& q, const ShapeSignature& t, const MatchParams& params,
                       std::vector<ChartPair>* pairs) {
  const bool partial = params.partial;
  std::vector<double> row(q.charts.size()), col(t.charts.size());
  for (std::size_t i = 0; i < row.size(); ++i) row[i] = q.charts[i].area_ratio;
  for (std::size_t j = 0; j < col.size(); ++j) col[j] = partial ? 0.0 : t.charts[j].area_ratio;
  std::vector<std::pair<std::size_t, std::size_t>> matched;
  const double cost = assign(
      row.size(), col.size(),
      [&](std::size_t i, std::size_t j) {
        return pair_cost(q.charts[i].area_ratio, t.charts[j].area_ratio,
                         chart_cost(q.charts[i], t.charts[j], MatchMethod::hungarian, params), partial);
      },
      row, col, pairs ? &matched : nullptr);
  if (pairs)
    for (const auto& [i, j] : matched)
      pairs->push_back({static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(j),
                        chart_cost(q.charts[i], t.charts[j], MatchMethod::hungarian, params)});
  return cost;
}

/// Total weight a distance is normalized by: both shapes' area shares (each sums to about 1),
/// or the query's alone when partial.
double normalizer(const ShapeSignature& q, const ShapeSignature& t, bool partial) {
  double a = 0, b = 0;
  for (const auto& c : q.charts) a += c.area_ratio;
  for (const auto& c : t.charts) b += c.area_ratio;
  const double total = partial ? a : a + b;
  return total > 0 ? total : 1.0;
}

/// A partial query whose charts on the input's boundary (pieces of a cut, whose shape says where
/// the cut ran, not what the part is) weigh nothing; they stay in its graph, whose structure the
/// pattern matching follows. The query itself when every chart is on the boundary.
ShapeSignature without_cut_charts(const ShapeSignature& q) {
  ShapeSignature out = q;
  bool intact = false;
  for (ChartSignature& c : out.charts) {
    if (c.on_boundary) c.area_ratio = 0;
    intact = intact || (!c.on_boundary && c.area_ratio > 0);
  }
  return intact ? out : q;
}

ShapeMatch match_impl(const ShapeSignature& query, const ShapeSignature& t, const MatchParams& given, bool keep_pairs) {
  // Partial: area shares and Morse intervals are fractions of different wholes, so only the
  // unfolding signatures (normalized per chart) compare; charts cut by the boundary weigh nothing.
  const ShapeSignature filtered = given.partial ? without_cut_charts(query) : ShapeSignature{};
  const ShapeSignature& q = given.partial ? filtered : query;
  MatchParams params = given;
  if (params.partial) params.attribute_weight = 0;
  ShapeMatch out;
  std::vector<ChartPair>* pairs = keep_pairs ? &out.pairs : nullptr;
  switch (params.method) {
    case MatchMethod::d2: out.distance = d2_distance(q, t); return out;
    case MatchMethod::hungarian: out.distance = hungarian_match(q, t, params, pairs); break;
    case MatchMethod::reeb_pattern:
    case MatchMethod::hba: {
      PatternMatcher matcher(q, t, params);
      out.distance = matcher.match(pairs);
      break;
    }
  }
  out.distance /= normalizer(q, t, params.partial);
  if (params.global_weight > 0 && !params.partial)
    out.distance = (1 - params.global_weight) * out.distance + params.global_weight * d2_distance(q, t);
  // Charts that weigh nothing are not matched parts.
  std::erase_if(out.pairs, [&](const ChartPair& p) { return !(q.charts[p.query_chart].area_ratio > 0); });
  std::sort(out.pairs.begin(), out.pairs.end(),
            [](const ChartPair& a, const ChartPair& b) { return a.query_chart < b.query_chart; });
  return out;
}

}  // namespace

std::string_view match_method_name(MatchMethod method) {
  switch (method) {
    case MatchMethod::reeb_pattern: return "reeb-pattern";
    case MatchMethod::hungarian: return "hungarian";
    case MatchMethod::hba: return "hba";
    case MatchMethod::d2: return "d2";
  }
  return "?";
}

std::optional<MatchMethod> parse_match_method(std::string_view name) {
  for (MatchMethod m : {MatchMethod::reeb_pattern, MatchMethod::hungarian, MatchMethod::hba, MatchMethod::d2})
    if (match_method_name(m) == name) return m;
  return std::nullopt;
}

double chart_signature_distance(const ChartSignature& a, const ChartSignature& b) {
  const std::size_t n = std::min(a.distortion.size(), b.distortion.size());
  if (n == 0) return 0;
  double s = 0;
  for (std::size_t k = 0; k < n; ++k) s += std::abs(static_cast<double>(a.distortion[k]) - b.distortion[k]);
  return s / static_cast<double>(n);
}

double d2_distance(const ShapeSignature& a, const ShapeSignature& b) {
  const std::size_t n = std::min(a.d2.size(), b.d2.size());
  double s = 0;
  for (std::size_t k = 0; k < n; ++k) s += std::abs(static_cast<double>(a.d2[k]) - b.d2[k]);
  return s;
}

ShapeMatch match_shapes(const ShapeSignature& query, const ShapeSignature& target, const MatchParams& params) {
  return match_impl(query, target, params, true);
}

double shape_distance(const ShapeSignature& query, const ShapeSignature& target, const MatchParams& params) {
  return match_impl(query, target, params, false).distance;
}

}  // namespace reebshape
