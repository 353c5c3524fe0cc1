#include "reebshape/io/json_readers.hpp"

#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "reebshape/common/error.hpp"
#include "reebshape/io/json_formats.hpp"
#include "reebshape/io/read_mesh.hpp"
#include "reebshape/mesh/union_find.hpp"

namespace reebshape {

using nlohmann::json;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// A short text of a value, for messages (one line: dump() escapes control characters).
std::string short_text(const json& v) {
  std::string s = v.dump();
  if (s.size() > 40) s = s.substr(0, 37) + "...";
  return s;
}

std::string kind_of(const json& v) {
  if (v.is_number_float()) return "the number " + short_text(v);
  if (v.is_number()) return "the integer " + short_text(v);
  if (v.is_string()) return "the string " + short_text(v);
  return std::string(v.type_name());
}

/// A JSON value at a path of a file, for reading with messages "FILE: PATH: what". Paths are
/// built as the reader descends (a few per element), not per number.
class At {
 public:
  At(const std::string& file, const json& value, std::string path)
      : file_(&file), value_(&value), path_(std::move(path)) {}

  const json& value() const { return *value_; }
  const std::string& path() const { return path_; }

  [[noreturn]] void fail(const std::string& what) const {
    throw_input(*file_, path_.empty() ? what : path_ + ": " + what);
  }
  [[noreturn]] void fail_key(const char* key, const std::string& what) const { child(key).fail(what); }

  At child(const char* key) const {
    return {*file_, empty_json(), path_.empty() ? std::string(key) : path_ + "." + key};
  }

  /// The member `key` of this object (which must be one).
  At key(const char* key) const {
    const json& obj = object();
    const auto it = obj.find(key);
    if (it == obj.end()) fail(fmt::format("missing key \"{}\"", key));
    return {*file_, *it, path_.empty() ? std::string(key) : path_ + "." + key};
  }
  bool has(const char* key) const { return object().contains(key); }
  std::optional<At> optional_key(const char* key) const {
    if (!has(key)) return std::nullopt;
    return this->key(key);
  }
  At operator[](std::size_t i) const { return {*file_, (*value_)[i], fmt::format("{}[{}]", path_, i)}; }

  const json& object() const {
    if (!value_->is_object()) fail("expected an object, got " + kind_of(*value_));
    return *value_;
  }
  /// The array's size (it must be one).
  std::size_t array() const {
    if (!value_->is_array()) fail("expected an array, got " + kind_of(*value_));
    return value_->size();
  }

  double real() const {
    if (!value_->is_number()) fail("expected a number, got " + kind_of(*value_));
    return value_->get<double>();
  }
  /// A level of f: null is +infinity (the writers write non-finite values as null).
  double level() const { return value_->is_null() ? kInf : real(); }
  std::uint64_t unsigned_integer(std::uint64_t max = std::numeric_limits<std::uint64_t>::max()) const {
    std::uint64_t v = 0;
    if (value_->is_number_unsigned()) {
      v = value_->get<std::uint64_t>();
    } else if (value_->is_number_integer()) {  // signed: parsed "-3", or set from an int
      if (value_->get<std::int64_t>() < 0) fail("expected a non-negative integer, got " + value_->dump());
      v = static_cast<std::uint64_t>(value_->get<std::int64_t>());
    } else {
      fail("expected a non-negative integer, got " + kind_of(*value_));
    }
    if (v > max) fail(fmt::format("{} is too large (at most {})", v, max));
    return v;
  }
  std::uint32_t u32() const { return static_cast<std::uint32_t>(unsigned_integer(0xfffffffeu)); }
  std::size_t size() const { return static_cast<std::size_t>(unsigned_integer()); }
  std::int64_t i64() const {
    if (value_->is_number_unsigned()) {
      const auto v = value_->get<std::uint64_t>();
      if (v > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max())) fail("integer too large");
      return static_cast<std::int64_t>(v);
    }
    if (!value_->is_number_integer()) fail("expected an integer, got " + kind_of(*value_));
    return value_->get<std::int64_t>();
  }
  std::int32_t i32() const {
    const std::int64_t v = i64();
    if (v < std::numeric_limits<std::int32_t>::min() || v > std::numeric_limits<std::int32_t>::max())
      fail(fmt::format("{} is out of the 32-bit range", v));
    return static_cast<std::int32_t>(v);
  }
  bool boolean() const {
    if (!value_->is_boolean()) fail("expected true or false, got " + kind_of(*value_));
    return value_->get<bool>();
  }
  std::string string() const {
    if (!value_->is_string()) fail("expected a string, got " + kind_of(*value_));
    return value_->get<std::string>();
  }
  Vec3 vec3() const {
    if (!value_->is_array() || value_->size() != 3) fail("expected [x, y, z], got " + short_text(*value_));
    Vec3 p;
    for (int k = 0; k < 3; ++k) {
      const json& c = (*value_)[static_cast<std::size_t>(k)];
      if (!c.is_number()) fail(fmt::format("expected [x, y, z] of numbers, got {}", short_text(*value_)));
      p[k] = c.get<double>();
    }
    return p;
  }
  std::vector<Vec3> polyline() const {
    std::vector<Vec3> out(array());
    for (std::size_t i = 0; i < out.size(); ++i) {
      const json& p = (*value_)[i];
      // The common case without building a path.
      if (p.is_array() && p.size() == 3 && p[0].is_number() && p[1].is_number() && p[2].is_number()) {
        out[i] = {p[0].get<double>(), p[1].get<double>(), p[2].get<double>()};
      } else {
        out[i] = (*this)[i].vec3();
      }
    }
    return out;
  }
  template <class T, class Read>
  std::vector<T> list(Read read) const {
    std::vector<T> out(array());
    for (std::size_t i = 0; i < out.size(); ++i) out[i] = read((*this)[i]);
    return out;
  }

