// Heat method geodesics against analytic distances, and the solver's conventions.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "reebshape/common/error.hpp"
#include "reebshape/fields/geodesic_dijkstra.hpp"
#include "reebshape/fields/geodesic_heat.hpp"
#include "reebshape/fields/intrinsic_delaunay.hpp"
#include "reebshape/mesh/generators.hpp"
#include "reebshape/mesh/topology.hpp"

namespace reebshape {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPi = std::numbers::pi;

// Mean of |d - exact| / exact over the vertices with exact > cutoff.
double mean_relative_error(const std::vector<double>& d, const std::vector<double>& exact,
                           double cutoff = 0.1) {
  double sum = 0;
  std::size_t n = 0;
  for (std::size_t v = 0; v < d.size(); ++v)
    if (exact[v] > cutoff) {
      sum += std::abs(d[v] - exact[v]) / exact[v];
      ++n;
    }
  return n ? sum / static_cast<double>(n) : 0.0;
}

void print_measured(const std::string& what, double value) {
  std::printf("[ measured ] %s: mean relative error %.4f%%\n", what.c_str(), 100 * value);
  ::testing::Test::RecordProperty(what, std::to_string(value));
}

std::vector<double> great_circle(const Mesh& mesh, std::uint32_t source) {
  std::vector<double> d(mesh.vertex_count());
  const Vec3 s = mesh.positions[source];
  for (std::size_t v = 0; v < d.size(); ++v)
    d[v] = std::acos(std::clamp(dot(s, mesh.positions[v]), -1.0, 1.0));
  return d;
}

// Grid of (n+1) x (n+1) vertices over the lattice origin + i a + j b, each cell split by the
// diagonal (i,j)-(i+1,j+1). With a = (h,0), b = (0,h) a square grid; shear b for obtuse triangles.
Mesh lattice(int n, Vec3 a, Vec3 b) {
  Mesh mesh;
  const Vec3 origin = -0.5 * static_cast<double>(n) * (a + b);
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i)
      mesh.positions.push_back(origin + static_cast<double>(i) * a + static_cast<double>(j) * b);
  const auto id = [n](int i, int j) { return static_cast<std::uint32_t>(j * (n + 1) + i); };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      mesh.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      mesh.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  mesh.polygon_count = static_cast<std::uint32_t>(mesh.triangles.size());
  return mesh;
}

std::vector<double> euclidean(const Mesh& mesh, std::uint32_t source) {
  std::vector<double> d(mesh.vertex_count());
  for (std::size_t v = 0; v < d.size(); ++v) d[v] = norm(mesh.positions[v] - mesh.positions[source]);
  return d;
}

std::uint32_t closest_vertex(const Mesh& mesh, Vec3 p) {
  std::uint32_t best = 0;
  for (std::uint32_t v = 1; v < mesh.vertex_count(); ++v)
    if (norm(mesh.positions[v] - p) < norm(mesh.positions[best] - p)) best = v;
  return best;
}

TEST(HeatGeodesic, SphereMatchesGreatCircle) {
  for (const int level : {5, 6}) {
    const Mesh mesh = make_sphere(level);
    const HeatGeodesicSolver solver(mesh);
    const std::uint32_t source = 7;
    const std::vector<double> d = solver.distance(std::vector<std::uint32_t>{source});
    const double err = mean_relative_error(d, great_circle(mesh, source));
    print_measured(
        "sphere level " + std::to_string(level) + " (" + std::to_string(mesh.face_count()) + " faces)", err);
    EXPECT_LT(err, 0.02);
    EXPECT_EQ(d[source], 0.0);
    EXPECT_EQ(solver.info().components, 1u);
    EXPECT_EQ(solver.info().boundary_vertices, 0u);
  }
}

