// 2D line plots with cairo: one painter shared by the image and the SVG surface.
#include "reebshape/render/plot.hpp"

#include <cairo-svg.h>
#include <cairo.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <numbers>

#include "reebshape/common/error.hpp"
#include "reebshape/common/xml.hpp"
#include "reebshape/render/detail.hpp"

namespace reebshape {
namespace {

using render_detail::valid_utf8;

constexpr int kMinSize = 16, kMaxSize = 8192;
constexpr double kHuge = std::numeric_limits<double>::max();

struct SurfaceDeleter {
  void operator()(cairo_surface_t* s) const { cairo_surface_destroy(s); }
};
struct ContextDeleter {
  void operator()(cairo_t* cr) const { cairo_destroy(cr); }
};
using SurfacePtr = std::unique_ptr<cairo_surface_t, SurfaceDeleter>;
using ContextPtr = std::unique_ptr<cairo_t, ContextDeleter>;

ContextPtr make_context(cairo_surface_t* surface, const char* what) {
  ContextPtr cr(cairo_create(surface));
  if (cairo_surface_status(surface) != CAIRO_STATUS_SUCCESS || cairo_status(cr.get()) != CAIRO_STATUS_SUCCESS)
    throw Error(std::string("render_plot: cannot create the cairo ") + what + " surface");
  return cr;
}

// Unhinted metrics, so that text measured on the scratch surface has the same size on the image and
// on the SVG surface (vector surfaces never hint).
void set_text_options(cairo_t* cr) {
  cairo_font_options_t* options = cairo_font_options_create();
  cairo_font_options_set_hint_metrics(options, CAIRO_HINT_METRICS_OFF);
  cairo_font_options_set_hint_style(options, CAIRO_HINT_STYLE_NONE);
  cairo_set_font_options(cr, options);
  cairo_font_options_destroy(options);
}

void set_font(cairo_t* cr, double size, bool bold = false) {
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL,
                         bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
}

double text_width(cairo_t* cr, const std::string& s) {
  cairo_text_extents_t e;
  cairo_text_extents(cr, s.c_str(), &e);
  return e.x_advance;
}

void set_colour(cairo_t* cr, Color c, double alpha = 1.0) {
  cairo_set_source_rgba(cr, c[0] / 255.0, c[1] / 255.0, c[2] / 255.0, alpha);
}

Color mix(Color a, Color b, double t) {
  Color out;
  for (int i = 0; i < 3; ++i) out[i] = static_cast<std::uint8_t>(std::lround(a[i] + t * (b[i] - a[i])));
  return out;
}

bool is_dark(Color c) {
  return 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2] < 128;
}

// A size in pixels kept sane (NaN, negative and huge values would upset cairo).
double pixels(double v, double lo, double hi) {
  return std::isfinite(v) ? std::clamp(v, lo, hi) : lo;
}

// ---- ranges and ticks ----

struct Extent {
  double lo = std::numeric_limits<double>::infinity(), hi = -std::numeric_limits<double>::infinity();
  void add(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  bool empty() const { return lo > hi; }
};

struct Range {
  double lo = 0, hi = 1;
};

// At least a tiny amount, so that denormal values still give a range of positive width.
double constant_pad(double v) {
  return v == 0 ? 1.0 : std::max(0.1 * std::abs(v), 1e-300);
}

Range resolve_range(Extent data, double want_lo, double want_hi) {
  const bool auto_lo = std::isnan(want_lo), auto_hi = std::isnan(want_hi);
  if (data.empty()) data = {0, 1};
  double lo = auto_lo ? data.lo : want_lo, hi = auto_hi ? data.hi : want_hi;
  if (hi > lo) {
    const double pad = 0.1 * (0.5 * hi - 0.5 * lo);  // 5 % of the span, without overflowing it
    if (auto_lo) lo = std::max(lo - pad, -kHuge);
    if (auto_hi) hi = std::min(hi + pad, kHuge);
    return {lo, hi};
  }
  // A constant range (or one bound given on the wrong side of the data): pad around the value.
  if (auto_lo && auto_hi) {
    const double pad = constant_pad(lo);
    return {std::max(lo - pad, -kHuge), std::min(lo + pad, kHuge)};
  }
  if (auto_hi) return {lo, std::min(lo + 2 * constant_pad(lo), kHuge)};
  return {std::max(hi - 2 * constant_pad(hi), -kHuge), hi};
}

// The smallest 1, 2 or 5 times a power of ten that is at least `raw` (0 when there is none).
double nice_step(double raw) {
  if (!(raw > 0) || !std::isfinite(raw)) return 0;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0})
    if (m * p >= raw * (1 - 1e-9)) return m * p;
  return 10 * p;
}

