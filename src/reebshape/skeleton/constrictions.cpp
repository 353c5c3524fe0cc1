#include "reebshape/skeleton/constrictions.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "reebshape/common/error.hpp"

namespace reebshape {

std::vector<double> smooth_profile(std::span<const double> values, double sigma) {
  const std::size_t n = values.size();
  if (!(sigma > 0) || n < 3) return {values.begin(), values.end()};
  const auto half = static_cast<std::ptrdiff_t>(std::ceil(3 * sigma));
  std::vector<double> kernel(2 * half + 1);
  for (std::ptrdiff_t k = -half; k <= half; ++k)
    kernel[k + half] = std::exp(-0.5 * (k / sigma) * (k / sigma));
  std::vector<double> out(n);
  for (std::ptrdiff_t i = 0; i < static_cast<std::ptrdiff_t>(n); ++i) {
    double sum = 0, weight = 0;
    for (std::ptrdiff_t k = -half; k <= half; ++k) {
      const std::ptrdiff_t j = i + k;
      if (j < 0 || j >= static_cast<std::ptrdiff_t>(n)) continue;
      sum += kernel[k + half] * values[j];
      weight += kernel[k + half];
    }
    out[i] = sum / weight;
  }
  return out;
}

std::vector<ProfileMinimum> find_constrictions(const ArcProfile& profile, const ConstrictionParams& params) {
  const std::size_t n = profile.f.size();
  if (profile.g.size() != n || profile.perimeter.size() != n || profile.centroid.size() != n)
    throw Error("find_constrictions: profile arrays differ in size");
  if (n < 3 || !(profile.hi > profile.lo)) return {};
  const std::vector<double> g = smooth_profile(profile.g, params.smoothing);
  const std::vector<double> p = smooth_profile(profile.perimeter, params.smoothing);
  // Arc length along the centroids.
  std::vector<double> s(n, 0.0);
  for (std::size_t i = 1; i < n; ++i) s[i] = s[i - 1] + norm(profile.centroid[i] - profile.centroid[i - 1]);
  auto radius = [&](std::size_t i) { return p[i] / (2 * std::numbers::pi); };
  const double range = profile.hi - profile.lo;

  // A narrowing (the neck test that was a veto before the girth became a support): from the
  // narrowest contour near the minimum (downhill in P, at most half the window away: the two
  // minima can be a few samples apart), the girth reaches (1 + rise) times its own within the
  // window on each side, no contour on the way `perimeter_tolerance` thinner.
  const auto is_neck = [&](std::size_t i, double window) {
    std::size_t narrow = i;
    for (;;) {
      std::size_t next = narrow;
      if (narrow > 0 && p[narrow - 1] < p[next]) next = narrow - 1;
      if (narrow + 1 < n && p[narrow + 1] < p[next]) next = narrow + 1;
      if (next == narrow || std::abs(s[next] - s[i]) > 0.5 * window) break;
      narrow = next;
    }
    const double rise = (1 + params.girth_rise) * p[narrow];
    double thinnest = p[narrow];
    bool left = false, right = false;
    for (std::size_t j = narrow; j-- > 0 && std::abs(s[j] - s[narrow]) <= window;) {
      if (p[j] >= rise) {
        left = true;
        break;
      }
      thinnest = std::min(thinnest, p[j]);
    }
    for (std::size_t j = narrow + 1; j < n && std::abs(s[j] - s[narrow]) <= window; ++j) {
      if (p[j] >= rise) {
        right = true;
        break;
      }
      thinnest = std::min(thinnest, p[j]);
    }
    return left && right && p[narrow] <= (1 + params.perimeter_tolerance) * thinnest;
  };
  std::vector<ProfileMinimum> candidates;
  for (std::size_t i = 1; i + 1 < n; ++i) {
    if (!(g[i] < g[i - 1] && g[i] <= g[i + 1])) continue;
    if (params.negative_only && !(g[i] < 0)) continue;
    const double t = (profile.f[i] - profile.lo) / range;
    if (t < params.end_margin || t > 1 - params.end_margin) continue;
    // Prominence: the highest g on each side before a lower value, within `neck_window` contour
    // radii (a dip at the contour's scale: on a cylinder g is flat there, whatever the caps do),
    // taken as the lower of the two (topographic) or, where g keeps falling on one side (a joint
    // on the slope toward a foot or a hand), as the depth below the line joining the two peaks.
    const double window = params.neck_window * radius(i);
    std::size_t left = i, right = i;
    for (std::size_t j = i; j-- > 0 && g[j] >= g[i] && s[i] - s[j] <= window;)
      if (g[j] > g[left]) left = j;
    for (std::size_t j = i + 1; j < n && g[j] >= g[i] && s[j] - s[i] <= window; ++j)
      if (g[j] > g[right]) right = j;
    double rise = std::min(g[left], g[right]) - g[i];
    double prominence = rise;
    if (left != i && right != i && s[right] > s[left]) {
      const double t = (s[i] - s[left]) / (s[right] - s[left]);
      prominence = std::max(prominence, (1 - t) * g[left] + t * g[right] - g[i]);
    }
    if (!params.negative_only) {
      rise /= std::max(std::abs(g[i]), 1e-300);
      prominence /= std::max(std::abs(g[i]), 1e-300);
    }
    // A dip on both sides at all (`min_rise`): on a flat profile that turns up (a cylinder into
    // its cap) the line to the far peak alone would make a minimum of the flat part's noise.
    if (rise < params.min_rise || prominence < params.min_prominence) continue;
    // The girth supports a minimum of g, it does not veto it (elbows and knees bend at nearly
    // constant girth). Each side within the window either rises to (1 + rise) times the minimum's
    // perimeter first, falls to 1/(1 + rise) of it first, or neither (a perimeter minimum a sample
    // or two away falls by less). Falling on both sides is a bulge (rejected); falling on one (a
    // tentacle's taper, a tube closing into its cap) asks `taper_prominence`.
    const double up = (1 + params.girth_rise) * p[i], down = p[i] / (1 + params.girth_rise);
    const auto side = [&](int step) {  // +1: rises first, -1: falls first, 0: neither in the window
      for (auto j = static_cast<std::ptrdiff_t>(i) + step;
           j >= 0 && j < static_cast<std::ptrdiff_t>(n) && std::abs(s[j] - s[i]) <= window; j += step) {
        if (p[j] >= up) return 1;
        if (p[j] <= down) return -1;
      }
      return 0;
    };
    const int before = side(-1), after = side(1);
    if (before == -1 && after == -1) continue;  // the widest contour around: a bulge, not a neck
    // Thinning away on one side (a taper, or a tube closing into its cap): the dip must be deep.
    if ((before == -1 || after == -1) && prominence < params.taper_prominence) continue;
    candidates.push_back({static_cast<std::uint32_t>(i), g[i], prominence, is_neck(i, window)});
  }
  // Non-maximum suppression, deepest first.
  std::sort(candidates.begin(), candidates.end(), [](const auto& a, const auto& b) { return a.g < b.g; });
  std::vector<ProfileMinimum> kept;
  for (const ProfileMinimum& c : candidates) {
    bool near = false;
    for (const ProfileMinimum& k : kept)
      near = near || std::abs(s[c.sample] - s[k.sample]) <
                         params.suppression * std::min(radius(c.sample), radius(k.sample));
    if (!near) kept.push_back(c);
  }
  std::sort(kept.begin(), kept.end(), [](const auto& a, const auto& b) { return a.sample < b.sample; });
  return kept;
}

}  // namespace reebshape
