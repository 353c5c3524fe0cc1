/// \file
/// Unfolding of a Reeb chart onto a canonical planar domain (Tierny, Vandeborre, Daoudi, EG 2007).
///
/// A disk (one boundary loop) goes onto the unit disk, its boundary onto the circle by arc length;
/// an annulus (two loops) onto the planar annulus ρ ≤ |x| ≤ 1, each loop onto its circle by arc
/// length, the loop of lower f outside. The interior solves a linear system whose weights are the
/// UnfoldingMethod's (Tutte 1963, uniform; Floater 2003, mean value; Pinkall–Polthier 1993,
/// cotangent = discrete harmonic/conformal), with the Eigen/CHOLMOD stack.
///
/// The inner radius ρ of an annulus is its conformal one: with u harmonic, 0 on the inner loop and
/// 1 on the outer, a planar annulus ρ < |x| < 1 has Dirichlet energy 2π / ln(1/ρ), so ρ =
/// exp(−2π / E(u)) is the radius of the planar annulus conformally equivalent to the chart (a long
/// tube gets a small ρ, a short wide ring one near 1); clamped to [kMinInnerRadius, kMaxInnerRadius].
/// This departs from the paper, which does not say how ρ is chosen.
///
/// Inputs: a chart mesh (any triangle mesh) and its per-vertex f.
/// Outputs: ChartUnfolding (2D position per vertex), or ok = false when the chart is not a disk or
/// an annulus (then no positions) or the solve fails.
/// Throws: nothing (a chart that cannot be unfolded is reported, not thrown).
/// Cost: one sparse factorization of the chart's interior (two for an annulus with harmonic ρ).
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <optional>
#include <vector>

#include "reebshape/mesh/mesh.hpp"

namespace reebshape {

enum class UnfoldingMethod : std::uint8_t { tutte, mean_value, harmonic };
std::string_view unfolding_method_name(UnfoldingMethod method);
/// "tutte", "mean-value", "harmonic"; nullopt otherwise.
std::optional<UnfoldingMethod> parse_unfolding_method(std::string_view name);

inline constexpr double kMinInnerRadius = 0.02;
inline constexpr double kMaxInnerRadius = 0.9;

struct UnfoldParams {
  UnfoldingMethod method = UnfoldingMethod::mean_value;
};

struct ChartUnfolding {
  bool ok = false;
  std::string why;  ///< when !ok: what the chart is
  std::uint32_t boundary_loops = 0;
  int euler_characteristic = 0;
  double inner_radius = 0;  ///< annulus: ρ; disk: 0
  /// The chart's boundary loops (Topology::boundary_loops), the outer one first when ok.
  std::vector<std::vector<std::uint32_t>> loops;
  std::vector<std::array<double, 2>> uv;  ///< per chart vertex (when ok)
};

/// Unfolds `chart` (vertices with values `f`, one per vertex). Unreferenced vertices get (0, 0).
ChartUnfolding unfold_chart(const Mesh& chart, std::span<const double> f, const UnfoldParams& params = {});

/// Per triangle: λ = (A3D / ΣA3D) / (A2D / ΣA2D), the area distortion of the map (NaN for a
/// triangle of zero 2D area). 1 everywhere for a map that scales all areas alike.
std::vector<double> area_distortion(const Mesh& chart, std::span<const std::array<double, 2>> uv);

}  // namespace reebshape