struct Ticks {
  std::vector<double> values;
  std::vector<std::string> labels;
  double max_width = 0;  // of the labels, in pixels
};

std::vector<double> tick_values(Range r, double step) {
  std::vector<double> v;
  if (!(step > 0)) return v;
  const double first = std::ceil(r.lo / step - 1e-9);
  if (!std::isfinite(first)) return v;
  const double slack = 1e-9 * (r.hi - r.lo);
  for (int i = 0; i < 100; ++i) {
    double t = (first + i) * step;
    if (!std::isfinite(t) || t > r.hi + slack) break;  // (k * step can overflow near the double limit)
    if (std::abs(t) < 1e-9 * step) t = 0;              // (k * step) rounding: no "1e-17" or "-0"
    v.push_back(t);
  }
  return v;
}

// Fixed decimals matching the step ("0.5 1.0 1.5"); exponents for large or tiny values ("2e6").
std::vector<std::string> tick_labels(const std::vector<double>& values, double step) {
  const int k = static_cast<int>(std::floor(std::log10(step) + 1e-9));  // step = m * 10^k
  double biggest = 0;
  for (double v : values) biggest = std::max(biggest, std::abs(v));
  const bool fixed = biggest < 1e6 && k >= -5;
  const double magnitude = std::floor(std::log10(std::max(biggest, step)));
  const int digits = fixed ? std::max(0, -k) : static_cast<int>(std::clamp(magnitude - k, 0.0, 15.0));
  std::vector<std::string> labels;
  for (double v : values) {
    char buf[64];
    std::snprintf(buf, sizeof buf, fixed ? "%.*f" : "%.*e", digits, v);
    std::string s = buf;
    if (!fixed) {  // "1.5e+06" -> "1.5e6", "2.0e-07" -> "2.0e-7"
      const std::size_t e = s.find('e');
      std::string exponent = s.substr(e + 1);
      const bool negative = exponent[0] == '-';
      exponent.erase(0, 1);
      exponent.erase(0, std::min(exponent.find_first_not_of('0'), exponent.size() - 1));
      s = s.substr(0, e + 1) + (negative ? "-" : "") + exponent;
    }
    if (v == 0) s = fixed ? s : "0";  // not "0.0e0"
    // A typographic minus sign, as wide as the digits' plus.
    for (std::size_t i = s.find('-'); i != std::string::npos; i = s.find('-', i)) s.replace(i, 1, "\u2212");
    labels.push_back(s);
  }
  return labels;
}

Ticks make_ticks(cairo_t* cr, Range r, double step) {
  Ticks t;
  t.values = tick_values(r, step);
  if (t.values.empty()) return t;
  t.labels = tick_labels(t.values, step);
  for (const auto& s : t.labels) t.max_width = std::max(t.max_width, text_width(cr, s));
  return t;
}

// ---- layout ----

struct Layout {
  PlotFrame frame;
  int width = 0, height = 0;
  bool text = true;  // false for pictures too small for text: curves and frame only
  double font = 12, title_font = 14, tick_len = 4, gap = 4, pad = 10;
  double ascent = 10, descent = 3;
  std::string title, x_label, y_label;
  Ticks x_ticks, y_ticks;
};

void validate(const PlotParams& p) {
  if (p.width < kMinSize || p.width > kMaxSize || p.height < kMinSize || p.height > kMaxSize)
    throw Error("render_plot: picture size " + std::to_string(p.width) + "x" + std::to_string(p.height) +
                " is out of range (16..8192)");
  for (std::size_t i = 0; i < p.series.size(); ++i)
    if (p.series[i].x.size() != p.series[i].y.size())
      throw Error("render_plot: series " + std::to_string(i) + " has " +
                  std::to_string(p.series[i].x.size()) + " x values but " +
                  std::to_string(p.series[i].y.size()) + " y values");
  const auto check = [](double lo, double hi, const char* axis) {
    if (std::isinf(lo) || std::isinf(hi))
      throw Error(std::string("render_plot: the ") + axis +
                  " range bounds must be finite (or NaN: from the data)");
    if (lo >= hi)
      throw Error(std::string("render_plot: the ") + axis + " range [" + std::to_string(lo) + ", " +
                  std::to_string(hi) + "] is empty");
  };
  check(p.x_min, p.x_max, "x");
  check(p.y_min, p.y_max, "y");
}

