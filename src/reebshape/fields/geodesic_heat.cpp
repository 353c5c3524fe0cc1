#include "reebshape/fields/geodesic_heat.hpp"

#include <cholmod.h>
#include <fmt/format.h>
#include <tbb/parallel_invoke.h>

#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <mutex>
#include <numeric>
#include <queue>
#include <utility>

#include "reebshape/common/error.hpp"
#include "reebshape/common/parallel.hpp"
#include "reebshape/fields/blas_info.hpp"
#include "reebshape/fields/laplacian.hpp"
#include "reebshape/mesh/union_find.hpp"

namespace reebshape {
namespace {

using u32 = std::uint32_t;
constexpr double kInf = std::numeric_limits<double>::infinity();

// The implicit Euler heat kernel decays like exp(-d / sqrt(t)) = exp(-d / h): past ~700 edge
// lengths from the sources it would underflow. Scaling the source up keeps far values
// representable; only the direction of grad u is used, so the scale is free.
constexpr double kSourceScale = 1e200;

// One Cholesky factor with its own cholmod_common, so that factors can be computed in parallel.
class CholmodFactor {
 public:
  CholmodFactor() {
    cholmod_start(&c_);
    c_.supernodal = CHOLMOD_SUPERNODAL;
    c_.print = 0;  // errors are reported by exceptions
  }
  ~CholmodFactor() {
    cholmod_free_dense(&x_, &c_);
    cholmod_free_dense(&y_, &c_);
    cholmod_free_dense(&e_, &c_);
    cholmod_free_factor(&factor_, &c_);
    cholmod_finish(&c_);
  }
  CholmodFactor(const CholmodFactor&) = delete;
  CholmodFactor& operator=(const CholmodFactor&) = delete;

  // a: lower triangle of a symmetric positive definite matrix. perm: a fill-reducing ordering,
  // or empty for CHOLMOD's choice (AMD, METIS when AMD does badly).
  void factorize(Eigen::SparseMatrix<double>& a, std::vector<int>& perm) {
    cholmod_sparse view = as_cholmod(a);
    if (!perm.empty()) {
      c_.nmethods = 1;
      c_.method[0].ordering = CHOLMOD_GIVEN;
      factor_ = cholmod_analyze_p(&view, perm.data(), nullptr, 0, &c_);
    } else {
      factor_ = cholmod_analyze(&view, &c_);
    }
    if (!factor_) throw Error(fmt::format("CHOLMOD analysis failed (status {})", c_.status));
    // The analysis (ordering, symbolic factor) calls no BLAS and may run side by side; the
    // numeric factorization is serialized when the BLAS is not thread safe (blas_info.hpp).
    const auto blas = lock_blas_if_unsafe();
    if (!cholmod_factorize(&view, factor_, &c_) || c_.status != CHOLMOD_OK)
      throw Error(fmt::format("CHOLMOD factorization failed (status {}; BLAS: {})", c_.status,
                              blas_description(blas_info())));
  }
  // Solves A x = b; the result stays valid until the next solve. The workspaces are kept
  // between calls: fresh pages cost more than the solve on some virtual machines.
  const double* solve(const Eigen::VectorXd& b) {
    cholmod_dense rhs{};
    rhs.nrow = static_cast<std::size_t>(b.size());
    rhs.ncol = 1;
    rhs.nzmax = rhs.nrow;
    rhs.d = rhs.nrow;
    rhs.x = const_cast<double*>(b.data());
    rhs.xtype = CHOLMOD_REAL;
    rhs.dtype = CHOLMOD_DOUBLE;
    const auto blas = lock_blas_if_unsafe();  // the supernodal solve calls dtrsv and dgemv
    if (!cholmod_solve2(CHOLMOD_A, factor_, &rhs, nullptr, &x_, nullptr, &y_, &e_, &c_))
      throw Error(fmt::format("CHOLMOD solve failed (status {})", c_.status));
    return static_cast<const double*>(x_->x);
  }

