#include "reebshape/eval/seg_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <unordered_map>

#include "reebshape/common/error.hpp"
#include "reebshape/fields/geodesic_dijkstra.hpp"

namespace reebshape {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double face_area(const Mesh& mesh, std::size_t f) {
  const Triangle& t = mesh.triangles[f];
  const Vec3 a = mesh.positions[t[0]], b = mesh.positions[t[1]], c = mesh.positions[t[2]];
  const double area = 0.5 * norm(cross(b - a, c - a));
  return std::isfinite(area) ? area : 0.0;
}

/// One cell of the contingency table: the faces labelled i in S1 and j in S2.
struct Cell {
  std::uint32_t i = 0, j = 0;
  double count = 0;  ///< faces
  double area = 0;   ///< their area
  double area2 = 0;  ///< sum of squared face areas (for the area-weighted pair counts)
};

/// The sparse contingency table of two labelings (only the label pairs that occur): everything the
/// region metrics need, built in O(F) instead of going over pairs of faces.
struct Contingency {
  std::size_t segments1 = 0, segments2 = 0;
  std::vector<Cell> cells;
};

/// Dense ids 0..k-1 for the labels, in order of first appearance: a lookup table when the labels span
/// a small range (the benchmark's 0-based files), a hash map otherwise.
std::vector<std::uint32_t> dense_ids(std::span<const std::int32_t> labels, std::size_t& count) {
  std::vector<std::uint32_t> ids(labels.size());
  count = 0;
  if (labels.empty()) return ids;
  const auto [lo, hi] = std::minmax_element(labels.begin(), labels.end());
  const std::int64_t range = std::int64_t{*hi} - std::int64_t{*lo} + 1;
  if (range <= std::max<std::int64_t>(1 << 16, static_cast<std::int64_t>(labels.size()))) {
    std::vector<std::uint32_t> table(static_cast<std::size_t>(range), kInvalid);
    for (std::size_t f = 0; f < labels.size(); ++f) {
      std::uint32_t& id = table[static_cast<std::size_t>(std::int64_t{labels[f]} - *lo)];
      if (id == kInvalid) id = static_cast<std::uint32_t>(count++);
      ids[f] = id;
    }
  } else {
    std::unordered_map<std::int32_t, std::uint32_t> map;
    for (std::size_t f = 0; f < labels.size(); ++f)
      ids[f] = map.try_emplace(labels[f], static_cast<std::uint32_t>(map.size())).first->second;
    count = map.size();
  }
  return ids;
}

Contingency build_contingency(std::span<const double> face_areas, std::span<const std::int32_t> s1,
                              std::span<const std::int32_t> s2) {
  Contingency c;
  const std::vector<std::uint32_t> d1 = dense_ids(s1, c.segments1), d2 = dense_ids(s2, c.segments2);
  // Cell of each label pair that occurs: a dense k1 x k2 index when it is small, a hash map otherwise.
  const std::uint64_t pairs = std::uint64_t{c.segments1} * c.segments2;
  const bool dense = pairs <= std::max<std::uint64_t>(1 << 20, 4 * s1.size());
  std::vector<std::uint32_t> dense_cell(dense ? pairs : 0, kInvalid);
  std::unordered_map<std::uint64_t, std::uint32_t> sparse_cell;
  for (std::size_t f = 0; f < s1.size(); ++f) {
    const std::uint64_t key = std::uint64_t{d1[f]} * c.segments2 + d2[f];
    std::uint32_t index = 0;
    if (dense) {
      std::uint32_t& slot = dense_cell[key];
      if (slot == kInvalid) {
        slot = static_cast<std::uint32_t>(c.cells.size());
        c.cells.push_back(Cell{d1[f], d2[f], 0, 0, 0});
      }
      index = slot;
    } else {
      const auto [it, inserted] = sparse_cell.try_emplace(key, static_cast<std::uint32_t>(c.cells.size()));
      if (inserted) c.cells.push_back(Cell{d1[f], d2[f], 0, 0, 0});
      index = it->second;
    }
    Cell& cell = c.cells[index];
    const double a = face_areas[f];
    cell.count += 1;
    cell.area += a;
    cell.area2 += a * a;
  }
  return c;
}

/// A weighting of the faces seen through the table: per cell its weight W and sum of squared weights Q.
struct Weights {
  bool by_area = false;
  double w(const Cell& c) const { return by_area ? c.area : c.count; }
  double q(const Cell& c) const { return by_area ? c.area2 : c.count; }
};

/// Per segment sums of w and q, total W and Q.
struct Marginals {
  std::vector<double> w1, q1, w2, q2;
  double w = 0, q = 0;
};

Marginals marginals(const Contingency& c, Weights weights) {
  Marginals m;
  m.w1.assign(c.segments1, 0);
  m.q1.assign(c.segments1, 0);
  m.w2.assign(c.segments2, 0);
  m.q2.assign(c.segments2, 0);
  for (const Cell& cell : c.cells) {
    const double w = weights.w(cell), q = weights.q(cell);
    m.w1[cell.i] += w;
    m.q1[cell.i] += q;
    m.w2[cell.j] += w;
    m.q2[cell.j] += q;
    m.w += w;
    m.q += q;
  }
  return m;
}

/// Weight of the unordered pairs {f, g}, f != g, inside a set: sum over f < g of w_f w_g.
double pair_weight(double w, double q) {
  return 0.5 * (w * w - q);
}

/// Rand Index error (Chen et al. 2009, sec. 4.3; Rand 1971): 1 - RI, with RI the fraction of pairs of
/// distinct faces on which S1 and S2 agree (same segment in both, or different in both). From the
/// table: 1 - RI = (P1 + P2 - 2 P12) / P with P the weight of all pairs, P1 (P2) that of the pairs
/// inside one segment of S1 (S2) and P12 inside one cell. Pairs weigh w_f w_g: with face counts
/// (segEval) these are the binomials C(n, 2) of its code. Departure: segEval divides by
/// n * ((n - 1) / 2) in integer arithmetic (off by 1/n for even n); the exact C(n, 2) here.
double rand_index_error(const Contingency& c, Weights weights) {
  const Marginals m = marginals(c, weights);
  const double all = pair_weight(m.w, m.q);
  if (!(all > 0)) return 0.0;
  double p1 = 0, p2 = 0, p12 = 0;
  for (std::size_t i = 0; i < c.segments1; ++i) p1 += pair_weight(m.w1[i], m.q1[i]);
  for (std::size_t j = 0; j < c.segments2; ++j) p2 += pair_weight(m.w2[j], m.q2[j]);
  for (const Cell& cell : c.cells) p12 += pair_weight(weights.w(cell), weights.q(cell));
  return std::clamp((p1 + p2 - 2 * p12) / all, 0.0, 1.0);
}

/// Consistency errors (Chen et al. 2009, sec. 4.2; Martin et al., ICCV 2001): with
/// E(S1, S2, f) = |R(S1, f) \ R(S2, f)| / |R(S1, f)| = 1 - |cell(f)| / |segment of f in S1|,
/// GCE = (1/n) min(sum_f E(S1, S2, f), sum_f E(S2, S1, f)) and LCE = (1/n) sum_f min(E12, E21).
/// Every face of a cell has the same E, so the sums run over cells. With weights, |.| is the weight
/// of a set and each face counts w_f (segEval: face counts; its area variants GCEa/LCEa, which mix
/// areas inside E with face counts outside, are not reproduced).
void consistency_errors(const Contingency& c, Weights weights, double& gce, double& lce) {
  const Marginals m = marginals(c, weights);
  gce = lce = 0;
  if (!(m.w > 0)) return;
  double sum12 = 0, sum21 = 0, sum_min = 0;
  for (const Cell& cell : c.cells) {
    const double w = weights.w(cell);
    if (!(w > 0)) continue;
    const double e12 = 1 - w / m.w1[cell.i], e21 = 1 - w / m.w2[cell.j];
    sum12 += w * e12;
    sum21 += w * e21;
    sum_min += w * std::min(e12, e21);
  }
  gce = std::clamp(std::min(sum12, sum21) / m.w, 0.0, 1.0);
  lce = std::clamp(sum_min / m.w, 0.0, 1.0);
}

/// Hamming distance (Chen et al. 2009, sec. 4.2; Huang and Dom, ICIP 1995). S1 = candidate, S2 =
/// reference. D_H(S1 => S2) = sum over segments R2_j of S2 of |R2_j \ R1_t(j)|, R1_t(j) the segment of S1
/// overlapping R2_j most, = |S| - sum_j max_i |R1_i & R2_j|. Rm = D_H(S1 => S2) / |S| (missing rate),
/// Rf = D_H(S2 => S1) / |S| (false alarm rate), as segEval's missingRate / falseAlarmRate with its
/// first segmentation the candidate. A single-segment candidate has Rm = 0 and a large Rf.
void hamming_rates(const Contingency& c, Weights weights, double& rm, double& rf) {
  const Marginals m = marginals(c, weights);
  rm = rf = 0;
  if (!(m.w > 0)) return;
  std::vector<double> best1(c.segments1, 0), best2(c.segments2, 0);
  for (const Cell& cell : c.cells) {
    const double w = weights.w(cell);
    best1[cell.i] = std::max(best1[cell.i], w);
    best2[cell.j] = std::max(best2[cell.j], w);
  }
  double covered2 = 0, covered1 = 0;
  for (const double b : best2) covered2 += b;
  for (const double b : best1) covered1 += b;
  rm = std::clamp((m.w - covered2) / m.w, 0.0, 1.0);
  rf = std::clamp((m.w - covered1) / m.w, 0.0, 1.0);
}

/// Directional cut discrepancy DCD(A => B) (Chen et al. 2009, sec. 4.1): the mean over the points of
/// cut A of their distance to cut B. The cut is a set of mesh edges: the mean weighs each edge by its
/// length and takes the mean of the distances at its two ends (the distance is piecewise linear along
/// the edge only approximately). Edges with an unreachable end (another component without cut B) are
/// left out; NaN when none is left.
double directional_cut_discrepancy(const Mesh& mesh, const Topology& topology, const SegmentationCut& a,
                                   const SegmentationCut& b) {
  double sum = 0, length = 0, plain_sum = 0;
  std::size_t plain_count = 0;
  for (const std::uint32_t e : a.edges) {
    const auto [u, v] = topology.edges[e];
    const double du = b.distance[u], dv = b.distance[v];
    if (!std::isfinite(du) || !std::isfinite(dv)) continue;
    const double len = norm(mesh.positions[v] - mesh.positions[u]);
    const double mid = 0.5 * (du + dv);
    if (std::isfinite(len)) {
      sum += len * mid;
      length += len;
    }
    plain_sum += mid;
    ++plain_count;
  }
  if (plain_count == 0) return kNaN;
  return length > 0 ? sum / length : plain_sum / static_cast<double>(plain_count);
}

}  // namespace