TEST(HeatGeodesic, SphereIntrinsicDelaunayMatchesGreatCircle) {
  const Mesh mesh = make_sphere(5);
  HeatGeodesicParams params;
  params.intrinsic_delaunay = true;
  const HeatGeodesicSolver solver(mesh, params);
  const std::vector<double> d = solver.distance(std::vector<std::uint32_t>{7});
  const double err = mean_relative_error(d, great_circle(mesh, 7));
  print_measured("sphere level 5, intrinsic Delaunay (" + std::to_string(solver.info().flips) + " flips)",
                 err);
  EXPECT_LT(err, 0.02);
}

TEST(HeatGeodesic, FlatGridMatchesEuclidean) {
  const int n = 80;
  const Mesh mesh = lattice(n, {2.0 / n, 0, 0}, {0, 2.0 / n, 0});
  const std::uint32_t source = closest_vertex(mesh, {0, 0, 0});
  const HeatGeodesicSolver solver(mesh);
  const std::vector<double> d = solver.distance(std::vector<std::uint32_t>{source});
  const double err = mean_relative_error(d, euclidean(mesh, source));
  print_measured("flat square grid 81x81, averaged boundary conditions", err);
  EXPECT_LT(err, 0.02);
  EXPECT_GT(solver.info().boundary_vertices, 0u);

  HeatGeodesicParams neumann;
  neumann.average_boundary_conditions = false;
  const double err_neumann =
      mean_relative_error(HeatGeodesicSolver(mesh, neumann).distance(std::vector<std::uint32_t>{source}),
                          euclidean(mesh, source));
  print_measured("flat square grid 81x81, Neumann only", err_neumann);
  EXPECT_LT(err_neumann, 0.02);
}

TEST(HeatGeodesic, DiskMatchesEuclidean) {
  const Mesh mesh = make_disk(40, 160);
  const HeatGeodesicSolver solver(mesh);
  const std::vector<double> d = solver.distance(std::vector<std::uint32_t>{0});
  const double err = mean_relative_error(d, euclidean(mesh, 0));
  print_measured("make_disk(40, 160) from the centre", err);
  EXPECT_LT(err, 0.02);
}

TEST(HeatGeodesic, CylinderMatchesUnrolledDistance) {
  const int n = 128, m = 40;  // spacing 2 pi / 128 ~ 0.049 around, 2 / 40 = 0.05 along
  const Mesh mesh = make_cylinder(n, m);
  const std::uint32_t source = static_cast<std::uint32_t>((m / 2) * n);  // angle 0, z = 0
  const HeatGeodesicSolver solver(mesh);
  const std::vector<double> d = solver.distance(std::vector<std::uint32_t>{source});
  std::vector<double> exact(mesh.vertex_count());
  for (std::size_t v = 0; v < exact.size(); ++v) {
    const Vec3 p = mesh.positions[v];
    const double angle = std::abs(std::atan2(p.y, p.x));  // in [0, pi]: the shorter way round
    exact[v] = std::hypot(angle, p.z);
  }
  const double err = mean_relative_error(d, exact);
  print_measured("cylinder 128 x 40 (unrolled distance)", err);
  EXPECT_LT(err, 0.02);
}

// A sheared lattice cut along the long diagonal: every triangle has a ~163 degree angle, so the
// cotan Laplacian has strongly negative weights. Flat and convex, so the geodesic is Euclidean.
TEST(HeatGeodesic, IntrinsicDelaunayFixesObtuseTriangulation) {
  const int n = 60;
  const double h = 1.0 / n;
  const Mesh mesh = lattice(n, {h, 0, 0}, {h, 0.3 * h, 0});
  const std::uint32_t source = closest_vertex(mesh, {0, 0, 0});
  const std::vector<double> exact = euclidean(mesh, source);
  // Away from the source: the cutoff 0.1 is about 6 edge lengths here.
  const std::vector<std::uint32_t> sources{source};
  HeatGeodesicParams plain_params;
  plain_params.intrinsic_delaunay = false;
  const double err_plain =
      mean_relative_error(HeatGeodesicSolver(mesh, plain_params).distance(sources), exact);
  HeatGeodesicParams idt_params;
  idt_params.intrinsic_delaunay = true;
  const HeatGeodesicSolver idt(mesh, idt_params);
  const double err_idt = mean_relative_error(idt.distance(sources), exact);
  print_measured("sheared lattice (163 deg angles), plain cotan", err_plain);
  print_measured(
      "sheared lattice (163 deg angles), intrinsic Delaunay (" + std::to_string(idt.info().flips) + " flips)",
      err_idt);
  EXPECT_LT(err_idt, 0.02);
  EXPECT_LT(err_idt, err_plain);
  EXPECT_GT(idt.info().flips, 0u);
}