Layout make_layout(const PlotParams& p) {
  validate(p);
  Extent xs, ys;
  for (const auto& s : p.series)
    for (std::size_t i = 0; i < s.x.size(); ++i)
      if (std::isfinite(s.x[i]) && std::isfinite(s.y[i])) {
        xs.add(s.x[i]);
        ys.add(s.y[i]);
      }
  for (const auto& m : p.markers)
    if (std::isfinite(m.x) && std::isfinite(m.y)) {
      xs.add(m.x);
      ys.add(m.y);
    }
  for (double x : p.x_lines) xs.add(x);
  const Range xr = resolve_range(xs, p.x_min, p.x_max), yr = resolve_range(ys, p.y_min, p.y_max);

  Layout L;
  L.width = p.width;
  L.height = p.height;
  L.frame.x_min = xr.lo;
  L.frame.x_max = xr.hi;
  L.frame.y_min = yr.lo;
  L.frame.y_max = yr.hi;
  L.title = valid_utf8(p.title);
  L.x_label = valid_utf8(p.x_label);
  L.y_label = valid_utf8(p.y_label);

  SurfacePtr scratch(cairo_image_surface_create(CAIRO_FORMAT_ARGB32, 1, 1));
  const ContextPtr owner = make_context(scratch.get(), "scratch");
  cairo_t* cr = owner.get();
  set_text_options(cr);

  L.font = std::clamp(std::min(p.width, static_cast<int>(1.6 * p.height)) / 50.0, 9.0, 32.0);
  L.tick_len = std::max(3.0, 0.4 * L.font);
  L.gap = 0.35 * L.font;
  L.pad = 0.8 * L.font;
  set_font(cr, L.font);
  cairo_font_extents_t fe;
  cairo_font_extents(cr, &fe);
  L.ascent = fe.ascent;
  L.descent = fe.descent;
  const double line_h = fe.ascent + fe.descent;

  double top = L.pad;
  if (!L.title.empty()) {
    // A title wider than the picture is drawn smaller (it is cut by the edge only below 7 px).
    L.title_font = 1.25 * L.font;
    set_font(cr, L.title_font, true);
    const double w = text_width(cr, L.title), room = p.width - 2 * L.pad;
    if (w > room) L.title_font = std::max(7.0, L.title_font * room / w);
    top += 1.25 * L.title_font + 0.5 * L.font;
  }
  set_font(cr, L.font);
  const double bottom = L.pad + L.tick_len + L.gap + line_h + (L.x_label.empty() ? 0 : L.gap + line_h);

  // y ticks about every three lines of text; the left margin follows their labels.
  const double plot_h = p.height - top - bottom;
  const double y_span = 0.5 * yr.hi - 0.5 * yr.lo;  // half the span, which cannot overflow
  L.y_ticks = make_ticks(cr, yr, nice_step(y_span / std::max(1.0, plot_h / (3 * L.font)) * 2));
  const double left =
      L.pad + (L.y_label.empty() ? 0 : line_h + L.gap) + L.y_ticks.max_width + L.gap + L.tick_len;

  // x ticks about every six ems, spread further while their labels would touch.
  double right = 1.5 * L.font;
  const double plot_w = p.width - left - right;
  const double x_span = 0.5 * xr.hi - 0.5 * xr.lo;
  double step = nice_step(x_span / std::max(1.0, plot_w / (6 * L.font)) * 2);
  for (int i = 0; i < 12; ++i) {
    L.x_ticks = make_ticks(cr, xr, step);
    const double n = static_cast<double>(L.x_ticks.values.size());
    if (n <= 2 || n * (L.x_ticks.max_width + 1.2 * L.font) <= plot_w) break;
    step = nice_step(step * 1.5);
  }
  if (!L.x_ticks.labels.empty())  // room for the last label's right half
    right = std::max(right, 0.5 * text_width(cr, L.x_ticks.labels.back()) + 0.3 * L.font);

  PlotFrame& f = L.frame;
  // Half-pixel positions keep the 1 px frame crisp.
  f.left = std::round(left) + 0.5;
  f.top = std::round(top) + 0.5;
  f.right = std::round(p.width - right) - 0.5;
  f.bottom = std::round(p.height - bottom) - 0.5;
  if (f.right - f.left < 0.35 * p.width || f.bottom - f.top < 0.35 * p.height) {
    L.text = false;
    const double m = std::round(std::max(2.0, 0.04 * std::min(p.width, p.height)));
    f.left = m + 0.5;
    f.top = m + 0.5;
    f.right = p.width - m - 0.5;
    f.bottom = p.height - m - 0.5;
  }
  return L;
}

