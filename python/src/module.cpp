// reebshape._reebshape: the library for Python. It parses arguments, calls the library (the
// pipeline, the JSON formats, the readers, the renderer) and returns its results; every default
// is read from the library's parameter structs, so the module has none of its own.
//
// Arrays: results are numpy views of the C++ vectors (read-only, no copy) whose base is the Python
// object that owns them (a Mesh, or a result sharing one pipeline run), so a view keeps its data
// alive. Copies happen only where the layouts differ: Mesh(V, F) copies the arrays into the mesh's
// own vectors (once when V is float64 and F uint32 or int64, C-contiguous; numpy converts other
// arrays first), lists of records (nodes, constrictions, ...) are Python lists of views of the
// records, Segmentation.polygon_labels() and render() build new data.
//
// The GIL is released while the library works (reading, the pipeline, JSON, rendering).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include <fmt/format.h>

#include "reebshape/common/error.hpp"
#include "reebshape/io/element_files.hpp"
#include "reebshape/io/json_formats.hpp"
#include "reebshape/io/read_mesh.hpp"
#include "reebshape/mesh/polygon_labels.hpp"
#include "reebshape/pipeline/pipeline.hpp"
#include "numpy_views.hpp"
#if REEBSHAPE_HAVE_RENDER
#include "reebshape/render/render.hpp"
#endif

namespace py = pybind11;

namespace {

using namespace reebshape;
using namespace reebshape::python;

static_assert(sizeof(Vec3) == 3 * sizeof(double) && std::is_standard_layout_v<Vec3>,
              "Vec3 must be three packed doubles to be shared with numpy as an (n, 3) array");
static_assert(sizeof(Triangle) == 3 * sizeof(std::uint32_t), "Triangle must be three packed uint32");

// ---------------------------------------------------------------------------------------------
// Meshes and runs

/// A mesh and where it came from (the `mesh.file` of the JSON documents; "" when built from arrays).
struct PyMesh {
  Mesh mesh;
  std::string file;
  std::optional<std::string> format;  ///< format_name() of the file read
  bool gzip = false;
  double read_seconds = 0;
};
using MeshPtr = std::shared_ptr<PyMesh>;

/// One call of run_pipeline: what every result object of that call shares.
struct Run {
  MeshPtr mesh;
  PipelineParams params;
  PipelineResult result;

