// Behaviour of render_mesh and encode_png on small meshes built here.
#include <gtest/gtest.h>
#include <stb/stb_image.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <numbers>
#include <string>

#include "reebshape/common/error.hpp"
#include "reebshape/io/read_mesh.hpp"
#include "reebshape/render/render.hpp"

// Under LeakSanitizer: fontconfig (loaded by cairo's toy text API) keeps its parsed configuration
// and pattern cache for the life of the process by design; those are not leaks of reebshape.
extern "C" const char* __lsan_default_suppressions() {
  return "leak:libfontconfig.so\n";
}

namespace reebshape {
namespace {

Mesh make_mesh(std::vector<Vec3> positions, std::vector<Triangle> triangles) {
  Mesh m;
  m.positions = std::move(positions);
  m.triangles = std::move(triangles);
  m.polygon_count = static_cast<std::uint32_t>(m.triangles.size());
  return m;
}

Mesh octahedron() {
  return make_mesh({{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}},
                   {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}});
}

// A UV sphere of radius r around c: poles on the y axis.
Mesh sphere(int rings = 24, int sectors = 48, double r = 1.0, Vec3 c = {}) {
  std::vector<Vec3> p;
  std::vector<Triangle> t;
  p.push_back(c + Vec3{0, r, 0});
  for (int i = 1; i < rings; ++i) {
    const double phi = std::numbers::pi * i / rings;
    for (int j = 0; j < sectors; ++j) {
      const double th = 2 * std::numbers::pi * j / sectors;
      p.push_back(c + r * Vec3{std::sin(phi) * std::cos(th), std::cos(phi), std::sin(phi) * std::sin(th)});
    }
  }
  p.push_back(c + Vec3{0, -r, 0});
  const auto id = [&](int ring, int j) {
    return static_cast<std::uint32_t>(1 + (ring - 1) * sectors + (j % sectors));
  };
  const auto south = static_cast<std::uint32_t>(p.size() - 1);
  for (int j = 0; j < sectors; ++j) {
    t.push_back({0, id(1, j + 1), id(1, j)});
    for (int i = 1; i + 1 < rings; ++i) {
      t.push_back({id(i, j), id(i, j + 1), id(i + 1, j)});
      t.push_back({id(i, j + 1), id(i + 1, j + 1), id(i + 1, j)});
    }
    t.push_back({south, id(rings - 1, j), id(rings - 1, j + 1)});
  }
  return make_mesh(std::move(p), std::move(t));
}

Mesh box(double sx, double sy, double sz) {
  std::vector<Vec3> p;
  for (int i = 0; i < 8; ++i)
    p.push_back({(i & 1 ? 0.5 : -0.5) * sx, (i & 2 ? 0.5 : -0.5) * sy, (i & 4 ? 0.5 : -0.5) * sz});
  return make_mesh(p, {{0, 2, 1},
                       {1, 2, 3},
                       {4, 5, 6},
                       {5, 7, 6},
                       {0, 1, 4},
                       {1, 5, 4},
                       {2, 6, 3},
                       {3, 6, 7},
                       {0, 4, 2},
                       {2, 4, 6},
                       {1, 3, 5},
                       {3, 7, 5}});
}

Color pixel(const Image& img, int x, int y) {
  const std::size_t i = 4 * (static_cast<std::size_t>(y) * img.width + x);
  return {img.rgba[i], img.rgba[i + 1], img.rgba[i + 2]};
}

bool same(Color a, Color b) {
  return a == b;
}

// Angle in degrees between two colours seen as RGB vectors: shading scales a colour, so an albedo
// keeps its direction.
double chroma_angle(Color a, Color b) {
  const double d = a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
  const double na = std::hypot(a[0], a[1], a[2]), nb = std::hypot(b[0], b[1], b[2]);
  if (na == 0 || nb == 0) return 180;
  return std::acos(std::clamp(d / (na * nb), -1.0, 1.0)) * 180 / std::numbers::pi;
}

struct Box2 {
  int x0 = 1 << 30, y0 = 1 << 30, x1 = -1, y1 = -1;
  int width() const { return x1 - x0 + 1; }
  int height() const { return y1 - y0 + 1; }
};

Box2 silhouette(const Image& img, Color background) {
  Box2 b;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x)
      if (!same(pixel(img, x, y), background)) {
        b.x0 = std::min(b.x0, x), b.x1 = std::max(b.x1, x);
        b.y0 = std::min(b.y0, y), b.y1 = std::max(b.y1, y);
      }
  return b;
}