// ---- painting ----

bool finite(PlotPixel p) {
  return std::isfinite(p.x) && std::isfinite(p.y);
}

// Liang-Barsky clip of the segment a-b to a box; false when nothing is left.
bool clip_segment(PlotPixel& a, PlotPixel& b, double x0, double y0, double x1, double y1) {
  const double dx = b.x - a.x, dy = b.y - a.y;
  if (!std::isfinite(dx) || !std::isfinite(dy)) return false;
  double t0 = 0, t1 = 1;
  const auto edge = [&](double q, double r) {  // keeps the part with q t <= r
    if (q == 0) return r >= 0;
    const double t = r / q;
    if (q < 0) {
      if (t > t1) return false;
      t0 = std::max(t0, t);
    } else {
      if (t < t0) return false;
      t1 = std::min(t1, t);
    }
    return true;
  };
  if (!edge(-dx, a.x - x0) || !edge(dx, x1 - a.x) || !edge(-dy, a.y - y0) || !edge(dy, y1 - a.y))
    return false;
  const PlotPixel start = a;
  a = {start.x + t0 * dx, start.y + t0 * dy};
  b = {start.x + t1 * dx, start.y + t1 * dy};
  return true;
}

// Adds the series as cairo subpaths, broken at non-finite points; lone points become dots (round
// caps). Coordinates are clipped to a guard band around the plot, as cairo's fixed point overflows.
void series_path(cairo_t* cr, const PlotFrame& f, const PlotSeries& s, double guard) {
  const std::size_t n = s.x.size();
  std::vector<PlotPixel> px(n);
  for (std::size_t i = 0; i < n; ++i)
    px[i] = std::isfinite(s.x[i]) && std::isfinite(s.y[i]) ? plot_to_pixel(f, s.x[i], s.y[i])
                                                           : PlotPixel{NAN, NAN};
  const double x0 = f.left - guard, y0 = f.top - guard, x1 = f.right + guard, y1 = f.bottom + guard;
  bool pen = false;
  PlotPixel at;
  for (std::size_t i = 0; i < n; ++i) {
    if (!finite(px[i])) {
      pen = false;
      continue;
    }
    const bool alone = (i == 0 || !finite(px[i - 1])) && (i + 1 == n || !finite(px[i + 1]));
    if (alone) {
      PlotPixel a = px[i], b = px[i];
      if (clip_segment(a, b, x0, y0, x1, y1)) {
        cairo_move_to(cr, a.x, a.y);
        cairo_line_to(cr, a.x, a.y);
      }
      continue;
    }
    if (i + 1 == n || !finite(px[i + 1])) continue;
    PlotPixel a = px[i], b = px[i + 1];
    if (!clip_segment(a, b, x0, y0, x1, y1)) {
      pen = false;
      continue;
    }
    if (!pen || a.x != at.x || a.y != at.y) cairo_move_to(cr, a.x, a.y);
    cairo_line_to(cr, b.x, b.y);
    at = b;
    pen = true;
  }
}

void dot(cairo_t* cr, PlotPixel p, double r, Color fill, double rim) {
  cairo_new_path(cr);
  cairo_arc(cr, p.x, p.y, r, 0, 2 * std::numbers::pi);
  set_colour(cr, fill);
  if (rim <= 0) {
    cairo_fill(cr);
    return;
  }
  cairo_fill_preserve(cr);
  // A darker rim keeps the dot apart from a line of a similar colour under it.
  set_colour(cr, mix(fill, {0, 0, 0}, 0.45));
  cairo_set_line_width(cr, rim);
  cairo_stroke(cr);
}

bool inside(const PlotFrame& f, PlotPixel p, double margin = 0) {
  return p.x >= f.left - margin && p.x <= f.right + margin && p.y >= f.top - margin &&
         p.y <= f.bottom + margin;
}

