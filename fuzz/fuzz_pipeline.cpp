// libFuzzer target: small random and degenerate meshes through the whole pipeline (topology →
// field → Reeb graph → simplification → skeleton → segmentation), then the retrieval signature on
// the same graph (charts unfolded, distances to itself). Success or a reebshape::Error
// (InputError included) with a one-line message are the only acceptable outcomes; any other
// exception, a crash, a sanitizer report or a timeout is a finding.
//
// Byte format (missing bytes read as 0; fuzz/make_pipeline_corpus.py writes seeds in it):
//   [0] field kind: features, height, geodesic, dijkstra, integral, gaussian, mean, curvature-index,
//       given (values of given_values()). Not `exact`: on a damaged 104-vertex shape it runs into its
//       window cap ("more than 1067500 windows") after 15 s under ASan, far above the 10 s timeout.
//   [1] bits 0-2 global scale {1, 1e-30, 1e30, 1e-8, 1e8, 1e-150, 1e150, 1e-300};
//       bits 3-4 offset added to x {0, 0, 1e3, 1e15} (far from the origin: round-off collapses)
//   [2] flags: intrinsic Delaunay, averaged boundary conditions, crease cuts, nodes kept inside,
//       collision caps merged, loops simplified, whole-border flat cuts, faces are quads
//   [3] bits 0-1 persistence {0, 0.02, 0.2, 1}; 2-3 segments {0, 1, 2, 5};
//       4-5 segmentation min_area {0.005, 0, 0.3, 1}; 6-7 simplification min_area {0, 0, 0.05, 0.5}
//   [4] axis (height), sources (geodesic, dijkstra), base vertices (integral)
//   [5] constriction measure {curvature, curvature, perimeter, area} (bits 0-1), no junction cuts (2),
//       a contour per vertex interval (3), samples per arc {auto, auto, 4, 32} (4-5), embedding
//       smoothing {2, 2, 0, 10} (6-7)
//   [6] below 192: a random mesh of 1 + [6] % 64 vertices: per vertex 4 bytes op, a, b, c (see vertex()),
//       then per face 3 (or 4) vertex ids mod n (random_mesh()); from 192: base shape [6] & 7 (a necked
//       capsule, a torus, ...) damaged by 4-byte edit records (edited_shape()).
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "fuzz_common.hpp"
#include "reebshape/mesh/generators.hpp"
#include "reebshape/pipeline/pipeline.hpp"
#include "reebshape/retrieval/matching.hpp"