template <class Pred>
int count_pixels(const Image& img, Pred pred) {
  int n = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) n += pred(pixel(img, x, y)) ? 1 : 0;
  return n;
}

RenderParams small(View view = View::front, int w = 160, int h = 120) {
  RenderParams p;
  p.view = view;
  p.width = w;
  p.height = h;
  return p;
}

TEST(Render, OctahedronCoversCentreNotCorners) {
  const RenderParams p = small(View::iso, 200, 150);
  const Image img = render_mesh(octahedron(), p);
  ASSERT_EQ(img.width, 200);
  ASSERT_EQ(img.height, 150);
  ASSERT_EQ(img.rgba.size(), 200u * 150u * 4u);
  EXPECT_FALSE(same(pixel(img, 100, 75), p.background));
  const std::pair<int, int> corners[] = {{0, 0}, {199, 0}, {0, 149}, {199, 149}};
  for (auto [x, y] : corners) EXPECT_TRUE(same(pixel(img, x, y), p.background));
  for (std::size_t i = 3; i < img.rgba.size(); i += 4) ASSERT_EQ(img.rgba[i], 255);  // opaque
}

TEST(Render, MeshFillsTheFrameWithAMargin) {
  const RenderParams p = small(View::front, 200, 200);
  const Box2 b = silhouette(render_mesh(sphere(), p), p.background);
  // Fitted: the sphere spans most of the frame but does not touch its edges.
  EXPECT_GT(b.x0, 0);
  EXPECT_GT(b.y0, 0);
  EXPECT_LT(b.x1, 199);
  EXPECT_LT(b.y1, 199);
  EXPECT_GT(b.width(), 150);
  EXPECT_NEAR(b.width(), b.height(), 3);  // round, centred
  EXPECT_NEAR(b.x0 + b.x1, 199, 3);
  EXPECT_NEAR(b.y0 + b.y1, 199, 3);
}

TEST(Render, ViewsShowTheExpectedSilhouettes) {
  const Mesh long_in_x = box(4, 1, 1);
  const RenderParams front = small(View::front, 200, 200), side = small(View::side, 200, 200);
  const Box2 f = silhouette(render_mesh(long_in_x, front), front.background);
  const Box2 s = silhouette(render_mesh(long_in_x, side), side.background);
  EXPECT_GT(f.width(), 2.5 * f.height());  // front: the long side across
  EXPECT_LT(s.width(), 1.5 * s.height());  // side: looking down the long axis
  EXPECT_GT(s.width(), 0.6 * s.height());
  // Top view: z runs down the picture, so a box long in z stands tall.
  const RenderParams top = small(View::top, 200, 200);
  const Box2 t = silhouette(render_mesh(box(1, 1, 4), top), top.background);
  EXPECT_GT(t.height(), 2.5 * t.width());
}

TEST(Render, AspectRatioIsRespected) {
  // A sphere stays round in a wide picture.
  const RenderParams p = small(View::front, 320, 120);
  const Box2 b = silhouette(render_mesh(sphere(), p), p.background);
  EXPECT_NEAR(b.width(), b.height(), 3);
}

TEST(Render, HeightFieldMapsToTheColormapEnds) {
  const Mesh s = sphere();
  RenderParams p = small(View::top, 160, 160);
  p.show_legend = false;
  for (const Vec3& v : s.positions) p.vertex_scalar.push_back(v.y);
  // Looking down, the centre is the top of the sphere: the maximum.
  const Image top = render_mesh(s, p);
  EXPECT_LT(chroma_angle(pixel(top, 80, 80), colormap_color(Colormap::viridis, 1)), 6);
  for (double& v : p.vertex_scalar) v = -v;
  const Image bottom = render_mesh(s, p);
  EXPECT_LT(chroma_angle(pixel(bottom, 80, 80), colormap_color(Colormap::viridis, 0)), 6);

  // From the front: yellow above, purple below.
  for (double& v : p.vertex_scalar) v = -v;
  p.view = View::front;
  const Image front = render_mesh(s, p);
  const Color up = pixel(front, 80, 30), down = pixel(front, 80, 130);
  EXPECT_GT(up[1], up[2]);
  EXPECT_GT(down[2], down[1]);
}

