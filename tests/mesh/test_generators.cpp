// Every generator at several resolutions: the invariants it promises, checked through the
// topology, the analysis and brute force.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>

#include "mesh_test_util.hpp"
#include "reebshape/common/error.hpp"
#include "reebshape/mesh/analysis.hpp"
#include "reebshape/eval/part_shapes.hpp"
#include "reebshape/mesh/generators.hpp"
#include "reebshape/mesh/marching_tetrahedra.hpp"
#include "reebshape/mesh/repair.hpp"

namespace reebshape {
namespace {

using test::brute_euler;

constexpr double kPi = std::numbers::pi;

struct Expect {
  long long chi;
  std::optional<long long> genus;
  std::size_t loops;
  bool orientable;
  std::size_t components = 1;
  std::size_t nm_edges = 0, nm_vertices = 0;
};

MeshReport check(const Mesh& mesh, const Expect& x) {
  const Topology topo = compute_topology(mesh);
  test::check_invariants(mesh, topo);
  if (mesh.face_count() < 30000) test::check_against_brute_force(mesh, topo);
  const MeshReport r = analyze_mesh(mesh, topo);
  EXPECT_EQ(r.euler_characteristic, x.chi);
  EXPECT_EQ(brute_euler(mesh), x.chi);
  EXPECT_EQ(r.genus, x.genus);
  EXPECT_EQ(r.boundary_loops, x.loops);
  EXPECT_EQ(r.orientable, x.orientable);
  EXPECT_EQ(r.components, x.components);
  EXPECT_EQ(r.non_manifold_edges, x.nm_edges);
  EXPECT_EQ(r.non_manifold_vertices, x.nm_vertices);
  EXPECT_EQ(r.degenerate_faces, 0u);
  EXPECT_EQ(r.duplicate_faces, 0u);
  EXPECT_EQ(r.unreferenced_vertices, 0u);
  EXPECT_EQ(r.faces, mesh.face_count());
  EXPECT_EQ(r.vertices, mesh.vertex_count());
  EXPECT_EQ(mesh.polygon_count, mesh.face_count());
  EXPECT_TRUE(mesh.triangle_polygon.empty());
  if (x.orientable && x.nm_edges == 0) {
    EXPECT_TRUE(test::consistently_oriented(mesh, topo));
  }
  return r;
}

TEST(Generators, SphereCountsAndShape) {
  for (int s : {0, 1, 2, 3, 5}) {
    SCOPED_TRACE(s);
    const Mesh m = make_sphere(s);
    const std::size_t p = std::size_t{1} << (2 * s);  // 4^s
    EXPECT_EQ(m.face_count(), 20 * p);
    EXPECT_EQ(m.vertex_count(), 10 * p + 2);
    const MeshReport r = check(m, {2, 0, 0, true});
    EXPECT_EQ(r.edges, 30 * p);
    EXPECT_EQ(r.boundary_edges, 0u);
    ASSERT_TRUE(r.volume.has_value());
    EXPECT_GT(test::raw_signed_volume(m), 0);  // outward
    for (const Vec3& v : m.positions) EXPECT_NEAR(norm(v), 1.0, 1e-12);
    RepairParams weld;  // shared vertices: nothing coincides
    weld.weld_epsilon = 1e-9;
    RepairReport rep;
    repair_mesh(m, weld, &rep);
    EXPECT_EQ(rep.welded_vertices, 0u);
    EXPECT_EQ(r.components_detail.size(), 1u);
    EXPECT_EQ(r.components_detail[0].genus, 0);
  }
}

TEST(Generators, SphereAreaAndVolumeConverge) {
  const Mesh m = make_sphere(6);
  const MeshReport r = analyze_mesh(m, compute_topology(m));
  EXPECT_NEAR(r.area, 4 * kPi, 4 * kPi * 1e-3);
  ASSERT_TRUE(r.volume.has_value());
  EXPECT_NEAR(*r.volume, 4 * kPi / 3, 4 * kPi / 3 * 2e-3);
  EXPECT_NEAR(test::raw_signed_volume(m), *r.volume, 1e-9);
  EXPECT_LT(r.area, 4 * kPi);  // inscribed
  EXPECT_NEAR(r.bbox_max.x, 1.0, 1e-12);
  EXPECT_NEAR(r.bbox_min.z, -1.0, 1e-12);
}

TEST(Generators, Torus) {
  for (auto [n, m] : {std::pair{3, 3}, {8, 4}, {24, 12}}) {
    SCOPED_TRACE(n);
    const Mesh t = make_torus(n, m);
    EXPECT_EQ(t.face_count(), 2u * n * m);
    const MeshReport r = check(t, {0, 1, 0, true});
    EXPECT_TRUE(r.volume.has_value());
    EXPECT_GT(test::raw_signed_volume(t), 0);
  }
  const double R = 2.0, rr = 0.5;
  const Mesh t = make_torus(400, 160, R, rr);
  const MeshReport r = analyze_mesh(t, compute_topology(t));
  EXPECT_NEAR(r.area, 4 * kPi * kPi * R * rr, 4 * kPi * kPi * R * rr * 1e-3);
  ASSERT_TRUE(r.volume.has_value());
  EXPECT_NEAR(*r.volume, 2 * kPi * kPi * R * rr * rr, 2 * kPi * kPi * R * rr * rr * 1e-3);
  EXPECT_EQ(r.genus, 1);
}

TEST(Generators, GenusSurface) {
  for (int g = 0; g <= 6; ++g)
    for (int res : {1, 2, 3}) {
      SCOPED_TRACE(testing::Message() << "g=" << g << " res=" << res);
      const Mesh m = make_genus_surface(g, res);
      EXPECT_EQ(m.face_count(), static_cast<std::size_t>((36 * g + 28) * res * res));
      const MeshReport r = check(m, {2 - 2 * g, g, 0, true});
      EXPECT_NEAR(r.area, 18.0 * g + 14.0, 1e-9);
      ASSERT_TRUE(r.volume.has_value());
      EXPECT_NEAR(*r.volume, 5.0 * g + 3.0, 1e-9);
      EXPECT_NEAR(test::raw_signed_volume(m), 5.0 * g + 3.0, 1e-9);  // outward
    }
  // A bigger one: still exact.
  const Mesh big = make_genus_surface(5, 20);
  check(big, {-8, 5, 0, true});
}

TEST(Generators, Cylinder) {
  for (auto [n, m] : {std::pair{3, 1}, {16, 4}, {64, 30}}) {
    SCOPED_TRACE(n);
    const Mesh c = make_cylinder(n, m);
    const MeshReport r = check(c, {0, 0, 2, true});
    EXPECT_EQ(r.boundary_edges, 2u * n);
    EXPECT_FALSE(r.volume.has_value());
    const Topology topo = compute_topology(c);
    for (const auto& loop : topo.boundary_loops) EXPECT_EQ(loop.size(), static_cast<std::size_t>(n));
    EXPECT_EQ(r.components_detail[0].boundary_loops, 2u);
    for (const auto& t : c.triangles) {  // outward: the normal points away from the axis
      const Vec3 a = c.positions[t[0]], b = c.positions[t[1]], d = c.positions[t[2]];
      const Vec3 centre = (a + b + d) / 3.0;
      EXPECT_GT(dot(cross(b - a, d - a), Vec3{centre.x, centre.y, 0}), 0);
    }
  }
}

TEST(Generators, Disk) {
  for (auto [rings, sectors] : {std::pair{1, 3}, {3, 12}, {40, 90}}) {
    SCOPED_TRACE(rings);
    const Mesh d = make_disk(rings, sectors);
    const MeshReport r = check(d, {1, 0, 1, true});
    const Topology topo = compute_topology(d);
    ASSERT_EQ(topo.boundary_loops.size(), 1u);
    EXPECT_EQ(topo.boundary_loops[0].size(), static_cast<std::size_t>(sectors));
    EXPECT_TRUE(topo.boundary_loop_closed[0]);
    EXPECT_NEAR(r.area, sectors / 2.0 * std::sin(2 * kPi / sectors), 1e-9);
    for (const auto& t : d.triangles) {  // faces +z
      const Vec3 nrm = cross(d.positions[t[1]] - d.positions[t[0]], d.positions[t[2]] - d.positions[t[0]]);
      EXPECT_GT(nrm.z, 0);
    }
  }
}

TEST(Generators, Mobius) {
  for (auto [n, m] : {std::pair{3, 1}, {5, 2}, {40, 6}, {200, 10}}) {
    SCOPED_TRACE(n);
    const Mesh mb = make_mobius(n, m);
    const MeshReport r = check(mb, {0, std::nullopt, 1, false});
    EXPECT_FALSE(r.components_detail[0].orientable);
    EXPECT_FALSE(r.volume.has_value());
    const Topology topo = compute_topology(mb);
    ASSERT_EQ(topo.boundary_loops.size(), 1u);
    EXPECT_EQ(topo.boundary_loops[0].size(), 2u * n);
  }
}

TEST(Generators, Bowtie) {
  const Mesh b = make_bowtie();
  const MeshReport r = check(b, {1, 0, 1, true, 1, 0, 1});
  EXPECT_EQ(r.examples_non_manifold_vertices, std::vector<std::uint32_t>{0});
  const Topology topo = compute_topology(b);
  ASSERT_EQ(topo.boundary_loops.size(), 1u);
  EXPECT_EQ(topo.boundary_loops[0], (std::vector<std::uint32_t>{0, 1, 2, 3, 0, 4, 5, 6}));
}

TEST(Generators, NonManifoldEdge) {
  const Mesh m = make_nonmanifold_edge();
  const Topology topo = compute_topology(m);
  test::check_invariants(m, topo);
  const MeshReport r = analyze_mesh(m, topo);
  EXPECT_EQ(r.non_manifold_edges, 1u);
  EXPECT_EQ(r.examples_non_manifold_edge_vertices, (std::vector<std::array<std::uint32_t, 2>>{{0, 1}}));
  EXPECT_EQ(r.non_manifold_vertices, 2u);
  EXPECT_EQ(r.euler_characteristic, 5 - 7 + 3);
  EXPECT_FALSE(r.genus.has_value());
  EXPECT_FALSE(r.components_detail[0].edge_manifold);
  EXPECT_EQ(r.boundary_edges, 6u);
  // Vertices 0 and 1 have three boundary edges each: one open chain and one closed loop.
  ASSERT_EQ(topo.boundary_loops.size(), 2u);
  EXPECT_FALSE(topo.boundary_loop_closed[0]);
  EXPECT_TRUE(topo.boundary_loop_closed[1]);
  // Orientation does not cross the non-manifold edge, so the three fins are "orientable".
  EXPECT_TRUE(r.orientable);
}

TEST(Generators, MergeAndTranslate) {
  const Mesh a = make_sphere(1), b = make_torus(12, 6), c = make_genus_surface(2, 1);
  const Mesh m = merge_meshes({a, translated(b, {5, 0, 0}), translated(c, {0, 8, 0})});
  EXPECT_EQ(m.face_count(), a.face_count() + b.face_count() + c.face_count());
  EXPECT_EQ(m.polygon_count, m.face_count());
  EXPECT_TRUE(m.triangle_polygon.empty());
  const Topology topo = compute_topology(m);
  test::check_invariants(m, topo);
  const MeshReport r = analyze_mesh(m, topo);
  EXPECT_EQ(r.components, 3u);
  EXPECT_EQ(r.euler_characteristic, 2 + 0 - 2);
  EXPECT_FALSE(r.genus.has_value());  // several components
  ASSERT_EQ(r.components_detail.size(), 3u);
  EXPECT_EQ(r.components_detail[0].genus, 0);
  EXPECT_EQ(r.components_detail[1].genus, 1);
  EXPECT_EQ(r.components_detail[2].genus, 2);
  EXPECT_EQ(r.components_detail[2].faces, c.face_count());
  EXPECT_EQ(r.components_detail[1].vertices, b.vertex_count());
  EXPECT_NEAR(r.components_detail[2].area, 18 * 2 + 14, 1e-9);
  ASSERT_TRUE(r.volume.has_value());
  EXPECT_NEAR(*r.volume, test::raw_signed_volume(a) + test::raw_signed_volume(b) + 13.0, 1e-9);
  EXPECT_NEAR(r.bbox_max.x, 5 + 1 + 0.35, 1e-9);
  EXPECT_EQ(topo.face_component[0], 0u);
  EXPECT_EQ(topo.face_component[a.face_count()], 1u);
}

TEST(Generators, MergeCarriesPolygonMaps) {
  Mesh quad;
  quad.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  const std::uint32_t ids[4] = {0, 1, 2, 3};
  add_polygon(quad, ids, 4);
  const Mesh s = make_sphere(0);
  const Mesh m = merge_meshes({s, quad, quad});
  ASSERT_EQ(m.triangle_polygon.size(), m.face_count());
  EXPECT_EQ(m.polygon_count, 20u + 1 + 1);
  EXPECT_EQ(m.polygon_of(19), 19u);
  EXPECT_EQ(m.polygon_of(20), 20u);
  EXPECT_EQ(m.polygon_of(21), 20u);
  EXPECT_EQ(m.polygon_of(22), 21u);
  EXPECT_EQ(m.polygon_of(23), 21u);
}

TEST(Generators, RejectBadParameters) {
  EXPECT_THROW(make_sphere(-1), Error);
  EXPECT_THROW(make_torus(2, 5), Error);
  EXPECT_THROW(make_cylinder(2, 1), Error);
  EXPECT_THROW(make_disk(0, 5), Error);
  EXPECT_THROW(make_mobius(2, 1), Error);
  EXPECT_THROW(make_genus_surface(-1, 1), Error);
  EXPECT_THROW(make_genus_surface(1, 0), Error);
}

// ---- Shapes of known geometry for neck detection ----

// pi * integral of r(z)^2 over [0, length] (composite Simpson; fine enough for sqrt ends).
double revolution_volume(const std::function<double(double)>& r, double length) {
  const int n = 200000;
  const double h = length / n;
  double sum = 0;
  for (int i = 0; i <= n; ++i) {
    const double w = (i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2);
    const double ri = (i == 0 || i == n) ? 0.0 : r(i * h);
    sum += w * ri * ri;
  }
  return kPi * sum * h / 3;
}

// A closed, outward, genus-0 surface of revolution with the promised counts and volume.
void check_revolution(const Mesh& m, const std::function<double(double)>& r, double length, int rings,
                      int sectors) {
  EXPECT_EQ(m.vertex_count(), static_cast<std::size_t>(rings) * sectors + 2);
  EXPECT_EQ(m.face_count(), 2u * rings * sectors);
  const MeshReport rep = check(m, {2, 0, 0, true});
  EXPECT_EQ(rep.boundary_edges, 0u);
  const double v = revolution_volume(r, length), signed_volume = test::raw_signed_volume(m);
  EXPECT_GT(signed_volume, 0);  // outward
  EXPECT_NEAR(signed_volume, v, 0.01 * v);
  ASSERT_TRUE(rep.volume.has_value());
  EXPECT_NEAR(*rep.volume, signed_volume, 1e-9 * v);
  EXPECT_NEAR(rep.bbox_min.z, 0, 1e-12);
  EXPECT_NEAR(rep.bbox_max.z, length, 1e-12);
  for (const Vec3& p : m.positions) {  // every vertex on the profile
    if (p.z <= 0 || p.z >= length) continue;
    EXPECT_NEAR(std::hypot(p.x, p.y), r(p.z), 1e-9);
  }
}

// Largest gap in z between consecutive rings, and the ring of minimum radius within [z0, z1].
struct Rings {
  double max_gap = 0;
  double min_radius = 1e300, min_radius_z = 0;
};
Rings rings_of(const Mesh& m, int rings, int sectors, double z0, double z1) {
  Rings out;
  double prev = 0;
  for (int k = 0; k < rings; ++k) {
    const Vec3 p = m.positions[1 + static_cast<std::size_t>(k) * sectors];
    out.max_gap = std::max(out.max_gap, p.z - prev);
    prev = p.z;
    const double r = std::hypot(p.x, p.y);
    if (p.z >= z0 && p.z <= z1 && r < out.min_radius) {
      out.min_radius = r;
      out.min_radius_z = p.z;
    }
  }
  return out;
}

TEST(Generators, RevolutionSphereProfile) {
  // r = sqrt(z (2 - z)): the unit sphere centred at z = 1.
  const auto r = [](double z) { return std::sqrt(z * (2 - z)); };
  for (auto [rings, sectors] : {std::pair{1, 3}, {5, 8}, {40, 24}, {200, 128}}) {
    SCOPED_TRACE(rings);
    const Mesh m = make_revolution(r, 2.0, rings, sectors);
    if (rings >= 200) {
      check_revolution(m, r, 2.0, rings, sectors);
    } else {
      check(m, {2, 0, 0, true});
      EXPECT_GT(test::raw_signed_volume(m), 0);
    }
  }
  // Even in arc length: on a sphere, even in polar angle, so the rings' z = 1 - cos(angle).
  const Mesh m = make_revolution(r, 2.0, 9, 6);
  for (int k = 1; k <= 9; ++k) EXPECT_NEAR(m.positions[1 + (k - 1) * 6].z, 1 - std::cos(kPi * k / 10), 1e-5);
}

TEST(Generators, Capsule) {
  const double R = 0.5, L = 3.0;
  const Mesh m = make_capsule(R, L, 200, 128);
  check_revolution(m, capsule_profile(R, L), L, 200, 128);
  EXPECT_NEAR(revolution_volume(capsule_profile(R, L), L),
              kPi * R * R * (L - 2 * R) + 4 * kPi * R * R * R / 3, 1e-6);
  // Caps as finely sampled as the side: ring gaps in z never exceed the arc-length step.
  const double arc = (L - 2 * R) + kPi * R;
  EXPECT_LE(rings_of(m, 200, 128, 0, L).max_gap, arc / 201 * 1.001);
  check(make_capsule(1.0, 2.0, 30, 16), {2, 0, 0, true});  // length == 2 radius: a sphere
}

TEST(Generators, NeckedCapsule) {
  const double R = 0.5, L = 4.0, depth = 0.4, width = 0.3;
  for (const double neck_z : {2.0, 1.3, 2.9}) {
    SCOPED_TRACE(neck_z);
    const auto profile = necked_capsule_profile(R, L, neck_z, depth, width);
    const Mesh m = make_necked_capsule(R, L, neck_z, depth, width, 200, 128);
    check_revolution(m, profile, L, 200, 128);
    // The thinnest ring away from the caps is at the neck, as thin as it should be.
    const Rings rings = rings_of(m, 200, 128, R, L - R);
    EXPECT_NEAR(rings.min_radius_z, neck_z, rings.max_gap);
    EXPECT_NEAR(rings.min_radius, R * (1 - depth), 1e-3);
    EXPECT_LT(rings.min_radius, 0.7 * R);
  }
}

TEST(Generators, Cone) {
  const double R = 0.6, L = 3.0;
  const auto profile = cone_profile(R, L);
  check_revolution(make_cone(R, L, 200, 128), profile, L, 200, 128);
  // The closed form: a spherical segment of height h = R (1 + sin a) and a cone on its top disk.
  const double sin_a = R / (L - R), h = R * (1 + sin_a), rt = R * std::sqrt(1 - sin_a * sin_a);
  const double v = kPi * h * h * (3 * R - h) / 3 + kPi * rt * rt * (L - h) / 3;
  EXPECT_NEAR(revolution_volume(profile, L), v, 1e-6);
  EXPECT_NEAR(profile(h), rt, 1e-12);                        // continuous at the tangency
  EXPECT_NEAR(profile(R), R, 1e-12);                         // widest at the ball's centre
  EXPECT_NEAR(profile(L - 0.3), 0.3 * rt / (L - h), 1e-12);  // straight to the apex
  check(make_cone(R, L, 3, 5), {2, 0, 0, true});
}

TEST(Generators, RevolutionRejectsBadParameters) {
  const auto r = [](double z) { return std::sqrt(z * (2 - z)); };
  EXPECT_THROW(make_revolution(r, 2.0, 0, 8), Error);
  EXPECT_THROW(make_revolution(r, 2.0, 4, 2), Error);
  EXPECT_THROW(make_revolution(r, 0.0, 4, 8), Error);
  EXPECT_THROW(make_revolution([](double z) { return z < 1 ? 1.0 : 0.0; }, 2.0, 10, 8), Error);
  EXPECT_THROW(make_revolution([](double) { return std::nan(""); }, 2.0, 10, 8), Error);
  EXPECT_THROW(make_capsule(1.0, 1.5, 10, 8), Error);
  EXPECT_THROW(make_capsule(0.0, 1.5, 10, 8), Error);
  EXPECT_THROW(make_necked_capsule(0.5, 3, 1.5, 1.0, 0.2, 10, 8), Error);
  EXPECT_THROW(make_necked_capsule(0.5, 3, 1.5, 0.5, 0.0, 10, 8), Error);
  EXPECT_THROW(make_cone(1.0, 2.0, 10, 8), Error);
  EXPECT_THROW(make_implicit_surface([](Vec3 p) { return norm(p) - 1; }, {-2, -2, -2}, {2, 2, 2}, 0), Error);
  EXPECT_THROW(make_implicit_surface([](Vec3 p) { return norm(p) - 1; }, {2, -2, -2}, {-2, 2, 2}, 0.1),
               Error);
  EXPECT_THROW(make_implicit_surface([](Vec3) { return std::nan(""); }, {-2, -2, -2}, {2, 2, 2}, 0.5), Error);
  EXPECT_THROW(make_capsule_hand(0), Error);
}

TEST(Generators, ImplicitSphere) {
  const double r = 1.0;
  const auto sphere = [r](Vec3 p) { return norm(p) - r; };
  for (const double cell : {0.5, 0.21, 0.1}) {  // coarse grids too: still closed and manifold
    SCOPED_TRACE(cell);
    const Mesh m = make_implicit_surface(sphere, {-1.3, -1.3, -1.3}, {1.3, 1.3, 1.3}, cell);
    check(m, {2, 0, 0, true});
    EXPECT_GT(test::raw_signed_volume(m), 0);
  }
  const Mesh m = make_implicit_surface(sphere, {-1.2, -1.2, -1.2}, {1.2, 1.2, 1.2}, 0.025);
  const MeshReport rep = check(m, {2, 0, 0, true});
  EXPECT_NEAR(rep.area, 4 * kPi * r * r, 0.02 * 4 * kPi * r * r);
  ASSERT_TRUE(rep.volume.has_value());
  EXPECT_NEAR(test::raw_signed_volume(m), 4 * kPi / 3, 0.01 * 4 * kPi / 3);  // outward
  for (const Vec3& p : m.positions) EXPECT_NEAR(norm(p), r, 0.01);
  // Outward face by face: normals point away from the centre.
  for (const auto& t : m.triangles) {
    const Vec3 a = m.positions[t[0]], b = m.positions[t[1]], c = m.positions[t[2]];
    EXPECT_GT(dot(cross(b - a, c - a), a + b + c), 0);
  }
  // Exact zeros at grid points (r a multiple of the cell) still give a proper closed surface.
  const Mesh z = make_implicit_surface([](Vec3 p) { return norm(p) - 0.5; }, {-1, -1, -1}, {1, 1, 1}, 0.125);
  check(z, {2, 0, 0, true});
}

TEST(Generators, ImplicitTorusAndClipping) {
  const double R = 1.0, rr = 0.35;
  const auto torus = [R, rr](Vec3 p) { return std::hypot(std::hypot(p.x, p.y) - R, p.z) - rr; };
  for (const double cell : {0.1, 0.04}) {
    SCOPED_TRACE(cell);
    const Mesh m = make_implicit_surface(torus, {-1.5, -1.5, -0.5}, {1.5, 1.5, 0.5}, cell);
    const MeshReport rep = check(m, {0, 1, 0, true});
    EXPECT_GT(test::raw_signed_volume(m), 0);
    if (cell < 0.05) {
      EXPECT_NEAR(rep.area, 4 * kPi * kPi * R * rr, 0.02 * 4 * kPi * kPi * R * rr);
    }
  }
  // A box smaller than the set: clipped, still closed (the box's faces count as outside).
  const Mesh clipped =
      make_implicit_surface([](Vec3 p) { return norm(p) - 1; }, {-0.5, -0.5, -0.5}, {0.5, 0.5, 0.5}, 0.1);
  check(clipped, {2, 0, 0, true});
}

// Distance from p to triangle abc (Ericson, Real-Time Collision Detection, 5.1.5).
double point_triangle_distance(Vec3 p, Vec3 a, Vec3 b, Vec3 c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return norm(p - a);
  const Vec3 bp = p - b;
  const double d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return norm(p - b);
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return norm(p - (a + d1 / (d1 - d3) * ab));
  const Vec3 cp = p - c;
  const double d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return norm(p - c);
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return norm(p - (a + d2 / (d2 - d6) * ac));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0)
    return norm(p - (b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b)));
  const double denom = 1 / (va + vb + vc);
  return norm(p - (a + ab * (vb * denom) + ac * (vc * denom)));
}

