// Shape signatures and their matching on generated shapes with known parts: what the charts are on
// closed manifolds, invariants of the signature, properties of the distances, invariance to a
// rotation, a scale, a remeshing and noise.
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "reebshape/eval/part_shapes.hpp"
#include "reebshape/eval/shape_variants.hpp"
#include "reebshape/mesh/generators.hpp"
#include "reebshape/mesh/submesh.hpp"
#include "reebshape/mesh/topology.hpp"
#include "reebshape/retrieval/matching.hpp"

namespace reebshape {
namespace {

struct Named {
  std::string name;
  Mesh mesh;
};

const std::vector<Named>& shapes() {
  static const std::vector<Named> s = [] {
    std::vector<Named> v;
    v.push_back({"chair", make_part_shape(chair_shape(), 0.03)});
    v.push_back({"cup", make_part_shape(cup_shape(), 0.03)});
    v.push_back({"octopus", make_part_shape(octopus_shape(), 0.05)});
    v.push_back({"bracket", make_part_shape(bracket_shape(), 0.03)});
    v.push_back({"hand", make_capsule_hand(0.05)});
    v.push_back({"torus", make_torus(48, 24)});
    return v;
  }();
  return s;
}

const std::vector<ShapeSignature>& signatures() {
  static const std::vector<ShapeSignature> s = [] {
    std::vector<ShapeSignature> v;
    for (const Named& n : shapes()) v.push_back(compute_shape_signature(n.mesh));
    return v;
  }();
  return s;
}

constexpr MatchMethod kMethods[] = {MatchMethod::reeb_pattern, MatchMethod::hungarian, MatchMethod::hba, MatchMethod::d2};

TEST(Signature, ChartsOfClosedManifoldsAreDisksAndAnnuli) {
  for (std::size_t s = 0; s < shapes().size(); ++s) {
    const ShapeSignature& sig = signatures()[s];
    SCOPED_TRACE(shapes()[s].name);
    ASSERT_FALSE(sig.charts.empty());
    double area = 0;
    for (const ChartSignature& c : sig.charts) {
      // The charts of an arc between two extrema (a closed surface with two feature points) would
      // be spheres; none of these shapes has one.
      EXPECT_NE(c.kind, ChartKind::other) << "arc " << c.arc;
      EXPECT_EQ(c.distortion.size(), SignatureParams{}.distortion_bins);
      for (float d : c.distortion) EXPECT_TRUE(std::isfinite(d));
      EXPECT_GE(c.f_upper, c.f_lower);
      EXPECT_GE(c.f_lower, 0.0);
      EXPECT_LE(c.f_upper, 1.0);
      area += c.area_ratio;
    }
    EXPECT_NEAR(area, 1.0, 1e-6);  // the charts tile the surface
    // Loops of the graph: the genus (cup and torus 1, the rest 0).
    const Topology topology = compute_topology(shapes()[s].mesh);
    const std::size_t genus = (2 - static_cast<int>(shapes()[s].mesh.vertex_count()) +
                               static_cast<int>(topology.edges.size()) - static_cast<int>(shapes()[s].mesh.face_count())) / 2;
    EXPECT_EQ(sig.genus_loops, genus);
    // Disks: one per leaf; annuli between saddles. The D2 histogram is a distribution.
    EXPECT_NEAR(std::accumulate(sig.d2.begin(), sig.d2.end(), 0.0), 1.0, 1e-5);
  }
}

TEST(Signature, IsDeterministic) {
  const ShapeSignature again = compute_shape_signature(shapes()[4].mesh);
  const ShapeSignature& first = signatures()[4];
  ASSERT_EQ(again.charts.size(), first.charts.size());
  for (std::size_t c = 0; c < first.charts.size(); ++c) EXPECT_EQ(again.charts[c].distortion, first.charts[c].distortion);
  EXPECT_EQ(again.d2, first.d2);
}

TEST(Matching, DistancesAreZeroOnItselfAndSymmetric) {
  for (MatchMethod m : kMethods) {
    for (std::size_t a = 0; a < signatures().size(); ++a) {
      EXPECT_NEAR(shape_distance(signatures()[a], signatures()[a], {.method = m}), 0.0, 1e-12) << match_method_name(m);
      for (std::size_t b = a + 1; b < signatures().size(); ++b) {
        const double ab = shape_distance(signatures()[a], signatures()[b], {.method = m});
        const double ba = shape_distance(signatures()[b], signatures()[a], {.method = m});
        EXPECT_NEAR(ab, ba, 1e-9) << match_method_name(m) << " " << a << " " << b;
        EXPECT_GT(ab, 0.0);
        EXPECT_LE(ab, 2.0);
      }
    }
  }
}

TEST(Matching, PairsNameChartsOnceAndMatchShapeDistance) {
  const ShapeMatch m = match_shapes(signatures()[0], signatures()[2]);
  EXPECT_NEAR(m.distance, shape_distance(signatures()[0], signatures()[2]), 1e-12);
  std::vector<bool> q(signatures()[0].charts.size()), t(signatures()[2].charts.size());
  for (const ChartPair& p : m.pairs) {
    ASSERT_LT(p.query_chart, q.size());
    ASSERT_LT(p.target_chart, t.size());
    EXPECT_FALSE(q[p.query_chart]);
    EXPECT_FALSE(t[p.target_chart]);
    q[p.query_chart] = t[p.target_chart] = true;
  }
  // Matching a shape with itself pairs every chart with itself.
  const ShapeMatch self = match_shapes(signatures()[4], signatures()[4]);
  EXPECT_EQ(self.pairs.size(), signatures()[4].charts.size());
  for (const ChartPair& p : self.pairs) EXPECT_EQ(p.query_chart, p.target_chart);
}

TEST(Matching, APartFindsTheShapeItComesFrom) {
  // The octopus cut down to its head and four of its eight tentacles (a mesh with four boundary
  // loops where the others were cut off): as a partial query it is nearest to the octopus.
  const Mesh& octopus = shapes()[2].mesh;
  const std::vector<std::int32_t> labels = part_labels(octopus_shape(), octopus);
  std::vector<std::uint32_t> faces;
  for (std::uint32_t f = 0; f < octopus.face_count(); ++f)
    if (labels[f] <= 4) faces.push_back(f);
  const ShapeSignature part = compute_shape_signature(extract_submesh(octopus, faces));
  for (MatchMethod m : {MatchMethod::reeb_pattern, MatchMethod::hungarian}) {
    std::vector<double> d;
    for (const ShapeSignature& s : signatures()) d.push_back(shape_distance(part, s, {.method = m, .partial = true}));
    for (std::size_t s = 0; s < d.size(); ++s) {
      if (s != 2) {
        EXPECT_LT(d[2], d[s]) << match_method_name(m) << ": octopus " << d[2] << ", " << shapes()[s].name;
      }
    }
  }
}

TEST(Matching, VariantsAreNearestToTheirOriginal) {
  // Rotated, scaled x5, remeshed (1-to-4) and with 0.5 % noise, each shape is nearer to itself
  // than to any other shape.
  for (std::size_t s = 0; s < shapes().size(); ++s) {
    const Mesh variant = make_shape_variant(shapes()[s].mesh, {.rotate = true, .scale = 5.0, .subdivisions = 1, .noise = 0.005},
                                            100 + s);
    const ShapeSignature sig = compute_shape_signature(variant);
    for (MatchMethod m : {MatchMethod::reeb_pattern, MatchMethod::hungarian}) {
      const double own = shape_distance(sig, signatures()[s], {.method = m});
      for (std::size_t o = 0; o < shapes().size(); ++o) {
        if (o != s) {
          EXPECT_LT(own, shape_distance(sig, signatures()[o], {.method = m}))
              << shapes()[s].name << " vs " << shapes()[o].name << " (" << match_method_name(m) << ")";
        }
      }
    }
  }
}

TEST(Matching, MethodNamesRoundTrip) {
  for (MatchMethod m : kMethods) EXPECT_EQ(parse_match_method(match_method_name(m)), m);
  EXPECT_FALSE(parse_match_method("mcs").has_value());
}

TEST(ShapeVariants, SubdivisionKeepsTheSurface) {
  const Mesh sphere = make_sphere(2);
  const Mesh fine = subdivide_midpoint(sphere);
  EXPECT_EQ(fine.face_count(), 4 * sphere.face_count());
  const Topology a = compute_topology(sphere), b = compute_topology(fine);
  EXPECT_EQ(static_cast<long>(sphere.vertex_count()) - static_cast<long>(a.edges.size()) + static_cast<long>(sphere.face_count()),
            static_cast<long>(fine.vertex_count()) - static_cast<long>(b.edges.size()) + static_cast<long>(fine.face_count()));
  EXPECT_TRUE(b.boundary_edges.empty());
}

}  // namespace
}  // namespace reebshape