  /// An index into a list of `count` `what` (e.g. nodes), as "node 17 out of range (12 nodes)".
  std::uint32_t index(std::size_t count, const char* one, const char* many) const {
    const std::uint64_t v = unsigned_integer();
    if (v >= count) fail(fmt::format("{} {} out of range ({} {})", one, v, count, many));
    return static_cast<std::uint32_t>(v);
  }
  /// The `id` key of element i of a list: it must be i.
  void check_id(std::size_t i) const {
    const At id = key("id");
    if (id.unsigned_integer() != i)
      id.fail(fmt::format("expected {} (ids are indices), got {}", i, id.value().dump()));
  }

 private:
  static const json& empty_json() {
    static const json empty;
    return empty;
  }

  const std::string* file_;
  const json* value_;
  std::string path_;
};

json parse_text(std::string_view text, const std::string& file) {
  try {
    return json::parse(text.begin(), text.end());
  } catch (const json::parse_error& e) {
    // "[json.exception.parse_error.101] parse error at line 1, column 5: syntax error ..."
    std::string what = e.what();
    if (const auto p = what.find("] "); p != std::string::npos) what = what.substr(p + 2);
    if (what.rfind("parse error ", 0) == 0) what = what.substr(12);
    if (what.rfind("at ", 0) == 0) {
      const auto colon = what.find(": ");
      if (colon != std::string::npos) what = "(" + what.substr(3, colon - 3) + "): " + what.substr(colon + 2);
    }
    throw_at_byte(file, e.byte > 0 ? e.byte - 1 : 0, "not JSON " + what);
  }
}

void check_format(const At& root, std::string_view expected) {
  root.object();
  const At format = root.key("format");
  const std::string name = format.string();
  if (name == expected) return;
  const std::string_view family = expected.substr(0, expected.find('/') + 1);
  if (name.rfind(family, 0) == 0)
    format.fail(
        fmt::format("\"{}\": this reader reads version {} only", name, expected.substr(family.size())));
  format.fail(fmt::format("\"{}\", expected \"{}\"", name, expected));
}

ReebNodeType node_type(const At& at) {
  const std::string name = at.string();
  for (const ReebNodeType t : {ReebNodeType::minimum, ReebNodeType::maximum, ReebNodeType::join,
                               ReebNodeType::split, ReebNodeType::saddle})
    if (reeb_node_type_name(t) == name) return t;
  at.fail(fmt::format("unknown node type \"{}\" (minimum, maximum, join, split or saddle)", name));
}

MeasureKind measure(const At& at) {
  const std::string name = at.string();
  for (const MeasureKind m : {MeasureKind::curvature, MeasureKind::perimeter, MeasureKind::area})
    if (measure_kind_name(m) == name) return m;
  at.fail(fmt::format("unknown measure \"{}\" (curvature, perimeter or area)", name));
}

JointKind joint_kind(const At& at) {
  const std::string name = at.string();
  for (const JointKind k : {JointKind::node, JointKind::root, JointKind::constriction, JointKind::junction})
    if (joint_kind_name(k) == name) return k;
  at.fail(fmt::format("unknown joint kind \"{}\" (node, root, constriction or junction)", name));
}

/// Per node, whether it is the root of its graph component: the node of highest value, the first
/// on ties (as compute_enhanced_skeleton picks it).
std::vector<bool> root_nodes(const SkeletonDocument& d) {
  detail::UnionFind components(d.nodes.size());
  for (const SkeletonDocument::Arc& arc : d.arcs) components.unite(arc.from, arc.to);
  std::vector<std::uint32_t> root(d.nodes.size(), kInvalid);
  for (std::uint32_t n = 0; n < d.nodes.size(); ++n) {
    std::uint32_t& r = root[components.find(n)];
    if (r == kInvalid || d.nodes[n].value > d.nodes[r].value) r = n;
  }
  std::vector<bool> is_root(d.nodes.size(), false);
  for (const std::uint32_t r : root)
    if (r != kInvalid) is_root[r] = true;
  return is_root;
}

RepairReport read_repairs(const At& at) {
  RepairReport r;
  r.welded_vertices = at.key("welded_vertices").size();
  r.dropped_degenerate_faces = at.key("dropped_degenerate_faces").size();
  r.dropped_duplicate_faces = at.key("dropped_duplicate_faces").size();
  r.flipped_faces = at.key("flipped_faces").size();
  r.non_orientable_components = at.key("non_orientable_components").size();
  r.dropped_unreferenced_vertices = at.key("dropped_unreferenced_vertices").size();
  return r;
}

