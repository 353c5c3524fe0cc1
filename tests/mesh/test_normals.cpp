// The library's one vertex-normal routine (mesh/normals.hpp): area weights, signs, what is left
// out, and unit normals of a sphere pointing outward.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "reebshape/common/error.hpp"
#include "reebshape/mesh/generators.hpp"
#include "reebshape/mesh/normals.hpp"

namespace reebshape {
namespace {

TEST(VertexNormals, SumsAreAreaWeightedAndSkipDegenerateFaces) {
  // Two triangles at vertex 0: one in the xy plane (area 2), one in the xz plane (area 0.5); a
  // face with a repeated id and a NaN face touch vertex 0 too and must not count.
  Mesh m;
  m.positions = {{0, 0, 0}, {2, 0, 0}, {0, 2, 0},
                 {1, 0, 0}, {0, 0, 1}, {std::numeric_limits<double>::quiet_NaN(), 0, 0}};
  m.triangles = {{0, 1, 2}, {0, 4, 3}, {0, 0, 1}, {0, 5, 2}};
  const std::vector<Vec3> s = vertex_normal_sums(m);
  ASSERT_EQ(s.size(), 6u);
  // (2,0,0) x (0,2,0) = (0,0,4); (0,0,1) x (1,0,0) = (0,1,0).
  EXPECT_EQ(s[0], (Vec3{0, 1, 4}));
  EXPECT_EQ(s[1], (Vec3{0, 0, 4}));
  EXPECT_EQ(s[3], (Vec3{0, 1, 0}));
  EXPECT_EQ(s[5], (Vec3{0, 0, 0}));
  // Per-face signs flip; a sliver tolerance drops the thin face.
  const std::vector<double> sign{1, -1, 1, 1};
  EXPECT_EQ(vertex_normal_sums(m, {.face_sign = sign})[0], (Vec3{0, -1, 4}));
  m.positions[4] = {0, 0, 1e-9};
  EXPECT_EQ(vertex_normal_sums(m, {.sliver = 1e-6})[0], (Vec3{0, 0, 4}));
  EXPECT_THROW(vertex_normal_sums(m, {.face_sign = std::vector<double>{1}}), Error);
}

TEST(VertexNormals, SphereNormalsPointOutward) {
  const Mesh sphere = make_sphere(3);
  const std::vector<Vec3> n = vertex_normals(sphere);
  for (std::size_t v = 0; v < n.size(); ++v) {
    EXPECT_NEAR(norm(n[v]), 1.0, 1e-12);
    EXPECT_GT(dot(n[v], normalized(sphere.positions[v])), 0.99) << v;
  }
}

}  // namespace
}  // namespace reebshape
