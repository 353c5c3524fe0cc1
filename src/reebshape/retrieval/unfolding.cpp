#include "reebshape/retrieval/unfolding.hpp"

#include <Eigen/SparseCholesky>
#include <Eigen/SparseLU>
#include <algorithm>
#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "reebshape/mesh/analysis.hpp"
#include "reebshape/mesh/topology.hpp"

namespace reebshape {

namespace {

using SparseMatrix = Eigen::SparseMatrix<double>;
using Triplet = Eigen::Triplet<double>;

double signed_area_2d(const std::array<double, 2>& a, const std::array<double, 2>& b, const std::array<double, 2>& c) {
  return 0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]));
}

/// Angle at corner p of the triangle (p, q, r), robust for slivers (atan2 of |cross| and dot).
double corner_angle(Vec3 p, Vec3 q, Vec3 r) {
  const Vec3 u = q - p, v = r - p;
  return std::atan2(norm(cross(u, v)), dot(u, v));
}

/// Directed edge weights w(i -> j) of one triangle's contribution, for the chosen method.
/// Uniform (Tutte 1963), mean value (Floater 2003: tan(θ/2)/|x_i − x_j| for both angles at i
/// beside edge ij), cotangent (Pinkall–Polthier 1993: (cot α + cot β)/2 of the angles opposite ij).
void add_triangle_weights(const Mesh& mesh, const Triangle& t, UnfoldingMethod method, std::vector<Triplet>& w) {
  for (int k = 0; k < 3; ++k) {
    const std::uint32_t i = t[k], j = t[(k + 1) % 3], l = t[(k + 2) % 3];
    const Vec3 pi = mesh.positions[i], pj = mesh.positions[j], pl = mesh.positions[l];
    switch (method) {
      case UnfoldingMethod::tutte:
        // Each interior edge is seen by two triangles: half a unit from each.
        w.emplace_back(i, j, 0.5);
        w.emplace_back(j, i, 0.5);
        break;
      case UnfoldingMethod::mean_value: {
        const double half_tan = std::tan(0.5 * corner_angle(pi, pj, pl));
        const double lij = norm(pj - pi), lil = norm(pl - pi);
        if (lij > 0) w.emplace_back(i, j, half_tan / lij);
        if (lil > 0) w.emplace_back(i, l, half_tan / lil);
        break;
      }
      case UnfoldingMethod::harmonic: {
        // The angle at l is opposite the edge ij.
        const Vec3 u = pi - pl, v = pj - pl;
        const double s = norm(cross(u, v));
        if (s > 0) {
          const double half_cot = 0.5 * dot(u, v) / s;
          w.emplace_back(i, j, half_cot);
          w.emplace_back(j, i, half_cot);
        }
        break;
      }
    }
  }
}

/// Places `loop` on the circle of radius r by arc length, starting at angle `start`, turning
/// counter-clockwise when ccw.
void place_loop(const Mesh& mesh, const std::vector<std::uint32_t>& loop, double r, double start, bool ccw,
                std::vector<std::array<double, 2>>& uv) {
  const std::size_t n = loop.size();
  std::vector<double> cumulative(n + 1, 0.0);
  for (std::size_t k = 0; k < n; ++k)
    cumulative[k + 1] = cumulative[k] + norm(mesh.positions[loop[(k + 1) % n]] - mesh.positions[loop[k]]);
  const double total = cumulative[n];
  for (std::size_t k = 0; k < n; ++k) {
    // A loop of zero length (all its vertices at one point) is spread evenly.
    const double s = total > 0 ? cumulative[k] / total : static_cast<double>(k) / static_cast<double>(n);
    const double angle = start + (ccw ? 1.0 : -1.0) * 2.0 * std::numbers::pi * s;
    uv[loop[k]] = {r * std::cos(angle), r * std::sin(angle)};
  }
}

struct InteriorSystem {
  std::vector<std::int64_t> interior_index;  // per vertex: row, or -1 (boundary or unreferenced)
  std::vector<std::uint32_t> interior;
  SparseMatrix weights;  // V x V, w(i, j) summed over triangles
};