void halo_text(cairo_t* cr, double x, double y, const std::string& s, double font, Color ink, Color bg) {
  cairo_new_path(cr);
  cairo_move_to(cr, x, y);
  cairo_text_path(cr, s.c_str());
  set_colour(cr, bg, 0.85);
  cairo_set_line_width(cr, std::max(2.0, font / 5));
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cairo_stroke_preserve(cr);
  set_colour(cr, ink);
  cairo_fill(cr);
}

void paint_legend(cairo_t* cr, const PlotParams& p, const Layout& L, Color ink) {
  std::vector<const PlotSeries*> entries;
  for (const auto& s : p.series)
    if (!s.label.empty()) entries.push_back(&s);
  if (entries.empty()) return;
  set_font(cr, L.font);
  const double row_h = 1.3 * (L.ascent + L.descent), swatch = 1.8 * L.font, inner = 0.5 * L.font;
  double label_w = 0;
  for (const auto* s : entries) label_w = std::max(label_w, text_width(cr, valid_utf8(s->label)));
  const double box_w = 2 * inner + swatch + L.gap + label_w, box_h = 2 * inner + entries.size() * row_h;
  const PlotFrame& f = L.frame;
  const double inset = 0.6 * L.font;
  if (box_w + 2 * inset > f.right - f.left || box_h + 2 * inset > f.bottom - f.top) return;  // no room

  // The corner that hides the least data: samples every ~3 px along the series, and the markers.
  const std::array<PlotPixel, 4> corners{{{f.right - inset - box_w, f.top + inset},
                                          {f.left + inset, f.top + inset},
                                          {f.right - inset - box_w, f.bottom - inset - box_h},
                                          {f.left + inset, f.bottom - inset - box_h}}};
  std::array<double, 4> hidden{};
  const auto count = [&](PlotPixel q) {
    for (int c = 0; c < 4; ++c)
      if (q.x >= corners[c].x && q.x <= corners[c].x + box_w && q.y >= corners[c].y &&
          q.y <= corners[c].y + box_h)
        hidden[c] += 1;
  };
  for (const auto& s : p.series)
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      PlotPixel a = plot_to_pixel(f, s.x[i], s.y[i]);
      if (!finite(a)) continue;
      if (i + 1 == s.x.size()) {
        if (inside(f, a)) count(a);
        continue;
      }
      PlotPixel b = plot_to_pixel(f, s.x[i + 1], s.y[i + 1]);
      if (!finite(b)) {
        if (inside(f, a)) count(a);
        continue;
      }
      if (!clip_segment(a, b, f.left, f.top, f.right, f.bottom)) continue;
      const int steps = static_cast<int>(std::min(std::hypot(b.x - a.x, b.y - a.y) / 3, 4096.0));
      for (int k = 0; k <= steps; ++k) {
        const double t = steps == 0 ? 0 : static_cast<double>(k) / steps;
        count({a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)});
      }
    }
  for (const auto& m : p.markers) {
    const PlotPixel q = plot_to_pixel(f, m.x, m.y);
    if (finite(q)) count(q);
  }
  const int best = static_cast<int>(std::min_element(hidden.begin(), hidden.end()) - hidden.begin());
  const double bx = std::round(corners[best].x) + 0.5, by = std::round(corners[best].y) + 0.5;

  cairo_new_path(cr);
  cairo_rectangle(cr, bx, by, std::round(box_w), std::round(box_h));
  set_colour(cr, p.background, 0.88);
  cairo_fill_preserve(cr);
  set_colour(cr, ink, 0.35);
  cairo_set_line_width(cr, 1.0);
  cairo_stroke(cr);
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const PlotSeries& s = *entries[i];
    const double mid = by + inner + (i + 0.5) * row_h;
    cairo_new_path(cr);
    cairo_move_to(cr, bx + inner, mid);
    cairo_line_to(cr, bx + inner + swatch, mid);
    set_colour(cr, s.color);
    cairo_set_line_width(cr, pixels(s.width_px, 0.5, 0.6 * L.font));
    cairo_stroke(cr);
    if (s.markers) dot(cr, {bx + inner + 0.5 * swatch, mid}, std::max(2.5, 0.3 * L.font), s.color, 0);
    set_colour(cr, ink);
    cairo_move_to(cr, bx + inner + swatch + L.gap, mid + 0.5 * (L.ascent - L.descent));
    cairo_show_text(cr, valid_utf8(s.label).c_str());
  }
}

