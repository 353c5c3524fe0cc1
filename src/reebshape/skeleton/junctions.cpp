#include "reebshape/skeleton/junctions.hpp"

#include <algorithm>
#include <numbers>
#include <optional>

namespace reebshape {
namespace {

/// Walking from the saddle end of the arc, the first sample at least `offset` radii from it.
std::optional<std::uint32_t> junction_sample(const std::vector<ContourSample>& s, bool saddle_at_upper,
                                             double offset) {
  const std::size_t n = s.size();
  if (n == 0) return std::nullopt;
  const auto at = [&](std::size_t k) { return saddle_at_upper ? n - 1 - k : k; };
  double along = 0;
  for (std::size_t k = 0; k < n; ++k) {
    if (k > 0) along += norm(s[at(k)].centroid - s[at(k - 1)].centroid);
    const double radius = s[at(k)].perimeter / (2 * std::numbers::pi);
    if (along >= offset * radius && s[at(k)].closed) return static_cast<std::uint32_t>(at(k));
    if (k > n / 2) break;  // a limb's base is in the half next to its saddle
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
  for (std::uint32_t node = 0; node < graph.nodes.size(); ++node) {
    const std::vector<std::uint32_t>& arcs = branches[node];
    if (arcs.size() < 2) continue;
    std::vector<std::optional<std::uint32_t>> at(arcs.size());
    double total = 0;
    for (std::size_t b = 0; b < arcs.size(); ++b) {
      const bool upper = graph.arcs[arcs[b]].upper == node;
      at[b] = junction_sample(samples[arcs[b]], upper, params.offset);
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