namespace {

using namespace reebshape;

constexpr std::size_t kMaxVertices = 64;
constexpr std::size_t kMaxFaces = 128;

class Bytes {
 public:
  Bytes(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  std::uint8_t next() { return pos_ < size_ ? data_[pos_++] : 0; }
  bool done() const { return pos_ >= size_; }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
};

/// A small grid: exact repeats, collinear and coplanar points are frequent.
double grid(std::uint8_t b) {
  return static_cast<double>(static_cast<std::int8_t>(b)) / 8.0;
}

/// Vertex i from (op, a, b, c): op & 7 = 0-3 a new grid point (times {1, 1, 1e-25, 1e25} by bits 3-4:
/// mixed scales, tiny components); 4 an exact copy of an earlier vertex; 5 a point on the segment of
/// two earlier ones (collinear); 6 an earlier vertex moved by 1e-12 (slivers); 7 an earlier vertex
/// moved along one axis only.
Vec3 vertex(const std::vector<Vec3>& p, std::uint8_t op, std::uint8_t a, std::uint8_t b, std::uint8_t c) {
  const std::size_t i = p.size();
  const auto earlier = [&](std::uint8_t k) { return p[k % i]; };
  const unsigned mode = (i == 0) ? 0 : (op & 7u);
  switch (mode) {
    case 4:
      return earlier(a);
    case 5: {
      const Vec3 u = earlier(a), w = earlier(b);
      const double t = c / 255.0;
      return u + (w - u) * t;
    }
    case 6:
      return earlier(a) + Vec3{grid(b), grid(c), grid(op)} * 1e-12;
    case 7: {
      Vec3 q = earlier(a);
      q[b % 3] += grid(c);
      return q;
    }
    default: {
      static constexpr std::array<double, 4> kMul{1, 1, 1e-25, 1e25};
      return Vec3{grid(a), grid(b), grid(c)} * kMul[(op >> 3) & 3u];
    }
  }
}

/// n vertices from 4-byte records, then faces of 3 (or 4) ids mod n up to kMaxFaces.
Mesh random_mesh(Bytes& in, std::size_t n, bool quads) {
  Mesh mesh;
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint8_t op = in.next(), a = in.next(), b = in.next(), c = in.next();
    mesh.positions.push_back(vertex(mesh.positions, op, a, b, c));
  }
  const std::size_t corners = quads ? 4 : 3;
  while (!in.done() && mesh.face_count() < kMaxFaces) {
    std::array<std::uint32_t, 4> ids{};
    for (std::size_t k = 0; k < corners; ++k) ids[k] = in.next() % n;
    add_polygon(mesh, ids.data(), corners);
  }
  return mesh;
}

/// Shapes with parts, necks, loops and boundaries (random meshes rarely have a constriction),
/// for edited_shape to damage. Each has at most 130 vertices.
const Mesh& base_shape(unsigned k) {
  static const std::array<Mesh, 8> shapes = [] {
    std::array<Mesh, 8> s;
    s[0] = make_necked_capsule(0.5, 6.0, 2.4, 0.4, 0.5, 18, 6);
    s[1] = make_torus(8, 4);
    // A tiny component beside a normal one.
    Mesh tiny = make_sphere(0);
    for (Vec3& p : tiny.positions) p = p * 1e-6 + Vec3{3, 0, 0};
    s[2] = merge_meshes({make_capsule(0.3, 2.0, 8, 6), tiny});
    s[3] = make_genus_surface(2, 1);
    s[4] = make_cylinder(6, 4);
    s[5] = make_mobius(6, 2);
    s[6] = merge_meshes({make_bowtie(), translated(make_nonmanifold_edge(), {2, 0, 0}),
                         translated(make_disk(2, 5), {0, 3, 0})});
    // Two necked capsules crossing each other (intersecting, not connected): a plus sign.
    Mesh b = make_necked_capsule(0.25, 2.0, 0.6, 0.4, 0.15, 10, 5);
    for (Vec3& p : b.positions) p = Vec3{p.z - 1.0, p.y, p.x + 1.0};
    s[7] = merge_meshes({make_necked_capsule(0.25, 2.0, 1.4, 0.4, 0.15, 10, 5), b});
    return s;
  }();
  return shapes[k % shapes.size()];
}

/// A base shape damaged by 4-byte edit records (op, a, b, c), op % 6: 0 move vertex a by (b, c)
/// scaled by {1/8, 1e-3, 1e-12} or onto vertex c; 1 weld vertex a onto b (exact repeat); 2 set corner
/// b of face a to vertex c (zero-area faces, repeated ids, non-manifold edges); 3 add the face
/// (a, b, c) (fans, duplicates); 4 remove face a (holes); 5 add a copy of face a, flipped when c is odd.
Mesh edited_shape(Bytes& in, unsigned k) {
  Mesh mesh = base_shape(k);
  mesh.triangle_polygon.clear();
  const auto vid = [&](std::uint8_t x) { return static_cast<std::uint32_t>(x % mesh.vertex_count()); };
  for (std::size_t edit = 0; edit < 64 && !in.done(); ++edit) {
    const std::uint8_t op = in.next(), a = in.next(), b = in.next(), c = in.next();
    const std::size_t nf = mesh.face_count();
    switch (op % 6) {
      case 0: {
        static constexpr std::array<double, 3> kStep{1.0 / 8, 1e-3, 1e-12};
        const unsigned m = (op >> 3) & 3u;
        Vec3& p = mesh.positions[vid(a)];
        if (m == 3) {
          p = mesh.positions[vid(c)];
        } else {
          p[(op >> 5) % 3] += grid(b) * kStep[m];
          p[((op >> 5) + 1) % 3] += grid(c) * kStep[m];
        }
        break;
      }
      case 1:
        mesh.positions[vid(a)] = mesh.positions[vid(b)];
        break;
      case 2:
        if (nf > 0) mesh.triangles[a % nf][b % 3] = vid(c);
        break;
      case 3:
        if (nf < 2 * kMaxFaces) mesh.triangles.push_back({vid(a), vid(b), vid(c)});
        break;
      case 4:
        if (nf > 0) mesh.triangles.erase(mesh.triangles.begin() + static_cast<std::ptrdiff_t>(a % nf));
        break;
      default:
        if (nf > 0 && nf < 2 * kMaxFaces) {
          Triangle t = mesh.triangles[a % nf];
          if (c & 1u) std::swap(t[1], t[2]);
          mesh.triangles.push_back(t);
        }
        break;
    }
  }
  mesh.polygon_count = static_cast<std::uint32_t>(mesh.face_count());
  return mesh;
}

/// Values for a given field: plateaus (one value per cell of a coarse grid over the positions) taken
/// from a palette of ties, near-ties, subnormals and values whose differences overflow.
std::vector<double> given_values(const Mesh& mesh, std::uint8_t choice) {
  static constexpr std::array<double, 16> kValues{
      0, 1, -1, 2, 0.5, 1e-300, 5e-324, -5e-324, 1e300, -1e300, 1e308, -1e308, 1e-16, 1 + 0x1p-52, 3, 1e15};
  std::vector<double> out;
  for (const Vec3& p : mesh.positions) {
    const double q = std::floor(p.x + 2 * p.y + 3 * p.z);
    const double cell = std::isfinite(q) ? std::fmod(std::fabs(q), 16.0) : 0.0;
    out.push_back(kValues[(static_cast<std::size_t>(cell) + choice) % kValues.size()]);
  }
  return out;
}

void check_labels(const std::vector<std::int32_t>& labels, std::size_t faces, const char* what) {
  if (labels.size() != faces) fuzz::bug("label count differs from the face count:", what);
  const std::size_t k = segment_count(labels);
  for (const std::int32_t l : labels)
    if (l < 0 || static_cast<std::size_t>(l) >= k) fuzz::bug("label out of range:", what);
}

void check_result(const Mesh& mesh, const PipelineResult& r, const PipelineParams& params,
                  bool finite_geometry) {
  if (r.last != Stage::segmentation || !r.skeleton || !r.segmentation) fuzz::bug("stage missing");
  if (r.field.field.values.size() != mesh.vertex_count()) fuzz::bug("field size");
  if (r.skeleton->arcs.size() != r.final_graph().arcs.size())
    fuzz::bug("skeleton arcs differ from the graph's");
  // Positions the writers put in JSON: finite (where the input's own squares do not overflow).
  if (finite_geometry) {
    const EnhancedSkeleton& sk = *r.skeleton;
    for (const SkeletonNode& n : sk.nodes)
      if (!is_finite(n.position)) fuzz::bug("non-finite skeleton node position");
    for (const SkeletonArc& a : sk.arcs)
      for (const Vec3& p : a.polyline)
        if (!is_finite(p)) fuzz::bug("non-finite arc polyline");
    for (const Constriction& c : sk.constrictions)
      if (!is_finite(c.centroid)) fuzz::bug("non-finite constriction centroid");
    for (const Junction& j : sk.junctions)
      if (!is_finite(j.centroid)) fuzz::bug("non-finite junction centroid");
    if (sk.joints.size() != sk.nodes.size() + sk.constrictions.size() + sk.junctions.size())
      fuzz::bug("joints: nodes + constrictions + junctions");
    for (const Joint& j : sk.joints)
      if ((j.arc != kInvalid) == j.contour.empty())
        fuzz::bug("a joint's arc without its contour, or the reverse");
  }
  const Segmentation& s = *r.segmentation;
  if (s.levels.empty()) fuzz::bug("no segmentation level");
  for (const SegmentationLevel& l : s.levels) check_labels(l.face_label, mesh.face_count(), "level");
  if (params.segmentation.segments > 0) check_labels(s.requested_label, mesh.face_count(), "requested");
  // Each segment of a level lies inside one segment of the level above.
  for (std::size_t l = 1; l < s.levels.size(); ++l) {
    std::vector<std::int32_t> above(segment_count(s.levels[l].face_label), -1);
    for (std::size_t f = 0; f < mesh.face_count(); ++f) {
      std::int32_t& a = above[static_cast<std::size_t>(s.levels[l].face_label[f])];
      if (a == -1) a = s.levels[l - 1].face_label[f];
      if (a != s.levels[l - 1].face_label[f])
        fuzz::bug("a segment straddles two segments of the level above");
    }
  }
}

/// The retrieval signature on the same field and graph: every chart unfolded or reported (never a
/// crash or a non-finite number), and each matching gives a shape distance 0 to itself.
void check_signature(const Mesh& mesh, const PipelineParams& params) {
  SignatureParams sp;
  sp.pipeline = params;
  sp.d2_points = 64;  // all pairs: keep it small
  const ShapeSignature s = compute_shape_signature(mesh, sp);
  for (const ChartSignature& c : s.charts) {
    if (!std::isfinite(c.area_ratio) || !std::isfinite(c.f_lower) || !std::isfinite(c.f_upper))
      fuzz::bug("non-finite chart attribute");
    if (c.distortion.size() != sp.distortion_bins) fuzz::bug("distortion bins");
    for (const float d : c.distortion)
      if (!std::isfinite(d)) fuzz::bug("non-finite chart distortion");
  }
  for (const float d : s.d2)
    if (!std::isfinite(d)) fuzz::bug("non-finite D2");
  for (const MatchMethod m : {MatchMethod::reeb_pattern, MatchMethod::hungarian, MatchMethod::hba, MatchMethod::d2}) {
    const double d = shape_distance(s, s, {.method = m});
    if (!(std::abs(d) <= 1e-9)) fuzz::bug("a signature is not at distance 0 from itself");
  }
}

void check_error(const Error& e) {
  const std::string m = e.what();
  if (m.empty()) fuzz::bug("empty error message");
  for (const char c : m)
    if (static_cast<unsigned char>(c) < 0x20) fuzz::bug("control byte or line break in the message", m);
}

void dump(const Mesh& mesh, const PipelineParams& p) {
  std::fprintf(
      stderr,
      "field %s axis %a,%a,%a sources %u%s%u base %zu idt %d abc %d creases %d inside %d caps %d loops %d "
      "whole %d persistence %g simplify_area %g segments %d min_area %g\n",
      std::string(field_kind_name(p.field.kind)).c_str(), p.field.axis.x, p.field.axis.y, p.field.axis.z,
      p.field.sources[0], p.field.sources.size() > 1 ? "," : " +", p.field.sources.back(),
      p.field.base_vertices, p.field.heat.intrinsic_delaunay, p.field.heat.average_boundary_conditions,
      p.segmentation.crease_cuts, p.skeleton.keep_nodes_inside, p.segmentation.merge_collision_caps,
      p.simplify.simplify_loops, p.segmentation.flat_cut_whole_border, p.simplify.persistence,
      p.simplify.min_area, p.segmentation.segments, p.segmentation.min_area);
  std::fprintf(stderr, "OFF\n%zu %zu 0\n", mesh.vertex_count(), mesh.face_count());
  for (const Vec3& v : mesh.positions) std::fprintf(stderr, "%.17g %.17g %.17g\n", v.x, v.y, v.z);
  for (const Triangle& t : mesh.triangles) std::fprintf(stderr, "3 %u %u %u\n", t[0], t[1], t[2]);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Bytes in(data, size);
  PipelineParams params;
  static constexpr std::array<FieldKind, 9> kKinds{
      FieldKind::features, FieldKind::height,          FieldKind::geodesic,
      FieldKind::dijkstra, FieldKind::integral,        FieldKind::gaussian,
      FieldKind::mean,     FieldKind::curvature_index, FieldKind::given};
  params.field.kind = kKinds[in.next() % kKinds.size()];
  const std::uint8_t geometry = in.next();
  static constexpr std::array<double, 8> kScale{1, 1e-30, 1e30, 1e-8, 1e8, 1e-150, 1e150, 1e-300};
  static constexpr std::array<double, 4> kOffset{0, 0, 1e3, 1e15};
  const double scale = kScale[geometry & 7u];
  const double offset = kOffset[(geometry >> 3) & 3u];

  const std::uint8_t flags = in.next();
  params.field.heat.intrinsic_delaunay = flags & 1u;
  params.field.heat.average_boundary_conditions = flags & 2u;
  params.segmentation.crease_cuts = flags & 4u;
  params.skeleton.keep_nodes_inside = flags & 8u;
  params.segmentation.merge_collision_caps = flags & 16u;
  params.simplify.simplify_loops = flags & 32u;
  params.segmentation.flat_cut_whole_border = flags & 64u;
  const bool quads = flags & 128u;

  const std::uint8_t knobs = in.next();
  static constexpr std::array<double, 4> kPersistence{0, 0.02, 0.2, 1};
  static constexpr std::array<int, 4> kSegments{0, 1, 2, 5};
  static constexpr std::array<double, 4> kSegArea{0.005, 0, 0.3, 1};
  static constexpr std::array<double, 4> kSimplifyArea{0, 0, 0.05, 0.5};
  params.simplify.persistence = kPersistence[knobs & 3u];
  params.segmentation.segments = kSegments[(knobs >> 2) & 3u];
  params.segmentation.min_area = kSegArea[(knobs >> 4) & 3u];
  params.simplify.min_area = kSimplifyArea[(knobs >> 6) & 3u];

  const std::uint8_t choice = in.next();
  const std::uint8_t skeleton = in.next();
  static constexpr std::array<MeasureKind, 4> kMeasure{MeasureKind::curvature, MeasureKind::curvature,
                                                       MeasureKind::perimeter, MeasureKind::area};
  static constexpr std::array<std::uint32_t, 4> kSamples{0, 0, 4, 32};
  static constexpr std::array<int, 4> kSmoothing{2, 2, 0, 10};
  params.skeleton.constriction_measure = kMeasure[skeleton & 3u];
  if (skeleton & 4u) params.segmentation.junction_growth = 0;
  params.skeleton.sampling.every_vertex = skeleton & 8u;
  params.skeleton.sampling.samples_per_arc = kSamples[(skeleton >> 4) & 3u];
  params.skeleton.embedding_smoothing = kSmoothing[(skeleton >> 6) & 3u];
  const std::uint8_t shape = in.next();
  Mesh mesh = shape < 192 ? random_mesh(in, 1 + shape % kMaxVertices, quads) : edited_shape(in, shape & 7u);
  const std::size_t n = mesh.vertex_count();
  if (params.field.kind == FieldKind::given) params.field.values = given_values(mesh, choice);  // unscaled
  bool finite_geometry = true;  // every squared coordinate is finite
  for (Vec3& p : mesh.positions) {
    p = p * scale;
    p[0] += offset;
    if (!is_finite(p)) fuzz::bug("the decoder made a non-finite position");
    if (!std::isfinite(dot(p, p) * 16)) finite_geometry = false;
  }

  static constexpr std::array<Vec3, 6> kAxes{
      {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 1}, {1, -1e-9, 0}, {1e-30, 0, 0}}};
  params.field.axis = kAxes[choice % kAxes.size()];
  params.field.sources = {static_cast<std::uint32_t>(choice % n)};
  if (choice & 128u) params.field.sources.push_back(static_cast<std::uint32_t>((choice / 3) % n));
  params.field.base_vertices = 1 + choice % 4;