  MeshSource source() const { return {mesh->file, nullptr, mesh->read_seconds}; }
};
using RunPtr = std::shared_ptr<const Run>;

// The result objects: handles on a run (cheap to copy; each Python object keeps the run alive).
struct FieldHandle {
  RunPtr run;
};
struct GraphHandle {
  RunPtr run;
};
struct SkeletonHandle {
  RunPtr run;
};
struct SegmentationHandle {
  RunPtr run;
  int level = 0;
};

// ---------------------------------------------------------------------------------------------
// numpy views

/// An (n, 3) float64 view of points.
py::array points_view(const std::vector<Vec3>& v, py::handle base) {
  return view(reinterpret_cast<const double*>(v.data()), {static_cast<py::ssize_t>(v.size()), 3},
              {static_cast<py::ssize_t>(sizeof(Vec3)), static_cast<py::ssize_t>(sizeof(double))}, base);
}

py::tuple vec3_tuple(Vec3 p) {
  return py::make_tuple(p.x, p.y, p.z);
}

py::object id_or_none(std::uint32_t id) {
  return id == kInvalid ? py::none() : py::cast(id);
}

/// A JSON value as Python objects (dict, list, ...).
py::object to_python(const nlohmann::json& j) {
  return py::module_::import("json").attr("loads")(j.dump());
}


std::string shape_text(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) s += (i ? ", " : "") + std::to_string(a.shape(i));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

// ---------------------------------------------------------------------------------------------
// Mesh construction

MeshPtr read_mesh_file(py::object path_like) {
  const std::optional<std::string> path = as_path(path_like);
  if (!path) throw py::type_error("read_mesh: expected a path (str or os.PathLike)");
  auto out = std::make_shared<PyMesh>();
  {
    py::gil_scoped_release release;
    const auto start = std::chrono::steady_clock::now();
    LoadedMesh loaded = read_mesh(*path);
    out->read_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    out->mesh = std::move(loaded.mesh);
    out->format = std::string(format_name(loaded.format));
    out->gzip = loaded.gzip;
  }
  out->file = *path;
  return out;
}

// V: float64 C-contiguous is copied once (into the mesh's vector); numpy converts anything else
// first. F: uint32 or int64 C-contiguous is copied once while its ids are checked.
MeshPtr mesh_from_arrays(py::array_t<double, py::array::c_style | py::array::forcecast> vertices,
                         py::object faces_like) {
  py::array faces = py::array::ensure(faces_like);
  if (!faces) {
    PyErr_Clear();
    throw InputError("Mesh: faces must be an (m, 3) array of vertex ids");
  }
  if (vertices.ndim() != 2 || vertices.shape(1) != 3)
    throw InputError("Mesh: vertices must be an (n, 3) array, got shape " + shape_text(vertices));
  if (faces.ndim() != 2 || faces.shape(1) != 3)
    throw InputError("Mesh: faces must be an (m, 3) array, got shape " + shape_text(faces));
  const char kind = faces.dtype().kind();
  if (kind != 'i' && kind != 'u')
    throw InputError(fmt::format("Mesh: faces must hold integers, got dtype {}",
                                 py::str(faces.dtype()).cast<std::string>()));
  const bool uint32_faces =
      faces.dtype().is(py::dtype::of<std::uint32_t>()) && (faces.flags() & py::array::c_style);
  py::array_t<std::int64_t, py::array::c_style | py::array::forcecast> faces64;
  if (!uint32_faces) faces64 = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>(faces);

  auto out = std::make_shared<PyMesh>();
  const std::size_t n = static_cast<std::size_t>(vertices.shape(0));
  const std::size_t m = static_cast<std::size_t>(faces.shape(0));
  const double* v = vertices.data();
  const void* f = uint32_faces ? faces.data() : static_cast<const void*>(faces64.data());
  py::gil_scoped_release release;
  Mesh& mesh = out->mesh;
  mesh.positions.resize(n);
  static_assert(std::is_trivially_copyable_v<Vec3>);
  if (n) std::memcpy(static_cast<void*>(mesh.positions.data()), v, n * sizeof(Vec3));
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3& p = mesh.positions[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
      throw InputError(
          fmt::format("Mesh: vertex {} has a non-finite coordinate ({}, {}, {})", i, p.x, p.y, p.z));
  }
  mesh.triangles.resize(m);
  for (std::size_t t = 0; t < m; ++t) {
    for (int c = 0; c < 3; ++c) {
      const std::int64_t id = uint32_faces ? static_cast<const std::uint32_t*>(f)[3 * t + c]
                                           : static_cast<const std::int64_t*>(f)[3 * t + c];
      if (id < 0 || static_cast<std::uint64_t>(id) >= n)
        throw InputError(
            fmt::format("Mesh: face {} uses vertex {}, out of range (the mesh has {} vertices)", t, id, n));
      mesh.triangles[t][c] = static_cast<std::uint32_t>(id);
    }
  }
  mesh.polygon_count = static_cast<std::uint32_t>(m);
  return out;
}

// ---------------------------------------------------------------------------------------------
// Options: the CLI's option names mapped onto the library's parameter structs. The defaults shown
// in the signatures are read from the structs through the same accessors.

enum class Group { field, graph, skeleton, segment };

std::string_view group_name(Group g) {
  switch (g) {
    case Group::field:
      return "field";
    case Group::graph:
      return "graph";
    case Group::skeleton:
      return "skeleton";
    case Group::segment:
      return "segment";
  }
  return "";
}

struct OptionDef {
  std::string name;
  Group group;
  std::string help;
  std::function<py::object(const PipelineParams&)> get;
  std::function<void(PipelineParams&, py::handle, const Mesh&)> set;
};

template <class T>
const char* type_word() {
  if constexpr (std::is_same_v<T, bool>)
    return "a bool";
  else if constexpr (std::is_floating_point_v<T>)
    return "a number";
  else if constexpr (std::is_unsigned_v<T>)
    return "a non-negative integer";
  else
    return "an integer";
}

template <class T>
T cast_option(const std::string& name, py::handle v) {
  // pybind11 would turn a bool into 1.0 or 1: refuse that for numbers, as for strings.
  const bool ok = std::is_same_v<T, bool> ? py::isinstance<py::bool_>(v) : !py::isinstance<py::bool_>(v);
  try {
    if (ok) return v.cast<T>();
  } catch (const py::cast_error&) {
  }
  throw py::type_error(
      fmt::format("{}: expected {}, got {}", name, type_word<T>(), py::repr(v).cast<std::string>()));
}

/// An option bound to a member: `ref` maps PipelineParams& to the member's reference.
template <class Ref>
OptionDef member(std::string name, Group group, std::string help, Ref ref) {
  OptionDef o{name, group, std::move(help), {}, {}};
  o.get = [ref](const PipelineParams& p) { return py::cast(ref(const_cast<PipelineParams&>(p))); };
  o.set = [ref, name](PipelineParams& p, py::handle v, const Mesh&) {
    using T = std::remove_reference_t<decltype(ref(p))>;
    ref(p) = cast_option<T>(name, v);
  };
  return o;
}

/// "a,b,c" of a sequence, for the library's parsers (which give the CLI's messages).
std::string joined(py::handle seq) {
  if (!py::isinstance<py::iterable>(seq)) return py::str(seq).cast<std::string>();
  std::string s;
  for (py::handle item : py::reinterpret_borrow<py::iterable>(seq)) {
    if (!s.empty()) s += ",";
    if (py::isinstance<py::float_>(item))
      s += fmt::format("{}", item.cast<double>());  // shortest round trip
    else
      s += py::str(item).cast<std::string>();
  }
  return s;
}

const std::vector<OptionDef>& option_table() {
  static const std::vector<OptionDef> table = [] {
    std::vector<OptionDef> t;
    // Field (FieldSpec): as `reebshape field` and --field of the graph commands.
    OptionDef axis{"axis",
                   Group::field,
                   "height: the direction, \"x\", \"y\", \"z\", \"a,b,c\" or three numbers",
                   {},
                   {}};
    axis.get = [](const PipelineParams& p) { return py::object(vec3_tuple(p.field.axis)); };
    axis.set = [](PipelineParams& p, py::handle v, const Mesh&) {
      p.field.axis = parse_axis(py::isinstance<py::str>(v) ? v.cast<std::string>() : joined(v));
    };
    t.push_back(axis);
    OptionDef sources{"sources",
                      Group::field,
                      "geodesic, dijkstra, exact: the source vertex ids (a sequence, or \"i,j,...\")",
                      {},
                      {}};
    sources.get = [](const PipelineParams& p) { return py::object(py::cast(p.field.sources)); };
    sources.set = [](PipelineParams& p, py::handle v, const Mesh& mesh) {
      const std::string text = py::isinstance<py::str>(v)    ? v.cast<std::string>()
                               : py::isinstance<py::int_>(v) ? py::str(v).cast<std::string>()
                                                             : joined(v);
      p.field.sources = parse_sources(text, mesh.vertex_count());
    };
    t.push_back(sources);
    t.push_back(member(
        "radius", Group::field,
        "curvature-index: the sphere's radius, a fraction of the bounding-box diagonal",
        [](auto& p) -> auto& { return p.field.radius; }));
    t.push_back(member(
        "intrinsic_delaunay", Group::field,
        "heat method on the intrinsic Delaunay triangulation (robust on poor triangulations; "
        "False: the plain cotan Laplacian)",
        [](auto& p) -> auto& { return p.field.heat.intrinsic_delaunay; }));
    t.push_back(member(
        "time_step", Group::field, "heat method: t = time_step x mean edge length squared",
        [](auto& p) -> auto& { return p.field.heat.time_step_factor; }));
    t.push_back(member(
        "base_vertices", Group::field, "integral: the number of base vertices",
        [](auto& p) -> auto& { return p.field.base_vertices; }));
    t.push_back(member(
        "neighbourhood", Group::field, "features: local-maximum radius, a fraction of the geodesic diameter",
        [](auto& p) -> auto& { return p.field.features.neighbourhood; }));
    t.push_back(member(
        "tolerance", Group::field, "features: pairing tolerance, a fraction of the diameter",
        [](auto& p) -> auto& { return p.field.features.tolerance; }));
    t.push_back(member(
        "merge", Group::field, "features: merge radius, a fraction of the diameter",
        [](auto& p) -> auto& { return p.field.features.merge_radius; }));
    t.push_back(member(
        "refine", Group::field,
        "features: move each feature point to the maximum of f1 + f2 within its neighbourhood "
        "(False: keep the local maximum of f1)",
        [](auto& p) -> auto& { return p.field.features.refine; }));
    // Graph (ReebSimplifyParams): --simplify, --min-area, --simplify-loops.
    t.push_back(member(
        "simplify", Group::graph,
        "remove leaf branches of persistence below simplify x the range of f (per component); "
        "0 keeps every branch",
        [](auto& p) -> auto& { return p.simplify.persistence; }));
    t.push_back(member(
        "min_area", Group::graph,
        "remove leaf branches whose region is below min_area x the component's area",
        [](auto& p) -> auto& { return p.simplify.min_area; }));
    t.push_back(member(
        "simplify_loops", Group::graph,
        "also cancel loops of persistence below `simplify` (the smaller arc is absorbed)",
        [](auto& p) -> auto& { return p.simplify.simplify_loops; }));
    // Skeleton (SkeletonParams): the options of `reebshape skeleton`.
    OptionDef g{"g",
                Group::skeleton,
                "the measure whose minima are the constrictions: curvature, perimeter, area",
                {},
                {}};
    g.get = [](const PipelineParams& p) {
      return py::object(py::str(std::string(measure_kind_name(p.skeleton.constriction_measure))));
    };
    g.set = [](PipelineParams& p, py::handle v, const Mesh&) {
      if (!py::isinstance<py::str>(v))
        throw py::type_error("g: expected a str, got " + py::repr(v).cast<std::string>());
      p.skeleton.constriction_measure = measure_kind_from_name(v.cast<std::string>());
    };
    t.push_back(g);
    t.push_back(member(
        "samples", Group::skeleton,
        "contours per arc (0: about the square root of the arc's vertex count, 4..128)",
        [](auto& p) -> auto& { return p.skeleton.sampling.samples_per_arc; }));
    t.push_back(member(
        "every_vertex", Group::skeleton, "one contour between every two consecutive vertex values",
        [](auto& p) -> auto& { return p.skeleton.sampling.every_vertex; }));
    t.push_back(member(
        "curvature_radius", Group::skeleton,
        "curvature-index sphere radius, a fraction of the contour's radius P/2pi",
        [](auto& p) -> auto& { return p.skeleton.measures.curvature_radius; }));
    t.push_back(member(
        "curvature_points", Group::skeleton,
        "curvature-index evaluations per contour (0: at every contour point)",
        [](auto& p) -> auto& { return p.skeleton.measures.curvature_points; }));
    t.push_back(member(
        "curvature_spacing", Group::skeleton,
        "evaluate the curvature on contours this many contour radii apart (interpolated between)",
        [](auto& p) -> auto& { return p.skeleton.measures.curvature_spacing; }));
    t.push_back(member(
        "fine_curvature_radius", Group::skeleton,
        "also look for constrictions in the curvature index at this sphere radius, a fraction of the "
        "contour's radius (kept where none of the main scale is close; 0: one scale only)",
        [](auto& p) -> auto& { return p.skeleton.fine_curvature_radius; }));
    t.push_back(member(
        "smoothing", Group::skeleton, "Gaussian smoothing of g(f), sigma in samples",
        [](auto& p) -> auto& { return p.skeleton.constrictions.smoothing; }));
    t.push_back(member(
        "prominence", Group::skeleton, "smallest prominence of a constriction's minimum",
        [](auto& p) -> auto& { return p.skeleton.constrictions.min_prominence; }));
    t.push_back(member(
        "min_rise", Group::skeleton,
        "smallest rise of g on the lower side of a constriction's minimum (relative to the minimum "
        "for perimeter and area)",
        [](auto& p) -> auto& { return p.skeleton.constrictions.min_rise; }));
    t.push_back(member(
        "end_margin", Group::skeleton, "ignore minima in this fraction of the arc's f-range at each end",
        [](auto& p) -> auto& { return p.skeleton.constrictions.end_margin; }));
    t.push_back(member(
        "suppression", Group::skeleton, "keep the deepest of minima closer than this many contour radii",
        [](auto& p) -> auto& { return p.skeleton.constrictions.suppression; }));
    t.push_back(member(
        "girth_rise", Group::skeleton,
        "the girth's rise (or fall, to 1/(1 + this)) that counts on each side of a constriction within "
        "neck_window: falling on both sides (a bulge) rejects it, on one (a taper) asks taper_prominence",
        [](auto& p) -> auto& { return p.skeleton.constrictions.girth_rise; }));
    t.push_back(member(
        "neck_window", Group::skeleton,
        "the neighbourhood of a constriction, in contour radii (P/2pi) along the skeleton",
        [](auto& p) -> auto& { return p.skeleton.constrictions.neck_window; }));
    t.push_back(member(
        "perimeter_tolerance", Group::skeleton,
        "kept for compatibility (written in the JSON parameters), no effect",
        [](auto& p) -> auto& { return p.skeleton.constrictions.perimeter_tolerance; }));
    t.push_back(member(
        "taper_prominence", Group::skeleton,
        "the prominence a constriction on a taper (the girth thinning on one side only) needs",
        [](auto& p) -> auto& { return p.skeleton.constrictions.taper_prominence; }));
    t.push_back(member(
        "junctions", Group::skeleton,
        "the skeleton's limb junctions: joints where a limb meets the body without narrowing (False: none)",
        [](auto& p) -> auto& { return p.skeleton.junctions.enabled; }));
    t.push_back(member(
        "junction_splits", Group::skeleton,
        "junctions also on the branches above split saddles (limbs hanging above a split, e.g. for a "
        "height field)",
        [](auto& p) -> auto& { return p.skeleton.junctions.splits; }));
    t.push_back(member(
        "junction_share", Group::skeleton,
        "a limb carries at most this share of its saddle's branches' girth",
        [](auto& p) -> auto& { return p.skeleton.junctions.max_share; }));
    t.push_back(member(
        "junction_core_share", Group::skeleton,
        "at a core saddle (where the body's halves meet), a branch that ends at no tip carries at most "
        "this share of the girth",
        [](auto& p) -> auto& { return p.skeleton.junctions.core_share; }));
    t.push_back(member(
        "junction_offset", Group::skeleton,
        "a junction's distance from its saddle, in contour radii (P/2pi) along the arc",
        [](auto& p) -> auto& { return p.skeleton.junctions.offset; }));
    t.push_back(member(
        "junction_widening", Group::skeleton,
        "contours wider than this many times the limb's radius are the saddle's flare: the junction is "
        "the first past it",
        [](auto& p) -> auto& { return p.skeleton.junctions.max_widening; }));
    t.push_back(member(
        "junction_min_length", Group::skeleton,
        "a limb is at least this many of its radii long from its junction to its arc's end (0: not "
        "tested)",
        [](auto& p) -> auto& { return p.skeleton.junctions.min_length; }));
    // Segmentation (SegmentationParams): the options of `reebshape segment`.
    t.push_back(member(
        "merge_area", Group::segment,
        "pieces below this fraction of their component's area merge into a neighbour",
        [](auto& p) -> auto& { return p.segmentation.min_area; }));
    t.push_back(member(
        "flat_cut", Group::segment,
        "drop a Reeb node cut whose border length^2 / smaller side's area exceeds this (0: keep all)",
        [](auto& p) -> auto& { return p.segmentation.flat_cut; }));
    t.push_back(member(
        "flat_cut_whole_border", Group::segment,
        "flat_cut scores a region's node borders together, not each alone",
        [](auto& p) -> auto& { return p.segmentation.flat_cut_whole_border; }));
    t.push_back(member(
        "junction_growth", Group::segment,
        "cut a limb where its contours' perimeter grows by this factor within junction_window "
        "(0: no junction cuts)",
        [](auto& p) -> auto& { return p.segmentation.junction_growth; }));
    t.push_back(member(
        "junction_window", Group::segment,
        "the distance, in contour radii along the skeleton, of junction_growth",
        [](auto& p) -> auto& { return p.segmentation.junction_window; }));
    t.push_back(member(
        "creases", Group::segment, "also cut along concave creases (the minima rule)",
        [](auto& p) -> auto& { return p.segmentation.crease_cuts; }));
    t.push_back(member(
        "crease_radius", Group::segment,
        "creases: ball radius for the concavity, a fraction of sqrt(component area / 4 pi)",
        [](auto& p) -> auto& { return p.segmentation.creases.concavity.radius; }));
    t.push_back(member(
        "crease_threshold", Group::segment,
        "creases: a face is in a crease band above this concavity (1/2: a right-angled edge)",
        [](auto& p) -> auto& { return p.segmentation.creases.threshold; }));
    t.push_back(member(
        "crease_area", Group::segment,
        "creases: patches below this fraction of their component's area do not seed a part",
        [](auto& p) -> auto& { return p.segmentation.creases.min_area; }));
    t.push_back(member(
        "crease_convexity", Group::segment,
        "creases: ... and only when they bulge: integrated mean curvature / boundary length",
        [](auto& p) -> auto& { return p.segmentation.creases.min_convexity; }));
    t.push_back(member(
        "merge_caps", Group::segment,
        "merge the pieces around maxima of f that hold no feature point into a neighbour",
        [](auto& p) -> auto& { return p.segmentation.merge_collision_caps; }));
    t.push_back(member(
        "segments", Group::segment,
        "ask for K segments: the finest level merged down to K (0: the method chooses)",
        [](auto& p) -> auto& { return p.segmentation.segments; }));
    return t;
  }();
  return table;
}

Stage stage_from_name(const std::string& name) {
  for (Stage s : {Stage::field, Stage::graph, Stage::skeleton, Stage::segmentation})
    if (stage_name(s) == name) return s;
  throw py::value_error("unknown stage '" + name + "'");
}

/// The option groups a stage takes.
bool stage_takes(Stage stage, Group group) {
  switch (group) {
    case Group::field:
      return true;
    case Group::graph:
      return stage >= Stage::graph;
    case Group::skeleton:
      return stage >= Stage::skeleton;
    case Group::segment:
      return stage >= Stage::segmentation;
  }
  return false;
}

/// The parameters a stage starts from: the library's, except that the Reeb graph alone is exact
/// unless asked (ReebSimplifyParams{}), as `reebshape reeb`; skeleton and segmentation simplify by
/// kSkeletonSimplifyPersistence (PipelineParams{}), as `reebshape skeleton` and `segment`.
PipelineParams base_params(Stage stage) {
  PipelineParams p;
  if (stage <= Stage::graph) p.simplify = ReebSimplifyParams{};
  return p;
}

std::string function_name(Stage stage) {
  switch (stage) {
    case Stage::field:
      return "compute_field";
    case Stage::graph:
      return "reeb_graph";
    case Stage::skeleton:
      return "skeleton";
    case Stage::segmentation:
      return "segment";
    default:
      return "run";
  }
}

/// [(name, group, default, help)] of a stage's options, in the table's order.
py::list stage_options(const std::string& stage_text) {
  const Stage stage = stage_from_name(stage_text);
  const PipelineParams base = base_params(stage);
  py::list out;
  for (const OptionDef& o : option_table())
    if (stage_takes(stage, o.group))
      out.append(py::make_tuple(o.name, std::string(group_name(o.group)), o.get(base), o.help));
  return out;
}

// ---------------------------------------------------------------------------------------------
// Runs

/// `field` as the CLI's --field reads it: a type name, else a file of one value per vertex; or
/// values in an array (a given field named "given").
FieldSpec resolve_field(py::handle field, FieldSpec spec, const Mesh& mesh) {
  if (const std::optional<std::string> text = as_path(field)) {
    if (const std::optional<FieldKind> kind = field_kind_from_name(*text)) {
      spec.kind = *kind;
      return spec;
    }
    spec.kind = FieldKind::given;
    {
      py::gil_scoped_release release;
      spec.values = read_vertex_scalar(*text, mesh.vertex_count());
    }
    spec.name = std::filesystem::path(*text).filename().string();
    spec.file = *text;
    return spec;
  }
  const auto values = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(field);
  if (!values || values.ndim() != 1) {
    PyErr_Clear();
    throw py::type_error(
        "field: expected a field name, a file, a Field or an array of one value per vertex, got " +
        py::repr(field).cast<std::string>());
  }
  spec.kind = FieldKind::given;
  spec.values.assign(values.data(), values.data() + values.size());
  return spec;
}

PipelineResult run_library(const PyMesh& mesh, const PipelineParams& params, Stage stage) {
  py::gil_scoped_release release;
  try {
    return run_pipeline(mesh.mesh, params, stage);
  } catch (const InputError& e) {
    // As the CLI: the pipeline's input errors name the mesh's file.
    if (mesh.file.empty()) throw;
    throw InputError(fmt::format("{}: {}", mesh.file, e.what()));
  }
}

RunPtr run_stage(const MeshPtr& mesh, py::handle field, Stage stage, const py::dict& options) {
  if (!mesh) throw py::type_error(function_name(stage) + "(): mesh must be a Mesh");
  auto run = std::make_shared<Run>();
  run->mesh = mesh;
  run->params = base_params(stage);
  bool field_options = false;
  for (const auto& [key, value] : options) {
    const std::string name = key.cast<std::string>();
    const auto& table = option_table();
    const auto it =
        std::find_if(table.begin(), table.end(), [&](const OptionDef& o) { return o.name == name; });
    if (it == table.end() || !stage_takes(stage, it->group))
      throw py::type_error(
          fmt::format("{}() got an unexpected keyword argument '{}'", function_name(stage), name));
    field_options |= it->group == Group::field;
    it->set(run->params, value, mesh->mesh);
  }

  if (py::isinstance<FieldHandle>(field)) {
    // A field computed before: the pipeline takes its values as given (FieldKind::given makes the
    // same ScalarField from the same values, so the graph is the same), and the result keeps the
    // original spec and ComputedField, so the documents name the field as the CLI does. Values
    // that are not finite (a geodesic distance on a component without a source) cannot be given:
    // the field is computed again from its spec.
    const RunPtr& computed = field.cast<const FieldHandle&>().run;
    if (computed->mesh != mesh) throw InputError("the field was computed on another mesh");
    if (field_options)
      throw InputError("field options (axis, sources, ...) apply to a field name, not to a computed Field");
    const ComputedField& f = computed->result.field;
    PipelineParams given = run->params;
    run->params.field = computed->params.field;
    if (std::all_of(f.field.values.begin(), f.field.values.end(),
                    [](double v) { return std::isfinite(v); })) {
      given.field = FieldSpec{};
      given.field.kind = FieldKind::given;
      given.field.values = f.field.values;
      given.field.name = f.field.name;
      run->result = run_library(*mesh, given, stage);
      run->result.field = f;
    } else {
      run->result = run_library(*mesh, run->params, stage);
    }
  } else {
    run->params.field = resolve_field(field, run->params.field, mesh->mesh);
    run->result = run_library(*mesh, run->params, stage);
  }
  return run;
}

py::object run_entry(const MeshPtr& mesh, py::handle field, const std::string& stage_text,
                     const py::dict& options, py::object level) {
  const Stage stage = stage_from_name(stage_text);
  if (!level.is_none() && stage != Stage::segmentation)
    throw py::type_error(function_name(stage) + "() got an unexpected keyword argument 'level'");
  RunPtr run = run_stage(mesh, field, stage, options);
  switch (stage) {
    case Stage::field:
      return py::cast(FieldHandle{run});
    case Stage::graph:
      return py::cast(GraphHandle{run});
    case Stage::skeleton:
      return py::cast(SkeletonHandle{run});
    default: {
      const int levels = static_cast<int>(run->result.segmentation->levels.size());
      const int l = level.is_none() ? levels - 1 : cast_option<int>("level", level);
      if (l < 0 || l >= levels) throw InputError(fmt::format("level: expected 0..{}, got {}", levels - 1, l));
      return py::cast(SegmentationHandle{run, l});
    }
  }
}

py::dict seconds_dict(const Run& run) {
  const PipelineSeconds& s = run.result.seconds;
  py::dict d;
  d["read"] = run.mesh->read_seconds;
  d["topology"] = s.topology;
  d["field"] = s.field;
  d["critical_points"] = s.critical_points;
  d["reeb"] = s.reeb;
  d["simplify"] = s.simplify;
  d["skeleton"] = s.skeleton;
  d["segment"] = s.segment;
  d["total"] = s.total;
  return d;
}

/// A document as the CLI writes it (json_text), built without the GIL.
template <class Make>
std::string document_text(Make make) {
  py::gil_scoped_release release;
  return json_text(make());
}

/// A one-dimensional array argument as a vector (numpy converts the dtype when needed).
template <class T>
std::vector<T> vector_argument(const char* what, py::handle x) {
  const auto a = py::array_t<T, py::array::c_style | py::array::forcecast>::ensure(x);
  if (!a || a.ndim() != 1) {
    PyErr_Clear();
    throw py::type_error(
        fmt::format("{}: expected a one-dimensional array, got {}", what, py::repr(x).cast<std::string>()));
  }
  return std::vector<T>(a.data(), a.data() + a.size());
}

// ---------------------------------------------------------------------------------------------
// Rendering

#if REEBSHAPE_HAVE_RENDER
py::bytes render_entry(const MeshPtr& mesh, const std::string& view_text, py::object size,
                       py::object vertex_scalar, py::object face_labels, py::object title, bool edges,
                       bool flat, int isolines) {
  if (!mesh) throw py::type_error("render(): mesh must be a Mesh");
  const Mesh& m = mesh->mesh;
  RenderParams params;
  const std::optional<View> view = view_from_name(view_text);
  if (!view) throw InputError("view: expected front, side, top or iso, got '" + view_text + "'");
  params.view = *view;
  const auto wh = size.cast<std::vector<int>>();
  if (wh.size() != 2) throw InputError("size: expected (width, height)");
  params.width = wh[0];
  params.height = wh[1];
  params.draw_edges = edges;
  params.smooth_shading = !flat;
  params.isolines = isolines;

  std::string scalar_title = params.scalar_title;
  if (py::isinstance<FieldHandle>(vertex_scalar)) {
    const ComputedField& f = vertex_scalar.cast<const FieldHandle&>().run->result.field;
    params.vertex_scalar = f.field.values;
    scalar_title = f.field.name;
  } else if (const std::optional<std::string> path = as_path(vertex_scalar)) {
    params.vertex_scalar = read_vertex_scalar(*path, m.vertex_count());  // as `render --vertex-scalar`
    scalar_title = std::filesystem::path(*path).filename().string();
  } else if (!vertex_scalar.is_none()) {
    params.vertex_scalar = vector_argument<double>("vertex_scalar", vertex_scalar);
  }
  params.scalar_title = title.is_none() ? scalar_title : title.cast<std::string>();

  if (py::isinstance<SegmentationHandle>(face_labels)) {
    const auto& s = face_labels.cast<const SegmentationHandle&>();
    params.face_labels = requested_labels(*s.run->result.segmentation, s.level);
  } else if (const std::optional<std::string> path = as_path(face_labels)) {
    // A label file holds one label per source polygon (as `render --face-labels`).
    params.face_labels = triangle_labels(m, read_face_labels(*path, source_face_count(m)));
  } else if (!face_labels.is_none()) {
    std::vector<std::int32_t> labels = vector_argument<std::int32_t>("face_labels", face_labels);
    if (labels.size() != m.face_count() && labels.size() == source_face_count(m))
      labels = triangle_labels(m, labels);
    params.face_labels = std::move(labels);
  }
  std::vector<std::uint8_t> png;
  {
    py::gil_scoped_release release;
    png = encode_png(render_mesh(m, params));
  }
  return py::bytes(reinterpret_cast<const char*>(png.data()), png.size());
}
#endif

}  // namespace

