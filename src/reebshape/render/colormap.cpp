// Colormaps (control points + linear interpolation) and the qualitative label palette.
#include <algorithm>
#include <array>
#include <cmath>

#include "reebshape/render/render.hpp"

namespace reebshape {
namespace {

struct Stop {
  double t, r, g, b;
};

// matplotlib's viridis (_cm_listed.py `_viridis_data`, by Nathaniel J. Smith, Stefan van der Walt
// and Eric Firing, CC0): every 8th of its 256 entries plus the last, at t = index / 255.
constexpr std::array<Stop, 33> kViridis{{
    {0 / 255.0, 0.267004, 0.004874, 0.329415},   {8 / 255.0, 0.277018, 0.050344, 0.375715},
    {16 / 255.0, 0.282327, 0.094955, 0.417331},  {24 / 255.0, 0.282884, 0.135920, 0.453427},
    {32 / 255.0, 0.278826, 0.175490, 0.483397},  {40 / 255.0, 0.270595, 0.214069, 0.507052},
    {48 / 255.0, 0.258965, 0.251537, 0.524736},  {56 / 255.0, 0.244972, 0.287675, 0.537260},
    {64 / 255.0, 0.229739, 0.322361, 0.545706},  {72 / 255.0, 0.214298, 0.355619, 0.551184},
    {80 / 255.0, 0.199430, 0.387607, 0.554642},  {88 / 255.0, 0.185556, 0.418570, 0.556753},
    {96 / 255.0, 0.172719, 0.448791, 0.557885},  {104 / 255.0, 0.160665, 0.478540, 0.558115},
    {112 / 255.0, 0.149039, 0.508051, 0.557250}, {120 / 255.0, 0.137770, 0.537492, 0.554906},
    {128 / 255.0, 0.127568, 0.566949, 0.550556}, {136 / 255.0, 0.120565, 0.596422, 0.543611},
    {144 / 255.0, 0.120638, 0.625828, 0.533488}, {152 / 255.0, 0.132268, 0.655014, 0.519661},
    {160 / 255.0, 0.157851, 0.683765, 0.501686}, {168 / 255.0, 0.196571, 0.711827, 0.479221},
    {176 / 255.0, 0.246070, 0.738910, 0.452024}, {184 / 255.0, 0.304148, 0.764704, 0.419943},
    {192 / 255.0, 0.369214, 0.788888, 0.382914}, {200 / 255.0, 0.440137, 0.811138, 0.340967},
    {208 / 255.0, 0.515992, 0.831158, 0.294279}, {216 / 255.0, 0.595839, 0.848717, 0.243329},
    {224 / 255.0, 0.678489, 0.863742, 0.189503}, {232 / 255.0, 0.762373, 0.876424, 0.137064},
    {240 / 255.0, 0.845561, 0.887322, 0.099702}, {248 / 255.0, 0.926106, 0.897330, 0.104071},
    {255 / 255.0, 0.993248, 0.906157, 0.143936},
}};

// Kenneth Moreland's cool-warm diverging map ("Diverging Color Maps for Scientific Visualization",
// 2009, CoolWarmFloat33.csv, as in matplotlib's `_coolwarm_data`): every other of its 33 entries.
constexpr std::array<Stop, 17> kCoolWarm{{
    {0.0000, 0.2298057, 0.298717966, 0.753683153},
    {0.0625, 0.30386891, 0.406535296, 0.84495867},
    {0.1250, 0.38301334, 0.50941904, 0.917387822},
    {0.1875, 0.46666708, 0.604562568, 0.968154911},
    {0.2500, 0.552953156, 0.688929332, 0.995375608},
    {0.3125, 0.639176211, 0.759599947, 0.998151185},
    {0.3750, 0.722193294, 0.813952739, 0.976574709},
    {0.4375, 0.798691636, 0.849786142, 0.931688648},
    {0.5000, 0.865395197, 0.86541021, 0.865395561},
    {0.5625, 0.924127593, 0.827384882, 0.774508472},
    {0.6250, 0.958852946, 0.769767752, 0.678007945},
    {0.6875, 0.969954137, 0.694266682, 0.579375448},
    {0.7500, 0.958003065, 0.602842431, 0.481775914},
    {0.8125, 0.923944917, 0.49730856, 0.387970225},
    {0.8750, 0.869186849, 0.378313092, 0.300267182},
    {0.9375, 0.795631745, 0.24128379, 0.220525627},
    {1.0000, 0.705673158, 0.01555616, 0.150232812},
}};

std::uint8_t to_byte(double v) {
  return static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0, 1.0) * 255.0));
}

template <std::size_t N>
Color sample(const std::array<Stop, N>& stops, double t) {
  t = std::clamp(t, 0.0, 1.0);
  std::size_t i = 1;
  while (i + 1 < N && stops[i].t < t) ++i;
  const Stop& a = stops[i - 1];
  const Stop& b = stops[i];
  const double s = b.t > a.t ? (t - a.t) / (b.t - a.t) : 0.0;
  return {to_byte(a.r + s * (b.r - a.r)), to_byte(a.g + s * (b.g - a.g)), to_byte(a.b + s * (b.b - a.b))};
}

Color from_hsv(double h, double s, double v) {
  h = 6.0 * (h - std::floor(h));
  const int sector = static_cast<int>(h) % 6;
  const double f = h - std::floor(h);
  const double p = v * (1 - s), q = v * (1 - s * f), u = v * (1 - s * (1 - f));
  switch (sector) {
    case 0:
      return {to_byte(v), to_byte(u), to_byte(p)};
    case 1:
      return {to_byte(q), to_byte(v), to_byte(p)};
    case 2:
      return {to_byte(p), to_byte(v), to_byte(u)};
    case 3:
      return {to_byte(p), to_byte(q), to_byte(v)};
    case 4:
      return {to_byte(u), to_byte(p), to_byte(v)};
    default:
      return {to_byte(v), to_byte(p), to_byte(q)};
  }
}

// Tableau 20 (matplotlib `tab20`) without its two greys (grey means unlabelled): the ten strong
// colours first, then their light partners.
constexpr std::array<Color, 18> kLabelPalette{{
    {31, 119, 180},
    {255, 127, 14},
    {44, 160, 44},
    {214, 39, 40},
    {148, 103, 189},
    {140, 86, 75},
    {227, 119, 194},
    {188, 189, 34},
    {23, 190, 207},
    {174, 199, 232},
    {255, 187, 120},
    {152, 223, 138},
    {255, 152, 150},
    {197, 176, 213},
    {196, 156, 148},
    {247, 182, 210},
    {219, 219, 141},
    {158, 218, 229},
}};

}  // namespace

Color colormap_color(Colormap map, double t) {
  if (std::isnan(t)) return kNoDataColor;
  return map == Colormap::cool_warm ? sample(kCoolWarm, t) : sample(kViridis, t);
}

Color label_color(std::int32_t label) {
  if (label < 0) return kNoDataColor;
  if (static_cast<std::size_t>(label) < kLabelPalette.size()) return kLabelPalette[label];
  // Golden-ratio hue steps spread any number of labels evenly around the wheel; saturation and
  // value alternate so that neighbours in hue still differ.
  const std::uint32_t k = static_cast<std::uint32_t>(label) - kLabelPalette.size();
  const double hue = 0.1 + 0.618033988749895 * k;
  const double sat = (k % 2 == 0) ? 0.70 : 0.50;
  const double val = (k % 3 == 0) ? 0.92 : (k % 3 == 1 ? 0.75 : 0.85);
  return from_hsv(hue, sat, val);
}

}  // namespace reebshape