MeshInfo read_mesh_info(const At& at) {
  MeshInfo m;
  m.file = at.key("file").string();
  m.vertices = at.key("vertices").size();
  m.faces = at.key("faces").size();
  m.source_polygons = at.key("source_polygons").size();
  if (const auto r = at.optional_key("repairs")) m.repairs = read_repairs(*r);
  return m;
}

/// `vertices` bounds feature points when known (0: not checked).
FieldInfo read_field(const At& at, std::size_t vertices) {
  FieldInfo f;
  f.name = at.key("name").string();
  const At parameters = at.key("parameters");
  f.parameters = parameters.object();
  const At range = at.key("range");
  if (!range.value().is_null()) {
    if (range.array() != 2) range.fail("expected null or [lo, hi]");
    f.range = std::array<double, 2>{range[0].real(), range[1].real()};
    if (!(f.range->at(0) <= f.range->at(1))) range.fail("lo above hi");
  }
  if (const auto points = at.optional_key("feature_points")) {
    f.feature_points = points->list<std::uint32_t>(
        [&](const At& p) { return vertices ? p.index(vertices, "vertex", "vertices") : p.u32(); });
  }
  return f;
}

CriticalPointCounts read_critical_points(const At& at) {
  CriticalPointCounts c;
  c.minima = at.key("minima").size();
  c.maxima = at.key("maxima").size();
  c.saddles = at.key("saddles").size();
  c.saddle_vertices = at.key("saddle_vertices").size();
  c.boundary = at.key("boundary").size();
  c.non_manifold = at.key("non_manifold").size();
  return c;
}

SimplificationInfo read_simplification(const At& at) {
  SimplificationInfo s;
  const At p = at.key("parameters");
  s.parameters.persistence = p.key("persistence").real();
  s.parameters.min_area = p.key("min_area").real();
  s.parameters.simplify_loops = p.key("simplify_loops").boolean();
  s.removed_branches = at.key("removed_branches").size();
  s.removed_loops = at.key("removed_loops").size();
  s.nodes_before = at.key("nodes_before").size();
  s.arcs_before = at.key("arcs_before").size();
  s.loops_before = at.key("loops_before").i64();
  return s;
}

json simplification_to_json(const SimplificationInfo& s) {
  return {{"parameters",
           {{"persistence", s.parameters.persistence},
            {"min_area", s.parameters.min_area},
            {"simplify_loops", s.parameters.simplify_loops}}},
          {"removed_branches", s.removed_branches},
          {"removed_loops", s.removed_loops},
          {"nodes_before", s.nodes_before},
          {"arcs_before", s.arcs_before},
          {"loops_before", s.loops_before}};
}

SkeletonParams read_skeleton_params(const At& at) {
  SkeletonParams p;
  p.constriction_measure = measure(at.key("measure"));
  p.sampling.samples_per_arc = at.key("samples").u32();
  p.sampling.every_vertex = at.key("every_vertex").boolean();
  p.measures.curvature_radius = at.key("curvature_radius").real();
  p.measures.curvature_points = at.key("curvature_points").u32();
  p.measures.curvature_spacing = at.key("curvature_spacing").real();
  p.constrictions.smoothing = at.key("smoothing").real();
  p.constrictions.min_prominence = at.key("prominence").real();
  p.constrictions.end_margin = at.key("end_margin").real();
  p.constrictions.neck_window = at.key("neck_window").real();
  p.constrictions.girth_rise = at.key("girth_rise").real();
  p.constrictions.perimeter_tolerance = at.key("perimeter_tolerance").real();
  p.constrictions.suppression = at.key("suppression").real();
  // Written before these three keys (always written together): the library's defaults. Such a
  // document came from an older constriction test (no min_rise, no taper rule, one curvature
  // scale) that no value of the new parameters reproduces, so there is no old behaviour to read
  // them as.
  if (at.has("min_rise") || at.has("taper_prominence") || at.has("fine_curvature_radius")) {
    p.constrictions.min_rise = at.key("min_rise").real();
    p.constrictions.taper_prominence = at.key("taper_prominence").real();
    p.fine_curvature_radius = at.key("fine_curvature_radius").real();
  }
  // Written before junctions: that run looked for none.
  p.junctions.enabled = false;
  if (at.has("junctions")) {
    p.junctions.enabled = at.key("junctions").boolean();
    p.junctions.splits = at.key("junction_splits").boolean();
    p.junctions.max_share = at.key("junction_share").real();
    p.junctions.offset = at.key("junction_offset").real();
  }
  // Written before these three keys (always written together): the library's defaults. That run
  // had no flare test (max_widening unbounded, which a JSON number cannot hold: the document
  // would not round-trip) and no core-saddle rule, so there is no finite old behaviour to read
  // them as; min_length's default, 0 (not tested), is what that run did.
  if (at.has("junction_core_share") || at.has("junction_widening") || at.has("junction_min_length")) {
    p.junctions.core_share = at.key("junction_core_share").real();
    p.junctions.max_widening = at.key("junction_widening").real();
    p.junctions.min_length = at.key("junction_min_length").real();
  }
  return p;
}

