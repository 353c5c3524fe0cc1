/// \file
/// 2D line plots drawn with cairo: "g against f" along the arcs of an enhanced topological skeleton
/// (f the Morse function on the x axis, g a measure of the contours on the y axis).
///
/// Inputs: PlotParams (series, markers, vertical lines, labels, ranges, size).
/// Outputs: an Image (render_plot), an SVG document (render_plot_svg), or the frame that maps data
/// to pixels (plot_frame).
/// Throws: Error on sizes outside 16..8192, a series whose x and y differ in length, infinite range
/// bounds and given ranges with min >= max.
/// Cost: linear in the points drawn, plus cairo's rasterization of width x height pixels.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "reebshape/render/render.hpp"

namespace reebshape {

struct PlotSeries {
  std::vector<double> x, y;  ///< same length; a non-finite x or y skips the point and breaks the line
  Color color{40, 90, 200};
  double width_px = 2.0;
  std::string label;     ///< listed in the legend box when not empty
  bool markers = false;  ///< a dot at every point as well
};

struct PlotMarker {
  double x = 0, y = 0;
  Color color{220, 30, 30};
  double radius_px = 5;
  std::string label;  ///< drawn beside the marker when not empty
};

struct PlotParams {
  int width = 640, height = 400;
  std::string title, x_label, y_label;
  std::vector<PlotSeries> series;  ///< drawn in order; a legend box lists the labelled ones
  std::vector<PlotMarker> markers;
  std::vector<double> x_lines;  ///< vertical dashed lines (e.g. arc ends)
  bool zero_line = true;        ///< horizontal line at y = 0 when 0 is in the y range
  bool grid = true;             ///< faint lines at the ticks
  /// Axis ranges; NaN means from the data (series points, markers, x_lines for x) with 5 % padding.
  /// A constant range is padded symmetrically (by 10 % of the value, or 1 around 0).
  double x_min = std::numeric_limits<double>::quiet_NaN();
  double x_max = std::numeric_limits<double>::quiet_NaN();
  double y_min = std::numeric_limits<double>::quiet_NaN();
  double y_max = std::numeric_limits<double>::quiet_NaN();
  Color background{255, 255, 255};
};

/// Where the data lands in the picture: the resolved axis ranges and the plot area in pixels
/// (image coordinates: pixel (i, j) covers [i, i+1] x [j, j+1], y grows downwards).
struct PlotFrame {
  double x_min = 0, x_max = 1, y_min = 0, y_max = 1;
  double left = 0, top = 0, right = 1, bottom = 1;
};

struct PlotPixel {
  double x = 0, y = 0;
};

/// The frame render_plot and render_plot_svg use for these params (ranges resolved, margins
/// measured from the tick labels, axis labels and title). Throws like render_plot.
PlotFrame plot_frame(const PlotParams& params);

/// The picture position of the data point (x, y); outside the plot area when outside the ranges.
inline PlotPixel plot_to_pixel(const PlotFrame& frame, double x, double y) {
  return {frame.left + (x - frame.x_min) / (frame.x_max - frame.x_min) * (frame.right - frame.left),
          frame.top + (frame.y_max - y) / (frame.y_max - frame.y_min) * (frame.bottom - frame.top)};
}

/// The plot as an opaque picture (encode it with encode_png). Throws Error on sizes outside
/// 16..8192, on a series whose x and y differ in length, on infinite range bounds and on given
/// ranges with min >= max. Pictures too small for text get the curves and the frame only.
Image render_plot(const PlotParams& params);

/// The same plot as an SVG document (1 user unit = 1 pixel). Cairo draws text as glyph outlines, so
/// the title is also stored as the document's `<title>` element.
std::string render_plot_svg(const PlotParams& params);

}  // namespace reebshape
