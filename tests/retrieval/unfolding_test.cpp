// Unfolding of charts onto the disk and the annulus: exact cases (a flat disk unfolds without
// distortion; a planar annulus keeps its inner radius), and closed forms (a hemisphere's harmonic
// unfolding is the stereographic projection, distortion 2 cos⁴(θ/2); a cylinder's conformal inner
// radius is exp(−2π h / C)).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "reebshape/mesh/generators.hpp"
#include "reebshape/retrieval/unfolding.hpp"

namespace reebshape {
namespace {

constexpr double kPi = std::numbers::pi;

/// A flat unit disk with its interior vertices jittered (an irregular planar triangulation).
Mesh jittered_disk(int rings, int sectors, std::uint64_t seed) {
  Mesh m = make_disk(rings, sectors);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> jitter(-0.05, 0.05);  // small enough to keep it embedded
  const double step = 1.0 / rings;
  for (std::size_t v = 1; v + sectors < m.positions.size(); ++v) {  // the last ring is the boundary
    m.positions[v].x += jitter(rng) * step;
    m.positions[v].y += jitter(rng) * step;
  }
  return m;
}

/// Hemisphere z >= 0 of the unit sphere, rings uniform in the polar angle θ from the pole.
Mesh hemisphere(int rings, int sectors) {
  Mesh m;
  m.positions.push_back({0, 0, 1});
  for (int k = 1; k <= rings; ++k) {
    const double theta = 0.5 * kPi * k / rings;
    for (int i = 0; i < sectors; ++i) {
      const double phi = 2 * kPi * i / sectors;
      m.positions.push_back({std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)});
    }
  }
  const auto vid = [sectors](int k, int i) { return static_cast<std::uint32_t>(1 + (k - 1) * sectors + i % sectors); };
  for (int i = 0; i < sectors; ++i) m.triangles.push_back({0, vid(1, i), vid(1, i + 1)});
  for (int k = 1; k < rings; ++k)
    for (int i = 0; i < sectors; ++i) {
      m.triangles.push_back({vid(k, i), vid(k + 1, i), vid(k + 1, i + 1)});
      m.triangles.push_back({vid(k, i), vid(k + 1, i + 1), vid(k, i + 1)});
    }
  m.polygon_count = static_cast<std::uint32_t>(m.triangles.size());
  return m;
}

/// Planar annulus r0 <= |x| <= 1.
Mesh planar_annulus(double r0, int rings, int sectors) {
  Mesh m;
  for (int k = 0; k <= rings; ++k) {
    const double r = r0 + (1 - r0) * k / rings;
    for (int i = 0; i < sectors; ++i) {
      const double phi = 2 * kPi * i / sectors;
      m.positions.push_back({r * std::cos(phi), r * std::sin(phi), 0});
    }
  }
  const auto vid = [sectors](int k, int i) { return static_cast<std::uint32_t>(k * sectors + i % sectors); };
  for (int k = 0; k < rings; ++k)
    for (int i = 0; i < sectors; ++i) {
      m.triangles.push_back({vid(k, i), vid(k + 1, i), vid(k + 1, i + 1)});
      m.triangles.push_back({vid(k, i), vid(k + 1, i + 1), vid(k, i + 1)});
    }
  m.polygon_count = static_cast<std::uint32_t>(m.triangles.size());
  return m;
}

std::vector<double> height_values(const Mesh& m) {
  std::vector<double> f;
  for (const Vec3& p : m.positions) f.push_back(p.z);
  return f;
}

std::vector<double> radius_values(const Mesh& m) {
  std::vector<double> f;
  for (const Vec3& p : m.positions) f.push_back(std::hypot(p.x, p.y));
  return f;
}

double signed_area(const std::array<double, 2>& a, const std::array<double, 2>& b, const std::array<double, 2>& c) {
  return 0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]));
}

std::size_t flips(const Mesh& m, const ChartUnfolding& u) {
  std::size_t pos = 0, neg = 0;
  for (const Triangle& t : m.triangles) (signed_area(u.uv[t[0]], u.uv[t[1]], u.uv[t[2]]) > 0 ? pos : neg)++;
  return std::min(pos, neg);
}

TEST(Unfolding, FlatDiskUnfoldsWithoutDistortion) {
  const Mesh disk = jittered_disk(12, 40, 7);
  const std::vector<double> f = radius_values(disk);
  for (UnfoldingMethod method : {UnfoldingMethod::harmonic, UnfoldingMethod::mean_value}) {
    const ChartUnfolding u = unfold_chart(disk, f, {.method = method});
    ASSERT_TRUE(u.ok) << u.why;
    EXPECT_EQ(u.boundary_loops, 1u);
    EXPECT_EQ(u.euler_characteristic, 1);
    // Both weightings reproduce linear functions, and the boundary (a regular polygon inscribed
    // in the unit circle) goes where it is: the map is the identity up to a rotation.
    for (double lambda : area_distortion(disk, u.uv)) EXPECT_NEAR(lambda, 1.0, 1e-6) << unfolding_method_name(method);  // 1e-9 weight floor
  }
  // Tutte's uniform weights do not reproduce an irregular triangulation, but still embed it.
  const ChartUnfolding tutte = unfold_chart(disk, f, {.method = UnfoldingMethod::tutte});
  ASSERT_TRUE(tutte.ok);
  EXPECT_EQ(flips(disk, tutte), 0u);
  double worst = 0;
  for (double lambda : area_distortion(disk, tutte.uv)) worst = std::max(worst, std::abs(std::log(lambda)));
  EXPECT_GT(worst, 0.01);
}