SegmentationParams read_segmentation_params(const At& at) {
  SegmentationParams p;
  p.min_area = at.key("merge_area").real();
  p.flat_cut = at.key("flat_cut").real();
  p.flat_cut_whole_border = at.key("flat_cut_whole_border").boolean();
  p.junction_growth = at.key("junction_growth").real();
  p.junction_window = at.key("junction_window").real();
  p.crease_cuts = at.key("creases").boolean();
  p.creases.concavity.radius = at.key("crease_radius").real();
  p.creases.threshold = at.key("crease_threshold").real();
  p.creases.min_area = at.key("crease_area").real();
  p.creases.min_convexity = at.key("crease_convexity").real();
  p.merge_collision_caps = at.key("merge_caps").boolean();
  p.segments = at.key("segments").i32();
  return p;
}

json field_to_json(const FieldInfo& f) {
  json j = {{"name", f.name}, {"parameters", f.parameters}};
  j["range"] = f.range ? json{f.range->at(0), f.range->at(1)} : json(nullptr);
  if (f.feature_points) j["feature_points"] = *f.feature_points;
  return j;
}

json mesh_to_json(const MeshInfo& m) {
  json j = {
      {"file", m.file}, {"vertices", m.vertices}, {"faces", m.faces}, {"source_polygons", m.source_polygons}};
  if (m.repairs) j["repairs"] = repair_report_json(*m.repairs);
  return j;
}

json critical_points_to_json(const CriticalPointCounts& c) {
  return {{"minima", c.minima},     {"maxima", c.maxima},
          {"saddles", c.saddles},   {"saddle_vertices", c.saddle_vertices},
          {"boundary", c.boundary}, {"non_manifold", c.non_manifold}};
}

void check_loops(const At& root, std::int64_t loops, std::size_t arcs, std::size_t nodes,
                 std::size_t components) {
  const std::int64_t expected = static_cast<std::int64_t>(arcs) - static_cast<std::int64_t>(nodes) +
                                static_cast<std::int64_t>(components);
  if (loops != expected)
    root.fail_key("loops", fmt::format("{}, but arcs - nodes + components = {} - {} + {} = {}", loops, arcs,
                                       nodes, components, expected));
}

template <class Doc>
Doc parse_with(std::string_view text, const std::string& file,
               Doc (*from_json)(const json&, const std::string&)) {
  return from_json(parse_text(text, file), file);
}

}  // namespace

std::string document_format(const json& document, const std::string& file) {
  const At root(file, document, "");
  return root.key("format").string();
}

// ---- reebshape.reebgraph/1 ----

ReebGraphDocument reeb_graph_document_from_json(const json& document, const std::string& file) {
  const At root(file, document, "");
  check_format(root, "reebshape.reebgraph/1");
  ReebGraphDocument d;
  d.mesh = read_mesh_info(root.key("mesh"));
  d.field = read_field(root.key("field"), d.mesh.vertices);
  d.components = root.key("components").size();
  d.loops = root.key("loops").i64();
  const At nodes = root.key("nodes");
  for (std::size_t i = 0; i < nodes.array(); ++i) {
    const At at = nodes[i];
    at.check_id(i);
    ReebGraphDocument::Node n;
    n.vertex = at.key("vertex").index(d.mesh.vertices, "vertex", "vertices");
    n.value = at.key("value").level();
    n.type = node_type(at.key("type"));
    n.position = at.key("position").vec3();
    n.component = at.key("component").index(d.components, "component", "components");
    d.nodes.push_back(n);
  }
  const At arcs = root.key("arcs");
  const std::size_t node_count = d.nodes.size();
  d.arcs.reserve(arcs.array());
  for (std::size_t a = 0; a < arcs.array(); ++a) {
    const At at = arcs[a];
    at.check_id(a);
    ReebGraphDocument::Arc arc;
    arc.from = at.key("from").index(node_count, "node", "nodes");
    arc.to = at.key("to").index(node_count, "node", "nodes");
    arc.vertex_count = at.key("vertex_count").size();
    arc.area = at.key("area").real();
    d.arcs.push_back(arc);
  }
  check_loops(root, d.loops, d.arcs.size(), d.nodes.size(), d.components);
  d.critical_points = read_critical_points(root.key("critical_points"));
  if (const auto s = root.optional_key("simplification")) d.simplification = read_simplification(*s);
  const At s = root.key("seconds");
  d.seconds = {
      s.key("read").real(), s.key("topology").real(), s.key("field").real(), s.key("critical_points").real(),
      s.key("reeb").real(), s.key("simplify").real(), s.key("total").real()};
  return d;
}