TEST(HeatGeodesic, MultipleSourcesAreTheMinimum) {
  const Mesh mesh = make_sphere(5);
  const HeatGeodesicSolver solver(mesh);
  const std::uint32_t a = 0, b = closest_vertex(mesh, normalized({0.3, -0.8, 0.5}));
  const std::vector<double> da = solver.distance(std::vector<std::uint32_t>{a});
  const std::vector<double> db = solver.distance(std::vector<std::uint32_t>{b});
  const std::vector<double> both = solver.distance(std::vector<std::uint32_t>{a, b, a});
  std::vector<double> expected(da.size()), exact(da.size());
  const std::vector<double> ga = great_circle(mesh, a), gb = great_circle(mesh, b);
  for (std::size_t v = 0; v < da.size(); ++v) {
    expected[v] = std::min(da[v], db[v]);
    exact[v] = std::min(ga[v], gb[v]);
  }
  const double err = mean_relative_error(both, expected);
  print_measured("two sources vs min of single-source heat distances", err);
  print_measured("two sources vs exact min of great-circle distances", mean_relative_error(both, exact));
  EXPECT_LT(err, 0.02);
  EXPECT_EQ(both[a], 0.0);
  EXPECT_EQ(both[b], 0.0);
}

TEST(HeatGeodesic, RotationAndScaling) {
  const Mesh mesh = make_torus(60, 30);
  const std::vector<std::uint32_t> sources{5, 400};
  const std::vector<double> d = HeatGeodesicSolver(mesh).distance(sources);
  // Rotation about an oblique axis, by Rodrigues' formula.
  const Vec3 k = normalized({1, 2, 3});
  const double c = std::cos(0.7), s = std::sin(0.7), scale = 3.7;
  Mesh moved = mesh;
  for (Vec3& p : moved.positions)
    p = scale * (c * p + s * cross(k, p) + (1 - c) * dot(k, p) * k) + Vec3{10, -4, 2};
  const std::vector<double> dm = HeatGeodesicSolver(moved).distance(sources);
  double worst = 0;
  for (std::size_t v = 0; v < d.size(); ++v) worst = std::max(worst, std::abs(dm[v] - scale * d[v]));
  std::printf("[ measured ] rotated, translated, scaled x3.7: max |d' - 3.7 d| = %.3g\n", worst);
  EXPECT_LT(worst, 1e-7 * scale);
  // Units do not matter, even far from 1 (the source scaling is relative to the mass).
  for (const double s2 : {1e-6, 1e6}) {
    Mesh scaled = mesh;
    for (Vec3& p : scaled.positions) p = s2 * p;
    const std::vector<double> ds = HeatGeodesicSolver(scaled).distance(sources);
    for (std::size_t v = 0; v < d.size(); ++v) ASSERT_NEAR(ds[v] / s2, d[v], 1e-9) << v;
  }
}