InteriorSystem weight_system(const Mesh& chart, const std::vector<bool>& fixed, UnfoldingMethod method) {
  InteriorSystem s;
  const std::size_t nv = chart.vertex_count();
  std::vector<Triplet> w;
  w.reserve(chart.face_count() * 6);
  std::vector<bool> referenced(nv, false);
  for (const Triangle& t : chart.triangles) {
    if (!is_proper(t)) continue;
    add_triangle_weights(chart, t, method, w);
    for (std::uint32_t v : t) referenced[v] = true;
  }
  s.weights.resize(static_cast<Eigen::Index>(nv), static_cast<Eigen::Index>(nv));
  s.weights.setFromTriplets(w.begin(), w.end());
  s.interior_index.assign(nv, -1);
  for (std::uint32_t v = 0; v < nv; ++v) {
    if (referenced[v] && !fixed[v]) {
      s.interior_index[v] = static_cast<std::int64_t>(s.interior.size());
      s.interior.push_back(v);
    }
  }
  return s;
}

/// Solves Σ_j w_ij (x_i − x_j) = 0 at interior vertices, boundary positions fixed. Returns false
/// when the factorization fails (then uv is unchanged for interior vertices).
bool solve_interior(const InteriorSystem& s, UnfoldingMethod method, std::vector<std::array<double, 2>>& uv) {
  const auto n = static_cast<Eigen::Index>(s.interior.size());
  if (n == 0) return true;
  // Row sums over all neighbours; a small uniform floor keeps rows of degenerate triangles
  // (zero angles, zero lengths) from vanishing, so the system stays non-singular.
  std::vector<Triplet> a;
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(n, 2);
  std::vector<double> diag(static_cast<std::size_t>(n), 0.0);
  double mean_weight = 0;
  std::size_t count = 0;
  for (Eigen::Index col = 0; col < s.weights.outerSize(); ++col)
    for (SparseMatrix::InnerIterator it(s.weights, col); it; ++it)
      if (std::isfinite(it.value())) mean_weight += std::abs(it.value()), ++count;
  const double floor = count > 0 && mean_weight > 0 ? 1e-9 * mean_weight / static_cast<double>(count) : 1e-9;
  for (Eigen::Index col = 0; col < s.weights.outerSize(); ++col) {
    for (SparseMatrix::InnerIterator it(s.weights, col); it; ++it) {
      const auto i = static_cast<std::uint32_t>(it.row()), j = static_cast<std::uint32_t>(it.col());
      if (i == j) continue;
      const std::int64_t ri = s.interior_index[i];
      if (ri < 0) continue;
      const double wij = (std::isfinite(it.value()) ? it.value() : 0.0) + floor;
      diag[static_cast<std::size_t>(ri)] += wij;
      const std::int64_t rj = s.interior_index[j];
      if (rj >= 0) {
        a.emplace_back(ri, rj, -wij);
      } else {
        rhs(ri, 0) += wij * uv[j][0];
        rhs(ri, 1) += wij * uv[j][1];
      }
    }
  }
  for (Eigen::Index r = 0; r < n; ++r) a.emplace_back(r, r, diag[static_cast<std::size_t>(r)]);
  SparseMatrix m(n, n);
  m.setFromTriplets(a.begin(), a.end());
  Eigen::MatrixXd x;
  if (method == UnfoldingMethod::mean_value) {
    // Mean value weights are not symmetric: LU.
    Eigen::SparseLU<SparseMatrix> lu;
    lu.compute(m);
    if (lu.info() != Eigen::Success) return false;
    x = lu.solve(rhs);
  } else {
    Eigen::SimplicialLDLT<SparseMatrix> ldlt;
    ldlt.compute(m);
    if (ldlt.info() != Eigen::Success) return false;
    x = ldlt.solve(rhs);
  }
  if (!x.allFinite()) return false;
  for (Eigen::Index r = 0; r < n; ++r) uv[s.interior[static_cast<std::size_t>(r)]] = {x(r, 0), x(r, 1)};
  return true;
}