 private:
  static cholmod_sparse as_cholmod(Eigen::SparseMatrix<double>& a) {
    a.makeCompressed();
    cholmod_sparse s{};
    s.nrow = s.ncol = static_cast<std::size_t>(a.rows());
    s.nzmax = static_cast<std::size_t>(a.nonZeros());
    s.p = a.outerIndexPtr();
    s.i = a.innerIndexPtr();
    s.x = a.valuePtr();
    s.stype = -1;  // symmetric, lower triangle stored
    s.itype = CHOLMOD_INT;
    s.xtype = CHOLMOD_REAL;
    s.dtype = CHOLMOD_DOUBLE;
    s.sorted = 1;
    s.packed = 1;
    return s;
  }
  cholmod_common c_{};
  cholmod_factor* factor_ = nullptr;
  cholmod_dense *x_ = nullptr, *y_ = nullptr, *e_ = nullptr;
};

// Geometric nested dissection (George 1973; Miller, Teng, Thurston, Vavasis 1997 for
// geometric separators): split the vertices at the median of the longest axis of their box,
// take as separator the vertices of the side with fewer of them that touch the other side,
// recurse, number separators last. O(n log n) and, on surface meshes, close to METIS's fill
// at a fraction of its cost (AMD alone leaves about twice the flops of either on grids).
std::vector<int> geometric_nested_dissection(const Mesh& mesh, const Csr& adjacency) {
  const std::size_t nv = mesh.vertex_count();
  std::vector<int> order;
  order.reserve(nv);
  std::vector<u32> region(nv, 0);  // vertices of the part being split carry its id
  std::vector<u32> all(nv);
  std::iota(all.begin(), all.end(), u32{0});
  u32 next_region = 1;
  constexpr std::size_t kLeaf = 64;
  const std::function<void(std::vector<u32>&, u32)> dissect = [&](std::vector<u32>& part, u32 id) {
    if (part.size() <= kLeaf) {
      for (const u32 v : part) order.push_back(static_cast<int>(v));
      return;
    }
    // Try the three axes; keep the cut with the smallest separator.
    const std::size_t half = part.size() / 2;
    const u32 left_id = next_region++, right_id = next_region++;
    const auto touches = [&](u32 v, u32 other) {
      for (const u32 w : adjacency.row(v))
        if (region[w] == other) return true;
      return false;
    };
    const auto cut = [&](int axis) {  // returns the separator size; leaves regions labelled
      std::nth_element(part.begin(), part.begin() + static_cast<std::ptrdiff_t>(half), part.end(),
                       [&](u32 a, u32 b) {
                         const double xa = mesh.positions[a][axis], xb = mesh.positions[b][axis];
                         return xa < xb || (!(xa >= xb) && a < b);  // a total order even with NaN
                       });
      for (std::size_t i = 0; i < part.size(); ++i) region[part[i]] = i < half ? left_id : right_id;
      std::size_t touch[2] = {0, 0};
      for (std::size_t i = 0; i < part.size(); ++i)
        touch[i >= half] += touches(part[i], i < half ? right_id : left_id);
      return std::pair{std::min(touch[0], touch[1]), touch[0] <= touch[1] ? left_id : right_id};
    };
    int best_axis = 0;
    std::size_t best = std::numeric_limits<std::size_t>::max();
    for (int axis = 0; axis < 3; ++axis) {
      const std::size_t size = cut(axis).first;
      if (size < best) best = size, best_axis = axis;
    }
    const u32 sep_side = cut(best_axis).second;
    const u32 other_side = sep_side == left_id ? right_id : left_id;
    std::vector<u32> left, right, sep;
    for (const u32 v : part) {
      if (region[v] == sep_side && touches(v, other_side)) {
        sep.push_back(v);
      } else {
        (region[v] == left_id ? left : right).push_back(v);
      }
    }
    for (const u32 v : sep) region[v] = id;  // out of both halves
    std::vector<u32>().swap(part);
    dissect(left, left_id);
    dissect(right, right_id);
    for (const u32 v : sep) order.push_back(static_cast<int>(v));
  };
  dissect(all, 0);
  return order;
}

}  // namespace

struct HeatGeodesicSolver::Impl {
  HeatGeodesicInfo info;
  std::vector<Triangle> faces;  // of the triangulation the operators live on
  std::vector<bool> face_used;
  std::vector<std::array<std::array<double, 2>, 3>> half_grad;
  std::vector<u32> component;        // per vertex, kInvalid when on no used face
  std::vector<u32> pin;              // per component
  std::vector<bool> boundary;        // per vertex
  std::vector<double> source_value;  // per vertex: the right-hand side entry of a source
  bool dirichlet = false;
  // Edge graph for the Dijkstra fix-up; empty when every reachable vertex is on a used face of
  // the same component as its neighbours (the usual case).
  Csr graph;
  std::vector<double> graph_length;
  CholmodFactor heat, heat_dirichlet, poisson;
  Eigen::VectorXd rhs, u_average, div;  // query buffers, reused (under the mutex)
  std::mutex mutex;
};

HeatGeodesicSolver::HeatGeodesicSolver(const Mesh& mesh, const HeatGeodesicParams& params)
    : HeatGeodesicSolver(mesh, compute_topology(mesh), params) {}

// Long (about 165 lines): the set-up is one sequence (time step, components and pinned vertices,
// boundary, the three systems and their factorizations), each step filling the Impl that the next
// steps and the queries read.
HeatGeodesicSolver::HeatGeodesicSolver(const Mesh& mesh, const Topology& topology,
                                       const HeatGeodesicParams& params)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  const std::size_t nv = mesh.vertex_count(), nf = mesh.face_count();
  if (topology.vertex_count != nv || topology.face_count != nf)
    throw Error("HeatGeodesicSolver: topology does not match the mesh");
  if (!(params.time_step_factor > 0) || !std::isfinite(params.time_step_factor))
    throw InputError(
        fmt::format("heat method time step factor must be positive, got {}", params.time_step_factor));