void check_face_labels(const Mesh& mesh, std::span<const std::int32_t> labels, const char* what) {
  if (labels.size() != mesh.face_count())
    throw InputError(std::string(what) + ": " + std::to_string(labels.size()) + " labels for a mesh of " +
                     std::to_string(mesh.face_count()) + " faces (one label per face is needed)");
}

std::size_t count_segments(std::span<const std::int32_t> labels) {
  std::vector<std::int32_t> sorted(labels.begin(), labels.end());
  std::sort(sorted.begin(), sorted.end());
  return static_cast<std::size_t>(std::unique(sorted.begin(), sorted.end()) - sorted.begin());
}

SegmentationCut compute_segmentation_cut(const Mesh& mesh, const Topology& topology,
                                         std::span<const std::int32_t> labels, bool with_distance) {
  check_face_labels(mesh, labels, "segmentation");
  SegmentationCut cut;
  std::vector<char> on_cut(mesh.vertex_count(), 0);
  for (std::size_t e = 0; e < topology.edges.size(); ++e) {
    const auto faces = topology.edge_faces.row(e);
    if (faces.size() < 2) continue;  // boundary edges are not cuts (as segEval)
    const std::int32_t first = labels[faces[0]];
    const bool differs =
        std::any_of(faces.begin() + 1, faces.end(), [&](std::uint32_t f) { return labels[f] != first; });
    if (!differs) continue;
    cut.edges.push_back(static_cast<std::uint32_t>(e));
    on_cut[topology.edges[e][0]] = on_cut[topology.edges[e][1]] = 1;
  }
  for (std::size_t v = 0; v < on_cut.size(); ++v)
    if (on_cut[v]) cut.vertices.push_back(static_cast<std::uint32_t>(v));
  if (!with_distance) return cut;
  if (cut.vertices.empty())
    cut.distance.assign(mesh.vertex_count(), std::numeric_limits<double>::infinity());
  else
    cut.distance = dijkstra_distance(mesh, topology, cut.vertices);
  return cut;
}

