#include "reebshape/skeleton/junctions.hpp"

#include <algorithm>
#include <numbers>
#include <optional>

namespace reebshape {
namespace {

/// The sample of the arc nearest to `offset` radii from the saddle's level, among the closed contours
/// of the arc's half next to it. The distance of a sample from the saddle's level is its level gap
/// times the arc's length per unit of f next to the saddle (the centroids' spacing over the levels'),
/// so the choice does not depend on how densely the arc is sampled.
std::optional<std::uint32_t> junction_sample(const std::vector<ContourSample>& s, double saddle_f,
                                             bool saddle_at_upper, double offset) {
  const std::size_t n = s.size();
  if (n < 2) return std::nullopt;
  const auto at = [&](std::size_t k) { return saddle_at_upper ? n - 1 - k : k; };
  const std::size_t half = std::max<std::size_t>(1, n / 2);
  double length = 0, levels = 0;
  for (std::size_t k = 1; k <= std::min<std::size_t>(half, 4); ++k) {
    length += norm(s[at(k)].centroid - s[at(k - 1)].centroid);
    levels += std::abs(s[at(k)].f - s[at(k - 1)].f);
  }
  if (!(levels > 0)) return std::nullopt;
  const double per_level = length / levels;
  std::optional<std::uint32_t> best;
  double best_gap = 0;
  for (std::size_t k = 0; k < half; ++k) {
    const ContourSample& c = s[at(k)];
    if (!c.closed) continue;
    const double radius = c.perimeter / (2 * std::numbers::pi);
    const double gap = std::abs(std::abs(saddle_f - c.f) * per_level - offset * radius);
    if (!best || gap < best_gap) best = static_cast<std::uint32_t>(at(k)), best_gap = gap;
  }
  return best;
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
  for (std::uint32_t node = 0; node < graph.nodes.size(); ++node) {
    const std::vector<std::uint32_t>& arcs = branches[node];
    if (arcs.size() < 2) continue;
    std::vector<std::optional<std::uint32_t>> at(arcs.size());
    double total = 0;
    for (std::size_t b = 0; b < arcs.size(); ++b) {
      const bool upper = graph.arcs[arcs[b]].upper == node;
      at[b] = junction_sample(samples[arcs[b]], graph.nodes[node].value, upper, params.offset);
      // A branch without a clean contour still counts in the girth, at its saddle-side sample.
      const std::vector<ContourSample>& s = samples[arcs[b]];
      if (!s.empty()) total += at[b] ? s[*at[b]].perimeter : (upper ? s.back() : s.front()).perimeter;
    }
    if (!(total > 0)) continue;
    for (std::size_t b = 0; b < arcs.size(); ++b) {
      if (!at[b]) continue;
      const double share = samples[arcs[b]][*at[b]].perimeter / total;
      if (share <= params.max_share) out.push_back({arcs[b], *at[b], node, share});
    }
  }
  std::sort(out.begin(), out.end(), [](const ArcJunction& x, const ArcJunction& y) {
    return x.arc != y.arc ? x.arc < y.arc : x.sample < y.sample;
  });
  return out;
}

}  // namespace reebshape
