#include "reebshape/skeleton/junctions.hpp"

#include <cmath>
#include <numbers>
#include <vector>

#include "reebshape/common/error.hpp"

namespace reebshape {

std::optional<ProfileJunction> find_junction(const ArcProfile& profile, bool saddle_at_upper,
                                             const JunctionParams& params) {
  const std::size_t n = profile.f.size();
  if (profile.perimeter.size() != n || profile.centroid.size() != n)
    throw Error("find_junction: profile arrays differ in size");
  if (!params.enabled || n < 4) return std::nullopt;
  // Walk from the saddle: index k = 0 is the contour next to it.
  const auto at = [&](std::size_t k) { return saddle_at_upper ? n - 1 - k : k; };
  std::vector<double> perimeter(n);
  for (std::size_t k = 0; k < n; ++k) perimeter[k] = profile.perimeter[at(k)];
  const std::vector<double> r = [&] {
    std::vector<double> p = smooth_profile(perimeter, 1.0);
    for (double& v : p) v /= 2 * std::numbers::pi;
    return p;
  }();
  const double r_saddle = r[0];
  const std::size_t last = static_cast<std::size_t>(params.max_fraction * static_cast<double>(n - 1));
  for (std::size_t k = 1; k + 1 < n && k <= last; ++k) {
    // Slope over the two neighbouring intervals (centred), so one uneven step does not end it.
    const double ds = norm(profile.centroid[at(k + 1)] - profile.centroid[at(k - 1)]);
    if (!(ds > 0)) continue;
    const double slope = std::abs(r[k + 1] - r[k - 1]) / ds;
    if (slope > params.max_slope) continue;
    // The flare is over at k; a junction only if it was one.
    if (!(r[k] > 0) || r_saddle < params.min_widening * r[k]) return std::nullopt;
    return ProfileJunction{static_cast<std::uint32_t>(at(k)), r_saddle / r[k]};
  }
  return std::nullopt;
}

}  // namespace reebshape