TEST(Render, NonFiniteScalarsAreGreyAndOutOfTheRange) {
  const Mesh s = sphere();
  RenderParams p = small(View::top, 160, 160);
  p.show_legend = false;
  for (const Vec3& v : s.positions) p.vertex_scalar.push_back(v.y);
  p.vertex_scalar.back() = std::numeric_limits<double>::infinity();  // the south pole
  // The range still ends at the top: an infinite value would squash everything to one end.
  EXPECT_LT(chroma_angle(pixel(render_mesh(s, p), 80, 80), colormap_color(Colormap::viridis, 1)), 6);
  std::fill(p.vertex_scalar.begin(), p.vertex_scalar.end(), std::numeric_limits<double>::quiet_NaN());
  const Color c = pixel(render_mesh(s, p), 80, 80);
  EXPECT_LT(chroma_angle(c, kNoDataColor), 2);
}

TEST(Render, GivenRangeOverridesTheData) {
  const Mesh s = sphere();
  RenderParams p = small(View::top, 160, 160);
  p.show_legend = false;
  for (const Vec3& v : s.positions) p.vertex_scalar.push_back(v.y);  // -1..1
  p.scalar_max = 2;                                                  // the top (1) is 2/3 up
  EXPECT_LT(chroma_angle(pixel(render_mesh(s, p), 80, 80), colormap_color(Colormap::viridis, 2.0 / 3)), 4);
  p.scalar_min = 5;  // min above max
  EXPECT_THROW(render_mesh(s, p), Error);
  p.scalar_max = std::numeric_limits<double>::quiet_NaN();  // min alone above the data: all at the bottom
  EXPECT_LT(chroma_angle(pixel(render_mesh(s, p), 80, 80), colormap_color(Colormap::viridis, 0)), 4);
}

TEST(Render, LegendTakesAStripOnTheRight) {
  const Mesh s = sphere();
  RenderParams p = small(View::front, 400, 240);
  for (const Vec3& v : s.positions) p.vertex_scalar.push_back(v.y);
  p.scalar_title = "height";
  const Image with = render_mesh(s, p);
  p.show_legend = false;
  const Image without = render_mesh(s, p);
  const auto right_strip = [](const Image& img, Color c) {
    int n = 0;
    for (int y = 0; y < img.height; ++y)
      for (int x = img.width * 85 / 100; x < img.width; ++x)
        n += chroma_angle(pixel(img, x, y), c) < 3 ? 1 : 0;
    return n;
  };
  const Color mid = colormap_color(Colormap::viridis, 0.5);
  EXPECT_GT(right_strip(with, mid), 10);  // the middle of the colour bar
  EXPECT_EQ(right_strip(without, mid), 0);
  // The sphere moves left to make room.
  EXPECT_LT(silhouette(with, p.background).x0, silhouette(without, p.background).x0);
}

TEST(Render, ColormapEndsAndInterpolation) {
  EXPECT_EQ(colormap_color(Colormap::viridis, 0), (Color{68, 1, 84}));  // matplotlib viridis(0)
  EXPECT_EQ(colormap_color(Colormap::viridis, 1), (Color{253, 231, 37}));
  EXPECT_EQ(colormap_color(Colormap::viridis, -3), colormap_color(Colormap::viridis, 0));
  EXPECT_EQ(colormap_color(Colormap::viridis, 7), colormap_color(Colormap::viridis, 1));
  EXPECT_EQ(colormap_color(Colormap::viridis, std::nan("")), kNoDataColor);
  const Color mid = colormap_color(Colormap::cool_warm, 0.5);
  EXPECT_NEAR(mid[0], mid[2], 1);  // diverging: neutral in the middle
  EXPECT_GT(colormap_color(Colormap::cool_warm, 0)[2], colormap_color(Colormap::cool_warm, 0)[0]);
  EXPECT_GT(colormap_color(Colormap::cool_warm, 1)[0], colormap_color(Colormap::cool_warm, 1)[2]);
}

TEST(Render, LabelPaletteIsDistinct) {
  for (int a = 0; a < 40; ++a)
    for (int b = a + 1; b < 40; ++b) EXPECT_NE(label_color(a), label_color(b)) << a << " " << b;
  EXPECT_EQ(label_color(-1), kNoDataColor);
  EXPECT_EQ(label_color(-7), kNoDataColor);
}

TEST(Render, TwoLabelsGiveTwoHues) {
  // A square facing the front camera, split along its diagonal into two labelled triangles.
  const Mesh quad = make_mesh({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}}, {{0, 1, 2}, {0, 2, 3}});
  RenderParams p = small(View::front, 100, 100);
  p.face_labels = {0, 1};
  const Image img = render_mesh(quad, p);
  const Color lower_right = pixel(img, 70, 70), upper_left = pixel(img, 30, 30);
  EXPECT_LT(chroma_angle(lower_right, label_color(0)), 4);
  EXPECT_LT(chroma_angle(upper_left, label_color(1)), 4);
  EXPECT_GT(chroma_angle(lower_right, upper_left), 20);
  p.face_labels = {-1, 1};
  EXPECT_LT(chroma_angle(pixel(render_mesh(quad, p), 70, 70), kNoDataColor), 2);
}