  LengthTriangulation tri;
  if (params.intrinsic_delaunay) {
    IntrinsicDelaunayReport report;
    IntrinsicDelaunayParams dp = params.delaunay;
    dp.degenerate_epsilon = params.degenerate_epsilon;
    tri = intrinsic_delaunay(mesh, topology, dp, &report);
    m.info.flips = report.flips;
  } else {
    tri = length_triangulation(mesh);
  }
  // h from the sides of the mesh's own non-degenerate faces (flips change the triangulation,
  // not the sampling; degenerate faces should not change the time step).
  double sum = 0;
  std::size_t count = 0;
  std::vector<bool> face_ok(nf, false);
  for (std::size_t f = 0; f < nf; ++f) {
    const Triangle& tr = mesh.triangles[f];
    double l[3];
    for (int k = 0; k < 3; ++k) l[k] = norm(mesh.positions[tr[(k + 1) % 3]] - mesh.positions[tr[k]]);
    const double lmax = std::max({l[0], l[1], l[2]});
    if (tr[0] == tr[1] || tr[1] == tr[2] || tr[2] == tr[0] || !std::isfinite(lmax) ||
        !(area_from_lengths(l[0], l[1], l[2]) > params.degenerate_epsilon * lmax * lmax))
      continue;
    face_ok[f] = true;
    sum += l[0] + l[1] + l[2];
    count += 3;
  }
  const double h = count ? sum / static_cast<double>(count) : 0;
  const double t = params.time_step_factor * h * h;

  CotanParams cp;
  cp.degenerate_epsilon = params.degenerate_epsilon;
  CotanOperators ops = assemble_cotan_operators(tri, cp);
  m.faces = std::move(tri.triangles);
  m.face_used = std::move(ops.face_used);
  m.half_grad = std::move(ops.half_grad);

  // Components through used faces; the lowest vertex of each is pinned.
  std::vector<u32> parent(nv);
  detail::make_sets(parent);
  std::vector<bool> on_face(nv, false);
  for (std::size_t f = 0; f < nf; ++f) {
    if (!m.face_used[f]) continue;
    const Triangle& tr = m.faces[f];
    for (int k = 0; k < 3; ++k) on_face[tr[k]] = true;
    for (int k = 1; k < 3; ++k) {
      detail::unite_lowest(parent, tr[0], tr[k]);  // the root stays the lowest id
    }
  }
  m.component.assign(nv, kInvalid);
  for (u32 v = 0; v < nv; ++v) {
    if (!on_face[v]) continue;
    const u32 r = detail::find_root(parent, v);
    if (r == v) {
      m.component[v] = static_cast<u32>(m.pin.size());
      m.pin.push_back(v);
    } else {
      m.component[v] = m.component[r];  // r < v was numbered already
    }
  }

  // Boundary: edges with exactly one non-degenerate face (flips never touch them).
  m.boundary.assign(nv, false);
  for (std::size_t e = 0; e < topology.edges.size(); ++e) {
    int used = 0;
    for (const u32 f : topology.edge_faces.row(e)) used += face_ok[f];
    if (used == 1) m.boundary[topology.edges[e][0]] = m.boundary[topology.edges[e][1]] = true;
  }
  std::size_t boundary_count = 0;
  for (u32 v = 0; v < nv; ++v) boundary_count += m.boundary[v] && on_face[v];
  m.dirichlet = params.average_boundary_conditions && boundary_count > 0;