json to_json(const ReebGraphDocument& d) {
  json nodes = json::array();
  for (std::size_t i = 0; i < d.nodes.size(); ++i) {
    const ReebGraphDocument::Node& n = d.nodes[i];
    nodes.push_back({{"id", i},
                     {"vertex", n.vertex},
                     {"value", n.value},
                     {"type", std::string(reeb_node_type_name(n.type))},
                     {"position", vec3_json(n.position)},
                     {"component", n.component}});
  }
  json arcs = json::array();
  for (std::size_t a = 0; a < d.arcs.size(); ++a)
    arcs.push_back({{"id", a},
                    {"from", d.arcs[a].from},
                    {"to", d.arcs[a].to},
                    {"vertex_count", d.arcs[a].vertex_count},
                    {"area", d.arcs[a].area}});
  json doc = {{"format", "reebshape.reebgraph/1"},
              {"mesh", mesh_to_json(d.mesh)},
              {"field", field_to_json(d.field)},
              {"nodes", nodes},
              {"arcs", arcs},
              {"loops", d.loops},
              {"components", d.components},
              {"critical_points", critical_points_to_json(d.critical_points)}};
  if (d.simplification) doc["simplification"] = simplification_to_json(*d.simplification);
  const ReebGraphDocument::Seconds& s = d.seconds;
  doc["seconds"] = {
      {"read", s.read}, {"topology", s.topology}, {"field", s.field}, {"critical_points", s.critical_points},
      {"reeb", s.reeb}, {"simplify", s.simplify}, {"total", s.total}};
  return doc;
}

// ---- reebshape.skeleton/1 ----

SkeletonDocument skeleton_document_from_json(const json& document, const std::string& file) {
  const At root(file, document, "");
  check_format(root, "reebshape.skeleton/1");
  SkeletonDocument d;
  d.mesh = read_mesh_info(root.key("mesh"));
  d.field = read_field(root.key("field"), d.mesh.vertices);
  d.parameters = read_skeleton_params(root.key("parameters"));
  const At top_measure = root.key("measure");
  if (measure(top_measure) != d.parameters.constriction_measure)
    top_measure.fail(fmt::format("\"{}\", but parameters.measure is \"{}\"", top_measure.string(),
                                 measure_kind_name(d.parameters.constriction_measure)));
  d.loops = root.key("loops").i64();
  d.components = root.key("components").size();
  if (const auto s = root.optional_key("simplification")) d.simplification = read_simplification(*s);

  const At nodes = root.key("nodes");
  for (std::size_t i = 0; i < nodes.array(); ++i) {
    const At at = nodes[i];
    at.check_id(i);
    SkeletonDocument::Node n;
    n.type = node_type(at.key("type"));
    n.value = at.key("value").level();
    n.position = at.key("position").vec3();
    n.vertex = at.key("vertex").index(d.mesh.vertices, "vertex", "vertices");
    d.nodes.push_back(n);
  }
  const At arcs = root.key("arcs");
  for (std::size_t a = 0; a < arcs.array(); ++a) {
    const At at = arcs[a];
    at.check_id(a);
    SkeletonDocument::Arc arc;
    arc.from = at.key("from").index(d.nodes.size(), "node", "nodes");
    arc.to = at.key("to").index(d.nodes.size(), "node", "nodes");
    arc.samples = at.key("samples").list<SkeletonDocument::Sample>([](const At& s) {
      SkeletonDocument::Sample out;
      out.f = s.key("f").level();
      const At g = s.key("g");
      out.g.perimeter = g.key("perimeter").real();
      out.g.scaled_perimeter = g.key("scaled_perimeter").real();
      out.g.curvature = g.key("curvature").real();
      out.g.enclosed_area = g.key("area").real();
      out.g.swept_area = g.key("swept_area").real();
      out.centroid = s.key("centroid").vec3();
      out.closed = s.key("closed").boolean();
      return out;
    });
    arc.polyline = at.key("polyline").polyline();
    d.arcs.push_back(std::move(arc));
  }
  check_loops(root, d.loops, d.arcs.size(), d.nodes.size(), d.components);
  const At constrictions = root.key("constrictions");
  for (std::size_t c = 0; c < constrictions.array(); ++c) {
    const At at = constrictions[c];
    at.check_id(c);
    SkeletonDocument::Constriction k;
    k.arc = at.key("arc").index(d.arcs.size(), "arc", "arcs");
    k.f = at.key("f").level();
    k.g = at.key("g").real();
    k.prominence = at.key("prominence").real();
    k.perimeter = at.key("perimeter").real();
    if (const auto fine = at.optional_key("fine")) k.fine = fine->boolean();  // absent before: false
    if (const auto neck = at.optional_key("neck")) k.neck = neck->boolean();  // absent before: false
    k.centroid = at.key("centroid").vec3();
    k.closed = at.key("closed").boolean();
    k.contour = at.key("contour").polyline();
    d.constrictions.push_back(std::move(k));
  }
  if (const auto junctions = root.optional_key("junctions")) {
    for (std::size_t c = 0; c < junctions->array(); ++c) {
      const At at = (*junctions)[c];
      at.check_id(c);
      SkeletonDocument::Junction k;
      k.arc = at.key("arc").index(d.arcs.size(), "arc", "arcs");
      k.node = at.key("node").index(d.nodes.size(), "node", "nodes");
      k.f = at.key("f").level();
      k.perimeter = at.key("perimeter").real();
      k.share = at.key("share").real();
      k.centroid = at.key("centroid").vec3();
      k.closed = at.key("closed").boolean();
      k.contour = at.key("contour").polyline();
      d.junctions.push_back(std::move(k));
    }
  }
  const At joints = root.key("joints");
  std::vector<bool> is_root;  // for joints without a kind
  for (std::size_t j = 0; j < joints.array(); ++j) {
    const At at = joints[j];
    at.check_id(j);
    SkeletonDocument::Joint joint;
    joint.position = at.key("position").vec3();
    if (const auto n = at.optional_key("node")) joint.node = n->index(d.nodes.size(), "node", "nodes");
    if (const auto k = at.optional_key("constriction"))
      joint.constriction = k->index(d.constrictions.size(), "constriction", "constrictions");
    if (const auto k = at.optional_key("junction"))
      joint.junction = k->index(d.junctions.size(), "junction", "junctions");
    if (const auto kind = at.optional_key("kind")) {
      joint.kind = joint_kind(*kind);
      joint.f = at.key("f").level();
      const bool articulation = joint.kind == JointKind::constriction || joint.kind == JointKind::junction;
      const char* reference =
          articulation ? (joint.kind == JointKind::junction ? "junction" : "constriction") : "node";
      if (!at.has(reference))
        at.fail(fmt::format("missing key \"{}\" (a {} joint)", reference, joint_kind_name(joint.kind)));
      if (articulation) {
        joint.arc = at.key("arc").index(d.arcs.size(), "arc", "arcs");
        joint.contour = at.key("contour").polyline();
        joint.closed = at.key("closed").boolean();
      }
    } else if (joint.constriction) {  // written before joints had kinds: as the writer now writes it
      const SkeletonDocument::Constriction& k = d.constrictions[*joint.constriction];
      joint.kind = JointKind::constriction;
      joint.f = k.f, joint.arc = k.arc, joint.contour = k.contour, joint.closed = k.closed;
    } else if (joint.node) {
      if (is_root.empty()) is_root = root_nodes(d);
      joint.kind = is_root[*joint.node] ? JointKind::root : JointKind::node;
      joint.f = d.nodes[*joint.node].value;
    } else {
      at.fail("missing key \"kind\"");
    }
    d.joints.push_back(std::move(joint));
  }
  const At bones = root.key("bones");
  for (std::size_t b = 0; b < bones.array(); ++b) {
    const At at = bones[b];
    at.check_id(b);
    SkeletonDocument::Bone bone;
    bone.from = at.key("from").index(d.joints.size(), "joint", "joints");
    bone.to = at.key("to").index(d.joints.size(), "joint", "joints");
    bone.arc = at.key("arc").index(d.arcs.size(), "arc", "arcs");
    bone.polyline = at.key("polyline").polyline();
    d.bones.push_back(std::move(bone));
  }
  if (const auto inside = root.optional_key("inside"))
    d.inside = SkeletonDocument::Inside{inside->key("points").size(), inside->key("inside").size()};
  const At s = root.key("seconds");
  d.seconds = {s.key("read").real(),     s.key("topology").real(),      s.key("field").real(),
               s.key("reeb").real(),     s.key("simplify").real(),      s.key("contours").real(),
               s.key("measures").real(), s.key("constrictions").real(), s.key("embedding").real(),
               s.key("total").real()};
  return d;
}

