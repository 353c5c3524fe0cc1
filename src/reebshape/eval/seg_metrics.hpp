/// \file
/// The metrics of the Princeton 3D Mesh Segmentation Benchmark (Chen, Golovinskiy, Funkhouser, 2009).
///
/// "A Benchmark for 3D Mesh Segmentation", ACM SIGGRAPH 2009 (section 4): Rand Index, global and
/// local consistency errors, Hamming distance and cut discrepancy. Definitions, weights, edge cases
/// and how they compare with the benchmark's own code (segEval): docs/segmentation_metrics.md.
/// A segmentation is one int32 label per face of the mesh (any values, not necessarily contiguous; the
/// benchmark's .seg files are 0-based); a segment is the set of faces sharing a label (connected or
/// not, as in the benchmark's files). Every metric is an error: 0 for identical segmentations.
///
/// Inputs: a mesh, its topology, a candidate and one or more reference labellings.
/// Outputs: SegmentationScores, or their means (AveragedScores).
/// Throws: InputError when a labelling's size is not the face count.
/// Cost: O(F) per pair for the region metrics (a sparse contingency table); cut discrepancy adds a
/// Dijkstra sweep per segmentation (compute_segmentation_cut: computed once and reused).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "reebshape/mesh/mesh.hpp"
#include "reebshape/mesh/topology.hpp"

namespace reebshape {

/// How faces are weighted in the region metrics.
enum class SegWeighting {
  /// As the benchmark's code (segEval): Rand Index, GCE and LCE count faces; Hamming weighs faces
  /// by area. The default, so numbers compare with the paper.
  reference,
  area,   ///< every region metric weighs faces by area
  faces,  ///< every region metric counts faces
};

struct SegMetricParams {
  SegWeighting weighting = SegWeighting::reference;
  bool cut_discrepancy = true;  ///< false: skip CD (two Dijkstra sweeps), reported as NaN
};

/// The scores of a candidate segmentation S1 against a reference (ground truth) S2.
struct SegmentationScores {
  double rand_index_error = 0;  ///< 1 - RI, pairs of faces (symmetric)
  double gce = 0;               ///< global consistency error (symmetric)
  double lce = 0;               ///< local consistency error (symmetric)
  double hamming = 0;           ///< (hamming_rm + hamming_rf) / 2
  double hamming_rm = 0;        ///< missing rate D_H(S1 => S2) / |S| (S2 = reference)
  double hamming_rf = 0;        ///< false alarm rate D_H(S2 => S1) / |S|
  /// (mean over the cut C1 of the distance to C2 + mean over C2 of the distance to C1) / avgRadius,
  /// means weighted by cut edge length, distances along mesh edges (paper's definition). 0 when
  /// neither segmentation has a cut; NaN when exactly one has (undefined) or when skipped.
  double cut_discrepancy = 0;
  /// The same distances as segEval pools them: their sum over the cut vertices of both cuts
  /// divided by the number of those vertices, over avgRadius (about half of cut_discrepancy).
  double cut_discrepancy_segeval = 0;
  std::size_t candidate_segments = 0;
  std::size_t reference_segments = 0;
};

/// A segmentation's cut and the distance field from it: what CD needs of one segmentation, computed
/// once and reused for every pair it is part of.
struct SegmentationCut {
  /// Edges with two or more faces whose labels are not all equal (boundary edges are never cuts).
  std::vector<std::uint32_t> edges;
  std::vector<std::uint32_t> vertices;  ///< endpoints of those edges, ascending
  /// Per vertex, the edge-graph distance to the nearest cut vertex (dijkstra_distance); +inf where
  /// no cut is reachable, all +inf when there is no cut.
  std::vector<double> distance;
};

/// Throws InputError unless labels.size() == mesh.face_count(); `what` names the labels in the message.
void check_face_labels(const Mesh& mesh, std::span<const std::int32_t> labels, const char* what);

/// `with_distance` false: the cut only, `distance` left empty (enough when the other segmentation has no
/// cut: CD is then 0 or undefined whatever the distances).
SegmentationCut compute_segmentation_cut(const Mesh& mesh, const Topology& topology,
                                         std::span<const std::int32_t> labels, bool with_distance = true);

/// Area-weighted mean Euclidean distance from the surface to its area-weighted centroid (the
/// normaliser of CD, like GAPS' R3Mesh::AverageRadius: face centroids weighted by face area).
double average_radius(const Mesh& mesh);

/// What scoring needs of the mesh itself, computed once per mesh: per face its area, and average_radius.
struct SegMeshGeometry {
  std::vector<double> face_area;
  double avg_radius = 0;
};

SegMeshGeometry compute_seg_geometry(const Mesh& mesh);

/// Number of distinct labels.
std::size_t count_segments(std::span<const std::int32_t> labels);

/// All scores of `candidate` (S1) against `reference` (S2). `topology` = compute_topology(mesh).
/// Throws InputError if either size differs from the face count.
SegmentationScores score_segmentation(const Mesh& mesh, const Topology& topology,
                                      std::span<const std::int32_t> candidate,
                                      std::span<const std::int32_t> reference, const SegMetricParams& params);

/// Same, with the cuts and the mesh's geometry computed beforehand (for many pairs on one mesh).
SegmentationScores score_segmentation(const Mesh& mesh, const Topology& topology,
                                      std::span<const std::int32_t> candidate,
                                      const SegmentationCut& candidate_cut,
                                      std::span<const std::int32_t> reference,
                                      const SegmentationCut& reference_cut, const SegMeshGeometry& geometry,
                                      const SegMetricParams& params);

/// A mean of scores. NaN values of CD are left out of its mean and counted.
struct AveragedScores {
  SegmentationScores mean;       ///< NaN everywhere when count == 0; CD NaN when no CD was defined
  std::size_t count = 0;         ///< scores averaged
  std::size_t cd_undefined = 0;  ///< of those, how many had an undefined (NaN) CD
};

/// The mean of `scores` (CD over the defined ones).
AveragedScores average_scores(std::span<const SegmentationScores> scores);

/// The candidate scored against every reference (the human segmentations of its model), averaged.
AveragedScores score_against_references(const Mesh& mesh, const Topology& topology,
                                        std::span<const std::int32_t> candidate,
                                        std::span<const std::vector<std::int32_t>> references,
                                        const SegMetricParams& params);

/// The people baseline of the paper (leave one out): each reference scored against the others of the
/// same model, averaged over the others, then over the references (CD: both means over the defined
/// ones; `cd_undefined` counts undefined pairs, `count` the pairs). Needs two references or more
/// (count 0 otherwise).
AveragedScores human_baseline(const Mesh& mesh, const Topology& topology,
                              std::span<const std::vector<std::int32_t>> references,
                              const SegMetricParams& params);

}  // namespace reebshape
