/// \file
/// A typed specification of the Morse function f, and its computation: what `--field features`,
/// `height --axis 0,0,1`, `geodesic --sources 3,7` or a file of values mean, for the CLI, the
/// Python module and the viewer alike (one parser, one set of defaults).
///
/// Inputs: a mesh, its topology, a FieldSpec.
/// Outputs: ComputedField (the ScalarField with its total order, the feature points when they were
/// computed, details for reports).
/// Throws: InputError on bad parameters (unknown type, axis, out-of-range sources, a wrong number
/// of given values, non-finite given values); Error when a computed field has a NaN.
/// Cost: that of the field (heat method: one factorization, then two solves per query).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "reebshape/fields/feature_points.hpp"
#include "reebshape/fields/geodesic_heat.hpp"
#include "reebshape/fields/scalar_field.hpp"
#include "reebshape/mesh/mesh.hpp"
#include "reebshape/mesh/topology.hpp"

namespace reebshape {

enum class FieldKind : std::uint8_t {
  height,           ///< projection on `axis`
  geodesic,         ///< heat-method distance to `sources`
  dijkstra,         ///< shortest paths along edges to `sources`
  exact,            ///< exact polyhedral distance to `sources`
  features,         ///< distance to the feature points, [0, 1] per component (the default)
  integral,         ///< Hilaga et al.'s integral geodesic, [0, 1]
  gaussian,         ///< angle defect
  mean,             ///< cotangent mean curvature
  curvature_index,  ///< Mortara et al.'s blown sphere at `radius`
  given,            ///< `values`, one per vertex (e.g. read from a file by the caller)
};

/// "height", ..., "curvature-index" (the CLI's spelling); "given" for values.
std::string_view field_kind_name(FieldKind kind);
/// The kind named `name` (as field_kind_name spells it, "given" excepted), or nullopt.
std::optional<FieldKind> field_kind_from_name(std::string_view name);
/// The names field_kind_from_name accepts, in the order the CLI lists them.
const std::vector<std::string>& field_kind_names();

struct FieldSpec {
  FieldKind kind = FieldKind::features;
  Vec3 axis{0, 1, 0};                      ///< height
  std::vector<std::uint32_t> sources{0};   ///< geodesic, dijkstra, exact
  double radius = 0.02;                    ///< curvature_index: fraction of the bounding-box diagonal
  HeatGeodesicParams heat;                 ///< geodesic, features, integral
  std::size_t base_vertices = 100;         ///< integral
  FeaturePointParams features;             ///< features
  std::vector<double> values;              ///< given: one finite value per vertex
  std::string name;                        ///< given: the field's name (e.g. the file name)
  std::string file;                        ///< given: where the values came from (for reports)
};

/// A direction: "x", "y", "z" or "a,b,c". Throws InputError("--axis: ...") otherwise.
Vec3 parse_axis(std::string_view text);
/// "i,j,..." vertex ids below vertex_count. Throws InputError("--sources: ...") otherwise.
std::vector<std::uint32_t> parse_sources(std::string_view text, std::size_t vertex_count);

/// Whether the kind uses sources, the heat method.
bool uses_sources(FieldKind kind);
bool uses_heat(FieldKind kind);

struct ComputedField {
  ScalarField field;  ///< name = field_kind_name(kind), or spec.name for given values
  /// features only: the feature points (sorted by component, then id) and their components.
  std::vector<std::uint32_t> feature_vertices;
  std::vector<std::uint32_t> feature_component;
  std::size_t base_vertices = 0;  ///< integral: base vertices used
  double radius = 0;              ///< curvature_index: the sphere radius in mesh units
  double heat_setup_seconds = 0;  ///< 0 when the heat method was not used
};

/// Computes f as the spec says. Vertices of a component without a source get +infinity.
ComputedField compute_field(const Mesh& mesh, const Topology& topology, const FieldSpec& spec);

}  // namespace reebshape