TEST(HeatGeodesic, ComponentWithoutSourceIsInfinite) {
  Mesh mesh = merge_meshes({make_sphere(3), translated(make_sphere(3), {5, 0, 0})});
  mesh.positions.push_back({9, 9, 9});  // unreferenced
  const std::size_t half = make_sphere(3).vertex_count();
  const HeatGeodesicSolver solver(mesh);
  EXPECT_EQ(solver.info().components, 2u);
  const std::vector<double> d = solver.distance(std::vector<std::uint32_t>{3});
  for (std::size_t v = 0; v < half; ++v) EXPECT_TRUE(std::isfinite(d[v])) << v;
  for (std::size_t v = half; v < mesh.vertex_count(); ++v) EXPECT_EQ(d[v], kInf) << v;
  // A source in each component: everything reachable is finite, the stray point is not.
  const std::vector<double> both =
      solver.distance(std::vector<std::uint32_t>{3, static_cast<std::uint32_t>(half + 3)});
  for (std::size_t v = 0; v + 1 < mesh.vertex_count(); ++v) EXPECT_TRUE(std::isfinite(both[v])) << v;
  EXPECT_EQ(both.back(), kInf);
  // Each part on its own: the same as solving it alone.
  const std::vector<double> alone =
      HeatGeodesicSolver(make_sphere(3)).distance(std::vector<std::uint32_t>{3});
  for (std::size_t v = 0; v < half; ++v) EXPECT_NEAR(both[v], alone[v], 1e-9);
  // No source at all.
  for (const double x : solver.distance({})) EXPECT_EQ(x, kInf);
}

TEST(HeatGeodesic, BadSourceThrowsInputError) {
  const Mesh mesh = make_sphere(1);
  const HeatGeodesicSolver solver(mesh);
  try {
    (void)solver.distance(std::vector<std::uint32_t>{1, 42});
    FAIL() << "no exception";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("42"), std::string::npos) << what;
    EXPECT_NE(what.find(std::to_string(mesh.vertex_count())), std::string::npos) << what;
  }
  HeatGeodesicParams bad;
  bad.time_step_factor = 0;
  EXPECT_THROW(HeatGeodesicSolver(mesh, bad), InputError);
}

// Zero-area faces (a cap through an edge midpoint, a face with a repeated id) are skipped; their
// extra vertex gets the Dijkstra fix-up, and the rest of the mesh is unaffected.
TEST(HeatGeodesic, DegenerateFacesAreSkipped) {
  const Mesh clean = make_sphere(4);
  Mesh mesh = clean;
  const std::uint32_t a = mesh.triangles[0][0], b = mesh.triangles[0][1];
  const std::uint32_t mid = static_cast<std::uint32_t>(mesh.positions.size());
  mesh.positions.push_back(0.5 * (mesh.positions[a] + mesh.positions[b]));
  mesh.triangles.push_back({a, mid, b});        // zero area
  mesh.triangles.push_back({a, a, b});          // repeated id
  mesh.positions.push_back(mesh.positions[a]);  // a needle: two coincident vertices
  const std::uint32_t twin = mid + 1;
  mesh.triangles.push_back({a, twin, mesh.triangles[0][2]});
  for (const bool idt : {false, true}) {
    HeatGeodesicParams params;
    params.intrinsic_delaunay = idt;
    const HeatGeodesicSolver solver(mesh, params);
    EXPECT_EQ(solver.info().skipped_faces, 3u);
    const std::vector<double> d = solver.distance(std::vector<std::uint32_t>{100});
    const std::vector<double> expected =
        HeatGeodesicSolver(clean, params).distance(std::vector<std::uint32_t>{100});
    for (std::size_t v = 0; v < clean.vertex_count(); ++v) EXPECT_NEAR(d[v], expected[v], 1e-9) << v;
    EXPECT_NEAR(d[mid],
                std::min(d[a] + norm(mesh.positions[mid] - mesh.positions[a]),
                         d[b] + norm(mesh.positions[mid] - mesh.positions[b])),
                1e-12);
    EXPECT_EQ(d[twin], d[a]);
  }
}