PYBIND11_MODULE(_reebshape, m) {
  m.doc() = "reebshape's C++ library (the pipeline, its results as numpy views, the JSON formats, pictures).";

  static py::exception<Error> error_type(m, "Error", PyExc_RuntimeError);
  static py::exception<InputError> input_error_type(m, "InputError",
                                                    py::make_tuple(error_type, py::handle(PyExc_ValueError)));
  error_type.attr("__doc__") =
      "Any failure inside reebshape (a RuntimeError); the message is complete and meant for the user.";
  input_error_type.attr("__doc__") =
      "Bad input (a file, a parameter): a ValueError and a reebshape.Error, with the CLI's one-line message "
      "(\"FILE:LINE: what\", \"FILE: byte OFFSET: what\", \"FILE: what\").";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      PyErr_SetString(input_error_type.ptr(), e.what());
    } catch (const Error& e) {
      PyErr_SetString(error_type.ptr(), e.what());
    }
  });

  m.attr("INVALID") = kInvalid;
  m.attr("SKELETON_SIMPLIFY_PERSISTENCE") = kSkeletonSimplifyPersistence;
  m.attr("DEFAULT_FIELD") = std::string(field_kind_name(FieldSpec{}.kind));
  m.attr("FIELD_KINDS") = field_kind_names();
  m.attr("HAVE_RENDER") = static_cast<bool>(REEBSHAPE_HAVE_RENDER);
  m.attr("__version__") = REEBSHAPE_VERSION;

  // --- Mesh
  py::class_<PyMesh, MeshPtr>(m, "Mesh", R"doc(A triangle mesh: positions and triangles in the file's order.

Mesh(vertices, faces) builds one from an (n, 3) array of coordinates and an (m, 3) array of
vertex ids (any integer dtype; ids are checked). The arrays are copied once into the mesh's own
storage (float64 and uint32/int64 C-contiguous arrays directly; numpy converts others first).
read_mesh() reads one from a file. A Mesh does not change after construction.)doc")
      .def(py::init(&mesh_from_arrays), py::arg("vertices"), py::arg("faces"))
      .def_property_readonly(
          "vertices", [](py::object self) { return points_view(self.cast<PyMesh&>().mesh.positions, self); },
          "(n, 3) float64, read-only: a view of the mesh's positions (no copy; its base is the Mesh)")
      .def_property_readonly(
          "faces",
          [](py::object self) {
            const auto& t = self.cast<PyMesh&>().mesh.triangles;
            return view(
                reinterpret_cast<const std::uint32_t*>(t.data()), {static_cast<py::ssize_t>(t.size()), 3},
                {static_cast<py::ssize_t>(sizeof(Triangle)), static_cast<py::ssize_t>(sizeof(std::uint32_t))},
                self);
          },
          "(m, 3) uint32, read-only: a view of the triangles' vertex ids (no copy)")
      .def_property_readonly(
          "triangle_polygon",
          [](py::object self) -> py::object {
            const Mesh& mesh = self.cast<PyMesh&>().mesh;
            if (mesh.triangle_polygon.empty()) return py::none();
            return vector_view(mesh.triangle_polygon, self);
          },
          "per triangle, its polygon of the source file (uint32 view); None when every face was a triangle")
      .def_property_readonly(
          "vertex_count", [](const PyMesh& p) { return p.mesh.vertex_count(); }, "the number of vertices")
      .def_property_readonly(
          "face_count", [](const PyMesh& p) { return p.mesh.face_count(); }, "the number of triangles")
      .def_property_readonly(
          "source_face_count", [](const PyMesh& p) { return source_face_count(p.mesh); },
          "faces of the source file: polygons when it had polygons, else triangles")
      .def_property_readonly(
          "file",
          [](const PyMesh& p) -> py::object { return p.file.empty() ? py::none() : py::cast(p.file); },
          "the path it was read from (as given to read_mesh), or None")
      .def_property_readonly(
          "format", [](const PyMesh& p) { return p.format; },
          "the file's format (\"obj\", \"ply-binary-le\", ...), or None")
      .def_property_readonly(
          "gzip", [](const PyMesh& p) { return p.gzip; }, "whether the file was gzip-compressed")
      .def("__repr__", [](const PyMesh& p) {
        return fmt::format("<reebshape.Mesh {} vertices, {} faces{}>", p.mesh.vertex_count(),
                           p.mesh.face_count(), p.file.empty() ? "" : ", from " + p.file);
      });

  m.def(
      "read_mesh", &read_mesh_file, py::arg("path"),
      R"doc(Reads a mesh: .off (COFF, NOFF), .obj, .ply (ascii, binary), .stl (ascii, binary), each optionally .gz.

Polygons are fan-triangulated (Mesh.triangle_polygon maps triangles back). Raises InputError with the
CLI's message ("FILE:LINE: what" or "FILE: byte N: what") on malformed input.)doc");

  // --- records (lists of them are views into the run: no copy of the records)
  py::class_<ReebNode>(m, "GraphNode", "A node of the Reeb graph: a critical vertex.")
      .def_readonly("vertex", &ReebNode::vertex, "the critical vertex it stands for")
      .def_readonly("value", &ReebNode::value, "f at the vertex")
      .def_property_readonly(
          "type", [](const ReebNode& n) { return std::string(reeb_node_type_name(n.type)); },
          "minimum, maximum, join, split or saddle");
  py::class_<ReebArc>(m, "GraphArc", "An arc of the Reeb graph, from its lower node to its upper node.")
      .def_readonly("lower", &ReebArc::lower, "the lower node")
      .def_readonly("upper", &ReebArc::upper, "the upper node");
  py::class_<CriticalPoint>(m, "CriticalPoint", "A critical vertex of the PL field (Banchoff).")
      .def_readonly("vertex", &CriticalPoint::vertex, "the vertex")
      .def_property_readonly(
          "type", [](const CriticalPoint& c) { return std::string(critical_type_name(c.type)); },
          "minimum, maximum or saddle")
      .def_readonly("lower_components", &CriticalPoint::lower_components, "components of the lower link")
      .def_readonly("upper_components", &CriticalPoint::upper_components, "components of the upper link")
      .def_readonly("multiplicity", &CriticalPoint::multiplicity,
                    "the simple saddles it unfolds into (0 for extrema)")
      .def_readonly("boundary", &CriticalPoint::boundary, "on a boundary (or bare) edge")
      .def_readonly("non_manifold", &CriticalPoint::non_manifold, "its star is not a disk or half-disk");
  py::class_<SkeletonNode>(m, "SkeletonNode",
                           "A node of the enhanced skeleton (a Reeb node, placed in space).")
      .def_readonly("vertex", &SkeletonNode::vertex, "the critical vertex")
      .def_readonly("value", &SkeletonNode::value, "f at the vertex")
      .def_property_readonly(
          "type", [](const SkeletonNode& n) { return std::string(reeb_node_type_name(n.type)); },
          "minimum, maximum, join, split or saddle")
      .def_property_readonly(
          "position", [](const SkeletonNode& n) { return vec3_tuple(n.position); },
          "the mean centroid of the nearest contour of each incident arc (x, y, z)");
  py::class_<ContourSample>(m, "ContourSample", "A contour of an arc at level f.")
      .def_readonly("f", &ContourSample::f, "its level")
      .def_readonly("perimeter", &ContourSample::perimeter, "its length")
      .def_readonly("area", &ContourSample::area, "area of the fan from its centroid")
      .def_property_readonly(
          "centroid", [](const ContourSample& s) { return vec3_tuple(s.centroid); },
          "its length-weighted centre (x, y, z)")
      .def_readonly("closed", &ContourSample::closed,
                    "a cycle (False: a path ending on the boundary, or branching)")
      .def_readonly("branching", &ContourSample::branching, "whether it crosses a non-manifold edge")
      .def_property_readonly(
          "polyline",
          [](py::object self) { return points_view(self.cast<const ContourSample&>().polyline, self); },
          "(k, 3) view of its points in walking order")
      .def_property_readonly(
          "edges", [](py::object self) { return vector_view(self.cast<const ContourSample&>().edges, self); },
          "the mesh edge of each point (uint32 view)");
  py::class_<ContourMeasures>(m, "ContourMeasures", "The measures g of a contour (Tierny et al. 2008).")
      .def_readonly("perimeter", &ContourMeasures::perimeter, "P(c), the contour's length")
      .def_readonly("scaled_perimeter", &ContourMeasures::scaled_perimeter, "P(c) / sqrt(surface area)")
      .def_readonly("curvature", &ContourMeasures::curvature,
                    "the length-weighted mean curvature index along the contour (Tierny et al. 2008, eq. 2)")
      .def_readonly("enclosed_area", &ContourMeasures::enclosed_area, "area of the fan from the centroid")
      .def_readonly("swept_area", &ContourMeasures::swept_area, "area of the arc's faces below the contour");
  py::class_<SkeletonArc>(m, "SkeletonArc",
                          "An arc of the enhanced skeleton: its contours, their measures, its polyline.")
      .def_readonly("from_", &SkeletonArc::from, "the lower node")
      .def_readonly("to", &SkeletonArc::to, "the upper node")
      .def_readonly("samples", &SkeletonArc::samples, "ContourSample list, in increasing f")
      .def_readonly("measures", &SkeletonArc::measures, "ContourMeasures list, one per sample")
      .def_property_readonly(
          "polyline",
          [](py::object self) { return points_view(self.cast<const SkeletonArc&>().polyline, self); },
          "(k, 3) view: from's position, the contour centroids (smoothed), to's position");
  py::class_<Constriction>(m, "Constriction",
                           "A constriction: a negative minimum of the contour curvature along an arc.")
      .def_readonly("arc", &Constriction::arc, "the arc it lies on")
      .def_readonly("sample", &Constriction::sample, "its contour sample on the arc")
      .def_readonly("f", &Constriction::f, "its level")
      .def_readonly("g", &Constriction::g, "the (smoothed) measure at the minimum")
      .def_readonly("prominence", &Constriction::prominence,
                    "how far g rises around the minimum (ConstrictionParams)")
      .def_readonly("perimeter", &Constriction::perimeter, "the contour's length")
      .def_readonly("fine", &Constriction::fine,
                    "found at fine_curvature_radius only (none of the main scale is close)")
      .def_readonly("neck", &Constriction::neck,
                    "the girth rises on both sides (a narrowing, not a bend of even girth)")
      .def_property_readonly(
          "centroid", [](const Constriction& k) { return vec3_tuple(k.centroid); },
          "the contour's centre (x, y, z)")
      .def_property_readonly(
          "contour",
          [](py::object self) { return points_view(self.cast<const Constriction&>().contour, self); },
          "(k, 3) view of its contour on the surface")
      .def_readonly("closed", &Constriction::closed, "whether the contour is a cycle");
  py::class_<Junction>(m, "Junction",
                       "A limb junction: where a limb meets the body, its contour next to the saddle.")
      .def_readonly("arc", &Junction::arc, "the arc (the limb's) it lies on")
      .def_readonly("sample", &Junction::sample, "its contour sample on the arc")
      .def_readonly("node", &Junction::node, "the saddle where the limb joins")
      .def_readonly("f", &Junction::f, "its level")
      .def_readonly("perimeter", &Junction::perimeter, "the contour's length")
      .def_readonly("share", &Junction::share, "the limb's share of its saddle's branches' girth")
      .def_property_readonly(
          "centroid", [](const Junction& k) { return vec3_tuple(k.centroid); },
          "the contour's centre (x, y, z)")
      .def_property_readonly(
          "contour", [](py::object self) { return points_view(self.cast<const Junction&>().contour, self); },
          "(k, 3) view of its contour on the surface")
      .def_readonly("closed", &Junction::closed, "whether the contour is a cycle");
  py::class_<Joint>(m, "Joint",
                    "A joint of the deformation skeleton: a Reeb node, a constriction or a junction.")
      .def_property_readonly(
          "kind", [](const Joint& j) { return std::string(joint_kind_name(j.kind)); },
          "node, root (the node of highest f of its graph component), constriction or junction")
      .def_property_readonly(
          "position", [](const Joint& j) { return vec3_tuple(j.position); }, "(x, y, z)")
      .def_readonly("f", &Joint::f, "the node's value, or the contour's level")
      .def_property_readonly(
          "node", [](const Joint& j) { return id_or_none(j.node); }, "the node id, or None")
      .def_property_readonly(
          "constriction", [](const Joint& j) { return id_or_none(j.constriction); },
          "the constriction id, or None")
      .def_property_readonly(
          "junction", [](const Joint& j) { return id_or_none(j.junction); }, "the junction id, or None")
      .def_property_readonly(
          "arc", [](const Joint& j) { return id_or_none(j.arc); },
          "the arc a constriction or junction joint cuts, or None")
      .def_property_readonly(
          "contour", [](py::object self) { return points_view(self.cast<const Joint&>().contour, self); },
          "(k, 3) view of the contour of a constriction or junction joint ((0, 3) for a node)")
      .def_readonly("closed", &Joint::closed, "whether the contour is a cycle");
  py::class_<Bone>(m, "Bone", "A bone: the part of an arc between two consecutive joints.")
      .def_readonly("from_", &Bone::from, "the joint at lower f")
      .def_readonly("to", &Bone::to, "the joint at higher f")
      .def_readonly("arc", &Bone::arc, "the arc it lies on")
      .def_property_readonly(
          "polyline", [](py::object self) { return points_view(self.cast<const Bone&>().polyline, self); },
          "(k, 3) view of its points, from joint to joint");
  py::class_<Segment>(m, "Segment", "One segment of one level of the segmentation hierarchy.")
      .def_readonly("level", &Segment::level, "its level (0..3)")
      .def_readonly("parent", &Segment::parent, "the segment of the level above that holds it; -1 at level 0")
      .def_readonly("children", &Segment::children, "its segments at the next level")
      .def_readonly("faces", &Segment::faces, "its triangles")
      .def_readonly("area", &Segment::area, "its area")
      .def_readonly("component", &Segment::component, "the graph component (mesh piece) it lies in")
      .def_readonly("core", &Segment::core, "the core of its component (level >= 1)")
      .def_readonly("constrictions", &Segment::constrictions, "the constrictions on its boundary")
      .def_readonly("boundary_length", &Segment::boundary_length,
                    "the length of its boundary with other segments of its level");
  py::class_<SegmentationLevel>(m, "SegmentationLevel", "A level of the hierarchy.")
      .def_property_readonly(
          "labels",
          [](py::object self) { return vector_view(self.cast<const SegmentationLevel&>().face_label, self); },
          "per triangle, its segment's label at this level (int32 view)")
      .def_readonly("segments", &SegmentationLevel::segments,
                    "the ids in Segmentation.segments of its segments");
  py::class_<JunctionCut>(m, "JunctionCut", "A cut where a limb meets a body without narrowing.")
      .def_readonly("arc", &JunctionCut::arc, "the arc cut")
      .def_readonly("sample", &JunctionCut::sample, "the contour sample where it is cut")
      .def_readonly("f", &JunctionCut::f, "its level")
      .def_readonly("perimeter", &JunctionCut::perimeter, "the contour's length")
      .def_property_readonly(
          "contour",
          [](py::object self) { return points_view(self.cast<const JunctionCut&>().contour, self); },
          "(k, 3) view of the contour")
      .def_readonly("closed", &JunctionCut::closed, "whether the contour is a cycle");

  // --- results
  py::class_<FieldHandle>(m, "Field", "A Morse function f on a mesh (compute_field()).")
      .def_property_readonly(
          "values",
          [](py::object self) {
            return vector_view(self.cast<const FieldHandle&>().run->result.field.field.values, self);
          },
          "(n,) float64 view, one value per vertex (+inf on components without a source)")
      .def_property_readonly(
          "name", [](const FieldHandle& f) { return f.run->result.field.field.name; },
          "the field's name: its kind, or the file name of given values")
      .def_property_readonly(
          "kind", [](const FieldHandle& f) { return std::string(field_kind_name(f.run->params.field.kind)); },
          "height, geodesic, ..., or given")
      .def_property_readonly(
          "parameters",
          [](const FieldHandle& f) { return to_python(field_parameters_json(f.run->params.field)); },
          "the parameters that apply to its kind, as in the JSON documents")
      .def_property_readonly(
          "feature_points",
          [](py::object self) {
            return vector_view(self.cast<const FieldHandle&>().run->result.field.feature_vertices, self);
          },
          "features: the feature points' vertex ids, sorted by component then id (uint32 view; empty "
          "otherwise)")
      .def_property_readonly(
          "feature_components",
          [](py::object self) {
            return vector_view(self.cast<const FieldHandle&>().run->result.field.feature_component, self);
          },
          "features: the mesh component of each feature point (uint32 view)")
      .def_property_readonly(
          "mesh", [](const FieldHandle& f) { return f.run->mesh; }, "the Mesh it was computed on")
      .def_property_readonly(
          "seconds", [](const FieldHandle& f) { return seconds_dict(*f.run); },
          "the run's timings per step (dict)")
      .def("__len__", [](const FieldHandle& f) { return f.run->result.field.field.values.size(); })
      .def("__repr__", [](const FieldHandle& f) {
        return fmt::format("<reebshape.Field {} on {} vertices>", f.run->result.field.field.name,
                           f.run->mesh->mesh.vertex_count());
      });

  const auto graph_of = [](const GraphHandle& g) -> const ReebGraph& { return g.run->result.final_graph(); };
  py::class_<GraphHandle>(m, "Graph", "The Reeb graph of f (reeb_graph()), simplified when asked; augmented.")
      .def_property_readonly(
          "nodes",
          [graph_of](const GraphHandle& g) -> const std::vector<ReebNode>& { return graph_of(g).nodes; },
          "GraphNode list (vertex, value, type)")
      .def_property_readonly(
          "arcs",
          [graph_of](const GraphHandle& g) -> const std::vector<ReebArc>& { return graph_of(g).arcs; },
          "GraphArc list (lower, upper)")
      .def_property_readonly(
          "loops", [graph_of](const GraphHandle& g) { return graph_of(g).loop_count(); },
          "arcs - nodes + components (the genus of a closed orientable surface)")
      .def_property_readonly(
          "components", [graph_of](const GraphHandle& g) { return graph_of(g).component_count; },
          "graph components (each mesh component gives its own)")
      .def_property_readonly(
          "vertex_arc",
          [graph_of](py::object self) {
            return vector_view(graph_of(self.cast<const GraphHandle&>()).vertex_arc, self);
          },
          "per vertex, its arc (uint32 view; INVALID for a node's vertex)")
      .def_property_readonly(
          "vertex_node",
          [graph_of](py::object self) {
            return vector_view(graph_of(self.cast<const GraphHandle&>()).vertex_node, self);
          },
          "per vertex, its node (uint32 view; INVALID for a regular vertex)")
      .def_property_readonly(
          "face_arc",
          [graph_of](py::object self) {
            return vector_view(graph_of(self.cast<const GraphHandle&>()).face_arc, self);
          },
          "per triangle, its arc (uint32 view; INVALID for a face with a repeated vertex)")
      .def_property_readonly(
          "node_component",
          [graph_of](py::object self) {
            return vector_view(graph_of(self.cast<const GraphHandle&>()).node_component, self);
          },
          "per node, its graph component (uint32 view)")
      .def_property_readonly(
          "arc_area",
          [graph_of](py::object self) {
            return vector_view(graph_of(self.cast<const GraphHandle&>()).arc_area, self);
          },
          "per arc, the area of its faces (float64 view)")
      .def(
          "arc_vertices",
          [graph_of](py::object self, std::size_t arc) {
            const Csr& c = graph_of(self.cast<const GraphHandle&>()).arc_vertices;
            if (arc >= c.rows())
              throw py::index_error(fmt::format("arc {} out of range ({} arcs)", arc, c.rows()));
            const std::span<const std::uint32_t> row = c.row(arc);
            return view(row.data(), {static_cast<py::ssize_t>(row.size())}, {sizeof(std::uint32_t)}, self);
          },
          py::arg("arc"), "the arc's vertices in increasing f (uint32 view)")
      .def_property_readonly(
          "critical_points",
          [](const GraphHandle& g) -> const std::vector<CriticalPoint>& {
            return g.run->result.critical_points;
          },
          "CriticalPoint list of the PL field, in increasing f")
      .def_property_readonly(
          "simplified", [](const GraphHandle& g) { return g.run->result.simplified.has_value(); },
          "whether the graph was simplified (simplify or min_area above 0)")
      .def_property_readonly(
          "simplification",
          [](const GraphHandle& g) {
            return to_python(simplification_json(g.run->params.simplify, g.run->result));
          },
          "what the simplification removed (as in the JSON), or None")
      .def_property_readonly(
          "field", [](const GraphHandle& g) { return FieldHandle{g.run}; },
          "the Field it is the graph of (the same run)")
      .def_property_readonly(
          "mesh", [](const GraphHandle& g) { return g.run->mesh; }, "the Mesh")
      .def_property_readonly(
          "seconds", [](const GraphHandle& g) { return seconds_dict(*g.run); },
          "the run's timings per step (dict)")
      .def(
          "to_json",
          [](const GraphHandle& g) {
            return document_text([&] {
              return reeb_graph_document(g.run->mesh->mesh, g.run->source(), g.run->params, g.run->result);
            });
          },
          "the reebshape.reebgraph/1 document, as `reebshape reeb -o` writes it")
      .def("__repr__", [graph_of](const GraphHandle& g) {
        const ReebGraph& r = graph_of(g);
        return fmt::format("<reebshape.Graph {} nodes, {} arcs, {} loops>", r.nodes.size(), r.arcs.size(),
                           r.loop_count());
      });

  const auto skeleton_of = [](const SkeletonHandle& s) -> const EnhancedSkeleton& {
    return *s.run->result.skeleton;
  };
  py::class_<SkeletonHandle>(m, "Skeleton", "The enhanced topological skeleton E(f, g) (skeleton()).")
      .def_property_readonly(
          "nodes",
          [skeleton_of](const SkeletonHandle& s) -> const std::vector<SkeletonNode>& {
            return skeleton_of(s).nodes;
          },
          "SkeletonNode list (the graph's nodes, same ids)")
      .def_property_readonly(
          "arcs",
          [skeleton_of](const SkeletonHandle& s) -> const std::vector<SkeletonArc>& {
            return skeleton_of(s).arcs;
          },
          "SkeletonArc list (the graph's arcs, same ids)")
      .def_property_readonly(
          "constrictions",
          [skeleton_of](const SkeletonHandle& s) -> const std::vector<Constriction>& {
            return skeleton_of(s).constrictions;
          },
          "Constriction list")
      .def_property_readonly(
          "junctions",
          [skeleton_of](const SkeletonHandle& s) -> const std::vector<Junction>& {
            return skeleton_of(s).junctions;
          },
          "Junction list: where limbs meet the body")
      .def_property_readonly(
          "joints",
          [skeleton_of](const SkeletonHandle& s) -> const std::vector<Joint>& {
            return skeleton_of(s).joints;
          },
          "Joint list: the nodes first (joint i = node i), then the constrictions and junctions, arc by "
          "arc in increasing f")
      .def_property_readonly(
          "bones",
          [skeleton_of](const SkeletonHandle& s) -> const std::vector<Bone>& { return skeleton_of(s).bones; },
          "Bone list: arcs cut at the joints")
      .def_property_readonly(
          "measure",
          [](const SkeletonHandle& s) {
            return std::string(measure_kind_name(s.run->params.skeleton.constriction_measure));
          },
          "the g of the constrictions (curvature, perimeter, area)")
      .def_property_readonly(
          "graph", [](const SkeletonHandle& s) { return GraphHandle{s.run}; }, "the Reeb graph it stands on")
      .def_property_readonly(
          "field", [](const SkeletonHandle& s) { return FieldHandle{s.run}; }, "the Field of the run")
      .def_property_readonly(
          "mesh", [](const SkeletonHandle& s) { return s.run->mesh; }, "the Mesh")
      .def_property_readonly(
          "seconds", [](const SkeletonHandle& s) { return seconds_dict(*s.run); },
          "the run's timings per step (dict)")
      .def(
          "to_json",
          [](const SkeletonHandle& s) {
            return document_text([&] {
              return skeleton_document(s.run->mesh->mesh, s.run->source(), s.run->params, s.run->result);
            });
          },
          "the reebshape.skeleton/1 document, as `reebshape skeleton -o` writes it")
      .def("__repr__", [skeleton_of](const SkeletonHandle& s) {
        const EnhancedSkeleton& k = skeleton_of(s);
        return fmt::format(
            "<reebshape.Skeleton {} nodes, {} arcs, {} constrictions, {} junctions, {} joints, {} bones>",
            k.nodes.size(), k.arcs.size(), k.constrictions.size(), k.junctions.size(), k.joints.size(),
            k.bones.size());
      });

  const auto segmentation_of = [](const SegmentationHandle& s) -> const Segmentation& {
    return *s.run->result.segmentation;
  };
  py::class_<SegmentationHandle>(m, "Segmentation", "The hierarchical segmentation (segment()).")
      .def_property_readonly(
          "labels",
          [segmentation_of](py::object self) {
            const auto& s = self.cast<const SegmentationHandle&>();
            return vector_view(requested_labels(segmentation_of(s), s.level), self);
          },
          "per triangle, its segment at `level` (or the K segments asked by `segments`): int32 view")
      .def(
          "polygon_labels",
          [segmentation_of](const SegmentationHandle& s) {
            std::vector<std::int32_t> labels;
            {
              py::gil_scoped_release release;
              labels = polygon_labels(s.run->mesh->mesh, requested_labels(segmentation_of(s), s.level));
            }
            return owning_array(std::move(labels));
          },
          "per source polygon, its label (the label files' convention, as `reebshape segment -o`): a new "
          "int32 array")
      .def_readonly("level", &SegmentationHandle::level, "the level `labels` gives")
      .def_property_readonly(
          "segment_count",
          [segmentation_of](const SegmentationHandle& s) {
            return segment_count(requested_labels(segmentation_of(s), s.level));
          },
          "the number of segments of `labels`")
      .def_property_readonly(
          "levels",
          [segmentation_of](const SegmentationHandle& s) -> const std::vector<SegmentationLevel>& {
            return segmentation_of(s).levels;
          },
          "SegmentationLevel list: 0 components, 1 core and limbs, 2 parts between topological "
          "transitions, 3 parts between constrictions and creases")
      .def_property_readonly(
          "segments",
          [segmentation_of](const SegmentationHandle& s) -> const std::vector<Segment>& {
            return segmentation_of(s).segments;
          },
          "Segment list, all levels, level by level")
      .def_property_readonly(
          "raw_labels",
          [segmentation_of](py::object self) {
            return vector_view(segmentation_of(self.cast<const SegmentationHandle&>()).raw_label, self);
          },
          "per triangle, its raw piece before any merging (int32 view)")
      .def_property_readonly(
          "raw_pieces",
          [segmentation_of](const SegmentationHandle& s) { return segmentation_of(s).raw_pieces; },
          "pieces before any merging")
      .def_property_readonly(
          "junctions",
          [segmentation_of](const SegmentationHandle& s) -> const std::vector<JunctionCut>& {
            return segmentation_of(s).junctions;
          },
          "JunctionCut list: where limbs meet a body without narrowing")
      .def_property_readonly(
          "crease_patches",
          [segmentation_of](const SegmentationHandle& s) { return segmentation_of(s).crease_patches; },
          "patches the concave creases cut the surface into")
      .def_property_readonly(
          "notes", [segmentation_of](const SegmentationHandle& s) { return segmentation_of(s).notes; },
          "remarks of the method (e.g. why there is one segment)")
      .def_property_readonly(
          "skeleton", [](const SegmentationHandle& s) { return SkeletonHandle{s.run}; },
          "the Skeleton it was cut from (the same run)")
      .def_property_readonly(
          "graph", [](const SegmentationHandle& s) { return GraphHandle{s.run}; },
          "the Reeb graph of the run")
      .def_property_readonly(
          "field", [](const SegmentationHandle& s) { return FieldHandle{s.run}; }, "the Field of the run")
      .def_property_readonly(
          "mesh", [](const SegmentationHandle& s) { return s.run->mesh; }, "the Mesh")
      .def_property_readonly(
          "seconds", [](const SegmentationHandle& s) { return seconds_dict(*s.run); },
          "the run's timings per step (dict)")
      .def(
          "to_json",
          [](const SegmentationHandle& s) {
            return document_text([&] {
              return segmentation_document(s.run->mesh->mesh, s.run->source(), s.run->params, s.run->result);
            });
          },
          "the reebshape.segmentation/1 document, as `reebshape segment --hierarchy` writes it")
      .def("__repr__", [segmentation_of](const SegmentationHandle& s) {
        return fmt::format("<reebshape.Segmentation level {}: {} segments>", s.level,
                           segment_count(requested_labels(segmentation_of(s), s.level)));
      });

  // --- entry points (the package's compute_field, reeb_graph, skeleton and segment call run)
  m.def("run", &run_entry, py::arg("mesh"), py::arg("field"), py::arg("stage"), py::arg("options"),
        py::arg("level") = py::none(),
        "Runs the pipeline up to `stage` (field, graph, skeleton, segmentation) with the options "
        "(names as options(stage) lists them); returns a Field, Graph, Skeleton or Segmentation.");
  m.def("options", &stage_options, py::arg("stage"),
        "[(name, group, default, help)] of a stage's options; the defaults are the library's.");

#if REEBSHAPE_HAVE_RENDER
  const RenderParams render_defaults;
  m.def("render", &render_entry, py::arg("mesh"),
        py::arg("view") = std::string(view_name(render_defaults.view)),
        py::arg("size") = py::make_tuple(render_defaults.width, render_defaults.height),
        py::arg("vertex_scalar") = py::none(), py::arg("face_labels") = py::none(),
        py::arg("title") = py::none(), py::arg("edges") = render_defaults.draw_edges,
        py::arg("flat") = !render_defaults.smooth_shading, py::arg("isolines") = render_defaults.isolines,
        R"doc(An offscreen picture of the mesh (Embree ray casting), as PNG bytes; as `reebshape render`.

view: front, side, top or iso (the camera is fitted to the bounding box).
size: (width, height) in pixels, 16..8192.
vertex_scalar: colour by one value per vertex: a Field (titled by its name), an array, or a file
  of one value per line (as --vertex-scalar).
face_labels: colour by one label per face: a Segmentation, an array per triangle or per source
  polygon, or a .seg file (one label per source polygon, as --face-labels).
title: the legend's title of the scalar. edges: draw the triangle edges. flat: one normal per
face. isolines: draw this many level lines of the scalar.)doc");
#endif

  m.def(
      "polygon_labels",
      [](const MeshPtr& mesh, py::handle labels) {
        std::vector<std::int32_t> l = vector_argument<std::int32_t>("labels", labels);
        {
          py::gil_scoped_release release;
          l = polygon_labels(mesh->mesh, l);
        }
        return owning_array(std::move(l));
      },
      py::arg("mesh"), py::arg("labels"),
      "Per source polygon, the label holding most of its triangles' area (identity on a triangle mesh).");
  m.def(
      "triangle_labels",
      [](const MeshPtr& mesh, py::handle labels) {
        return owning_array(triangle_labels(mesh->mesh, vector_argument<std::int32_t>("labels", labels)));
      },
      py::arg("mesh"), py::arg("labels"),
      "Per triangle, its source polygon's label (the inverse on label files).");

  void bind_retrieval(py::module_&); bind_retrieval(m);  // retrieval.cpp: signatures, the shape library
}