/// The conformal inner radius of an annulus: exp(−2π / E(u)), u harmonic (cotangent weights),
/// 0 on the inner loop and 1 on the outer. NaN when it cannot be computed.
double conformal_inner_radius(const Mesh& chart, const std::vector<bool>& fixed, const std::vector<std::uint32_t>& outer,
                              const std::vector<std::uint32_t>& inner) {
  std::vector<std::array<double, 2>> u(chart.vertex_count(), {0.0, 0.0});
  for (std::uint32_t v : outer) u[v] = {1.0, 0.0};
  for (std::uint32_t v : inner) u[v] = {0.0, 0.0};
  const InteriorSystem s = weight_system(chart, fixed, UnfoldingMethod::harmonic);
  if (!solve_interior(s, UnfoldingMethod::harmonic, u)) return std::numeric_limits<double>::quiet_NaN();
  // Dirichlet energy Σ over edges of w_ij (u_i − u_j)², each edge counted once (w is symmetric).
  double energy = 0;
  for (Eigen::Index col = 0; col < s.weights.outerSize(); ++col)
    for (SparseMatrix::InnerIterator it(s.weights, col); it; ++it)
      if (it.row() < it.col()) {
        const double d = u[static_cast<std::size_t>(it.row())][0] - u[static_cast<std::size_t>(it.col())][0];
        energy += it.value() * d * d;
      }
  if (!(energy > 0)) return std::numeric_limits<double>::quiet_NaN();
  return std::exp(-2.0 * std::numbers::pi / energy);
}

std::size_t flipped_triangles(const Mesh& chart, const std::vector<std::array<double, 2>>& uv) {
  std::size_t positive = 0, negative = 0;
  for (const Triangle& t : chart.triangles) {
    if (!is_proper(t)) continue;
    const double a = signed_area_2d(uv[t[0]], uv[t[1]], uv[t[2]]);
    if (a > 0) ++positive;
    if (a < 0) ++negative;
  }
  return std::min(positive, negative);
}

double loop_mean(const std::vector<std::uint32_t>& loop, std::span<const double> f) {
  double s = 0;
  for (std::uint32_t v : loop) s += f[v];
  return loop.empty() ? 0.0 : s / static_cast<double>(loop.size());
}

}  // namespace

std::string_view unfolding_method_name(UnfoldingMethod method) {
  switch (method) {
    case UnfoldingMethod::tutte: return "tutte";
    case UnfoldingMethod::mean_value: return "mean-value";
    case UnfoldingMethod::harmonic: return "harmonic";
  }
  return "?";
}

std::optional<UnfoldingMethod> parse_unfolding_method(std::string_view name) {
  for (UnfoldingMethod m : {UnfoldingMethod::tutte, UnfoldingMethod::mean_value, UnfoldingMethod::harmonic})
    if (unfolding_method_name(m) == name) return m;
  return std::nullopt;
}