TEST(HeatGeodesic, NonManifoldAndBowtieAreFinite) {
  for (const Mesh& mesh : {make_nonmanifold_edge(), make_bowtie(), make_mobius(40, 6)}) {
    for (const bool idt : {false, true}) {
      HeatGeodesicParams params;
      params.intrinsic_delaunay = idt;
      const std::vector<double> d = HeatGeodesicSolver(mesh, params).distance(std::vector<std::uint32_t>{1});
      const std::vector<double> graph = dijkstra_distance(mesh, std::vector<std::uint32_t>{1});
      for (std::size_t v = 0; v < d.size(); ++v) {
        EXPECT_TRUE(std::isfinite(d[v])) << v;
        EXPECT_GE(d[v], 0.0);
        EXPECT_LE(d[v], 1.5 * graph[v] + 1e-9) << v;  // never wildly above the graph distance
      }
    }
  }
}

TEST(HeatGeodesic, OneShotMatchesSolver) {
  const Mesh mesh = make_sphere(3);
  const std::vector<std::uint32_t> sources{4};
  const std::vector<double> d = HeatGeodesicSolver(mesh).distance(sources);
  EXPECT_EQ(heat_geodesic_distance(mesh, sources), d);
  // The ordering changes round-off only.
  HeatGeodesicParams amd;
  amd.intrinsic_delaunay = false;  // the ordering applies to the plain operator only
  amd.geometric_ordering = false;
  const std::vector<double> d_amd = HeatGeodesicSolver(mesh, amd).distance(sources);
  for (std::size_t v = 0; v < d.size(); ++v) EXPECT_NEAR(d_amd[v], d[v], 1e-10) << v;
}

TEST(IntrinsicDelaunay, FlipsUntilDelaunayAndKeepsTheMetric) {
  const int n = 30;
  const Mesh mesh = lattice(n, {1.0 / n, 0, 0}, {1.0 / n, 0.3 / n, 0});
  const Topology topo = compute_topology(mesh);
  IntrinsicDelaunayReport report;
  const LengthTriangulation tri = intrinsic_delaunay(mesh, topo, {}, &report);
  EXPECT_GT(report.flips, 0u);
  EXPECT_EQ(report.non_delaunay_remaining, 0u);
  ASSERT_EQ(tri.triangles.size(), mesh.face_count());
  double area = 0, area0 = 0;
  for (std::size_t f = 0; f < tri.triangles.size(); ++f) {
    area += area_from_lengths(tri.lengths[f][0], tri.lengths[f][1], tri.lengths[f][2]);
    const Triangle& t = mesh.triangles[f];
    area0 += 0.5 * norm(cross(mesh.positions[t[1]] - mesh.positions[t[0]],
                              mesh.positions[t[2]] - mesh.positions[t[0]]));
  }
  EXPECT_NEAR(area, area0, 1e-12 * area0);
  // Flat: the flipped edges are straight segments between the vertices, so their lengths are
  // the Euclidean ones.
  for (std::size_t f = 0; f < tri.triangles.size(); ++f)
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR(tri.lengths[f][k],
                  norm(mesh.positions[tri.triangles[f][(k + 1) % 3]] - mesh.positions[tri.triangles[f][k]]),
                  1e-12);
  // Every cotan weight is now non-negative.
  const CotanOperators ops = assemble_cotan_operators(tri);
  for (int j = 0; j < ops.stiffness.outerSize(); ++j)
    for (Eigen::SparseMatrix<double>::InnerIterator it(ops.stiffness, j); it; ++it)
      if (it.row() != it.col()) {
        EXPECT_LE(it.value(), 1e-9);
      }
}

TEST(IntrinsicDelaunay, DelaunayMeshNeedsNoFlip) {
  const Mesh mesh = make_sphere(3);  // subdivided icosahedron: acute triangles
  IntrinsicDelaunayReport report;
  (void)intrinsic_delaunay(mesh, compute_topology(mesh), {}, &report);
  EXPECT_EQ(report.flips, 0u);
  EXPECT_EQ(report.flippable_edges, compute_topology(mesh).edges.size());
}

}  // namespace
}  // namespace reebshape
