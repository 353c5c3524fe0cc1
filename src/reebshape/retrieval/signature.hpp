/// \file
/// Reeb chart signatures of a shape, for retrieval by parts (Tierny, Vandeborre, Daoudi, "Reeb chart
/// unfolding based 3D shape signatures", Eurographics 2007; "Partial 3D shape retrieval by Reeb pattern
/// unfolding", Computer Graphics Forum 2009).
///
/// f is the pipeline's default field (geodesic distance to the feature points), its Reeb graph
/// simplified as for the skeleton; each arc's region is a Reeb chart (extract_reeb_charts), mapped
/// onto a canonical planar domain (unfolding.hpp); the chart's signature is the area distortion of
/// that map sampled along f. A ShapeSignature also keeps the graph structure the charts hang on (for
/// the Reeb pattern matching of matching.hpp) and a D2 shape distribution (Osada et al. 2002) as a
/// global descriptor and prefilter.
///
/// Inputs: a triangle mesh (any: boundaries, non-manifold, several components, any coordinate scale)
/// and SignatureParams. The signature is computed on the mesh centred and scaled into [-1, 1]³.
/// Outputs: ShapeSignature (plain values, serializable).
/// Throws: InputError on a mesh with no usable face; Error on an internal failure.
/// Cost: the pipeline's field and graph, plus one sparse solve per chart (O(chart size) each).
#pragma once

#include <cstdint>
#include <string_view>
#include <vector>

#include "reebshape/mesh/mesh.hpp"
#include "reebshape/pipeline/pipeline.hpp"
#include "reebshape/retrieval/unfolding.hpp"

namespace reebshape {

/// What a chart is, from its own topology (Euler characteristic χ and boundary loops b).
enum class ChartKind : std::uint8_t {
  disk = 0,     ///< χ = 1, b = 1: an arc ending at an extremum on a closed manifold
  annulus = 1,  ///< χ = 0, b = 2: an arc between two saddles
  /// Anything else (input boundaries, non-manifold pinches, a handle left inside a chart by the
  /// simplification): no canonical domain; its signature is the area profile along f instead.
  other = 2,
};
std::string_view chart_kind_name(ChartKind kind);

/// One Reeb chart's attributes.
struct ChartSignature {
  std::uint32_t arc = 0;         ///< arc of the simplified graph
  std::uint32_t lower_node = 0;  ///< the arc's end nodes in the simplified graph
  std::uint32_t upper_node = 0;
  ChartKind kind = ChartKind::other;
  /// Some of its faces lie on a boundary edge of the input: a hole, or where a part was cut off.
  /// A partial query leaves such charts out of its matching (they are pieces of a cut).
  bool on_boundary = false;
  double area_ratio = 0;  ///< chart area / shape area (the HBA attribute)
  double f_lower = 0;     ///< f of the end nodes, normalized by the shape's f range to [0, 1]
  double f_upper = 0;
  /// The unfolding's area distortion along f: bin k of `distortion_bins` equal parts of the
  /// chart's f range holds log2( (A3D_k / ΣA3D) / (A2D_k / ΣA2D) ), A_k the area of the chart's
  /// triangles whose barycentre falls in the bin (empty bins interpolated). 0 everywhere for a
  /// map without distortion. For ChartKind::other, log2 of the bin's share of the 3D area over its
  /// share of the f range.
  std::vector<float> distortion;
};

/// A shape's signature: its charts, the graph they hang on, and a global D2 distribution.
struct ShapeSignature {
  std::uint32_t node_count = 0;  ///< nodes of the simplified graph
  std::vector<double> node_f;    ///< per node: normalized f
  std::vector<ChartSignature> charts;  ///< in arc order
  /// D2 shape distribution: histogram of distances between random surface points divided by
  /// their mean, `d2_bins` bins over [0, kD2Range], summing to 1.
  std::vector<float> d2;
  /// Surface area of the input over the square of half its bounding box's largest side (the
  /// signature is computed on the mesh scaled into [-1, 1]³, so that no coordinate overflows).
  double area = 0;
  std::uint32_t faces = 0;     ///< input faces
  std::uint32_t genus_loops = 0;  ///< independent loops of the simplified graph
};

/// Histogram range of the D2 distribution, in units of the mean distance.
inline constexpr double kD2Range = 3.0;

struct SignatureParams {
  /// Field, graph and simplification; the defaults are the skeleton's (features field, 2 %).
  PipelineParams pipeline;
  UnfoldParams unfold;
  std::uint32_t distortion_bins = 32;
  std::uint32_t d2_bins = 64;
  std::uint32_t d2_points = 2048;  ///< area-weighted random points (all pairs are used)
  std::uint64_t d2_seed = 1;       ///< deterministic: the same mesh gives the same histogram
};

/// The signature of one mesh. Deterministic for given inputs and parameters.
ShapeSignature compute_shape_signature(const Mesh& mesh, const SignatureParams& params = {});

/// The signature and the per-face chart of each input face (index into ShapeSignature::charts,
/// or UINT32_MAX for faces in no chart), for pictures of matched charts.
struct ShapeCharts {
  ShapeSignature signature;
  std::vector<std::uint32_t> face_chart;
};
ShapeCharts compute_shape_charts(const Mesh& mesh, const SignatureParams& params = {});

/// The D2 distribution alone (Osada, Funkhouser, Chazelle, Dobkin, "Shape distributions", ACM TOG
/// 2002): `points` area-weighted random points, all pairs, distances over their mean.
std::vector<float> d2_distribution(const Mesh& mesh, std::uint32_t points, std::uint32_t bins, std::uint64_t seed);

}  // namespace reebshape