// The local radius of the solid at an interior point: its distance to the surface.
double distance_to_mesh(const Mesh& m, Vec3 p) {
  double best = 1e300;
  for (const auto& t : m.triangles)
    best =
        std::min(best, point_triangle_distance(p, m.positions[t[0]], m.positions[t[1]], m.positions[t[2]]));
  return best;
}

TEST(Generators, CapsuleHand) {
  const Mesh m = make_capsule_hand(0.035);  // ~46k faces
  EXPECT_GT(m.face_count(), 20000u);
  EXPECT_LT(m.face_count(), 60000u);
  const MeshReport rep = check(m, {2, 0, 0, true});
  EXPECT_GT(test::raw_signed_volume(m), 0);
  const std::vector<Vec3> necks = capsule_hand_necks();
  ASSERT_EQ(necks.size(), 10u);
  for (std::size_t d = 0; d < 5; ++d) {
    SCOPED_TRACE(d);
    const Vec3 j0 = necks[2 * d], j1 = necks[2 * d + 1], along = normalized(j1 - j0);
    for (const Vec3 j : {j0, j1}) {
      EXPECT_NEAR(winding_number(m, j), 1.0, 1e-6);  // inside
      EXPECT_LT(capsule_hand_sdf(j), 0);
      for (int a = 0; a < 3; ++a) {  // inside the mesh's box, well off the palm
        EXPECT_GT(j[a], rep.bbox_min[a]);
        EXPECT_LT(j[a], rep.bbox_max[a]);
      }
    }
    // Thinner at each joint than a bit further along the digit (mid-phalanx, or near the tip).
    const double r0 = distance_to_mesh(m, j0), r1 = distance_to_mesh(m, j1);
    const double mid = distance_to_mesh(m, 0.5 * (j0 + j1)), tip = distance_to_mesh(m, j1 + 0.1 * along);
    EXPECT_NEAR(r0, 0.09, 0.01);
    EXPECT_NEAR(r1, 0.09, 0.01);
    EXPECT_LT(r0, 0.9 * mid);
    EXPECT_LT(r1, 0.9 * mid);
    EXPECT_LT(r1, 0.9 * tip);
  }
  EXPECT_LT(winding_number(m, {0, 0, 0.5}), 1e-6);  // above the palm: outside
  EXPECT_NEAR(winding_number(m, {0, 0, 0}), 1.0, 1e-6);
}

