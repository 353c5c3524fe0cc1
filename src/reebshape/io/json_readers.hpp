/// \file
/// Readers of reebshape's versioned JSON formats (json_formats.hpp writes them), as typed documents.
///
/// - reebshape.reebgraph/1: ReebGraphDocument;
/// - reebshape.skeleton/1: SkeletonDocument;
/// - reebshape.segmentation/1: SegmentationDocument.
///
/// And a writer of each document back to JSON: json_text(to_json(read(text))) == text for every file
/// the CLI writes (and for json_text(reeb_graph_document(...)) etc.), byte for byte.
/// Schemas: `docs/formats/*.schema.json`.
///
/// What a document holds is what its file holds, no more: reebgraph/1 has no augmentation (no
/// vertex_arc, face_arc or arc vertex lists, only each arc's vertex_count and area); skeleton/1 has
/// no contour points of the samples (only their f, g and centroid), no per-vertex arcs; segmentation/1
/// has no face labels (write them with `segment -o`), only the hierarchy. A document is not a
/// ReebGraph / EnhancedSkeleton / Segmentation and cannot be turned back into one.
///
/// Conventions: an `id` key is the element's index (checked on reading, not stored); a JSON null
/// where a level of f is expected (node values, sample and constriction levels) is +infinity, which
/// is how the writers store a non-finite value (a vertex no geodesic source reaches); field.range is
/// null when f has no finite value. Keys the format does not define are ignored (and so are not
/// written back). Parameters of the field stay JSON (their keys depend on the field's kind).
///
/// Inputs: a file, text or parsed JSON, and a name for messages.
/// Outputs: the typed document; to_json gives the JSON back.
/// Throws: InputError with a one-line message "FILE: PATH: what", PATH the JSON path of the value
/// ("g.json: arcs[3].from: node 17 out of range (12 nodes)"), or "FILE: byte N: not JSON: ..." for
/// text that does not parse (N the 0-based offset where the parser stopped). Checked: the format
/// name and version, every key's presence and type, unsigned integers, node / arc / joint /
/// constriction / junction / segment references in range, ids equal to indices, loops = arcs -
/// nodes + components, node types, joint kinds (and that a joint has the reference its kind
/// names) and measure names.
/// Cost: linear in the file.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "reebshape/mesh/repair.hpp"
#include "reebshape/mesh/vec3.hpp"
#include "reebshape/reeb/reeb_graph.hpp"
#include "reebshape/reeb/simplify.hpp"
#include "reebshape/segment/segmentation.hpp"
#include "reebshape/skeleton/measures.hpp"
#include "reebshape/skeleton/skeleton.hpp"