TEST(Unfolding, HemisphereHarmonicDistortionIsStereographic) {
  // The conformal map of the hemisphere onto the disk with the equator on the circle by arc length
  // is the stereographic projection from the south pole, r = tan(θ/2). Area element ratio
  // sinθ dθ dφ / (r dr dφ) = 4 cos⁴(θ/2); normalized by the total areas 2π and π: λ = 2 cos⁴(θ/2).
  const Mesh h = hemisphere(40, 96);
  const ChartUnfolding u = unfold_chart(h, height_values(h), {.method = UnfoldingMethod::harmonic});
  ASSERT_TRUE(u.ok) << u.why;
  EXPECT_EQ(flips(h, u), 0u);
  const std::vector<double> lambda = area_distortion(h, u.uv);
  double sum_error = 0, weight = 0;
  for (std::size_t t = 0; t < h.triangles.size(); ++t) {
    const Triangle& tri = h.triangles[t];
    const Vec3 c = (h.positions[tri[0]] + h.positions[tri[1]] + h.positions[tri[2]]) / 3.0;
    const double theta = std::atan2(std::hypot(c.x, c.y), c.z);
    const double expected = 2 * std::pow(std::cos(theta / 2), 4);
    sum_error += std::abs(lambda[t] - expected) / expected;
    weight += 1;
    EXPECT_NEAR(lambda[t], expected, 0.08 * expected) << "triangle " << t << " at theta " << theta;
  }
  EXPECT_LT(sum_error / weight, 0.02);
  // The pole is the centre, the equator the circle.
  EXPECT_LT(std::hypot(u.uv[0][0], u.uv[0][1]), 1e-6);
}

TEST(Unfolding, PlanarAnnulusKeepsItsConformalRadius) {
  const Mesh ring = planar_annulus(0.4, 16, 96);
  // The loop of lower f goes outside: f = −radius keeps the annulus as it is.
  std::vector<double> f = radius_values(ring);
  for (double& v : f) v = -v;
  const ChartUnfolding u = unfold_chart(ring, f, {.method = UnfoldingMethod::harmonic});
  ASSERT_TRUE(u.ok) << u.why;
  EXPECT_EQ(u.boundary_loops, 2u);
  EXPECT_EQ(u.euler_characteristic, 0);
  EXPECT_NEAR(u.inner_radius, 0.4, 0.01);
  EXPECT_EQ(flips(ring, u), 0u);
  double worst = 0;
  for (double lambda : area_distortion(ring, u.uv)) worst = std::max(worst, std::abs(std::log(lambda)));
  EXPECT_LT(worst, 0.05);
}

TEST(Unfolding, CylinderInnerRadiusIsItsConformalModulus) {
  // Radius 1, height 2: the exponential map sends it onto the annulus exp(−2π·2/2π) = e^−2 < |x| < 1.
  const Mesh tube = make_cylinder(96, 40);
  for (UnfoldingMethod method : {UnfoldingMethod::tutte, UnfoldingMethod::mean_value, UnfoldingMethod::harmonic}) {
    const ChartUnfolding u = unfold_chart(tube, height_values(tube), {.method = method});
    ASSERT_TRUE(u.ok) << u.why;
    EXPECT_NEAR(u.inner_radius, std::exp(-2.0), 0.01) << unfolding_method_name(method);
    // Tutte's theorem covers a convex outer boundary only: with the inner circle fixed too, uniform
    // weights fold this grid near the small inner circle (one reason they are not the default).
    if (method != UnfoldingMethod::tutte) EXPECT_EQ(flips(tube, u), 0u) << unfolding_method_name(method);
  }
}

TEST(Unfolding, ReportsChartsThatAreNeitherDiskNorAnnulus) {
  const Mesh sphere = make_sphere(2);
  const ChartUnfolding closed = unfold_chart(sphere, height_values(sphere));
  EXPECT_FALSE(closed.ok);
  EXPECT_NE(closed.why.find("not a disk or an annulus"), std::string::npos);
  const Mesh bowtie = make_bowtie();
  EXPECT_FALSE(unfold_chart(bowtie, height_values(bowtie)).ok);
  const Mesh mobius = make_mobius(24, 3);
  EXPECT_FALSE(unfold_chart(mobius, height_values(mobius)).ok);
  const Mesh empty;
  EXPECT_FALSE(unfold_chart(empty, {}).ok);
  EXPECT_FALSE(unfold_chart(sphere, std::vector<double>(3, 0.0)).ok);  // wrong value count
}

TEST(Unfolding, DegenerateTrianglesDoNotBreakTheSolve) {
  Mesh disk = jittered_disk(6, 24, 3);
  // Collapse one interior triangle to a segment and one to a point.
  disk.positions[2] = disk.positions[1];
  disk.positions[30] = disk.positions[29];
  for (UnfoldingMethod method : {UnfoldingMethod::tutte, UnfoldingMethod::mean_value, UnfoldingMethod::harmonic}) {
    const ChartUnfolding u = unfold_chart(disk, radius_values(disk), {.method = method});
    ASSERT_TRUE(u.ok) << u.why;
    for (const auto& p : u.uv) EXPECT_TRUE(std::isfinite(p[0]) && std::isfinite(p[1]));
  }
}

TEST(Unfolding, MethodNamesRoundTrip) {
  for (UnfoldingMethod m : {UnfoldingMethod::tutte, UnfoldingMethod::mean_value, UnfoldingMethod::harmonic})
    EXPECT_EQ(parse_unfolding_method(unfolding_method_name(m)), m);
  EXPECT_FALSE(parse_unfolding_method("conformal").has_value());
}

}  // namespace
}  // namespace reebshape