SegMeshGeometry compute_seg_geometry(const Mesh& mesh) {
  SegMeshGeometry g;
  g.face_area.resize(mesh.face_count());
  for (std::size_t f = 0; f < mesh.face_count(); ++f) g.face_area[f] = face_area(mesh, f);
  g.avg_radius = average_radius(mesh);
  return g;
}

double average_radius(const Mesh& mesh) {
  double area = 0;
  Vec3 centroid{0, 0, 0};
  std::vector<double> areas(mesh.face_count());
  std::vector<Vec3> centres(mesh.face_count());
  for (std::size_t f = 0; f < mesh.face_count(); ++f) {
    const Triangle& t = mesh.triangles[f];
    centres[f] = (mesh.positions[t[0]] + mesh.positions[t[1]] + mesh.positions[t[2]]) * (1.0 / 3.0);
    areas[f] = is_finite(centres[f]) ? face_area(mesh, f) : 0.0;
    area += areas[f];
    if (areas[f] > 0) centroid = centroid + centres[f] * areas[f];
  }
  if (!(area > 0)) return 0.0;
  centroid = centroid * (1.0 / area);
  double sum = 0;
  for (std::size_t f = 0; f < mesh.face_count(); ++f)
    if (areas[f] > 0) sum += areas[f] * norm(centres[f] - centroid);
  return sum / area;
}