namespace reebshape {

/// `mesh` of reebgraph/1 and skeleton/1.
struct MeshInfo {
  std::string file;
  std::size_t vertices = 0, faces = 0, source_polygons = 0;
  /// The counts only: face_origin and vertex_map are not in the file.
  std::optional<RepairReport> repairs;
};

/// `field` of every document.
struct FieldInfo {
  std::string name;
  nlohmann::json parameters = nlohmann::json::object();      ///< kind-specific, e.g. {"axis": [0, 1, 0]}
  std::optional<std::array<double, 2>> range;                ///< none: f has no finite value
  std::optional<std::vector<std::uint32_t>> feature_points;  ///< the `features` field only
};

struct CriticalPointCounts {
  std::size_t minima = 0, maxima = 0, saddles = 0, saddle_vertices = 0, boundary = 0, non_manifold = 0;
};

/// `simplification` of reebgraph/1 and skeleton/1.
struct SimplificationInfo {
  ReebSimplifyParams parameters;
  std::size_t removed_branches = 0, removed_loops = 0, nodes_before = 0, arcs_before = 0;
  std::int64_t loops_before = 0;
};

struct ReebGraphDocument {
  struct Node {
    std::uint32_t vertex = 0;
    double value = 0;  ///< +infinity for a null
    ReebNodeType type = ReebNodeType::minimum;
    Vec3 position;
    std::uint32_t component = 0;
  };
  struct Arc {
    std::uint32_t from = 0, to = 0;  ///< lower and upper node
    std::size_t vertex_count = 0;    ///< vertices of its interior
    double area = 0;
  };
  struct Seconds {
    double read = 0, topology = 0, field = 0, critical_points = 0, reeb = 0, simplify = 0, total = 0;
  };
  MeshInfo mesh;
  FieldInfo field;
  std::vector<Node> nodes;
  std::vector<Arc> arcs;
  std::int64_t loops = 0;
  std::size_t components = 0;
  CriticalPointCounts critical_points;
  std::optional<SimplificationInfo> simplification;
  Seconds seconds;
};

struct SkeletonDocument {
  struct Node {
    ReebNodeType type = ReebNodeType::minimum;
    double value = 0;  ///< +infinity for a null
    Vec3 position;
    std::uint32_t vertex = 0;
  };
  struct Sample {
    double f = 0;
    ContourMeasures g;  ///< "area" is enclosed_area
    Vec3 centroid;
    bool closed = false;
  };
  struct Arc {
    std::uint32_t from = 0, to = 0;
    std::vector<Sample> samples;
    std::vector<Vec3> polyline;
  };
  struct Constriction {
    std::uint32_t arc = 0;
    double f = 0, g = 0, prominence = 0, perimeter = 0;
    bool fine = false;  ///< found at fine_curvature_radius only (false when the key is absent)
    bool neck = false;  ///< the girth rises on both sides (false when the key is absent)
    Vec3 centroid;
    bool closed = false;
    std::vector<Vec3> contour;
  };
  struct Junction {
    std::uint32_t arc = 0, node = 0;  ///< the arc it cuts and the saddle
    double f = 0, perimeter = 0, share = 0;
    Vec3 centroid;
    bool closed = false;
    std::vector<Vec3> contour;
  };
  /// A document written before joints had kinds (no "kind") reads as the writer now writes it:
  /// the kind from the reference (root: the node of highest value of its graph component), f,
  /// arc, contour and closed from the node or constriction.
  struct Joint {
    Vec3 position;
    JointKind kind = JointKind::node;
    double f = 0;  ///< +infinity for a null
    std::optional<std::uint32_t> node, constriction, junction;
    std::optional<std::uint32_t> arc;  ///< constriction and junction joints
    std::vector<Vec3> contour;         ///< constriction and junction joints
    bool closed = false;
  };
  struct Bone {
    std::uint32_t from = 0, to = 0, arc = 0;  ///< joints, and the arc it follows
    std::vector<Vec3> polyline;
  };
  struct Inside {
    std::size_t points = 0, inside = 0;
  };
  struct Seconds {
    double read = 0, topology = 0, field = 0, reeb = 0, simplify = 0, contours = 0, measures = 0,
           constrictions = 0, embedding = 0, total = 0;
  };
  MeshInfo mesh;
  FieldInfo field;
  /// The keys of `parameters` (skeleton_params_json); constriction_measure is also `measure`.
  /// Members the format does not hold keep their defaults; a document without the junction keys
  /// (written before junctions) has junctions.enabled = false, as its run looked for none; one
  /// without min_rise, taper_prominence and fine_curvature_radius (written before them; one of
  /// them present, all three are required) has the library's defaults for them, and so has one
  /// without junction_core_share, junction_widening and junction_min_length (likewise together).
  SkeletonParams parameters;
  std::int64_t loops = 0;
  std::size_t components = 0;
  std::optional<SimplificationInfo> simplification;
  std::vector<Node> nodes;
  std::vector<Arc> arcs;
  std::vector<Constriction> constrictions;
  std::vector<Junction> junctions;  ///< none in a document written before junctions
  std::vector<Joint> joints;
  std::vector<Bone> bones;
  std::optional<Inside> inside;  ///< `skeleton --check-inside`
  Seconds seconds;
};

struct SegmentationDocument {
  struct Level {
    std::vector<std::int32_t> segments;  ///< indices into `segments`
  };
  struct Bound {
    std::uint32_t constriction = 0, arc = 0;
    double f = 0, perimeter = 0;
    std::vector<Vec3> contour;
  };
  struct Segment {
    std::int32_t level = 0;
    std::size_t label = 0;     ///< its label in that level's face labels (its index in the level)
    std::int32_t parent = -1;  ///< -1 at level 0
    std::vector<std::int32_t> children;
    std::size_t faces = 0;
    double area = 0;
    std::uint32_t component = 0;
    bool core = false;
    double boundary_length = 0;
    std::vector<Bound> bounding_constrictions;
  };
  struct JunctionCut {
    std::uint32_t arc = 0;
    double f = 0, perimeter = 0;
    std::vector<Vec3> contour;
  };
  struct Seconds {
    double read = 0, field = 0, reeb = 0, skeleton = 0, segment = 0, total = 0;
  };
  std::string mesh_file;
  std::size_t mesh_faces = 0;
  FieldInfo field;
  SkeletonParams skeleton;  ///< as in SkeletonDocument::parameters
  /// The keys of `parameters` (segmentation_params_json); the rest keep their defaults.
  SegmentationParams parameters;
  std::size_t raw_pieces = 0;
  std::size_t merged_small = 0, merged_caps = 0, merged_flat = 0;
  std::size_t constrictions = 0;  ///< how many the skeleton had
  std::vector<JunctionCut> junction_cuts;
  std::vector<Level> levels;
  std::vector<Segment> segments;
  std::vector<std::string> notes;
  std::optional<std::size_t> requested_segments;  ///< with `--segments K`
  Seconds seconds;
};

/// The "format" string of a parsed document ("reebshape.skeleton/1"); throws InputError if absent.
std::string document_format(const nlohmann::json& document, const std::string& file);

/// From parsed JSON; `file` names the source in messages.
ReebGraphDocument reeb_graph_document_from_json(const nlohmann::json& document, const std::string& file);
SkeletonDocument skeleton_document_from_json(const nlohmann::json& document, const std::string& file);
SegmentationDocument segmentation_document_from_json(const nlohmann::json& document, const std::string& file);

/// From text (the JSON parse errors become InputError "FILE: byte N: not JSON: ...").
ReebGraphDocument parse_reeb_graph_document(std::string_view text, const std::string& file);
SkeletonDocument parse_skeleton_document(std::string_view text, const std::string& file);
SegmentationDocument parse_segmentation_document(std::string_view text, const std::string& file);

/// From a file (gunzipped when it ends in .gz); messages name the path.
ReebGraphDocument read_reeb_graph_document(const std::filesystem::path& path);
SkeletonDocument read_skeleton_document(const std::filesystem::path& path);
SegmentationDocument read_segmentation_document(const std::filesystem::path& path);

/// The document as the writers make it; json_text() of it is the file.
nlohmann::json to_json(const ReebGraphDocument& document);
nlohmann::json to_json(const SkeletonDocument& document);
nlohmann::json to_json(const SegmentationDocument& document);

}  // namespace reebshape
