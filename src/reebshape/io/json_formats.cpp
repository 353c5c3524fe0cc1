#include "reebshape/io/json_formats.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "reebshape/common/error.hpp"

namespace reebshape {

using nlohmann::json;

json vec3_json(Vec3 p) {
  return json::array({p.x, p.y, p.z});
}

json polyline_json(const std::vector<Vec3>& points) {
  json out = json::array();
  for (const Vec3& p : points) out.push_back(vec3_json(p));
  return out;
}

json repair_report_json(const RepairReport& r) {
  return {{"welded_vertices", r.welded_vertices},
          {"dropped_degenerate_faces", r.dropped_degenerate_faces},
          {"dropped_duplicate_faces", r.dropped_duplicate_faces},
          {"flipped_faces", r.flipped_faces},
          {"non_orientable_components", r.non_orientable_components},
          {"dropped_unreferenced_vertices", r.dropped_unreferenced_vertices}};
}

json mesh_json(const Mesh& mesh, const MeshSource& source) {
  json j = {{"file", source.file},
            {"vertices", mesh.vertex_count()},
            {"faces", mesh.face_count()},
            {"source_polygons", mesh.polygon_count}};
  if (source.repairs) j["repairs"] = repair_report_json(*source.repairs);
  return j;
}

json field_parameters_json(const FieldSpec& spec) {
  json j = json::object();
  if (spec.kind == FieldKind::given) return {{"file", spec.file}};
  if (spec.kind == FieldKind::height) j["axis"] = vec3_json(spec.axis);
  if (uses_sources(spec.kind)) j["sources"] = spec.sources;
  if (uses_heat(spec.kind)) {
    j["time_step"] = spec.heat.time_step_factor;
    j["intrinsic_delaunay"] = spec.heat.intrinsic_delaunay;
  }
  if (spec.kind == FieldKind::features) {
    j["neighbourhood"] = spec.features.neighbourhood;
    j["tolerance"] = spec.features.tolerance;
    j["merge"] = spec.features.merge_radius;
    j["refine"] = spec.features.refine;
  }
  if (spec.kind == FieldKind::integral) j["base_vertices"] = spec.base_vertices;
  if (spec.kind == FieldKind::curvature_index) j["radius"] = spec.radius;
  return j;
}

json field_json(const FieldSpec& spec, const ComputedField& field) {
  json j = {{"name", field.field.name}, {"parameters", field_parameters_json(spec)}};
  if (spec.kind == FieldKind::features) j["feature_points"] = field.feature_vertices;
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const double v : field.field.values) {
    if (!std::isfinite(v)) continue;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  j["range"] = lo <= hi ? json{lo, hi} : json(nullptr);
  return j;
}

json critical_points_json(const std::vector<CriticalPoint>& points) {
  std::size_t minima = 0, maxima = 0, saddles = 0, saddle_vertices = 0, boundary = 0, non_manifold = 0;
  for (const CriticalPoint& c : points) {
    minima += c.type == CriticalType::minimum;
    maxima += c.type == CriticalType::maximum;
    if (c.type == CriticalType::saddle) {
      saddles += c.multiplicity;
      ++saddle_vertices;
    }
    boundary += c.boundary;
    non_manifold += c.non_manifold;
  }
  return {{"minima", minima},     {"maxima", maxima},
          {"saddles", saddles},   {"saddle_vertices", saddle_vertices},
          {"boundary", boundary}, {"non_manifold", non_manifold}};
}

json simplification_json(const ReebSimplifyParams& p, const PipelineResult& r) {
  if (!r.simplified) return nullptr;
  return {{"parameters",
           {{"persistence", p.persistence}, {"min_area", p.min_area}, {"simplify_loops", p.simplify_loops}}},
          {"removed_branches", r.simplified->removed_branches},
          {"removed_loops", r.simplified->removed_loops},
          {"nodes_before", r.graph.nodes.size()},
          {"arcs_before", r.graph.arcs.size()},
          {"loops_before", r.graph.loop_count()}};
}

json skeleton_params_json(const SkeletonParams& p) {
  return {{"measure", std::string(measure_kind_name(p.constriction_measure))},
          {"samples", p.sampling.samples_per_arc},
          {"every_vertex", p.sampling.every_vertex},
          {"curvature_radius", p.measures.curvature_radius},
          {"curvature_points", p.measures.curvature_points},
          {"curvature_spacing", p.measures.curvature_spacing},
          {"smoothing", p.constrictions.smoothing},
          {"prominence", p.constrictions.min_prominence},
          {"min_rise", p.constrictions.min_rise},
          {"end_margin", p.constrictions.end_margin},
          {"neck_window", p.constrictions.neck_window},
          {"girth_rise", p.constrictions.girth_rise},
          {"perimeter_tolerance", p.constrictions.perimeter_tolerance},
          {"taper_prominence", p.constrictions.taper_prominence},
          {"suppression", p.constrictions.suppression},
          {"fine_curvature_radius", p.fine_curvature_radius},
          {"junctions", p.junctions.enabled},
          {"junction_splits", p.junctions.splits},
          {"junction_share", p.junctions.max_share},
          {"junction_core_share", p.junctions.core_share},
          {"junction_offset", p.junctions.offset},
          {"junction_widening", p.junctions.max_widening},
          {"junction_min_length", p.junctions.min_length}};
}

json segmentation_params_json(const SegmentationParams& p) {
  return {{"merge_area", p.min_area},
          {"flat_cut", p.flat_cut},
          {"flat_cut_whole_border", p.flat_cut_whole_border},
          {"junction_growth", p.junction_growth},
          {"junction_window", p.junction_window},
          {"creases", p.crease_cuts},
          {"crease_radius", p.creases.concavity.radius},
          {"crease_threshold", p.creases.threshold},
          {"crease_area", p.creases.min_area},
          {"crease_convexity", p.creases.min_convexity},
          {"merge_caps", p.merge_collision_caps},
          {"segments", p.segments}};
}

namespace {

void require(const PipelineResult& r, Stage stage, const char* what) {
  if (static_cast<int>(r.last) < static_cast<int>(stage))
    throw Error(std::string(what) + ": the pipeline did not reach the " + std::string(stage_name(stage)) +
                " stage");
}

json graph_json(const Mesh& mesh, const ReebGraph& g) {
  json nodes = json::array();
  for (std::size_t i = 0; i < g.nodes.size(); ++i) {
    const ReebNode& n = g.nodes[i];
    nodes.push_back({{"id", i},
                     {"vertex", n.vertex},
                     {"value", n.value},
                     {"type", std::string(reeb_node_type_name(n.type))},
                     {"position", vec3_json(mesh.positions[n.vertex])},
                     {"component", g.node_component[i]}});
  }
  json arcs = json::array();
  for (std::size_t a = 0; a < g.arcs.size(); ++a)
    arcs.push_back({{"id", a},
                    {"from", g.arcs[a].lower},
                    {"to", g.arcs[a].upper},
                    {"vertex_count", g.arc_vertices.row(a).size()},
                    {"area", g.arc_area[a]}});
  return {{"nodes", nodes}, {"arcs", arcs}, {"loops", g.loop_count()}, {"components", g.component_count}};
}

json skeleton_body_json(const EnhancedSkeleton& sk) {
  json nodes = json::array();
  for (std::size_t i = 0; i < sk.nodes.size(); ++i) {
    const SkeletonNode& n = sk.nodes[i];
    nodes.push_back({{"id", i},
                     {"type", std::string(reeb_node_type_name(n.type))},
                     {"value", n.value},
                     {"position", vec3_json(n.position)},
                     {"vertex", n.vertex}});
  }
  json arcs = json::array();
  for (std::size_t a = 0; a < sk.arcs.size(); ++a) {
    const SkeletonArc& arc = sk.arcs[a];
    json samples = json::array();
    for (std::size_t i = 0; i < arc.samples.size(); ++i) {
      const ContourSample& s = arc.samples[i];
      const ContourMeasures& m = arc.measures[i];
      samples.push_back({{"f", s.f},
                         {"g",
                          {{"perimeter", m.perimeter},
                           {"scaled_perimeter", m.scaled_perimeter},
                           {"curvature", m.curvature},
                           {"area", m.enclosed_area},
                           {"swept_area", m.swept_area}}},
                         {"centroid", vec3_json(s.centroid)},
                         {"closed", s.closed}});
    }
    arcs.push_back({{"id", a},
                    {"from", arc.from},
                    {"to", arc.to},
                    {"samples", samples},
                    {"polyline", polyline_json(arc.polyline)}});
  }
  json constrictions = json::array();
  for (std::size_t c = 0; c < sk.constrictions.size(); ++c) {
    const Constriction& k = sk.constrictions[c];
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
  for (std::size_t c = 0; c < sk.junctions.size(); ++c) {
    const Junction& k = sk.junctions[c];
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
  for (std::size_t j = 0; j < sk.joints.size(); ++j) {
    const Joint& joint = sk.joints[j];
    json e = {{"id", j},
              {"kind", std::string(joint_kind_name(joint.kind))},
              {"position", vec3_json(joint.position)},
              {"f", joint.f}};
    if (joint.node != kInvalid) e["node"] = joint.node;
    if (joint.constriction != kInvalid) e["constriction"] = joint.constriction;
    if (joint.junction != kInvalid) e["junction"] = joint.junction;
    if (joint.arc != kInvalid) {  // a constriction or a junction: the contour it stands at
      e["arc"] = joint.arc;
      e["contour"] = polyline_json(joint.contour);
      e["closed"] = joint.closed;
    }
    joints.push_back(e);
  }
  json bones = json::array();
  for (std::size_t b = 0; b < sk.bones.size(); ++b) {
    const Bone& bone = sk.bones[b];
    bones.push_back({{"id", b},
                     {"from", bone.from},
                     {"to", bone.to},
                     {"arc", bone.arc},
                     {"polyline", polyline_json(bone.polyline)}});
  }
  return {{"nodes", nodes},         {"arcs", arcs},     {"constrictions", constrictions},
          {"junctions", junctions}, {"joints", joints}, {"bones", bones}};
}

json segments_json(const Segmentation& s, const EnhancedSkeleton& sk) {
  json segments = json::array();
  for (std::size_t i = 0; i < s.segments.size(); ++i) {
    const Segment& seg = s.segments[i];
    const auto& ids = s.levels[seg.level].segments;
    const auto label = std::find(ids.begin(), ids.end(), static_cast<std::int32_t>(i)) - ids.begin();
    json bounds = json::array();
    for (const std::uint32_t c : seg.constrictions) {
      const Constriction& k = sk.constrictions[c];
      bounds.push_back({{"constriction", c},
                        {"arc", k.arc},
                        {"f", k.f},
                        {"perimeter", k.perimeter},
                        {"contour", polyline_json(k.contour)}});
    }
    segments.push_back({{"id", i},
                        {"level", seg.level},
                        {"label", label},
                        {"parent", seg.parent},
                        {"children", seg.children},
                        {"faces", seg.faces},
                        {"area", seg.area},
                        {"component", seg.component},
                        {"core", seg.core},
                        {"boundary_length", seg.boundary_length},
                        {"bounding_constrictions", bounds}});
  }
  return segments;
}

}  // namespace

json reeb_graph_document(const Mesh& mesh, const MeshSource& source, const PipelineParams& params,
                         const PipelineResult& r) {
  require(r, Stage::graph, "reeb_graph_document");
  json doc = {{"format", "reebshape.reebgraph/1"},
              {"mesh", mesh_json(mesh, source)},
              {"field", field_json(params.field, r.field)}};
  doc.update(graph_json(mesh, r.final_graph()));
  doc["critical_points"] = critical_points_json(r.critical_points);
  if (r.simplified) doc["simplification"] = simplification_json(params.simplify, r);
  doc["seconds"] = {{"read", source.read_seconds},
                    {"topology", r.seconds.topology},
                    {"field", r.seconds.field},
                    {"critical_points", r.seconds.critical_points},
                    {"reeb", r.seconds.reeb},
                    {"simplify", r.seconds.simplify},
                    {"total", source.read_seconds + r.seconds.total}};
  return doc;
}

json skeleton_document(const Mesh& mesh, const MeshSource& source, const PipelineParams& params,
                       const PipelineResult& r) {
  require(r, Stage::skeleton, "skeleton_document");
  const ReebGraph& graph = r.final_graph();
  const EnhancedSkeleton& sk = *r.skeleton;
  json doc = {{"format", "reebshape.skeleton/1"},
              {"mesh", mesh_json(mesh, source)},
              {"field", field_json(params.field, r.field)},
              {"measure", std::string(measure_kind_name(params.skeleton.constriction_measure))},
              {"parameters", skeleton_params_json(params.skeleton)},
              {"loops", graph.loop_count()},
              {"components", graph.component_count}};
  if (r.simplified) doc["simplification"] = simplification_json(params.simplify, r);
  doc.update(skeleton_body_json(sk));
  doc["seconds"] = {{"read", source.read_seconds},
                    {"topology", r.seconds.topology},
                    {"field", r.seconds.field},
                    {"reeb", r.seconds.reeb + r.seconds.critical_points},
                    {"simplify", r.seconds.simplify},
                    {"contours", sk.seconds.contours},
                    {"measures", sk.seconds.measures},
                    {"constrictions", sk.seconds.constrictions},
                    {"embedding", sk.seconds.embedding},
                    {"total", source.read_seconds + r.seconds.total}};
  return doc;
}

json segmentation_document(const Mesh& mesh, const MeshSource& source, const PipelineParams& params,
                           const PipelineResult& r) {
  require(r, Stage::segmentation, "segmentation_document");
  const Segmentation& s = *r.segmentation;
  json levels = json::array();
  for (std::size_t l = 0; l < s.levels.size(); ++l)
    levels.push_back({{"level", l}, {"segments", s.levels[l].segments}});
  json junctions = json::array();
  for (const JunctionCut& j : s.junctions)
    junctions.push_back(
        {{"arc", j.arc}, {"f", j.f}, {"perimeter", j.perimeter}, {"contour", polyline_json(j.contour)}});
  json doc = {{"format", "reebshape.segmentation/1"},
              {"mesh", {{"file", source.file}, {"faces", mesh.face_count()}}},
              {"field", field_json(params.field, r.field)},
              {"skeleton", skeleton_params_json(params.skeleton)},
              {"parameters", segmentation_params_json(params.segmentation)},
              {"raw_pieces", s.raw_pieces},
              {"merged", {{"small", s.merged_small}, {"caps", s.merged_caps}, {"flat", s.merged_flat}}},
              {"constrictions", r.skeleton->constrictions.size()},
              {"junction_cuts", junctions},
              {"levels", levels},
              {"segments", segments_json(s, *r.skeleton)},
              {"notes", s.notes},
              {"seconds",
               {{"read", source.read_seconds},
                {"field", r.seconds.field},
                {"reeb", r.seconds.reeb + r.seconds.simplify},
                {"skeleton", r.seconds.skeleton},
                {"segment", r.seconds.segment},
                {"total", source.read_seconds + r.seconds.total}}}};
  if (!s.requested_label.empty()) doc["requested_segments"] = segment_count(s.requested_label);
  return doc;
}

std::string json_text(const json& document) {
  return document.dump(1) + "\n";
}

}  // namespace reebshape