SegmentationScores score_segmentation(const Mesh& mesh, const Topology& topology,
                                      std::span<const std::int32_t> candidate,
                                      const SegmentationCut& candidate_cut,
                                      std::span<const std::int32_t> reference,
                                      const SegmentationCut& reference_cut, const SegMeshGeometry& geometry,
                                      const SegMetricParams& params) {
  check_face_labels(mesh, candidate, "candidate segmentation");
  check_face_labels(mesh, reference, "reference segmentation");
  if (geometry.face_area.size() != mesh.face_count())
    throw Error("score_segmentation: a SegMeshGeometry of another mesh");
  const double avg_radius = geometry.avg_radius;
  const Contingency table = build_contingency(geometry.face_area, candidate, reference);
  const Weights counts{params.weighting == SegWeighting::area};
  const Weights hamming{params.weighting != SegWeighting::faces};

  SegmentationScores s;
  s.candidate_segments = table.segments1;
  s.reference_segments = table.segments2;
  s.rand_index_error = rand_index_error(table, counts);
  consistency_errors(table, counts, s.gce, s.lce);
  hamming_rates(table, hamming, s.hamming_rm, s.hamming_rf);
  s.hamming = 0.5 * (s.hamming_rm + s.hamming_rf);

  // Cut discrepancy (Chen et al. 2009, sec. 4.1): CD = (DCD(S1 => S2) + DCD(S2 => S1)) / avgRadius,
  // distances along mesh edges from the other cut's vertices (segEval does the same: Dijkstra over the
  // edge graph; the paper says geodesic). Edge cases: no cut in either -> 0; a cut in only one -> NaN
  // (undefined: segEval returns no score).
  if (!params.cut_discrepancy) {
    s.cut_discrepancy = s.cut_discrepancy_segeval = kNaN;
    return s;
  }
  const bool has1 = !candidate_cut.edges.empty(), has2 = !reference_cut.edges.empty();
  if (!has1 && !has2) {
    s.cut_discrepancy = s.cut_discrepancy_segeval = 0;
    return s;
  }
  if (!has1 || !has2 || !(avg_radius > 0)) {
    s.cut_discrepancy = s.cut_discrepancy_segeval = kNaN;
    return s;
  }
  if (candidate_cut.distance.size() != mesh.vertex_count() ||
      reference_cut.distance.size() != mesh.vertex_count())
    throw Error("score_segmentation: a SegmentationCut of another mesh, or without distances");
  const double d12 = directional_cut_discrepancy(mesh, topology, candidate_cut, reference_cut);
  const double d21 = directional_cut_discrepancy(mesh, topology, reference_cut, candidate_cut);
  s.cut_discrepancy = (d12 + d21) / avg_radius;  // NaN when a cut cannot reach the other
  // segEval's pooling: every cut vertex of either cut counts once, whatever the edge lengths.
  double sum = 0;
  std::size_t count = 0;
  for (const std::uint32_t v : candidate_cut.vertices)
    if (std::isfinite(reference_cut.distance[v])) sum += reference_cut.distance[v], ++count;
  for (const std::uint32_t v : reference_cut.vertices)
    if (std::isfinite(candidate_cut.distance[v])) sum += candidate_cut.distance[v], ++count;
  s.cut_discrepancy_segeval = count == 0 ? kNaN : sum / static_cast<double>(count) / avg_radius;
  return s;
}

SegmentationScores score_segmentation(const Mesh& mesh, const Topology& topology,
                                      std::span<const std::int32_t> candidate,
                                      std::span<const std::int32_t> reference,
                                      const SegMetricParams& params) {
  check_face_labels(mesh, candidate, "candidate segmentation");
  check_face_labels(mesh, reference, "reference segmentation");
  if (!params.cut_discrepancy)
    return score_segmentation(mesh, topology, candidate, SegmentationCut{}, reference, SegmentationCut{},
                              compute_seg_geometry(mesh), params);
  const SegmentationCut c1 = compute_segmentation_cut(mesh, topology, candidate);
  const SegmentationCut c2 = compute_segmentation_cut(mesh, topology, reference);
  return score_segmentation(mesh, topology, candidate, c1, reference, c2, compute_seg_geometry(mesh), params);
}

