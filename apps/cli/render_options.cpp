#include "render_options.hpp"

#include <cstdio>

#include "reebshape/common/error.hpp"

namespace reebshape::cli {

void add_picture_options(CLI::App& app, PictureOptions& o, const std::string& what) {
  app.add_option("--view", o.view, what + "camera: front, side, top or iso")
      ->check(CLI::IsMember({"front", "side", "top", "iso"}));
  app.add_option("--size", o.size, what + "image size WIDTHxHEIGHT (16..8192)");
}

std::pair<int, int> parse_size(const std::string& s) {
  int w = 0, h = 0;
  char x = 0, extra = 0;
  if (std::sscanf(s.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || (x != 'x' && x != 'X'))
    throw InputError("--size: expected WIDTHxHEIGHT, e.g. 1024x768, got '" + s + "'");
  if (w < 16 || h < 16 || w > 8192 || h > 8192)
    throw InputError("--size: width and height must be in 16..8192, got '" + s + "'");
  return {w, h};
}

void apply_picture_options(const PictureOptions& o, RenderParams& params) {
  std::tie(params.width, params.height) = parse_size(o.size);
  params.view = view_from_name(o.view).value_or(View::iso);
}

}  // namespace reebshape::cli