void paint_plot(cairo_t* cr, const PlotParams& p, const Layout& L) {
  const PlotFrame& f = L.frame;
  const Color ink = is_dark(p.background) ? Color{235, 235, 235} : Color{35, 35, 35};
  set_text_options(cr);
  cairo_set_antialias(cr, CAIRO_ANTIALIAS_BEST);
  set_colour(cr, p.background);
  cairo_paint(cr);

  // Inside the plot area: grid, reference lines, curves, markers.
  cairo_save(cr);
  cairo_rectangle(cr, f.left, f.top, f.right - f.left, f.bottom - f.top);
  cairo_clip(cr);
  cairo_set_line_width(cr, 1.0);
  const auto snap = [](double v) { return std::round(v - 0.5) + 0.5; };  // crisp 1 px lines
  if (p.grid && L.text) {
    set_colour(cr, mix(p.background, ink, 0.12));
    for (double x : L.x_ticks.values) {
      const double px = snap(plot_to_pixel(f, x, 0).x);
      cairo_move_to(cr, px, f.top);
      cairo_line_to(cr, px, f.bottom);
    }
    for (double y : L.y_ticks.values) {
      const double py = snap(plot_to_pixel(f, 0, y).y);
      cairo_move_to(cr, f.left, py);
      cairo_line_to(cr, f.right, py);
    }
    cairo_stroke(cr);
  }
  if (p.zero_line && f.y_min <= 0 && 0 <= f.y_max) {
    set_colour(cr, mix(p.background, ink, 0.5));
    const double py = snap(plot_to_pixel(f, 0, 0).y);
    cairo_move_to(cr, f.left, py);
    cairo_line_to(cr, f.right, py);
    cairo_stroke(cr);
  }
  if (!p.x_lines.empty()) {
    const double dash[2] = {5, 4};
    cairo_set_dash(cr, dash, 2, 0);
    cairo_set_line_width(cr, 1.2);
    set_colour(cr, mix(p.background, ink, 0.6));
    for (double x : p.x_lines) {
      if (!(x >= f.x_min && x <= f.x_max)) continue;
      const double px = snap(plot_to_pixel(f, x, 0).x);
      cairo_move_to(cr, px, f.top);
      cairo_line_to(cr, px, f.bottom);
    }
    cairo_stroke(cr);
    cairo_set_dash(cr, nullptr, 0, 0);
  }
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  const double guard = std::max(L.width, L.height);
  for (const auto& s : p.series) {
    const double w = pixels(s.width_px, 0.25, 0.1 * L.height);
    cairo_new_path(cr);
    series_path(cr, f, s, guard + w);
    set_colour(cr, s.color);
    cairo_set_line_width(cr, w);
    cairo_stroke(cr);
    if (s.markers)
      for (std::size_t i = 0; i < s.x.size(); ++i) {
        const PlotPixel q = plot_to_pixel(f, s.x[i], s.y[i]);
        if (finite(q) && inside(f, q, 2 * guard)) dot(cr, q, std::max(2.5, 1.6 * w), s.color, 0);
      }
  }
  for (const auto& m : p.markers) {
    const PlotPixel q = plot_to_pixel(f, m.x, m.y);
    const double r = pixels(m.radius_px, 0.5, 0.1 * L.height);
    if (finite(q) && inside(f, q, r)) dot(cr, q, r, m.color, std::clamp(0.25 * r, 1.0, 2.5));
  }
  cairo_restore(cr);

  // The frame, and around it ticks, labels and the title.
  cairo_new_path(cr);
  set_colour(cr, ink);
  cairo_set_line_width(cr, 1.0);
  cairo_rectangle(cr, f.left, f.top, f.right - f.left, f.bottom - f.top);
  cairo_stroke(cr);
  if (!L.text) return;

  set_font(cr, L.font);
  const double digit_mid = 0.5 * (L.ascent - L.descent);  // baseline offset centring a line on y
  for (std::size_t i = 0; i < L.x_ticks.values.size(); ++i) {
    const double px = snap(plot_to_pixel(f, L.x_ticks.values[i], 0).x);
    cairo_move_to(cr, px, f.bottom);
    cairo_line_to(cr, px, f.bottom + L.tick_len);
    cairo_stroke(cr);
    const std::string& s = L.x_ticks.labels[i];
    cairo_move_to(cr, px - 0.5 * text_width(cr, s), f.bottom + L.tick_len + L.gap + L.ascent);
    cairo_show_text(cr, s.c_str());
  }
  for (std::size_t i = 0; i < L.y_ticks.values.size(); ++i) {
    const double py = snap(plot_to_pixel(f, 0, L.y_ticks.values[i]).y);
    cairo_move_to(cr, f.left - L.tick_len, py);
    cairo_line_to(cr, f.left, py);
    cairo_stroke(cr);
    const std::string& s = L.y_ticks.labels[i];
    cairo_move_to(cr, f.left - L.tick_len - L.gap - text_width(cr, s), py + digit_mid);
    cairo_show_text(cr, s.c_str());
  }
  if (!L.x_label.empty()) {
    const double y = f.bottom + L.tick_len + L.gap + (L.ascent + L.descent) + L.gap + L.ascent;
    cairo_move_to(cr, 0.5 * (f.left + f.right - text_width(cr, L.x_label)), y);
    cairo_show_text(cr, L.x_label.c_str());
  }
  if (!L.y_label.empty()) {
    cairo_save(cr);
    cairo_translate(cr, L.pad + L.ascent, 0.5 * (f.top + f.bottom));
    cairo_rotate(cr, -0.5 * std::numbers::pi);
    cairo_move_to(cr, -0.5 * text_width(cr, L.y_label), 0);
    cairo_show_text(cr, L.y_label.c_str());
    cairo_restore(cr);
  }
  if (!L.title.empty()) {
    set_font(cr, L.title_font, true);
    cairo_move_to(cr, 0.5 * (L.width - text_width(cr, L.title)), L.pad + L.title_font);
    cairo_show_text(cr, L.title.c_str());
    set_font(cr, L.font);
  }
  // Marker labels beside their dots, haloed so that curves and grid do not cross the text.
  for (const auto& m : p.markers) {
    const PlotPixel q = plot_to_pixel(f, m.x, m.y);
    const double r = pixels(m.radius_px, 0.5, 0.1 * L.height);
    if (m.label.empty() || !finite(q) || !inside(f, q)) continue;
    // Above right of the dot, flipped below or to the left where the frame would cut it.
    const std::string label = valid_utf8(m.label);
    const double w = text_width(cr, label);
    double x = q.x + r + 3, y = q.y - r - 1;
    if (x + w > f.right - 2) x = q.x - r - 3 - w;
    if (y - L.ascent < f.top + 2) y = q.y + r + 1 + L.ascent;
    halo_text(cr, x, y, label, L.font, ink, p.background);
  }
  paint_legend(cr, p, L, ink);
}