AveragedScores average_scores(std::span<const SegmentationScores> scores) {
  AveragedScores a;
  a.count = scores.size();
  SegmentationScores& m = a.mean;
  if (scores.empty()) {
    m.rand_index_error = m.gce = m.lce = m.hamming = m.hamming_rm = m.hamming_rf = m.cut_discrepancy =
        m.cut_discrepancy_segeval = kNaN;
    return a;
  }
  m = SegmentationScores{};
  double cd = 0, cd_segeval = 0, segments1 = 0, segments2 = 0;
  std::size_t cd_count = 0;
  for (const SegmentationScores& s : scores) {
    m.rand_index_error += s.rand_index_error;
    m.gce += s.gce;
    m.lce += s.lce;
    m.hamming += s.hamming;
    m.hamming_rm += s.hamming_rm;
    m.hamming_rf += s.hamming_rf;
    segments1 += static_cast<double>(s.candidate_segments);
    segments2 += static_cast<double>(s.reference_segments);
    if (std::isnan(s.cut_discrepancy)) {
      ++a.cd_undefined;
    } else {
      cd += s.cut_discrepancy;
      cd_segeval += s.cut_discrepancy_segeval;
      ++cd_count;
    }
  }
  const double n = static_cast<double>(scores.size());
  m.rand_index_error /= n;
  m.gce /= n;
  m.lce /= n;
  m.hamming /= n;
  m.hamming_rm /= n;
  m.hamming_rf /= n;
  m.candidate_segments = static_cast<std::size_t>(std::lround(segments1 / n));
  m.reference_segments = static_cast<std::size_t>(std::lround(segments2 / n));
  m.cut_discrepancy = cd_count ? cd / static_cast<double>(cd_count) : kNaN;
  m.cut_discrepancy_segeval = cd_count ? cd_segeval / static_cast<double>(cd_count) : kNaN;
  return a;
}

AveragedScores score_against_references(const Mesh& mesh, const Topology& topology,
                                        std::span<const std::int32_t> candidate,
                                        std::span<const std::vector<std::int32_t>> references,
                                        const SegMetricParams& params) {
  check_face_labels(mesh, candidate, "candidate segmentation");
  const SegMeshGeometry geometry = compute_seg_geometry(mesh);
  const SegmentationCut cut =
      params.cut_discrepancy ? compute_segmentation_cut(mesh, topology, candidate) : SegmentationCut{};
  std::vector<SegmentationScores> scores;
  for (const auto& reference : references) {
    check_face_labels(mesh, reference, "reference segmentation");
    // A candidate without cut needs no distances to the reference's cut (CD is 0 or undefined).
    const SegmentationCut rcut = params.cut_discrepancy
                                     ? compute_segmentation_cut(mesh, topology, reference, !cut.edges.empty())
                                     : SegmentationCut{};
    scores.push_back(score_segmentation(mesh, topology, candidate, cut, reference, rcut, geometry, params));
  }
  return average_scores(scores);
}

AveragedScores human_baseline(const Mesh& mesh, const Topology& topology,
                              std::span<const std::vector<std::int32_t>> references,
                              const SegMetricParams& params) {
  AveragedScores out;
  if (references.size() < 2) {
    out = average_scores({});
    return out;
  }
  const SegMeshGeometry geometry = compute_seg_geometry(mesh);
  std::vector<SegmentationCut> cuts(references.size());
  for (std::size_t i = 0; i < references.size(); ++i) {
    check_face_labels(mesh, references[i], "reference segmentation");
    if (params.cut_discrepancy) cuts[i] = compute_segmentation_cut(mesh, topology, references[i]);
  }
  std::vector<SegmentationScores> per_reference;
  for (std::size_t i = 0; i < references.size(); ++i) {
    std::vector<SegmentationScores> scores;
    for (std::size_t j = 0; j < references.size(); ++j)
      if (j != i)
        scores.push_back(score_segmentation(mesh, topology, references[i], cuts[i], references[j], cuts[j],
                                            geometry, params));
    const AveragedScores a = average_scores(scores);
    out.count += a.count;
    out.cd_undefined += a.cd_undefined;
    per_reference.push_back(a.mean);
  }
  out.mean = average_scores(per_reference).mean;
  return out;
}

}  // namespace reebshape