  // REEBSHAPE_FUZZ_VERBOSE=1: one line per input saying what became of it (to read seeds and findings);
  // 2: also the parameters and the mesh (as OFF, coordinates exact) before the run.
  static const int verbose =
      std::getenv("REEBSHAPE_FUZZ_VERBOSE") ? std::atoi(std::getenv("REEBSHAPE_FUZZ_VERBOSE")) : 0;
  if (verbose >= 2) dump(mesh, params);
  try {
    const PipelineResult r = run_pipeline(mesh, params, Stage::segmentation);
    check_result(mesh, r, params, finite_geometry);
    check_signature(mesh, params);
    if (verbose)
      std::fprintf(stderr, "%zu vertices, %zu faces, field %s: %zu arcs, %zu constrictions, %zu segments\n",
                   mesh.vertex_count(), mesh.face_count(),
                   std::string(field_kind_name(params.field.kind)).c_str(), r.final_graph().arcs.size(),
                   r.skeleton->constrictions.size(), segment_count(requested_labels(*r.segmentation, 3)));
  } catch (const Error& e) {
    check_error(e);
    if (verbose)
      std::fprintf(stderr, "%zu vertices, %zu faces, field %s: error: %s\n", mesh.vertex_count(),
                   mesh.face_count(), std::string(field_kind_name(params.field.kind)).c_str(), e.what());
  } catch (const std::exception& e) {
    fuzz::bug("an exception that is not a reebshape::Error:", e.what());
  }
  return 0;
}