json to_json(const SkeletonDocument& d) {
  json nodes = json::array();
  for (std::size_t i = 0; i < d.nodes.size(); ++i) {
    const SkeletonDocument::Node& n = d.nodes[i];
    nodes.push_back({{"id", i},
                     {"type", std::string(reeb_node_type_name(n.type))},
                     {"value", n.value},
                     {"position", vec3_json(n.position)},
                     {"vertex", n.vertex}});
  }
  json arcs = json::array();
  for (std::size_t a = 0; a < d.arcs.size(); ++a) {
    const SkeletonDocument::Arc& arc = d.arcs[a];
    json samples = json::array();
    for (const SkeletonDocument::Sample& s : arc.samples)
      samples.push_back({{"f", s.f},
                         {"g",
                          {{"perimeter", s.g.perimeter},
                           {"scaled_perimeter", s.g.scaled_perimeter},
                           {"curvature", s.g.curvature},
                           {"area", s.g.enclosed_area},
                           {"swept_area", s.g.swept_area}}},
                         {"centroid", vec3_json(s.centroid)},
                         {"closed", s.closed}});
    arcs.push_back({{"id", a},
                    {"from", arc.from},
                    {"to", arc.to},
                    {"samples", samples},
                    {"polyline", polyline_json(arc.polyline)}});
  }
  json constrictions = json::array();
  for (std::size_t c = 0; c < d.constrictions.size(); ++c) {
    const SkeletonDocument::Constriction& k = d.constrictions[c];
    constrictions.push_back({{"id", c},
                             {"arc", k.arc},
                             {"f", k.f},
                             {"g", k.g},
                             {"prominence", k.prominence},
                             {"perimeter", k.perimeter},
                             {"fine", k.fine},
                             {"neck", k.neck},
                             {"centroid", vec3_json(k.centroid)},
                             {"closed", k.closed},
                             {"contour", polyline_json(k.contour)}});
  }
  json junctions = json::array();
  for (std::size_t c = 0; c < d.junctions.size(); ++c) {
    const SkeletonDocument::Junction& k = d.junctions[c];
    junctions.push_back({{"id", c},
                         {"arc", k.arc},
                         {"node", k.node},
                         {"f", k.f},
                         {"perimeter", k.perimeter},
                         {"share", k.share},
                         {"centroid", vec3_json(k.centroid)},
                         {"closed", k.closed},
                         {"contour", polyline_json(k.contour)}});
  }
  json joints = json::array();
  for (std::size_t j = 0; j < d.joints.size(); ++j) {
    const SkeletonDocument::Joint& joint = d.joints[j];
    json e = {{"id", j},
              {"kind", std::string(joint_kind_name(joint.kind))},
              {"position", vec3_json(joint.position)},
              {"f", joint.f}};
    if (joint.node) e["node"] = *joint.node;
    if (joint.constriction) e["constriction"] = *joint.constriction;
    if (joint.junction) e["junction"] = *joint.junction;
    if (joint.arc) {
      e["arc"] = *joint.arc;
      e["contour"] = polyline_json(joint.contour);
      e["closed"] = joint.closed;
    }
    joints.push_back(e);
  }
  json bones = json::array();
  for (std::size_t b = 0; b < d.bones.size(); ++b) {
    const SkeletonDocument::Bone& bone = d.bones[b];
    bones.push_back({{"id", b},
                     {"from", bone.from},
                     {"to", bone.to},
                     {"arc", bone.arc},
                     {"polyline", polyline_json(bone.polyline)}});
  }
  json doc = {{"format", "reebshape.skeleton/1"},
              {"mesh", mesh_to_json(d.mesh)},
              {"field", field_to_json(d.field)},
              {"measure", std::string(measure_kind_name(d.parameters.constriction_measure))},
              {"parameters", skeleton_params_json(d.parameters)},
              {"loops", d.loops},
              {"components", d.components},
              {"nodes", nodes},
              {"arcs", arcs},
              {"constrictions", constrictions},
              {"junctions", junctions},
              {"joints", joints},
              {"bones", bones}};
  if (d.simplification) doc["simplification"] = simplification_to_json(*d.simplification);
  if (d.inside) doc["inside"] = {{"points", d.inside->points}, {"inside", d.inside->inside}};
  const SkeletonDocument::Seconds& s = d.seconds;
  doc["seconds"] = {{"read", s.read},         {"topology", s.topology},           {"field", s.field},
                    {"reeb", s.reeb},         {"simplify", s.simplify},           {"contours", s.contours},
                    {"measures", s.measures}, {"constrictions", s.constrictions}, {"embedding", s.embedding},
                    {"total", s.total}};
  return doc;
}