TEST(Render, LabelBordersAreDark) {
  const Mesh quad = make_mesh({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}}, {{0, 1, 2}, {0, 2, 3}});
  RenderParams p = small(View::front, 100, 100);
  p.face_labels = {0, 1};
  const auto diagonal_min = [](const Image& img) {
    int darkest = 255;
    for (int i = 30; i < 70; ++i) darkest = std::min<int>(darkest, pixel(img, i, i)[1]);
    return darkest;
  };
  const int with = diagonal_min(render_mesh(quad, p));
  p.label_borders = false;
  const int without = diagonal_min(render_mesh(quad, p));
  EXPECT_LT(with, without - 40);
  p.face_labels = {4, 4};  // one region: no border
  const Image flat = render_mesh(quad, p);
  p.label_borders = true;
  EXPECT_EQ(render_mesh(quad, p).rgba, flat.rgba);
}

TEST(Render, IsolinesDrawLevelLines) {
  const Mesh s = sphere(48, 96);
  RenderParams p = small(View::front, 200, 200);
  p.show_legend = false;
  for (const Vec3& v : s.positions) p.vertex_scalar.push_back(v.y);
  const Image plain = render_mesh(s, p);
  p.isolines = 3;  // at y = -0.5, 0, 0.5
  const Image lined = render_mesh(s, p);
  // Down the middle column, the lines are dark dips of the brightness at the three levels.
  int dips = 0;
  bool in_dip = false;
  for (int y = 10; y < 190; ++y) {
    const Color a = pixel(plain, 100, y), b = pixel(lined, 100, y);
    const bool dip = a[0] + a[1] + a[2] - (b[0] + b[1] + b[2]) > 60;
    if (dip && !in_dip) ++dips;
    in_dip = dip;
  }
  EXPECT_EQ(dips, 3);
  p.isolines = -1;
  EXPECT_THROW(render_mesh(s, p), Error);
}

TEST(Render, LegendCopesWithAwkwardTitlesAndSizes) {
  const Mesh s = sphere(12, 24);
  RenderParams p = small(View::front, 400, 240);
  for (const Vec3& v : s.positions) p.vertex_scalar.push_back(v.y);
  const Color mid = colormap_color(Colormap::viridis, 0.5);
  const auto bar_pixels = [&](const Image& img) {
    return count_pixels(img,
                        [&](Color c) { return chroma_angle(c, mid) < 2 && std::abs(c[1] - mid[1]) < 6; });
  };
  for (const std::string& title :
       {std::string(300, 'w'), std::string("bad \xff\xfe utf-8 \x01"), std::string()}) {
    p.scalar_title = title;
    EXPECT_GT(bar_pixels(render_mesh(s, p)), 10);
  }
  p.width = p.height = 16;  // no room for a legend: the mesh alone
  EXPECT_NO_THROW(render_mesh(s, p));
  p = small(View::front, 300, 200);
  p.vertex_scalar.assign(s.vertex_count(), 5.0);  // constant: the middle of the map
  EXPECT_LT(chroma_angle(pixel(render_mesh(s, p), 100, 100), mid), 6);
}

TEST(Render, RealMeshFromTheSharedData) {
  const std::filesystem::path file =
      std::filesystem::path(REEBSHAPE_SHARED_DATA) / "open/hand/hand_lowres.obj";
  if (!std::filesystem::exists(file)) GTEST_SKIP() << file << " is absent";
  const Mesh m = read_mesh(file).mesh;
  RenderParams p = small(View::front, 320, 240);
  const Image img = render_mesh(m, p);
  const int covered = count_pixels(img, [&](Color c) { return c != p.background; });
  EXPECT_GT(covered, 320 * 240 / 10);
  EXPECT_LT(covered, 320 * 240 * 9 / 10);
}

bool magenta(Color c) {
  return c[0] > 200 && c[2] > 200 && c[1] < 70;
}
bool purplish(Color c) {
  return c[0] > c[1] + 80 && c[2] > c[1] + 80;
}

Overlay::Polyline line(Vec3 a, Vec3 b) {
  Overlay::Polyline l;
  l.points = {a, b};
  l.color = {255, 0, 255};
  l.width_px = 4;
  return l;
}