ChartUnfolding unfold_chart(const Mesh& chart, std::span<const double> f, const UnfoldParams& params) {
  ChartUnfolding out;
  if (f.size() != chart.vertex_count()) {
    out.why = fmt::format("{} values for {} vertices", f.size(), chart.vertex_count());
    return out;
  }
  const Topology topology = compute_topology(chart);
  std::size_t referenced = 0, proper = 0;
  for (std::uint32_t c : topology.vertex_component) referenced += c != kInvalid;
  for (const Triangle& t : chart.triangles) proper += is_proper(t);
  out.euler_characteristic = static_cast<int>(referenced) - static_cast<int>(topology.edges.size()) + static_cast<int>(proper);
  std::size_t closed = 0;
  for (bool c : topology.boundary_loop_closed) closed += c;
  out.boundary_loops = static_cast<std::uint32_t>(topology.boundary_loops.size());
  const bool manifold = topology.non_manifold_edges.empty() && topology.non_manifold_vertices.empty() &&
                        closed == topology.boundary_loops.size() && topology.component_count == 1 &&
                        proper == chart.face_count();
  const bool disk = manifold && out.boundary_loops == 1 && out.euler_characteristic == 1;
  const bool annulus = manifold && out.boundary_loops == 2 && out.euler_characteristic == 0;
  if (!disk && !annulus) {
    out.why = fmt::format("not a disk or an annulus: {} boundary loops, Euler characteristic {}, {} components{}",
                          out.boundary_loops, out.euler_characteristic, topology.component_count,
                          manifold ? "" : ", not manifold");
    return out;
  }

  std::vector<std::array<double, 2>> uv(chart.vertex_count(), {0.0, 0.0});
  std::vector<bool> fixed(chart.vertex_count(), false);
  for (const auto& loop : topology.boundary_loops)
    for (std::uint32_t v : loop) fixed[v] = true;

  const InteriorSystem system = weight_system(chart, fixed, params.method);
  out.loops = topology.boundary_loops;
  if (disk) {
    place_loop(chart, topology.boundary_loops[0], 1.0, 0.0, true, uv);
    if (!solve_interior(system, params.method, uv)) {
      out.why = "the unfolding's linear system could not be solved";
      return out;
    }
    out.ok = true;
    out.uv = std::move(uv);
    return out;
  }

  // Annulus: the loop of lower f outside.
  const bool first_outer = loop_mean(topology.boundary_loops[0], f) <= loop_mean(topology.boundary_loops[1], f);
  const auto& outer = topology.boundary_loops[first_outer ? 0 : 1];
  const auto& inner = topology.boundary_loops[first_outer ? 1 : 0];
  double rho = conformal_inner_radius(chart, fixed, outer, inner);
  if (!std::isfinite(rho)) rho = 0.5;
  rho = std::clamp(rho, kMinInnerRadius, kMaxInnerRadius);
  out.inner_radius = rho;
  // Start the inner loop at its vertex nearest (in 3D) to the outer loop's start, so the map is
  // not twisted. Both loops follow their faces' direction, so on a consistently oriented chart
  // the inner circle turns the other way; an inconsistently oriented input may need the other
  // sense, so the sense with fewer flipped triangles is kept.
  std::size_t start = 0;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < inner.size(); ++k) {
    const double d = norm(chart.positions[inner[k]] - chart.positions[outer[0]]);
    if (d < best) best = d, start = k;
  }
  std::vector<std::uint32_t> inner_from_start(inner.begin() + static_cast<std::ptrdiff_t>(start), inner.end());
  inner_from_start.insert(inner_from_start.end(), inner.begin(), inner.begin() + static_cast<std::ptrdiff_t>(start));
  place_loop(chart, outer, 1.0, 0.0, true, uv);
  std::vector<std::array<double, 2>> best_uv;
  std::size_t best_flips = std::numeric_limits<std::size_t>::max();
  for (bool inner_ccw : {false, true}) {
    std::vector<std::array<double, 2>> trial = uv;
    place_loop(chart, inner_from_start, rho, 0.0, inner_ccw, trial);
    if (!solve_interior(system, params.method, trial)) continue;
    const std::size_t flips = flipped_triangles(chart, trial);
    if (flips < best_flips) best_flips = flips, best_uv = std::move(trial);
    if (best_flips == 0) break;
  }
  if (best_uv.empty()) {
    out.why = "the unfolding's linear system could not be solved";
    return out;
  }
  out.ok = true;
  out.uv = std::move(best_uv);
  if (!first_outer) std::swap(out.loops[0], out.loops[1]);
  return out;
}

std::vector<double> area_distortion(const Mesh& chart, std::span<const std::array<double, 2>> uv) {
  const std::size_t nf = chart.face_count();
  std::vector<double> a3(nf, 0.0), a2(nf, 0.0);
  double s3 = 0, s2 = 0;
  for (std::size_t t = 0; t < nf; ++t) {
    const Triangle& tri = chart.triangles[t];
    if (!is_proper(tri)) continue;
    a3[t] = triangle_area(chart, t);
    a2[t] = std::abs(signed_area_2d(uv[tri[0]], uv[tri[1]], uv[tri[2]]));
    s3 += a3[t];
    s2 += a2[t];
  }
  std::vector<double> lambda(nf, std::numeric_limits<double>::quiet_NaN());
  if (!(s3 > 0) || !(s2 > 0)) return lambda;
  for (std::size_t t = 0; t < nf; ++t)
    if (a2[t] > 0) lambda[t] = (a3[t] / s3) / (a2[t] / s2);
  return lambda;
}

}  // namespace reebshape
