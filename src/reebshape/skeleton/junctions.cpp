#include "reebshape/skeleton/junctions.hpp"

#include <algorithm>
#include <numbers>
#include <optional>
#include <vector>

namespace reebshape {
namespace {

/// The junction sample of a branch arc: the closed contour nearest to `offset` radii from the
/// saddle's level, or, when the contours there are still the saddle's flare (wider than
/// `max_widening` times the limb's own radius), the first past it. The distance of a sample from
/// the saddle's level is its level gap times the arc's length per unit of f next to the saddle (the
/// centroids' spacing over the levels'), so the choice does not depend on how densely the arc is
/// sampled. The start is searched in the arc's half next to the saddle, the flare's end up to the
/// last tenth before the arc's far end.
std::optional<std::uint32_t> junction_sample(const std::vector<ContourSample>& s, double saddle_f,
                                             bool saddle_at_upper, const JunctionParams& params) {
  const std::size_t n = s.size();
  if (n < 2) return std::nullopt;
  const auto at = [&](std::size_t k) { return saddle_at_upper ? n - 1 - k : k; };
  const auto radius = [&](std::size_t k) { return s[at(k)].perimeter / (2 * std::numbers::pi); };
  const std::size_t half = std::max<std::size_t>(1, n / 2);
  double length = 0, levels = 0;
  for (std::size_t k = 1; k <= std::min<std::size_t>(half, 4); ++k) {
    length += norm(s[at(k)].centroid - s[at(k - 1)].centroid);
    levels += std::abs(s[at(k)].f - s[at(k - 1)].f);
  }
  if (!(levels > 0)) return std::nullopt;
  const double per_level = length / levels;
  std::optional<std::size_t> start;
  double best_gap = 0;
  for (std::size_t k = 0; k < half; ++k) {
    if (!s[at(k)].closed) continue;
    const double gap = std::abs(std::abs(saddle_f - s[at(k)].f) * per_level - params.offset * radius(k));
    if (!start || gap < best_gap) start = k, best_gap = gap;
  }
  if (!start) return std::nullopt;
  // Past the flare: the first closed contour at most `max_widening` times the limb's own radius
  // (the median over the arc's far half, its tip's last tenth left out).
  std::vector<double> far;
  for (std::size_t k = half; 10 * k < 9 * n; ++k) far.push_back(radius(k));
  if (far.empty()) far.push_back(radius(n - 1));
  std::nth_element(far.begin(), far.begin() + far.size() / 2, far.end());
  const double limb = far[far.size() / 2];
  // A limb is a tube: from its junction to the arc's far end at least `min_length` of its radii
  // (the arcs between two saddles of a palm or a torso are short for their girth).
  std::vector<double> to_end(n, 0.0);
  for (std::size_t k = n - 1; k-- > 0;) to_end[k] = to_end[k + 1] + norm(s[at(k + 1)].centroid - s[at(k)].centroid);
  for (std::size_t k = *start; 10 * k < 9 * n; ++k) {
    if (!s[at(k)].closed || radius(k) > params.max_widening * limb) continue;
    if (to_end[k] < params.min_length * limb) return std::nullopt;
    return static_cast<std::uint32_t>(at(k));
  }
  return std::nullopt;
}

}  // namespace

std::vector<ArcJunction> find_junctions(const ReebGraph& graph,
                                        const std::vector<std::vector<ContourSample>>& samples,
                                        const JunctionParams& params) {
  std::vector<ArcJunction> out;
  if (!params.enabled) return out;
  // Per saddle, its branch arcs and their junction candidates.
  std::vector<std::vector<std::uint32_t>> branches(graph.nodes.size());
  for (std::uint32_t a = 0; a < graph.arcs.size(); ++a) {
    const ReebArc& arc = graph.arcs[a];
    if (graph.nodes[arc.upper].type == ReebNodeType::join) branches[arc.upper].push_back(a);
    if (params.splits && graph.nodes[arc.lower].type == ReebNodeType::split) branches[arc.lower].push_back(a);
  }
  // A core saddle: its arc on the other side (the trunk) ends at an extremum of f (the body's
  // centre for the features field). There the body's halves meet, two branches of about equal
  // girth that are no limbs; a branch there that does not end at a tip must be clearly the
  // thinner to be a limb.
  const auto extremum = [&](std::uint32_t n) {
    return graph.nodes[n].type == ReebNodeType::maximum || graph.nodes[n].type == ReebNodeType::minimum;
  };
  std::vector<std::uint8_t> core_saddle(graph.nodes.size(), 0);
  for (const ReebArc& arc : graph.arcs) {
    if (graph.nodes[arc.lower].type == ReebNodeType::join && extremum(arc.upper)) core_saddle[arc.lower] = 1;
    if (graph.nodes[arc.upper].type == ReebNodeType::split && extremum(arc.lower)) core_saddle[arc.upper] = 1;
  }
  for (std::uint32_t node = 0; node < graph.nodes.size(); ++node) {
    const std::vector<std::uint32_t>& arcs = branches[node];
    if (arcs.size() < 2) continue;
    std::vector<std::optional<std::uint32_t>> at(arcs.size());
    double total = 0;
    for (std::size_t b = 0; b < arcs.size(); ++b) {
      const bool upper = graph.arcs[arcs[b]].upper == node;
      at[b] = junction_sample(samples[arcs[b]], graph.nodes[node].value, upper, params);
      // A branch without a clean contour still counts in the girth, at its saddle-side sample.
      const std::vector<ContourSample>& s = samples[arcs[b]];
      if (!s.empty()) total += at[b] ? s[*at[b]].perimeter : (upper ? s.back() : s.front()).perimeter;
    }
    if (!(total > 0)) continue;
    const bool core = core_saddle[node];
    for (std::size_t b = 0; b < arcs.size(); ++b) {
      if (!at[b]) continue;
      const ReebArc& arc = graph.arcs[arcs[b]];
      const bool leaf = extremum(arc.upper == node ? arc.lower : arc.upper);
      const double max_share = core && !leaf ? params.core_share : params.max_share;
      const double share = samples[arcs[b]][*at[b]].perimeter / total;
      if (share <= max_share) out.push_back({arcs[b], *at[b], node, share});
    }
  }
  std::sort(out.begin(), out.end(), [](const ArcJunction& x, const ArcJunction& y) {
    return x.arc != y.arc ? x.arc < y.arc : x.sample < y.sample;
  });
  return out;
}

}  // namespace reebshape