TEST(Render, OverlayInFrontIsDrawn) {
  RenderParams p = small(View::front, 200, 200);
  p.overlay.polylines.push_back(line({-0.6, 0, 1.5}, {0.6, 0, 1.5}));  // between the eye and the sphere
  EXPECT_GT(count_pixels(render_mesh(sphere(), p), magenta), 100);
}

TEST(Render, OverlayInsideIsHiddenOrXRayed) {
  RenderParams p = small(View::front, 200, 200);
  p.overlay.polylines.push_back(line({-0.5, 0, 0}, {0.5, 0, 0}));  // inside the closed sphere
  Overlay::Point inside;
  inside.position = {0, 0.3, 0};
  inside.color = {255, 0, 255};
  inside.label = "x";
  p.overlay.points.push_back(inside);
  p.overlay.show_hidden = false;
  const Image hidden = render_mesh(sphere(), p);
  EXPECT_EQ(count_pixels(hidden, purplish), 0);
  p.overlay.show_hidden = true;
  EXPECT_GT(count_pixels(render_mesh(sphere(), p), purplish), 50);
}

TEST(Render, OverlayPartlyHiddenIsSplit) {
  // A line through the sphere: its two ends stick out and are visible, its middle is inside.
  RenderParams p = small(View::front, 320, 200);
  p.overlay.polylines.push_back(line({-2, 0, 0}, {2, 0, 0}));
  p.overlay.show_hidden = false;
  const Image img = render_mesh(sphere(), p);
  int left = 0, right = 0, middle = 0;
  for (int y = 90; y < 110; ++y)
    for (int x = 0; x < 320; ++x) {
      if (!magenta(pixel(img, x, y))) continue;
      if (x < 50) ++left;
      if (x > 270) ++right;
      if (x > 120 && x < 200) ++middle;
    }
  EXPECT_GT(left, 20);
  EXPECT_GT(right, 20);
  EXPECT_EQ(middle, 0);
}

TEST(Render, OverlayThroughTheEyeAndFarAwayIsClipped) {
  RenderParams p = small(View::front, 200, 200);
  // The front camera sits on +z: this line starts behind it and runs through the sphere.
  p.overlay.polylines.push_back(line({0.3, 0.3, 100}, {0.3, 0.3, -100}));
  p.overlay.polylines.push_back(line({-1e9, 5, 0}, {1e9, 5, 0}));        // far above, off the picture
  p.overlay.polylines.push_back(line({-1e12, 0, 1.5}, {1e12, 0, 1.5}));  // across in front of the sphere
  Overlay::Point far;
  far.position = {1e15, 0, 0};
  p.overlay.points.push_back(far);
  p.overlay.show_hidden = false;
  const Image img = render_mesh(sphere(), p);
  int row_hits = 0;
  for (int x = 0; x < 200; ++x) row_hits += magenta(pixel(img, x, 100)) ? 1 : 0;
  EXPECT_GT(row_hits, 150);  // the crossing line, clipped but drawn across the picture
}

TEST(Render, OverlayOnTheSurfaceStaysVisible) {
  // A polyline through vertices of the sphere (on the surface) facing the camera.
  const Mesh s = sphere(24, 48);
  RenderParams p = small(View::side, 200, 200);  // the camera on +x sees the sectors near angle 0
  Overlay::Polyline l;
  l.color = {255, 0, 255};
  for (int i = 8; i <= 16; ++i) l.points.push_back(s.positions[1 + (i - 1) * 48]);  // one meridian
  p.overlay.polylines.push_back(l);
  p.overlay.show_hidden = false;
  EXPECT_GT(count_pixels(render_mesh(s, p), magenta), 60);
}

TEST(Render, PointsAreDrawnWithOutline) {
  RenderParams p = small(View::front, 200, 200);
  Overlay::Point pt;
  pt.position = {0, 0, 1.5};
  pt.color = {255, 0, 255};
  pt.radius_px = 8;
  pt.label = "tip";
  p.overlay.points.push_back(pt);
  const Image img = render_mesh(sphere(), p);
  EXPECT_TRUE(magenta(pixel(img, 100, 100)));
  const Color rim = pixel(img, 100, 100 + 8);
  EXPECT_LT(rim[0], 150);  // dark outline
}