// ---- reebshape.segmentation/1 ----

SegmentationDocument segmentation_document_from_json(const json& document, const std::string& file) {
  const At root(file, document, "");
  check_format(root, "reebshape.segmentation/1");
  SegmentationDocument d;
  const At mesh = root.key("mesh");
  d.mesh_file = mesh.key("file").string();
  d.mesh_faces = mesh.key("faces").size();
  d.field = read_field(root.key("field"), 0);
  d.skeleton = read_skeleton_params(root.key("skeleton"));
  d.parameters = read_segmentation_params(root.key("parameters"));
  d.raw_pieces = root.key("raw_pieces").size();
  const At merged = root.key("merged");
  d.merged_small = merged.key("small").size();
  d.merged_caps = merged.key("caps").size();
  d.merged_flat = merged.key("flat").size();
  d.constrictions = root.key("constrictions").size();
  d.junction_cuts = root.key("junction_cuts").list<SegmentationDocument::JunctionCut>([](const At& at) {
    SegmentationDocument::JunctionCut j;
    j.arc = at.key("arc").u32();
    j.f = at.key("f").level();
    j.perimeter = at.key("perimeter").real();
    j.contour = at.key("contour").polyline();
    return j;
  });

  const At segments = root.key("segments");
  const std::size_t segment_count = segments.array();
  const At levels = root.key("levels");
  for (std::size_t l = 0; l < levels.array(); ++l) {
    const At at = levels[l];
    const At level = at.key("level");
    if (level.unsigned_integer() != l)
      level.fail(fmt::format("expected {} (levels in order), got {}", l, level.value().dump()));
    d.levels.push_back({at.key("segments").list<std::int32_t>([&](const At& s) {
      return static_cast<std::int32_t>(s.index(segment_count, "segment", "segments"));
    })});
  }
  for (std::size_t i = 0; i < segment_count; ++i) {
    const At at = segments[i];
    at.check_id(i);
    SegmentationDocument::Segment s;
    s.level = static_cast<std::int32_t>(at.key("level").index(d.levels.size(), "level", "levels"));
    const At label = at.key("label");
    s.label = label.size();
    const std::vector<std::int32_t>& members = d.levels[static_cast<std::size_t>(s.level)].segments;
    if (s.label >= members.size() || members[s.label] != static_cast<std::int32_t>(i))
      label.fail(fmt::format("segment {} is not at position {} of levels[{}].segments", i, s.label, s.level));
    const At parent = at.key("parent");
    s.parent = parent.i32();
    if (s.parent < -1 || s.parent >= static_cast<std::int64_t>(segment_count))
      parent.fail(fmt::format("segment {} out of range ({} segments; -1 for none)", s.parent, segment_count));
    s.children = at.key("children").list<std::int32_t>([&](const At& c) {
      return static_cast<std::int32_t>(c.index(segment_count, "segment", "segments"));
    });
    s.faces = at.key("faces").size();
    s.area = at.key("area").real();
    s.component = at.key("component").u32();
    s.core = at.key("core").boolean();
    s.boundary_length = at.key("boundary_length").real();
    s.bounding_constrictions =
        at.key("bounding_constrictions").list<SegmentationDocument::Bound>([&](const At& b) {
          SegmentationDocument::Bound out;
          out.constriction = b.key("constriction").index(d.constrictions, "constriction", "constrictions");
          out.arc = b.key("arc").u32();
          out.f = b.key("f").level();
          out.perimeter = b.key("perimeter").real();
          out.contour = b.key("contour").polyline();
          return out;
        });
    d.segments.push_back(std::move(s));
  }
  d.notes = root.key("notes").list<std::string>([](const At& n) { return n.string(); });
  if (const auto r = root.optional_key("requested_segments")) d.requested_segments = r->size();
  const At s = root.key("seconds");
  d.seconds = {s.key("read").real(),     s.key("field").real(),   s.key("reeb").real(),
               s.key("skeleton").real(), s.key("segment").real(), s.key("total").real()};
  return d;
}

