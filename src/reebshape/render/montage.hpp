/// \file
/// Pictures side by side with a caption under each (a query and its results, like the figures of
/// retrieval papers), drawn with cairo.
///
/// Inputs: tiles (Image + caption), MontageParams.
/// Outputs: one opaque Image.
/// Throws: Error on an empty list, tiles of different sizes or a picture beyond 8192 pixels a side.
/// Cost: O(output pixels).
#pragma once

#include <span>
#include <string>

#include "reebshape/render/render.hpp"

namespace reebshape {

struct MontageTile {
  Image image;
  std::string caption;  ///< one line; cut with an ellipsis when wider than the tile
};

struct MontageParams {
  int columns = 0;      ///< tiles per row; 0 = all in one row
  int caption_height = 28;
  Color background{255, 255, 255};
};

Image render_montage(std::span<const MontageTile> tiles, const MontageParams& params = {});

}  // namespace reebshape
