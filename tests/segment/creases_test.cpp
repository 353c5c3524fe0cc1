// Concave creases: the concavity measure against its closed form on a sphere (either winding),
// smooth convex shapes stay one patch, the generated bracket is cut into its three true parts.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "reebshape/eval/part_shapes.hpp"
#include "reebshape/mesh/generators.hpp"
#include "reebshape/segment/creases.hpp"
#include "reebshape/eval/seg_metrics.hpp"

namespace reebshape {
namespace {

// On a sphere of radius R both principal curvatures are 1/R and the ball of radius r cuts a cap of
// area pi r^2 exactly, so the concavity is -r/2R everywhere: -radius/2 (sqrt(area / 4 pi) = R).
// Outward is told by the volume, so winding the faces the other way changes nothing.
TEST(Creases, SphereConcavityIsMinusHalfTheRadiusRatioInEitherWinding) {
  Mesh mesh = make_sphere(4);
  for (Vec3& p : mesh.positions) p = p * 3.0;
  const ConcavityParams params{.radius = 0.1};
  const std::vector<double> c = face_concavity(mesh, compute_topology(mesh), params);
  const double mean = std::accumulate(c.begin(), c.end(), 0.0) / static_cast<double>(c.size());
  EXPECT_NEAR(mean, -0.05, 0.003);
  EXPECT_LT(*std::max_element(c.begin(), c.end()), -0.04);
  for (Triangle& t : mesh.triangles) std::swap(t[1], t[2]);
  const std::vector<double> flipped = face_concavity(mesh, compute_topology(mesh), params);
  for (std::size_t f = 0; f < c.size(); ++f) ASSERT_NEAR(flipped[f], c[f], 1e-12);
}

// A straight tube is flat along its axis: its most concave principal curvature is 0 (the mean
// curvature would be half the convex one around it).
TEST(Creases, ConvexTubeIsNotConcaveAlongItsAxis) {
  const Mesh mesh = make_capsule(0.5, 6.0, 96, 48);
  const std::vector<double> c = face_concavity(mesh, compute_topology(mesh), {});
  std::size_t middle = 0;
  for (std::size_t f = 0; f < mesh.face_count(); ++f) {
    const Triangle& t = mesh.triangles[f];
    const double z = (mesh.positions[t[0]].z + mesh.positions[t[1]].z + mesh.positions[t[2]].z) / 3;
    if (std::abs(z - 3.0) > 1.0) continue;  // the cylinder's middle, well away from the caps
    ++middle;
    EXPECT_NEAR(c[f], 0.0, 0.01) << "face " << f;
  }
  EXPECT_GT(middle, 100u);
}

TEST(Creases, SmoothShapesAreOnePatch) {
  for (const Mesh& mesh : {make_capsule(0.5, 3.0, 48, 24), make_torus(64, 32, 1.0, 0.4)}) {
    const CreasePatches p = crease_patches(mesh, compute_topology(mesh));
    EXPECT_EQ(p.patch_count, 1u);
  }
}

// A base plate, a block and a round boss meet at concave right-angled creases with no narrowing:
// the three patches are the three parts, up to the faces along the creases. The creases score
// close to the right angle's 1/2.
TEST(Creases, BracketIsCutIntoItsParts) {
  const PartShape shape = bracket_shape();
  const Mesh mesh = make_part_shape(shape, 0.025);
  const Topology topology = compute_topology(mesh);
  const CreasePatches p = crease_patches(mesh, topology);
  EXPECT_EQ(p.patch_count, 3u);
  const double peak = *std::max_element(p.concavity.begin(), p.concavity.end());
  EXPECT_GT(peak, 0.3);
  EXPECT_LT(peak, 0.6);
  std::vector<std::int32_t> labels(p.face_patch.begin(), p.face_patch.end());
  const SegmentationScores s = score_segmentation(mesh, topology, labels, part_labels(shape, mesh), {});
  EXPECT_LT(s.rand_index_error, 0.02);
}

}  // namespace
}  // namespace reebshape
