/// \file
/// Internal to the render module: what its .cpp files share (not installed, not for other modules).
#pragma once

#include <cairo.h>
#include <embree3/rtcore.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "reebshape/mesh/mesh.hpp"
#include "reebshape/render/render.hpp"

namespace reebshape::render_detail {

/// A pinhole camera in the scene's (centred) coordinates. Pixel (i, j) covers [i, i+1] x [j, j+1];
/// image y grows downwards.
struct Camera {
  Vec3 origin, right, up, forward;  // orthonormal, right = forward x up
  double focal = 1;                 // in pixels
  double cx = 0, cy = 0;            // principal point in pixels

  Vec3 ray_direction(double px, double py) const {
    return forward + ((px - cx) / focal) * right - ((py - cy) / focal) * up;
  }
  /// Camera-space coordinates (x right, y up, z depth along forward).
  Vec3 to_camera(Vec3 p) const {
    const Vec3 d = p - origin;
    return {dot(d, right), dot(d, up), dot(d, forward)};
  }
  /// Pixel position of a camera-space point with z > 0.
  void project_camera(Vec3 c, double& px, double& py) const {
    px = cx + focal * c.x / c.z;
    py = cy - focal * c.y / c.z;
  }
};

/// The part of the picture the mesh is fitted into (the legend takes a strip on the right).
struct Viewport {
  double x0 = 0, y0 = 0, width = 0, height = 0;
};

/// Vertical field of view of the fitted camera.
inline constexpr double kFieldOfViewDegrees = 30.0;

/// The tightest camera of `view` that sees every point inside the viewport shrunk by `margin_px`.
Camera fit_camera(View view, const std::vector<Vec3>& points, const Viewport& viewport, int image_height,
                  double margin_px);

/// One Embree device and scene holding the mesh as a triangle geometry. The vertex buffer is a
/// float copy (centred on `centre` for precision); the index buffer is shared with the mesh.
class RayScene {
 public:
  RayScene(const Mesh& mesh, Vec3 centre);
  ~RayScene();
  RayScene(const RayScene&) = delete;
  RayScene& operator=(const RayScene&) = delete;

  RTCScene scene() const { return scene_; }
  /// Float vertex positions, 3 per vertex, centred.
  const std::vector<float>& vertices() const { return vertices_; }
  /// True when something of the surface lies strictly between `from` and `from + t_max * dir`.
  bool occluded(Vec3 from, Vec3 dir, double t_max) const;

 private:
  std::vector<float> vertices_;
  RTCDevice device_ = nullptr;
  RTCScene scene_ = nullptr;
};

/// What the overlay and legend painters need to know about the picture.
struct PaintContext {
  const Camera* camera = nullptr;
  const RayScene* scene = nullptr;
  Vec3 centre;          // subtracted from overlay coordinates to get scene coordinates
  double diagonal = 1;  // of the mesh's bounding box
  int width = 0, height = 0;
  Color background{255, 255, 255};
};

/// Draws the overlay's polylines and points, depth-tested against the surface.
void paint_overlay(cairo_t* cr, const PaintContext& ctx, const Overlay& overlay);

/// The colour bar: its layout is measured first so that the camera can leave room for it.
struct Legend {
  std::string title;
  double min = 0, max = 1;
  bool has_range = false;    // false when no finite value exists
  bool has_no_data = false;  // draw the swatch of non-finite values
  Colormap colormap = Colormap::viridis;
  // Layout, filled by layout_legend.
  std::string shown_title;  // the title, cut with an ellipsis if even a small font is too wide
  double font_size = 12, title_font_size = 12, tick_width = 0, strip_width = 0;
  bool visible = true;  // false when the image is too small for a legend
};

/// Measures the legend strip (its width grows with the tick labels and the title).
void layout_legend(cairo_t* cr, Legend& legend, int width, int height);
void paint_legend(cairo_t* cr, const Legend& legend, int width, int height, Color background);

/// "%.4g", and "0" rather than "-0".
std::string format_tick(double v);

/// The pixels of an opaque ARGB32 cairo image surface (flushed) as an RGBA Image.
Image image_from_surface(cairo_surface_t* surface);

/// The text with invalid UTF-8 and control characters replaced by '?' (cairo refuses invalid text).
std::string valid_utf8(const std::string& text);

}  // namespace reebshape::render_detail
