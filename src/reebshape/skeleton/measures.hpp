/// \file
/// Geometric measuring functions g of the enhanced topological skeleton, one value per contour:
/// perimeter, contour curvature, enclosed and swept areas (Tierny, Vandeborre, Daoudi, 2008).
///
/// The curvature is the paper's equation 2 (see ContourMeasures::curvature).
///
/// Inputs: a curvature indexer on the mesh, the field, the graph the samples belong to, the samples,
/// MeasureParams.
/// Outputs: per arc, per sample, its ContourMeasures; level_set_length gives the exact length of
/// whole level sets.
/// Throws: InputError on an unknown measure name; Error when the samples, graph or field do not fit
/// the mesh.
/// Cost: MeasureParams::curvature_points curvature-index queries per evaluated contour (each
/// O(faces inside its ball)), in parallel; the rest linear in the samples.
#pragma once

#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "reebshape/fields/curvature.hpp"
#include "reebshape/fields/scalar_field.hpp"
#include "reebshape/mesh/mesh.hpp"
#include "reebshape/reeb/reeb_graph.hpp"
#include "reebshape/skeleton/contour_samples.hpp"

namespace reebshape {

/// Which g drives the constrictions and the plots.
enum class MeasureKind : std::uint8_t { curvature, perimeter, area };
std::string_view measure_kind_name(MeasureKind kind);
/// "curvature", "perimeter" or "area"; throws InputError otherwise.
MeasureKind measure_kind_from_name(std::string_view name);

/// Every g of one contour.
struct ContourMeasures {
  double perimeter = 0;         ///< P(c)
  double scaled_perimeter = 0;  ///< P(c) / √(surface area): invariant under uniform scaling
  /// Tierny, Vandeborre, Daoudi 2008, eq. 2: the length-weighted mean of the curvature index along
  /// the contour (see compute_contour_measures for the radius and the quadrature).
  double curvature = 0;
  double enclosed_area = 0;  ///< area of the fan from the centroid (ContourSample::area)
  double swept_area = 0;     ///< area of the arc's faces below the contour (by barycentre value)
};

struct MeasureParams {
  /// Radius of the curvature-index sphere as a fraction of the contour's equivalent radius
  /// P(c)/(2π). Proportional to the contour, so g is scale invariant and a thin finger and a
  /// thick leg are measured alike; 1 puts the sphere at the size of the tube it sits on (below 2
  /// the sphere cuts a tube in one ring).
  double curvature_radius = 0.75;
  /// Points per contour at which the index is evaluated (a quadrature of the length-weighted mean:
  /// the contour is cut into this many pieces of equal length, each represented by its middle
  /// point). 0 evaluates every contour point, as the paper does.
  std::uint32_t curvature_points = 8;
  /// The index is evaluated on contours at least this many contour radii apart along the arc (its
  /// centroids), and interpolated linearly in f between them: g varies on the scale of the sphere,
  /// so denser evaluation only repeats work (each surface point would be inside ~R/spacing balls).
  /// 0 evaluates every sample.
  double curvature_spacing = 0.25;
  bool compute_curvature = true;
};

/// Every measure of every sample: out[a][i] for samples[a][i]. `graph` is the graph the samples
/// belong to (its face_arc gives the swept area). The curvature index queries run in parallel.
std::vector<std::vector<ContourMeasures>> compute_contour_measures(
    const CurvatureIndexer& indexer, const ScalarField& field, const ReebGraph& graph,
    const std::vector<std::vector<ContourSample>>& samples, const MeasureParams& params = {});

/// The exact total length of the level set f = c for each of `levels` (any order), by one sweep
/// over the faces: inside a triangle the length of the level segment is linear in c between
/// consecutive corner values, so each face adds its two linear pieces to the levels inside its
/// range (binary search). O(F log L + Σ contour sizes). Faces with a repeated id are skipped.
std::vector<double> level_set_length(const Mesh& mesh, const ScalarField& field,
                                     std::span<const double> levels);

}  // namespace reebshape