TEST(Render, EdgesDarkenTheSurface) {
  RenderParams p = small(View::iso, 200, 150);
  const Mesh o = octahedron();
  const Image plain = render_mesh(o, p);
  p.draw_edges = true;
  const Image edged = render_mesh(o, p);
  const auto dark = [](Color c) { return c[0] < 90; };
  EXPECT_GT(count_pixels(edged, dark), count_pixels(plain, dark) + 100);
}

TEST(Render, DeterministicAndAllViewsWork) {
  const Mesh s = sphere(12, 24);
  for (View v : {View::front, View::side, View::top, View::iso}) {
    RenderParams p = small(v);
    p.smooth_shading = v != View::top;
    p.supersample = v == View::iso ? 3 : 2;
    const Image a = render_mesh(s, p), b = render_mesh(s, p);
    EXPECT_EQ(a.rgba, b.rgba) << view_name(v);
  }
  EXPECT_EQ(view_name(View::side), "side");
}

TEST(Render, DegenerateAndNonManifoldMeshesRender) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  // Three triangles on one edge (non-manifold), a zero-area triangle, a duplicate, a NaN vertex
  // and a stray vertex far away that no face uses.
  const Mesh m = make_mesh({{0, 0, 0},
                            {0, 1, 0},
                            {1, 0.5, 0},
                            {-1, 0.5, 0},
                            {0, 0.5, 1},
                            {0, 0.5, 0},
                            {nan, 0, 0},
                            {1e6, 1e6, 1e6}},
                           {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}, {0, 1, 5}, {0, 1, 2}, {2, 3, 6}});
  RenderParams p = small(View::front, 120, 120);
  p.draw_edges = true;
  const Image img = render_mesh(m, p);
  EXPECT_FALSE(same(pixel(img, 60, 60), p.background));
  EXPECT_TRUE(same(pixel(img, 0, 0), p.background));
}

TEST(Render, InvalidInputThrows) {
  const Mesh o = octahedron();
  const std::pair<int, int> sizes[] = {{15, 100}, {100, 15}, {8193, 100}, {100, 8193}, {0, 0}, {-5, 100}};
  for (auto [w, h] : sizes) {
    RenderParams p = small(View::front, w, h);
    EXPECT_THROW(render_mesh(o, p), Error) << w << "x" << h;
  }
  EXPECT_NO_THROW(render_mesh(o, small(View::front, 16, 16)));
  RenderParams p = small();
  p.supersample = 0;
  EXPECT_THROW(render_mesh(o, p), Error);

  p = small();
  p.vertex_scalar = {1, 2, 3};
  try {
    render_mesh(o, p);
    ADD_FAILURE() << "no throw";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find('3'), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find('6'), std::string::npos) << e.what();
  }
  p = small();
  p.face_labels = {1, 2};
  try {
    render_mesh(o, p);
    ADD_FAILURE() << "no throw";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find('2'), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find('8'), std::string::npos) << e.what();
  }
  try {
    render_mesh(Mesh{}, small());
    ADD_FAILURE() << "no throw";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("no faces"), std::string::npos) << e.what();
  }
  Mesh bad = o;
  bad.triangles[3][1] = 99;
  EXPECT_THROW(render_mesh(bad, small()), Error);
  p = small();
  p.vertex_scalar.assign(o.vertex_count(), 1.0);
  p.scalar_min = 2;
  p.scalar_max = 1;
  EXPECT_THROW(render_mesh(o, p), Error);
}

TEST(Render, EncodePngRoundTrips) {
  RenderParams p = small(View::iso, 64, 48);
  const Image img = render_mesh(octahedron(), p);
  const std::vector<std::uint8_t> png = encode_png(img);
  ASSERT_GT(png.size(), 8u);
  const std::uint8_t signature[8] = {0x89, 'P', 'N', 'G', 0x0D, 0x0A, 0x1A, 0x0A};
  EXPECT_TRUE(std::equal(signature, signature + 8, png.begin()));
  int w = 0, h = 0, channels = 0;
  unsigned char* decoded =
      stbi_load_from_memory(png.data(), static_cast<int>(png.size()), &w, &h, &channels, 4);
  ASSERT_NE(decoded, nullptr);
  EXPECT_EQ(w, 64);
  EXPECT_EQ(h, 48);
  EXPECT_TRUE(std::equal(img.rgba.begin(), img.rgba.end(), decoded));  // lossless
  stbi_image_free(decoded);

  Image broken = img;
  broken.rgba.pop_back();
  EXPECT_THROW(encode_png(broken), Error);
  EXPECT_THROW(encode_png(Image{}), Error);
}

}  // namespace
}  // namespace reebshape
