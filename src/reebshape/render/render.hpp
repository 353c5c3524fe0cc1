/// \file
/// Offscreen pictures of meshes: Embree ray casting for the surface, cairo for overlays and legend.
///
/// Inputs: a mesh and RenderParams (view, size, per-vertex scalar or per-face labels, overlays).
/// Outputs: an RGBA Image (encode_png makes the PNG bytes); colormap and label colours.
/// Throws: Error on bad sizes (16..8192), on per-element arrays whose size differs from the mesh,
/// on a mesh without faces and on out-of-range vertex indices.
/// Cost: building Embree's BVH (O(F log F)), then supersample^2 rays per pixel.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "reebshape/mesh/color.hpp"
#include "reebshape/mesh/mesh.hpp"

namespace reebshape {

struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgba;  ///< row-major, top row first, 4 bytes per pixel
};

/// PNG bytes of an image (write them with write_file_atomically).
std::vector<std::uint8_t> encode_png(const Image& image);

/// Camera directions (the distance and framing are fitted to the mesh).
/// front: looks along -z, y up, x right. side: camera on +x looking along -x, y up, +z to the left.
/// top: looks down -y, x right, +z towards the bottom of the picture. iso: camera on the (1,1,1)
/// diagonal side of the box looking at its centre, y up.
enum class View {
  front,
  side,
  top,
  iso,
};

/// "front", "side", "top", "iso".
std::string_view view_name(View view);
/// The view of a name given by view_name, or nullopt.
std::optional<View> view_from_name(std::string_view name);

/// Viridis (perceptually uniform, sequential) or Moreland's cool-warm (diverging, for signed data).
enum class Colormap {
  viridis,
  cool_warm,
};

/// The sRGB colour of a colormap at t in [0, 1] (clamped; NaN gives the neutral grey).
Color colormap_color(Colormap map, double t);

/// The colour of a face label: a fixed qualitative palette for 0..17, golden-ratio hue steps after;
/// negative labels are unlabelled grey.
Color label_color(std::int32_t label);

/// The colour of non-finite scalar values and unlabelled faces.
inline constexpr Color kNoDataColor{150, 150, 150};

/// 3D polylines and points drawn over the surface (skeletons, graphs, contours, feature points).
struct Overlay {
  struct Polyline {
    std::vector<Vec3> points;
    Color color{220, 30, 30};
    double width_px = 3.0;
    bool closed = false;
  };
  struct Point {
    Vec3 position;
    Color color{30, 30, 220};
    double radius_px = 5.0;
    std::string label;  ///< drawn beside the point when not empty
  };
  std::vector<Polyline> polylines;
  std::vector<Point> points;
  /// When true, hidden parts are drawn faded instead of being skipped (x-ray skeletons).
  bool show_hidden = true;
  /// A point counts as visible unless the surface is more than this in front of it, as a
  /// fraction of the bounding-box diagonal (curves lying on the surface stay visible).
  double depth_bias = 2e-3;
};

struct RenderParams {
  View view = View::iso;
  int width = 1024, height = 768;
  /// Per-vertex scalar, coloured with a perceptual colormap and a legend (empty: none).
  std::vector<double> vertex_scalar;
  std::string scalar_title = "value";
  Colormap colormap = Colormap::viridis;
  /// Range mapped to the colormap's ends; NaN means the finite minimum / maximum of the data.
  double scalar_min = std::numeric_limits<double>::quiet_NaN();
  double scalar_max = std::numeric_limits<double>::quiet_NaN();
  bool show_legend = true;  ///< colour bar with the range and the title, at the right
  /// Thin dark level lines of the scalar at `isolines` evenly spaced interior values (0: none).
  int isolines = 0;
  /// Per-face labels, each label a distinct colour (empty: none). Negative = unlabelled (grey).
  /// face_labels take precedence over vertex_scalar when both are given.
  std::vector<std::int32_t> face_labels;
  bool label_borders = true;  ///< dark lines where faces of different labels meet
  Overlay overlay;
  Color background{255, 255, 255};
  Color surface{200, 200, 205};
  bool draw_edges = false;  ///< thin wireframe over the faces
  /// Interpolated normals, smoothed across edges whose dihedral angle is below 45 degrees (creases
  /// and inconsistently oriented neighbours stay sharp). False: flat per-face normals.
  bool smooth_shading = true;
  int supersample = 2;  ///< antialiasing: supersample x supersample rays per pixel, 1..4
};

/// Renders the mesh with a perspective camera (30 degree vertical field of view) placed so that
/// every vertex used by a face is in the picture with a 4% margin (the legend strip excluded).
/// Throws Error on bad sizes (16..8192), on per-element arrays whose size differs from the mesh,
/// on a mesh without faces and on out-of-range vertex indices.
Image render_mesh(const Mesh& mesh, const RenderParams& params);

}  // namespace reebshape