  // The Dijkstra fix-up is needed only if some vertex on no used face has an edge, or some
  // topological component splits into several used-face components.
  bool fixup = false;
  std::vector<u32> first_component(topology.component_count, kInvalid);
  for (u32 v = 0; v < nv && !fixup; ++v) {
    const u32 tc = topology.vertex_component[v];
    if (tc == kInvalid) continue;
    if (m.component[v] == kInvalid) {
      fixup = !topology.vertex_vertices.row(v).empty();
    } else if (first_component[tc] == kInvalid) {
      first_component[tc] = m.component[v];
    } else {
      fixup = first_component[tc] != m.component[v];
    }
  }
  if (fixup) {
    m.graph = topology.vertex_vertices;
    m.graph_length.resize(m.graph.values.size());
    for (u32 v = 0; v < nv; ++v)
      for (u32 p = m.graph.offsets[v]; p < m.graph.offsets[v + 1]; ++p)
        m.graph_length[p] = norm(mesh.positions[m.graph.values[p]] - mesh.positions[v]);
  }

  // The three systems share K's pattern (every diagonal present, lower triangle).
  Eigen::SparseMatrix<double>& k = ops.stiffness;
  const int* outer = k.outerIndexPtr();
  const int* inner = k.innerIndexPtr();
  std::vector<bool> pinned(nv, false);
  for (const u32 p : m.pin) pinned[p] = true;
  // Rows and columns of `fixed` vertices become the identity.
  const auto build = [&](Eigen::SparseMatrix<double>& out, double k_scale, bool with_mass,
                         const std::vector<bool>* fixed) {
    out = k;
    double* val = out.valuePtr();
    for (Eigen::Index j = 0; j < k.outerSize(); ++j) {
      const u32 cj = static_cast<u32>(j);
      const bool free_j = on_face[cj] && !(fixed && (*fixed)[cj]);
      for (int p = outer[j]; p < outer[j + 1]; ++p) {
        const u32 i = static_cast<u32>(inner[p]);
        const bool free_i = on_face[i] && !(fixed && (*fixed)[i]);
        if (i == cj) {
          val[p] = free_j ? k_scale * val[p] + (with_mass ? ops.mass[j] : 0.0) : 1.0;
        } else {
          val[p] = free_i && free_j ? k_scale * val[p] : 0.0;
        }
      }
    }
  };
  // u at a lone source is about b / (M + tK)_ss: aim at kSourceScale whatever the units.
  m.source_value.assign(nv, 0.0);
  for (Eigen::Index j = 0; j < k.outerSize(); ++j) {
    const double diag = t * k.valuePtr()[outer[j]] + ops.mass[j];  // first entry: the diagonal
    m.source_value[static_cast<std::size_t>(j)] = std::min(kSourceScale * diag, 1e300);
  }
  std::vector<int> perm;
  // The geometric ordering dissects the mesh's own edge graph; after intrinsic flips the matrix
  // has other edges and that ordering fills in badly (measured on snowden-hi, 36.6k flips: 16.8 s
  // set-up against 1.3 s with CHOLMOD's AMD), so it is used only on the extrinsic operators.
  if (params.geometric_ordering && !params.intrinsic_delaunay)
    perm = geometric_nested_dissection(mesh, topology.vertex_vertices);
  // The systems are independent: factor them side by side.
  Eigen::SparseMatrix<double> a_heat, a_dirichlet, a_poisson;
  detail::parallel_invoke(
      [&] {
        build(a_heat, t, true, nullptr);
        m.heat.factorize(a_heat, perm);
      },
      [&] {
        build(a_poisson, 1.0, false, &pinned);
        std::vector<int> p = perm;  // CHOLMOD may not write to it, but keep the threads apart
        m.poisson.factorize(a_poisson, p);
      },
      [&] {
        if (!m.dirichlet) return;
        build(a_dirichlet, t, true, &m.boundary);
        std::vector<int> p = perm;
        m.heat_dirichlet.factorize(a_dirichlet, p);
      });

  m.info.vertices = nv;
  m.info.faces = nf;
  m.info.skipped_faces = static_cast<std::size_t>(std::count(m.face_used.begin(), m.face_used.end(), false));
  m.info.components = m.pin.size();
  m.info.boundary_vertices = boundary_count;
  m.info.time_step = t;
  m.info.mean_edge_length = h;
}

