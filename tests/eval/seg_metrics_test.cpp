// The Princeton benchmark metrics (seg_metrics.hpp) against brute-force oracles over pairs of faces and
// per face, on random labelings of small generated meshes; known values; invariances; a hand-checked
// cut discrepancy.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <random>
#include <set>
#include <vector>

#include "reebshape/common/error.hpp"
#include "reebshape/mesh/generators.hpp"
#include "reebshape/mesh/topology.hpp"
#include "reebshape/eval/seg_metrics.hpp"

namespace {

using namespace reebshape;

double area_of(const Mesh& mesh, std::size_t f) {
  const Triangle& t = mesh.triangles[f];
  return 0.5 * norm(cross(mesh.positions[t[1]] - mesh.positions[t[0]],
                          mesh.positions[t[2]] - mesh.positions[t[0]]));
}

std::vector<double> weights_of(const Mesh& mesh, bool by_area) {
  std::vector<double> w(mesh.face_count(), 1.0);
  if (by_area)
    for (std::size_t f = 0; f < w.size(); ++f) w[f] = area_of(mesh, f);
  return w;
}

/// 1 - RI over all pairs of distinct faces, pair {f, g} weighing w_f w_g.
double oracle_rand_error(const std::vector<int32_t>& a, const std::vector<int32_t>& b,
                         const std::vector<double>& w) {
  double agree = 0, all = 0;
  for (std::size_t f = 0; f < a.size(); ++f)
    for (std::size_t g = f + 1; g < a.size(); ++g) {
      const double pw = w[f] * w[g];
      all += pw;
      if ((a[f] == a[g]) == (b[f] == b[g])) agree += pw;
    }
  return 1 - agree / all;
}

/// GCE and LCE face by face, each region's size the weight of its faces found by a scan.
void oracle_consistency(const std::vector<int32_t>& a, const std::vector<int32_t>& b,
                        const std::vector<double>& w, double& gce, double& lce) {
  double s12 = 0, s21 = 0, smin = 0, total = 0;
  for (std::size_t f = 0; f < a.size(); ++f) {
    double ra = 0, rb = 0, both = 0;
    for (std::size_t g = 0; g < a.size(); ++g) {
      if (a[g] == a[f]) ra += w[g];
      if (b[g] == b[f]) rb += w[g];
      if (a[g] == a[f] && b[g] == b[f]) both += w[g];
    }
    const double e12 = (ra - both) / ra, e21 = (rb - both) / rb;
    s12 += w[f] * e12;
    s21 += w[f] * e21;
    smin += w[f] * std::min(e12, e21);
    total += w[f];
  }
  gce = std::min(s12, s21) / total;
  lce = smin / total;
}

/// D_H(S1 => S2) / |S|: for each segment of s2 the part not in the s1 segment overlapping it most.
double oracle_directional_hamming(const std::vector<int32_t>& s1, const std::vector<int32_t>& s2,
                                  const std::vector<double>& w) {
  const std::set<int32_t> l1(s1.begin(), s1.end()), l2(s2.begin(), s2.end());
  double d = 0, total = 0;
  for (double x : w) total += x;
  for (const int32_t j : l2) {
    double size = 0, best = 0;
    for (std::size_t f = 0; f < s2.size(); ++f) size += s2[f] == j ? w[f] : 0;
    for (const int32_t i : l1) {
      double overlap = 0;
      for (std::size_t f = 0; f < s2.size(); ++f) overlap += (s2[f] == j && s1[f] == i) ? w[f] : 0;
      best = std::max(best, overlap);
    }
    d += size - best;
  }
  return d / total;
}

/// k distinct label values over the faces: arbitrary int32 values (negative ones too) when `wide`, else
/// small ones (-3..40, the lookup-table path).
std::vector<int32_t> random_labels(std::size_t n, int k, std::mt19937& rng, bool wide = true) {
  std::vector<int32_t> values;
  std::uniform_int_distribution<int32_t> any(wide ? std::numeric_limits<int32_t>::min() : -3,
                                             wide ? std::numeric_limits<int32_t>::max() : 40);
  while (static_cast<int>(values.size()) < k) {
    const int32_t v = any(rng);
    if (std::find(values.begin(), values.end(), v) == values.end()) values.push_back(v);
  }
  std::uniform_int_distribution<int> pick(0, k - 1);
  std::vector<int32_t> labels(n);
  for (auto& l : labels) l = values[pick(rng)];
  return labels;
}

std::vector<Mesh> small_meshes() {
  return {make_sphere(1), make_torus(7, 5), make_disk(3, 9), make_cylinder(8, 4),
          merge_meshes({make_sphere(0), translated(make_torus(5, 4), Vec3{3, 0, 0})})};
}

TEST(SegMetrics, RegionMetricsMatchBruteForce) {
  std::mt19937 rng(7);
  for (const Mesh& mesh : small_meshes()) {
    const Topology topo = compute_topology(mesh);
    for (int trial = 0; trial < 12; ++trial) {
      const int k1 = 1 + trial % 5, k2 = 1 + (trial * 3) % 7;
      const auto a = random_labels(mesh.face_count(), k1, rng, trial % 2 == 0);
      const auto b = random_labels(mesh.face_count(), k2, rng, trial % 3 == 0);
      for (const SegWeighting weighting :
           {SegWeighting::reference, SegWeighting::area, SegWeighting::faces}) {
        SCOPED_TRACE(::testing::Message() << "faces " << mesh.face_count() << " trial " << trial
                                          << " weighting " << static_cast<int>(weighting));
        SegMetricParams params;
        params.weighting = weighting;
        const SegmentationScores s = score_segmentation(mesh, topo, a, b, params);
        const auto w_region = weights_of(mesh, weighting == SegWeighting::area);
        const auto w_hamming = weights_of(mesh, weighting != SegWeighting::faces);
        EXPECT_NEAR(s.rand_index_error, oracle_rand_error(a, b, w_region), 1e-12);
        double gce = 0, lce = 0;
        oracle_consistency(a, b, w_region, gce, lce);
        EXPECT_NEAR(s.gce, gce, 1e-12);
        EXPECT_NEAR(s.lce, lce, 1e-12);
        EXPECT_NEAR(s.hamming_rm, oracle_directional_hamming(a, b, w_hamming), 1e-12);
        EXPECT_NEAR(s.hamming_rf, oracle_directional_hamming(b, a, w_hamming), 1e-12);
        EXPECT_NEAR(s.hamming, 0.5 * (s.hamming_rm + s.hamming_rf), 1e-15);
        EXPECT_EQ(s.candidate_segments, count_segments(a));
        EXPECT_EQ(s.reference_segments, count_segments(b));
      }
    }
  }
}

TEST(SegMetrics, IdenticalSegmentationsScoreZero) {
  std::mt19937 rng(11);
  for (const Mesh& mesh : small_meshes()) {
    const Topology topo = compute_topology(mesh);
    for (int k : {1, 2, 5}) {
      const auto a = random_labels(mesh.face_count(), k, rng);
      const SegmentationScores s = score_segmentation(mesh, topo, a, a, {});
      EXPECT_EQ(s.rand_index_error, 0);
      EXPECT_EQ(s.gce, 0);
      EXPECT_EQ(s.lce, 0);
      EXPECT_EQ(s.hamming, 0);
      EXPECT_EQ(s.hamming_rm, 0);
      EXPECT_EQ(s.hamming_rf, 0);
      EXPECT_EQ(s.cut_discrepancy, 0);
      EXPECT_EQ(s.cut_discrepancy_segeval, 0);
    }
  }
}

TEST(SegMetrics, InvariantUnderRelabelling) {
  std::mt19937 rng(3);
  const Mesh mesh = make_torus(9, 6);
  const Topology topo = compute_topology(mesh);
  for (int trial = 0; trial < 8; ++trial) {
    const auto a = random_labels(mesh.face_count(), 2 + trial % 4, rng);
    const auto b = random_labels(mesh.face_count(), 3, rng);
    // A bijection onto other values: the same partition.
    std::map<int32_t, int32_t> renamed;
    for (int32_t l : a) renamed.emplace(l, 0);
    int32_t next = -5;
    for (auto& [from, to] : renamed) to = (next += 17);
    std::vector<int32_t> a2 = a;
    for (auto& l : a2) l = renamed[l];
    const SegmentationScores s = score_segmentation(mesh, topo, a, b, {});
    const SegmentationScores t = score_segmentation(mesh, topo, a2, b, {});
    EXPECT_DOUBLE_EQ(s.rand_index_error, t.rand_index_error);
    EXPECT_DOUBLE_EQ(s.gce, t.gce);
    EXPECT_DOUBLE_EQ(s.lce, t.lce);
    EXPECT_DOUBLE_EQ(s.hamming_rm, t.hamming_rm);
    EXPECT_DOUBLE_EQ(s.hamming_rf, t.hamming_rf);
    EXPECT_DOUBLE_EQ(s.cut_discrepancy, t.cut_discrepancy);
  }
}

TEST(SegMetrics, SymmetriesAndSwap) {
  std::mt19937 rng(5);
  for (const Mesh& mesh : small_meshes()) {
    const Topology topo = compute_topology(mesh);
    for (int trial = 0; trial < 6; ++trial) {
      const auto a = random_labels(mesh.face_count(), 2 + trial % 3, rng);
      const auto b = random_labels(mesh.face_count(), 1 + trial % 4, rng);
      const SegmentationScores ab = score_segmentation(mesh, topo, a, b, {});
      const SegmentationScores ba = score_segmentation(mesh, topo, b, a, {});
      EXPECT_NEAR(ab.rand_index_error, ba.rand_index_error, 1e-14);
      EXPECT_NEAR(ab.gce, ba.gce, 1e-14);
      EXPECT_NEAR(ab.lce, ba.lce, 1e-14);
      EXPECT_NEAR(ab.hamming, ba.hamming, 1e-14);
      EXPECT_NEAR(ab.hamming_rm, ba.hamming_rf, 1e-14);
      EXPECT_NEAR(ab.hamming_rf, ba.hamming_rm, 1e-14);
      if (std::isnan(ab.cut_discrepancy)) {
        EXPECT_TRUE(std::isnan(ba.cut_discrepancy));
      } else {
        EXPECT_NEAR(ab.cut_discrepancy, ba.cut_discrepancy, 1e-12);
        EXPECT_NEAR(ab.cut_discrepancy_segeval, ba.cut_discrepancy_segeval, 1e-12);
      }
      for (double v : {ab.rand_index_error, ab.gce, ab.lce, ab.hamming_rm, ab.hamming_rf}) {
        EXPECT_GE(v, 0);
        EXPECT_LE(v, 1);
      }
      EXPECT_LE(ab.lce, ab.gce + 1e-15);  // LCE <= GCE always
    }
  }
}

TEST(SegMetrics, OneSegmentAgainstKSegments) {
  const Mesh mesh = make_sphere(2);  // 320 faces
  const Topology topo = compute_topology(mesh);
  const std::size_t n = mesh.face_count();
  std::vector<int32_t> one(n, 42), four(n);
  for (std::size_t f = 0; f < n; ++f) four[f] = static_cast<int32_t>(f % 4);
  SegMetricParams faces;
  faces.weighting = SegWeighting::faces;
  const SegmentationScores s = score_segmentation(mesh, topo, one, four, faces);
  const double c = [](double m) { return m * (m - 1) / 2; }(static_cast<double>(n));
  const double inside = 4 * (n / 4.0) * (n / 4.0 - 1) / 2;
  EXPECT_NEAR(s.rand_index_error, 1 - inside / c, 1e-14);  // 0.752351
  EXPECT_EQ(s.gce, 0);
  EXPECT_EQ(s.lce, 0);
  EXPECT_EQ(s.hamming_rm, 0);                  // every reference segment lies inside the one segment
  EXPECT_NEAR(s.hamming_rf, 0.75, 1e-14);      // the one segment matches a quarter
  EXPECT_TRUE(std::isnan(s.cut_discrepancy));  // only the reference has a cut: undefined
  EXPECT_TRUE(std::isnan(s.cut_discrepancy_segeval));
  // Area weighting for Hamming (the default): Rf = 1 - largest reference segment's area share.
  const SegmentationScores r = score_segmentation(mesh, topo, one, four, {});
  std::vector<double> area(4, 0);
  double total = 0;
  for (std::size_t f = 0; f < n; ++f) area[f % 4] += area_of(mesh, f), total += area_of(mesh, f);
  EXPECT_NEAR(r.hamming_rf, 1 - *std::max_element(area.begin(), area.end()) / total, 1e-12);
  EXPECT_NEAR(r.rand_index_error, s.rand_index_error, 1e-15);  // RI counts faces by default
  // Both single segments: everything 0, CD too.
  const SegmentationScores z = score_segmentation(mesh, topo, one, std::vector<int32_t>(n, -1), {});
  EXPECT_EQ(z.rand_index_error, 0);
  EXPECT_EQ(z.cut_discrepancy, 0);
}

TEST(SegMetrics, CutDiscrepancyOfTwoRingsOnACylinder) {
  // Rings at z = -1 + 0.2 j; the quads' vertical sides are edges, so the edge-graph distance between
  // two rings is exactly their height difference.
  const Mesh mesh = make_cylinder(16, 10);
  const Topology topo = compute_topology(mesh);
  const auto cut_at = [&](double z) {
    std::vector<int32_t> labels(mesh.face_count());
    for (std::size_t f = 0; f < labels.size(); ++f) {
      const Triangle& t = mesh.triangles[f];
      const double c = (mesh.positions[t[0]].z + mesh.positions[t[1]].z + mesh.positions[t[2]].z) / 3;
      labels[f] = c < z ? 0 : 1;
    }
    return labels;
  };
  const auto a = cut_at(-0.6), b = cut_at(0.4);  // one unit apart
  const double radius = average_radius(mesh);
  // Mean distance from the cylinder r = 1, z in [-1, 1] to its centre: (sqrt 2 + asinh 1) / 2, a little
  // less for the 16-gon.
  EXPECT_NEAR(radius, (std::sqrt(2.0) + std::asinh(1.0)) / 2, 0.03);
  const SegmentationScores s = score_segmentation(mesh, topo, a, b, {});
  EXPECT_NEAR(s.cut_discrepancy, 2.0 / radius, 1e-12);
  EXPECT_NEAR(s.cut_discrepancy_segeval, 1.0 / radius, 1e-12);
  const SegmentationCut cut = compute_segmentation_cut(mesh, topo, a);
  EXPECT_EQ(cut.edges.size(), 16u);  // one ring; boundary rings are not cuts
  EXPECT_EQ(cut.vertices.size(), 16u);
  const SegmentationCut bare = compute_segmentation_cut(mesh, topo, a, false);
  EXPECT_EQ(bare.edges, cut.edges);
  EXPECT_TRUE(bare.distance.empty());
  // A diagonal shift within the edge-graph error: a ring cut against the same ring is 0.
  EXPECT_EQ(score_segmentation(mesh, topo, a, a, {}).cut_discrepancy, 0);
  // The boundary is never a cut: a labelling with a single segment has no cut at all.
  EXPECT_TRUE(compute_segmentation_cut(mesh, topo, std::vector<int32_t>(mesh.face_count(), 3)).edges.empty());
}

TEST(SegMetrics, AggregatesAverage) {
  std::mt19937 rng(19);
  const Mesh mesh = make_sphere(1);
  const Topology topo = compute_topology(mesh);
  const std::size_t n = mesh.face_count();
  std::vector<std::vector<int32_t>> humans;
  for (int k : {2, 3, 4}) humans.push_back(random_labels(n, k, rng));
  humans.push_back(std::vector<int32_t>(n, 0));  // no cut: CD undefined against the others
  const auto cand = random_labels(n, 3, rng);
  const AveragedScores a = score_against_references(mesh, topo, cand, humans, {});
  EXPECT_EQ(a.count, 4u);
  EXPECT_EQ(a.cd_undefined, 1u);
  double ri = 0, cd = 0;
  for (std::size_t h = 0; h < 3; ++h) {
    const SegmentationScores s = score_segmentation(mesh, topo, cand, humans[h], {});
    ri += s.rand_index_error;
    cd += s.cut_discrepancy;
  }
  ri += score_segmentation(mesh, topo, cand, humans[3], {}).rand_index_error;
  EXPECT_NEAR(a.mean.rand_index_error, ri / 4, 1e-14);
  EXPECT_NEAR(a.mean.cut_discrepancy, cd / 3, 1e-12);

  const AveragedScores b = human_baseline(mesh, topo, humans, {});
  EXPECT_EQ(b.count, 12u);
  EXPECT_EQ(b.cd_undefined, 6u);  // the uncut human against 3 others, and 3 others against it
  double expect = 0;
  for (std::size_t i = 0; i < humans.size(); ++i) {
    std::vector<std::vector<int32_t>> others;
    for (std::size_t j = 0; j < humans.size(); ++j)
      if (j != i) others.push_back(humans[j]);
    expect += score_against_references(mesh, topo, humans[i], others, {}).mean.gce;
  }
  EXPECT_NEAR(b.mean.gce, expect / 4, 1e-14);
  EXPECT_EQ(human_baseline(mesh, topo, std::span(humans).first(1), {}).count, 0u);
}

TEST(SegMetrics, WrongSizesAreInputErrors) {
  const Mesh mesh = make_sphere(0);
  const Topology topo = compute_topology(mesh);
  const std::vector<int32_t> good(mesh.face_count(), 0), bad(mesh.face_count() + 1, 0);
  EXPECT_THROW(score_segmentation(mesh, topo, good, bad, {}), InputError);
  EXPECT_THROW(score_segmentation(mesh, topo, bad, good, {}), InputError);
  try {
    score_segmentation(mesh, topo, std::vector<int32_t>(3, 0), good, {});
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("3 labels for a mesh of 20 faces"), std::string::npos) << e.what();
  }
}

}  // namespace