json to_json(const SegmentationDocument& d) {
  json levels = json::array();
  for (std::size_t l = 0; l < d.levels.size(); ++l)
    levels.push_back({{"level", l}, {"segments", d.levels[l].segments}});
  json junctions = json::array();
  for (const SegmentationDocument::JunctionCut& j : d.junction_cuts)
    junctions.push_back(
        {{"arc", j.arc}, {"f", j.f}, {"perimeter", j.perimeter}, {"contour", polyline_json(j.contour)}});
  json segments = json::array();
  for (std::size_t i = 0; i < d.segments.size(); ++i) {
    const SegmentationDocument::Segment& seg = d.segments[i];
    json bounds = json::array();
    for (const SegmentationDocument::Bound& b : seg.bounding_constrictions)
      bounds.push_back({{"constriction", b.constriction},
                        {"arc", b.arc},
                        {"f", b.f},
                        {"perimeter", b.perimeter},
                        {"contour", polyline_json(b.contour)}});
    segments.push_back({{"id", i},
                        {"level", seg.level},
                        {"label", seg.label},
                        {"parent", seg.parent},
                        {"children", seg.children},
                        {"faces", seg.faces},
                        {"area", seg.area},
                        {"component", seg.component},
                        {"core", seg.core},
                        {"boundary_length", seg.boundary_length},
                        {"bounding_constrictions", bounds}});
  }
  const SegmentationDocument::Seconds& s = d.seconds;
  json doc = {{"format", "reebshape.segmentation/1"},
              {"mesh", {{"file", d.mesh_file}, {"faces", d.mesh_faces}}},
              {"field", field_to_json(d.field)},
              {"skeleton", skeleton_params_json(d.skeleton)},
              {"parameters", segmentation_params_json(d.parameters)},
              {"raw_pieces", d.raw_pieces},
              {"merged", {{"small", d.merged_small}, {"caps", d.merged_caps}, {"flat", d.merged_flat}}},
              {"constrictions", d.constrictions},
              {"junction_cuts", junctions},
              {"levels", levels},
              {"segments", segments},
              {"notes", d.notes},
              {"seconds",
               {{"read", s.read},
                {"field", s.field},
                {"reeb", s.reeb},
                {"skeleton", s.skeleton},
                {"segment", s.segment},
                {"total", s.total}}}};
  if (d.requested_segments) doc["requested_segments"] = *d.requested_segments;
  return doc;
}

// ---- text and files ----

ReebGraphDocument parse_reeb_graph_document(std::string_view text, const std::string& file) {
  return parse_with(text, file, &reeb_graph_document_from_json);
}
SkeletonDocument parse_skeleton_document(std::string_view text, const std::string& file) {
  return parse_with(text, file, &skeleton_document_from_json);
}
SegmentationDocument parse_segmentation_document(std::string_view text, const std::string& file) {
  return parse_with(text, file, &segmentation_document_from_json);
}

ReebGraphDocument read_reeb_graph_document(const std::filesystem::path& path) {
  return parse_reeb_graph_document(read_file_bytes(path), path.string());
}
SkeletonDocument read_skeleton_document(const std::filesystem::path& path) {
  return parse_skeleton_document(read_file_bytes(path), path.string());
}
SegmentationDocument read_segmentation_document(const std::filesystem::path& path) {
  return parse_segmentation_document(read_file_bytes(path), path.string());
}

}  // namespace reebshape