TEST(Generators, CapsuleHandFingerBasesOnThePalm) {
  const std::vector<Vec3> bases = capsule_hand_finger_bases(), necks = capsule_hand_necks();
  ASSERT_EQ(bases.size(), 5u);
  for (std::size_t d = 0; d < 5; ++d) {
    SCOPED_TRACE(d);
    // On the digit's axis, before its first joint, and inside the hand (the digit covers it).
    const Vec3 along = normalized(necks[2 * d + 1] - necks[2 * d]);
    EXPECT_LT(norm(cross(necks[2 * d] - bases[d], along)), 1e-9);
    EXPECT_GT(dot(necks[2 * d] - bases[d], along), 0.1);
    EXPECT_LT(capsule_hand_sdf(bases[d]), -0.1);
  }
  EXPECT_NEAR(bases[2].y, 0.4 + 0.15, 1e-9);  // the middle finger: the palm's edge + its rounding
}

TEST(Generators, FourLegged) {
  const Mesh m = make_four_legged(0.035);
  EXPECT_GT(m.face_count(), 40000u);
  EXPECT_LT(m.face_count(), 80000u);
  const MeshReport rep = check(m, {2, 0, 0, true});
  EXPECT_GT(test::raw_signed_volume(m), 0);
  // The documented extent, to a cell.
  const Vec3 lo{-1.65, -0.48, -1.33}, hi{1.56, 0.48, 0.84};
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(rep.bbox_min[a], lo[a], 0.035) << a;
    EXPECT_NEAR(rep.bbox_max[a], hi[a], 0.035) << a;
  }
  const FourLeggedTruth t = four_legged_truth();
  ASSERT_EQ(t.leg_bases.size(), 4u);
  ASSERT_EQ(t.knees.size(), 4u);
  ASSERT_EQ(t.feet.size(), 4u);
  EXPECT_EQ(t.articulation_count(), 11u);
  EXPECT_LT(t.leg_radius, 0.5 * 0.38);  // clearly thinner than the body
  EXPECT_LT(t.tail_radius, 0.5 * t.leg_radius);
  for (std::size_t leg = 0; leg < 4; ++leg) {
    SCOPED_TRACE(leg);
    const Vec3 base = t.leg_bases[leg], knee = t.knees[leg], foot = t.feet[leg];
    EXPECT_LT(base.z, -0.15);  // under the body, at its corners
    EXPECT_GT(std::abs(base.x), 0.5);
    EXPECT_GT(std::abs(base.y), 0.2);
    const Vec3 along = normalized(foot - base);
    EXPECT_LT(norm(cross(knee - base, along)), 1e-9);  // one axis
    EXPECT_GT(dot(knee - base, along), 0.4);
    EXPECT_GT(dot(foot - knee, along), 0.4);
    for (const Vec3 p : {base, knee, foot}) EXPECT_NEAR(winding_number(m, p), 1.0, 1e-6);
    // The knee is a neck of radius 0.09: thinner than mid-thigh and mid-shin.
    const double r = distance_to_mesh(m, knee);
    EXPECT_NEAR(r, t.knee_radius, 0.01);
    EXPECT_LT(r, 0.85 * distance_to_mesh(m, 0.5 * (base + knee)));
    EXPECT_LT(r, 0.85 * distance_to_mesh(m, 0.5 * (knee + foot)));
    EXPECT_NEAR(distance_to_mesh(m, 0.5 * (knee + foot)), t.leg_radius, 0.01);
  }
  for (const Vec3 p : {t.neck_base, t.head_base, t.tail_base, t.tail_tip})
    EXPECT_NEAR(winding_number(m, p), 1.0, 1e-6);
  EXPECT_NEAR(distance_to_mesh(m, 0.5 * (t.tail_base + t.tail_tip)), t.tail_radius, 0.01);
  EXPECT_NEAR(distance_to_mesh(m, 0.5 * (t.neck_base + t.head_base)), t.neck_radius, 0.01);
  EXPECT_NEAR(norm(t.head_tip - Vec3{1.56, 0, 0.66}), 0, 0.01);
  EXPECT_LT(winding_number(m, {0, 0, 0.5}), 1e-6);   // above the back: outside
  EXPECT_LT(winding_number(m, {0, 0, -0.7}), 1e-6);  // between the legs
  EXPECT_NEAR(winding_number(m, {0, 0, 0}), 1.0, 1e-6);
  EXPECT_THROW(make_four_legged(0), Error);
}

TEST(Generators, CapsuleHandFine) {
  const Mesh m = make_capsule_hand(0.02);  // ~142k faces, a few tenths of a second
  check(m, {2, 0, 0, true});
  EXPECT_GT(test::raw_signed_volume(m), 0);
}

}  // namespace
}  // namespace reebshape