cairo_status_t append_text(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

}  // namespace

PlotFrame plot_frame(const PlotParams& params) {
  return make_layout(params).frame;
}

Image render_plot(const PlotParams& params) {
  const Layout layout = make_layout(params);
  const int width = params.width, height = params.height;
  SurfacePtr surface(cairo_image_surface_create(CAIRO_FORMAT_ARGB32, width, height));
  {
    const ContextPtr cr = make_context(surface.get(), "image");
    paint_plot(cr.get(), params, layout);
  }
  cairo_surface_flush(surface.get());

  return render_detail::image_from_surface(surface.get());
}

std::string render_plot_svg(const PlotParams& params) {
  const Layout layout = make_layout(params);
  std::string svg;
  SurfacePtr surface(cairo_svg_surface_create_for_stream(append_text, &svg, params.width, params.height));
  cairo_svg_surface_set_document_unit(surface.get(), CAIRO_SVG_UNIT_PX);
  {
    const ContextPtr cr = make_context(surface.get(), "SVG");
    paint_plot(cr.get(), params, layout);
  }
  cairo_surface_finish(surface.get());  // writes the document
  if (cairo_surface_status(surface.get()) != CAIRO_STATUS_SUCCESS)
    throw Error(std::string("render_plot_svg: cairo failed: ") +
                cairo_status_to_string(cairo_surface_status(surface.get())));
  // The text is glyph outlines: keep the title readable by tools and screen readers.
  const std::size_t open = svg.find("<svg");
  const std::size_t end = open == std::string::npos ? open : svg.find('>', open);
  if (!layout.title.empty() && end != std::string::npos)
    svg.insert(end + 1, "\n<title>" + xml_escape(layout.title) + "</title>");
  return svg;
}

}  // namespace reebshape