HeatGeodesicSolver::~HeatGeodesicSolver() = default;
HeatGeodesicSolver::HeatGeodesicSolver(HeatGeodesicSolver&&) noexcept = default;
HeatGeodesicSolver& HeatGeodesicSolver::operator=(HeatGeodesicSolver&&) noexcept = default;

const HeatGeodesicInfo& HeatGeodesicSolver::info() const {
  return impl_->info;
}

std::vector<double> HeatGeodesicSolver::distance(std::span<const std::uint32_t> sources) const {
  Impl& m = *impl_;
  const std::size_t nv = m.info.vertices;
  for (const u32 s : sources)
    if (s >= nv)
      throw InputError(fmt::format("source vertex {} is out of range: the mesh has {} vertices", s, nv));
  std::vector<double> dist(nv, kInf);
  if (sources.empty()) return dist;

  const std::lock_guard<std::mutex> lock(m.mutex);
  const Eigen::Index n = static_cast<Eigen::Index>(nv);
  Eigen::VectorXd& b = m.rhs;
  b.setZero(n);
  for (const u32 s : sources)
    if (m.component[s] != kInvalid) b[s] = m.source_value[s];
  const double* u = m.heat.solve(b);
  if (m.dirichlet) {
    m.u_average = Eigen::Map<const Eigen::VectorXd>(u, n);
    for (u32 v = 0; v < nv; ++v)
      if (m.boundary[v]) b[v] = 0;
    m.u_average += Eigen::Map<const Eigen::VectorXd>(m.heat_dirichlet.solve(b), n);
    m.u_average *= 0.5;
    u = m.u_average.data();
  }

  // Integrated divergence of X = -grad u / |grad u|, face by face.
  Eigen::VectorXd& div = m.div;
  div.setZero(n);
  for (std::size_t f = 0; f < m.faces.size(); ++f) {
    if (!m.face_used[f]) continue;
    const Triangle& tr = m.faces[f];
    const auto& g = m.half_grad[f];
    double gx = 0, gy = 0;
    for (int i = 0; i < 3; ++i) gx += u[tr[i]] * g[i][0], gy += u[tr[i]] * g[i][1];
    // Normalize by the larger component first: u is scaled near 1e200, so gx^2 would overflow.
    const double big = std::max(std::abs(gx), std::abs(gy));
    if (!(big > 0) || !std::isfinite(big)) continue;
    gx /= big, gy /= big;
    const double len = std::sqrt(gx * gx + gy * gy);
    const double xx = -gx / len, xy = -gy / len;
    for (int i = 0; i < 3; ++i) div[tr[i]] += g[i][0] * xx + g[i][1] * xy;
  }
  for (const u32 p : m.pin) div[p] = 0;
  const double* phi = m.poisson.solve(div);

  std::vector<double> shift(m.pin.size(), kInf);
  for (const u32 s : sources)
    if (m.component[s] != kInvalid) shift[m.component[s]] = std::min(shift[m.component[s]], phi[s]);
  for (u32 v = 0; v < nv; ++v) {
    const u32 c = m.component[v];
    if (c != kInvalid && shift[c] != kInf) dist[v] = std::max(0.0, phi[v] - shift[c]);
  }
  for (const u32 s : sources) dist[s] = 0;

  if (!m.graph.values.empty()) {
    // Dijkstra from the finite values into the vertices left at +infinity.
    std::vector<bool> open(nv);
    using Item = std::pair<double, u32>;
    std::priority_queue<Item, std::vector<Item>, std::greater<>> heap;
    for (u32 v = 0; v < nv; ++v) {
      open[v] = dist[v] == kInf;
      if (!open[v]) heap.push({dist[v], v});
    }
    while (!heap.empty()) {
      const auto [d, v] = heap.top();
      heap.pop();
      if (d > dist[v]) continue;
      for (u32 p = m.graph.offsets[v]; p < m.graph.offsets[v + 1]; ++p) {
        const u32 w = m.graph.values[p];
        const double nd = d + m.graph_length[p];
        if (open[w] && nd < dist[w]) {
          dist[w] = nd;
          heap.push({nd, w});
        }
      }
    }
  }
  return dist;
}

std::vector<double> heat_geodesic_distance(const Mesh& mesh, std::span<const std::uint32_t> sources,
                                           const HeatGeodesicParams& params) {
  return HeatGeodesicSolver(mesh, params).distance(sources);
}

}  // namespace reebshape
