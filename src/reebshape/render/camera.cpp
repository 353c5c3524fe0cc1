// Camera directions and the tight perspective fit of a point set into a viewport.
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "reebshape/render/detail.hpp"

#include <optional>

namespace reebshape {

std::string_view view_name(View view) {
  switch (view) {
    case View::front:
      return "front";
    case View::side:
      return "side";
    case View::top:
      return "top";
    case View::iso:
      return "iso";
  }
  return "iso";
}

std::optional<View> view_from_name(std::string_view name) {
  for (View v : {View::front, View::side, View::top, View::iso})
    if (view_name(v) == name) return v;
  return std::nullopt;
}

namespace render_detail {

Camera fit_camera(View view, const std::vector<Vec3>& points, const Viewport& viewport, int image_height,
                  double margin_px) {
  Camera cam;
  Vec3 forward, up;
  switch (view) {
    case View::front:
      forward = {0, 0, -1}, up = {0, 1, 0};
      break;
    case View::side:
      forward = {-1, 0, 0}, up = {0, 1, 0};
      break;
    case View::top:
      forward = {0, -1, 0}, up = {0, 0, -1};
      break;
    case View::iso: {
      forward = normalized(Vec3{-1, -1, -1});
      const Vec3 y{0, 1, 0};
      up = normalized(y - dot(y, forward) * forward);
      break;
    }
  }
  cam.forward = forward;
  cam.up = up;
  cam.right = cross(forward, up);
  cam.focal = 0.5 * image_height / std::tan(0.5 * kFieldOfViewDegrees * std::numbers::pi / 180.0);
  cam.cx = viewport.x0 + 0.5 * viewport.width;
  cam.cy = viewport.y0 + 0.5 * viewport.height;
  const double tx = std::max(1.0, 0.5 * viewport.width - margin_px) / cam.focal;
  const double ty = std::max(1.0, 0.5 * viewport.height - margin_px) / cam.focal;

  // Camera at a*right + b*up - D*forward sees p iff |x_p - a| <= tx (z_p + D) and likewise in y.
  // With A = max(x/tx - z) and B = max(-x/tx - z) the smallest D is (A + B) / 2 at
  // a = tx (A - B) / 2: an exact perspective fit of the points, not of a bounding sphere.
  constexpr double kInf = std::numeric_limits<double>::infinity();
  double ax = -kInf, bx = -kInf, ay = -kInf, by = -kInf, max_minus_z = -kInf, radius = 0;
  for (const Vec3& p : points) {
    const double x = dot(p, cam.right), y = dot(p, cam.up), z = dot(p, forward);
    ax = std::max(ax, x / tx - z);
    bx = std::max(bx, -x / tx - z);
    ay = std::max(ay, y / ty - z);
    by = std::max(by, -y / ty - z);
    max_minus_z = std::max(max_minus_z, -z);
    radius = std::max(radius, norm(p));
  }
  if (points.empty()) ax = bx = ay = by = max_minus_z = 0;
  if (!(radius > 0)) radius = 1;  // a single point: any distance works
  const double a = 0.5 * tx * (ax - bx), b = 0.5 * ty * (ay - by);
  double distance = std::max(0.5 * (ax + bx), 0.5 * (ay + by));
  // Keep the nearest point well in front of the eye (degenerate, flat-on point sets).
  distance = std::max(distance, max_minus_z + 0.05 * radius);
  cam.origin = a * cam.right + b * cam.up - distance * forward;
  return cam;
}

}  // namespace render_detail
}  // namespace reebshape
