#include "reebshape/render/montage.hpp"

#include <algorithm>
#include <memory>

#include "reebshape/common/error.hpp"
#include "reebshape/render/detail.hpp"

namespace reebshape {

namespace {

struct SurfaceDeleter {
  void operator()(cairo_surface_t* s) const { cairo_surface_destroy(s); }
};
struct ContextDeleter {
  void operator()(cairo_t* cr) const { cairo_destroy(cr); }
};

/// The caption, shortened with an ellipsis until it fits `width` pixels.
std::string fitted(cairo_t* cr, std::string text, double width) {
  cairo_text_extents_t e;
  cairo_text_extents(cr, text.c_str(), &e);
  while (e.x_advance > width && text.size() > 1) {
    text.pop_back();
    while (!text.empty() && (static_cast<unsigned char>(text.back()) & 0xc0) == 0x80) text.pop_back();  // whole UTF-8 characters
    const std::string shown = text + "…";
    cairo_text_extents(cr, shown.c_str(), &e);
    if (e.x_advance <= width) return shown;
  }
  return text;
}

}  // namespace

Image render_montage(std::span<const MontageTile> tiles, const MontageParams& params) {
  if (tiles.empty()) throw Error("render_montage: no tiles");
  const int tw = tiles[0].image.width, th = tiles[0].image.height;
  for (const MontageTile& t : tiles)
    if (t.image.width != tw || t.image.height != th || t.image.rgba.size() != static_cast<std::size_t>(tw) * th * 4)
      throw Error("render_montage: tiles of different sizes");
  const int n = static_cast<int>(tiles.size());
  const int columns = params.columns > 0 ? std::min(params.columns, n) : n;
  const int rows = (n + columns - 1) / columns;
  const int caption = std::max(params.caption_height, 0);
  const long width = static_cast<long>(columns) * tw, height = static_cast<long>(rows) * (th + caption);
  if (tw <= 0 || th <= 0 || width > 8192 || height > 8192) throw Error("render_montage: picture too large");

  std::unique_ptr<cairo_surface_t, SurfaceDeleter> surface(
      cairo_image_surface_create(CAIRO_FORMAT_ARGB32, static_cast<int>(width), static_cast<int>(height)));
  std::unique_ptr<cairo_t, ContextDeleter> cr(cairo_create(surface.get()));
  if (cairo_status(cr.get()) != CAIRO_STATUS_SUCCESS) throw Error("render_montage: cannot create the cairo surface");
  cairo_set_source_rgb(cr.get(), params.background[0] / 255.0, params.background[1] / 255.0, params.background[2] / 255.0);
  cairo_paint(cr.get());
  cairo_surface_flush(surface.get());
  // Tiles are opaque: copy their pixels straight into the surface (ARGB32 is native-endian
  // premultiplied; opaque pixels need no premultiplication).
  unsigned char* data = cairo_image_surface_get_data(surface.get());
  const int stride = cairo_image_surface_get_stride(surface.get());
  for (int k = 0; k < n; ++k) {
    const int x0 = (k % columns) * tw, y0 = (k / columns) * (th + caption);
    const Image& im = tiles[k].image;
    for (int y = 0; y < th; ++y) {
      auto* row = reinterpret_cast<std::uint32_t*>(data + static_cast<std::size_t>(y0 + y) * stride) + x0;
      const std::uint8_t* src = im.rgba.data() + static_cast<std::size_t>(y) * tw * 4;
      for (int x = 0; x < tw; ++x)
        row[x] = 0xff000000u | (static_cast<std::uint32_t>(src[4 * x]) << 16) |
                 (static_cast<std::uint32_t>(src[4 * x + 1]) << 8) | src[4 * x + 2];
    }
  }
  cairo_surface_mark_dirty(surface.get());
  cairo_select_font_face(cr.get(), "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr.get(), std::max(9.0, std::min(16.0, 0.55 * caption)));
  cairo_set_source_rgb(cr.get(), 0.1, 0.1, 0.1);
  if (caption > 0) {
    for (int k = 0; k < n; ++k) {
      const std::string text = fitted(cr.get(), render_detail::valid_utf8(tiles[k].caption), tw - 8.0);
      cairo_text_extents_t e;
      cairo_text_extents(cr.get(), text.c_str(), &e);
      const double x = (k % columns) * tw + 0.5 * (tw - e.x_advance);
      const double y = (k / columns) * (th + caption) + th + 0.5 * caption + 0.5 * e.height;
      cairo_move_to(cr.get(), x, y);
      cairo_show_text(cr.get(), text.c_str());
    }
  }
  cairo_surface_flush(surface.get());
  return render_detail::image_from_surface(surface.get());
}

}  // namespace reebshape
