// reebshape._reebshape, retrieval by parts: Reeb chart signatures (retrieval/signature.hpp), their
// matching (matching.hpp) and the shape library (index/): the calls of `reebshape index add|query|
// matrix|list|remove|info`, with the same defaults (read from SignatureParams, MatchParams,
// RankParams, AddParams) and the same messages. bind_retrieval() is called by module.cpp.
//
// Arrays: a Signature's per-chart numbers and D2 histogram, a Match's or QueryHit's chart pairs
// are read-only numpy views of the C++ vectors (strided over the records, no copy) whose base is
// the Python object; Signature.distortion (one vector per chart), the face charts and the distance
// matrix are new arrays. Meshes: a path is read here; an rs.Mesh is copied once (its arrays) into
// a mesh of this file, since the module's Mesh type is private to module.cpp.
//
// The GIL is released while the library works (reading, signatures, adds, queries, matrices); a
// Library serializes its calls (a mutex: one SQLite connection is used by one thread at a time).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <tbb/global_control.h>

#include "reebshape/common/error.hpp"
#include "reebshape/index/add_shapes.hpp"
#include "reebshape/index/library_query.hpp"
#include "reebshape/index/shape_library.hpp"
#include "reebshape/index/signature_blob.hpp"
#include "reebshape/io/read_mesh.hpp"
#include "reebshape/retrieval/matching.hpp"
#include "reebshape/retrieval/ranking.hpp"
#include "reebshape/retrieval/signature.hpp"
#include "numpy_views.hpp"

namespace py = pybind11;

namespace {

using namespace reebshape;
using namespace reebshape::python;

using SignaturePtr = std::shared_ptr<ShapeSignature>;

// ---------------------------------------------------------------------------------------------
// numpy views (numpy_views.hpp has those module.cpp shares)

/// A (n,) view of one member of each record of `v` (strided over the records).
template <class T, class S>
py::array member_view(const std::vector<S>& v, T S::*member, py::handle base) {
  const T* first = v.empty() ? nullptr : &(v.front().*member);
  return view(first, {static_cast<py::ssize_t>(v.size())}, {static_cast<py::ssize_t>(sizeof(S))}, base);
}

/// (k, 2) uint32 view of the pairs' (query_chart, target_chart) and (k,) float64 of their distance.
py::array pairs_view(const std::vector<ChartPair>& pairs, py::handle base) {
  const ChartPair* first = pairs.empty() ? nullptr : pairs.data();
  const auto column =
      static_cast<py::ssize_t>(offsetof(ChartPair, target_chart) - offsetof(ChartPair, query_chart));
  return view(first ? &first->query_chart : static_cast<const std::uint32_t*>(nullptr),
              {static_cast<py::ssize_t>(pairs.size()), 2},
              {static_cast<py::ssize_t>(sizeof(ChartPair)), column}, base);
}
py::array pair_distances_view(const std::vector<ChartPair>& pairs, py::handle base) {
  return member_view(pairs, &ChartPair::distance, base);
}

std::string repr_text(py::handle x) {
  return py::repr(x).cast<std::string>();
}

// ---------------------------------------------------------------------------------------------
// Meshes

/// rs.Mesh (set by bind_retrieval; the module's attribute keeps it alive).
PyObject* mesh_class = nullptr;

struct MeshArgument {
  Mesh mesh;
  std::string file;  ///< "" for a mesh built from arrays
};

/// A path (read here) or an rs.Mesh (its arrays copied).
MeshArgument mesh_argument(py::handle x, const char* function) {
  MeshArgument out;
  if (const std::optional<std::string> path = as_path(x)) {
    py::gil_scoped_release release;
    out.mesh = read_mesh(*path).mesh;
    out.file = *path;
    return out;
  }
  if (!mesh_class || !py::isinstance(x, py::handle(mesh_class)))
    throw py::type_error(fmt::format("{}(): mesh must be a Mesh or a path, got {}", function, repr_text(x)));
  using Doubles = py::array_t<double, py::array::c_style | py::array::forcecast>;
  using Ids = py::array_t<std::uint32_t, py::array::c_style | py::array::forcecast>;
  const Doubles vertices = x.attr("vertices").cast<Doubles>();  // views: no conversion, no copy
  const Ids faces = x.attr("faces").cast<Ids>();
  const py::object polygons = x.attr("triangle_polygon");
  const Ids triangle_polygon = polygons.is_none() ? Ids(0) : polygons.cast<Ids>();
  const py::object file = x.attr("file");
  out.file = file.is_none() ? "" : file.cast<std::string>();
  out.mesh.polygon_count = x.attr("source_face_count").cast<std::uint32_t>();
  const std::size_t n = static_cast<std::size_t>(vertices.shape(0)),
                    m = static_cast<std::size_t>(faces.shape(0));
  py::gil_scoped_release release;
  out.mesh.positions.resize(n);
  out.mesh.triangles.resize(m);
  if (n) std::memcpy(static_cast<void*>(out.mesh.positions.data()), vertices.data(), n * sizeof(Vec3));
  if (m) std::memcpy(static_cast<void*>(out.mesh.triangles.data()), faces.data(), m * sizeof(Triangle));
  out.mesh.triangle_polygon.assign(triangle_polygon.data(),
                                   triangle_polygon.data() + triangle_polygon.size());
  return out;
}

/// As `index add` and `index query` name the file in a signature's message.
[[noreturn]] void rethrow_naming(const InputError& e, const std::string& file) {
  const std::string what = e.what();
  if (file.empty() || what.starts_with(file)) throw;
  throw InputError(fmt::format("{}: {}", file, what));
}

// ---------------------------------------------------------------------------------------------
// Parameters

constexpr MatchMethod kMatchMethods[] = {MatchMethod::reeb_pattern, MatchMethod::hungarian, MatchMethod::hba,
                                         MatchMethod::d2};
constexpr UnfoldingMethod kUnfoldingMethods[] = {UnfoldingMethod::tutte, UnfoldingMethod::mean_value,
                                                 UnfoldingMethod::harmonic};

/// The library's names of the enumerators.
template <class E, std::size_t N>
std::vector<std::string> names(const E (&values)[N], std::string_view (*name)(E)) {
  std::vector<std::string> out;
  for (const E v : values) out.emplace_back(name(v));
  return out;
}

/// "a, b or c"
std::string alternatives(const std::vector<std::string>& words) {
  std::string s;
  for (std::size_t i = 0; i < words.size(); ++i)
    s += (i == 0 ? "" : i + 1 == words.size() ? " or " : ", ") + words[i];
  return s;
}

SignatureParams signature_params(const std::string& unfold, std::uint32_t bins, std::uint32_t d2_bins,
                                 std::uint32_t d2_points, std::uint64_t d2_seed) {
  SignatureParams p;
  const std::optional<UnfoldingMethod> method = parse_unfolding_method(unfold);
  if (!method)
    throw InputError(fmt::format("unfold: expected {}, got '{}'",
                                 alternatives(names(kUnfoldingMethods, unfolding_method_name)), unfold));
  p.unfold.method = *method;
  if (bins == 0) throw InputError("bins: expected a positive integer, got 0");
  if (d2_bins == 0) throw InputError("d2_bins: expected a positive integer, got 0");
  if (d2_points < 2) throw InputError(fmt::format("d2_points: expected at least 2, got {}", d2_points));
  p.distortion_bins = bins;
  p.d2_bins = d2_bins;
  p.d2_points = d2_points;
  p.d2_seed = d2_seed;
  return p;
}

/// The matching options as `index query` and `index matrix` check them (CLI11's checks).
MatchParams match_params(const std::string& method, bool partial, double signature_scale,
                         double attribute_weight, double global_weight) {
  MatchParams p;
  const std::optional<MatchMethod> m = parse_match_method(method);
  if (!m)
    throw InputError(fmt::format("method: expected {}, got '{}'",
                                 alternatives(names(kMatchMethods, match_method_name)), method));
  p.method = *m;
  p.partial = partial;
  if (!(signature_scale > 0))
    throw InputError(fmt::format("signature_scale: expected a positive number, got {}", signature_scale));
  if (!(attribute_weight >= 0 && attribute_weight <= 1))
    throw InputError(fmt::format("attribute_weight: expected a number in 0..1, got {}", attribute_weight));
  if (!(global_weight >= 0 && global_weight <= 1))
    throw InputError(fmt::format("global_weight: expected a number in 0..1, got {}", global_weight));
  p.signature_scale = signature_scale;
  p.attribute_weight = attribute_weight;
  p.global_weight = global_weight;
  return p;
}

/// The matching keywords, with the library's defaults (MatchParams{}).
struct MatchArgs {
  py::arg_v method, partial, signature_scale, attribute_weight, global_weight;
};
MatchArgs match_args() {
  const MatchParams d;
  return {py::arg("method") = std::string(match_method_name(d.method)), py::arg("partial") = d.partial,
          py::arg("signature_scale") = d.signature_scale, py::arg("attribute_weight") = d.attribute_weight,
          py::arg("global_weight") = d.global_weight};
}

constexpr const char* kMatchDoc = R"doc(
method: reeb-pattern (the charts matched along the graph's structure), hungarian (one optimal
  assignment), hba (reeb-pattern on the area and Morse-interval attributes), d2 (the global D2
  distributions alone, no chart pairs).
partial: the query may be a part of the target (unmatched target charts cost nothing; not symmetric).
signature_scale, attribute_weight, global_weight: the chart cost's weights (MatchParams; as the
  CLI's --signature-scale, --attribute-weight, --global-weight).)doc";

// ---------------------------------------------------------------------------------------------
// Signatures

py::bytes signature_bytes(const ShapeSignature& s) {
  std::vector<std::uint8_t> b;
  {
    py::gil_scoped_release release;
    b = encode_signature(s);
  }
  return py::bytes(reinterpret_cast<const char*>(b.data()), b.size());
}

SignaturePtr signature_from_bytes(const py::bytes& data) {
  std::string_view text = data;
  std::span<const std::uint8_t> bytes(reinterpret_cast<const std::uint8_t*>(text.data()), text.size());
  auto out = std::make_shared<ShapeSignature>();
  py::gil_scoped_release release;
  *out = decode_signature(bytes);
  return out;
}

/// Per chart its distortion profile, as a (charts, bins) float32 array (shorter rows NaN-padded).
py::array distortion_array(const ShapeSignature& s) {
  std::size_t bins = 0;
  for (const ChartSignature& c : s.charts) bins = std::max(bins, c.distortion.size());
  std::vector<float> values(s.charts.size() * bins, std::numeric_limits<float>::quiet_NaN());
  for (std::size_t i = 0; i < s.charts.size(); ++i)
    std::copy(s.charts[i].distortion.begin(), s.charts[i].distortion.end(), values.begin() + i * bins);
  return owning_array(std::move(values),
                      {static_cast<py::ssize_t>(s.charts.size()), static_cast<py::ssize_t>(bins)});
}

std::string signature_repr(const ShapeSignature& s) {
  std::size_t kinds[3] = {0, 0, 0};
  for (const ChartSignature& c : s.charts) ++kinds[static_cast<int>(c.kind)];
  return fmt::format(
      "<reebshape.Signature {} charts ({} disks, {} annuli, {} other), {} nodes, {} loops, {} faces>",
      s.charts.size(), kinds[0], kinds[1], kinds[2], s.node_count, s.genus_loops, s.faces);
}

ShapeCharts charts_of(py::handle mesh_like, const SignatureParams& params, const char* function) {
  MeshArgument mesh = mesh_argument(mesh_like, function);
  py::gil_scoped_release release;
  try {
    return compute_shape_charts(mesh.mesh, params);
  } catch (const InputError& e) {
    rethrow_naming(e, mesh.file);
  }
}

// ---------------------------------------------------------------------------------------------
// The library

struct PyLibrary {
  std::string path;  ///< as given (the library's messages use it)
  OpenMode mode = OpenMode::read_only;
  std::optional<ShapeLibrary> library;
  std::mutex mutex;
};
using LibraryPtr = std::shared_ptr<PyLibrary>;

std::string_view mode_name(OpenMode mode) {
  switch (mode) {
    case OpenMode::read_only:
      return "r";
    case OpenMode::read_write:
      return "rw";
    case OpenMode::create:
      return "create";
  }
  return "";
}

/// Runs `work(library)` without the GIL, one call at a time. `work` must not touch Python objects.
template <class Work>
auto with_library(PyLibrary& l, Work work) {
  py::gil_scoped_release release;
  const std::lock_guard lock(l.mutex);
  if (!l.library) throw py::value_error(fmt::format("{}: the library is closed", l.path));
  return work(*l.library);
}

LibraryPtr open_entry(py::handle path_like, const std::string& mode_text) {
  const std::optional<std::string> path = as_path(path_like);
  if (!path)
    throw py::type_error("Library: expected a path (str or os.PathLike), got " + repr_text(path_like));
  auto l = std::make_shared<PyLibrary>();
  l->path = *path;
  if (mode_text == "r")
    l->mode = OpenMode::read_only;
  else if (mode_text == "rw")
    l->mode = OpenMode::read_write;
  else if (mode_text == "create")
    l->mode = OpenMode::create;
  else
    throw InputError(fmt::format("mode: expected 'r', 'rw' or 'create', got '{}'", mode_text));
  py::gil_scoped_release release;
  l->library.emplace(open_library(l->path, l->mode));
  return l;
}

/// The paths of `paths`: one path, or an iterable of them.
std::vector<std::string> path_list(py::handle paths, const char* what) {
  std::vector<std::string> out;
  if (const std::optional<std::string> one = as_path(paths)) return {*one};
  if (!py::isinstance<py::iterable>(paths))
    throw py::type_error(
        fmt::format("{}: expected a path or a list of paths, got {}", what, repr_text(paths)));
  for (py::handle p : py::reinterpret_borrow<py::iterable>(paths)) {
    const std::optional<std::string> path = as_path(p);
    if (!path) throw py::type_error(fmt::format("{}: expected paths, got {}", what, repr_text(p)));
    out.push_back(*path);
  }
  return out;
}

py::list add_entry(PyLibrary& l, py::handle paths, py::handle classes, int jobs, std::size_t batch) {
  const std::vector<std::string> files = path_list(paths, "paths");
  std::vector<MeshToAdd> meshes;
  const bool one_class = py::isinstance<py::str>(classes);
  const bool per_id = !classes.is_none() && !one_class;
  if (per_id && !py::isinstance<py::dict>(classes) && !py::hasattr(classes, "get"))
    throw py::type_error("classes: expected None, a class name or a dict of id -> class, got " +
                         repr_text(classes));
  for (const std::string& f : files) {
    MeshToAdd add{f, std::nullopt};
    if (one_class) add.cls = classes.cast<std::string>();
    if (per_id) {
      // As --classes: keyed by the file's stem (its id); a file without one keeps its class.
      const py::object cls = classes.attr("get")(mesh_stem(f));
      if (cls.is_none())
        py::module_::import("warnings").attr("warn")(fmt::format("{}: no class in classes", f));
      else
        add.cls = cls.cast<std::string>();
    }
    meshes.push_back(std::move(add));
  }
  if (jobs < 0) throw InputError(fmt::format("jobs: expected a non-negative integer, got {}", jobs));
  if (batch == 0) throw InputError("batch: expected a positive integer, got 0");
  AddParams params;
  params.jobs = jobs;
  params.batch = batch;
  AddSummary summary = with_library(l, [&](ShapeLibrary& library) {
    // jobs above the cores: allowed, as the CLI allows it.
    std::optional<tbb::global_control> allow;
    if (jobs > 0 && static_cast<std::size_t>(jobs) >
                        tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism))
      allow.emplace(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(jobs));
    return add_meshes(library, meshes, params);
  });
  py::list out;
  for (AddOutcome& o : summary.outcomes) out.append(py::cast(std::move(o)));
  return out;
}

/// `query` as `index query` reads it: a mesh file when there is one by that name, else a shape of
/// the library; or a Signature, or a Mesh (its signature computed with the library's defaults).
py::list query_entry(PyLibrary& l, py::handle query, std::size_t top, std::size_t prefilter,
                     const std::string& method, bool partial, double signature_scale, double attribute_weight,
                     double global_weight) {
  RankParams params;
  params.top = top;
  params.prefilter = prefilter;
  params.match = match_params(method, partial, signature_scale, attribute_weight, global_weight);

  std::optional<LibraryQuery> given;
  std::optional<MeshArgument> mesh;
  const std::optional<std::string> text = as_path(query);
  if (py::isinstance<ShapeSignature>(query)) {
    given.emplace();
    given->signature = query.cast<const ShapeSignature&>();
  } else if (!text) {
    mesh.emplace(mesh_argument(query, "Library.query"));
  }
  QueryResult r = with_library(l, [&](ShapeLibrary& library) {
    LibraryQuery q;
    if (given) {
      q = std::move(*given);
    } else if (mesh) {
      const SignatureParams defaults;
      require_same_params(library, defaults);
      q.path = mesh->file;
      q.id = mesh->file.empty() ? "" : mesh_stem(mesh->file);
      try {
        q.signature = compute_shape_signature(mesh->mesh, defaults);
      } catch (const InputError& e) {
        rethrow_naming(e, mesh->file);
      }
    } else if (is_mesh_path(*text) && std::filesystem::exists(*text)) {
      q = query_from_mesh(library, *text);
    } else if (library.find(*text)) {
      q = query_from_library(library, *text);
    } else if (is_mesh_path(*text)) {
      throw InputError(fmt::format("{}: no such file", *text));
    } else {
      throw InputError(fmt::format("{}: no shape {} (and no mesh file of that name)", l.path, *text));
    }
    return query_library(library, std::move(q), params);
  });
  py::list out;
  for (QueryHit& h : r.hits) out.append(py::cast(std::move(h)));
  return out;
}

py::tuple matrix_entry(PyLibrary& l, const std::string& method, bool partial, double signature_scale,
                       double attribute_weight, double global_weight) {
  const MatchParams params = match_params(method, partial, signature_scale, attribute_weight, global_weight);
  DistanceMatrix m = with_library(l, [&](ShapeLibrary& library) {
    const std::vector<ShapeEntry> entries = library.load_signatures();
    if (entries.empty()) throw InputError(fmt::format("{}: no shapes", l.path));
    return distance_matrix(entries, params);
  });
  const auto n = static_cast<py::ssize_t>(m.size());
  py::list ids;
  for (const std::string& id : m.ids) ids.append(id);
  return py::make_tuple(ids, owning_array(std::move(m.values), {n, n}));
}

py::list remove_entry(PyLibrary& l, py::handle ids_like) {
  std::vector<std::string> ids;
  if (py::isinstance<py::str>(ids_like)) {
    ids.push_back(ids_like.cast<std::string>());
  } else {
    try {
      ids = ids_like.cast<std::vector<std::string>>();
    } catch (const py::cast_error&) {
      throw py::type_error("remove: expected an id or a list of ids, got " + repr_text(ids_like));
    }
  }
  const std::vector<std::string> removed = with_library(l, [&](ShapeLibrary& library) {
    // All or nothing: an unknown id removes nothing (as `index remove`).
    for (const std::string& id : ids)
      if (!library.find(id)) throw InputError(fmt::format("{}: no shape {}", l.path, id));
    return library.remove(ids);
  });
  return py::cast(removed);
}

py::dict info_entry(PyLibrary& l, bool integrity_check) {
  const LibraryInfo i = with_library(l, [&](ShapeLibrary& library) { return library.info(integrity_check); });
  // The keys and values of `index info --json`.
  py::dict classes;
  for (const auto& [cls, n] : i.classes) classes[py::str(cls)] = n;
  py::dict d;
  d["format"] = std::string(kLibraryFormat);
  d["path"] = i.path;
  d["schema_version"] = i.schema_version;
  d["shapes"] = i.shapes;
  d["classes"] = classes;
  d["file_bytes"] = i.file_bytes;
  d["wal_bytes"] = i.wal_bytes;
  d["page_size"] = i.page_size;
  d["pages"] = i.pages;
  d["free_pages"] = i.free_pages;
  d["signature_bytes"] = i.signature_bytes;
  d["bytes_per_shape"] = i.bytes_per_shape;
  d["integrity"] = i.integrity;
  d["signature_params"] = py::module_::import("json").attr("loads")(i.signature_params);
  return d;
}

}  // namespace

void bind_retrieval(py::module_& m) {
  mesh_class = m.attr("Mesh").ptr();
  m.attr("MATCH_METHODS") = names(kMatchMethods, match_method_name);
  m.attr("UNFOLD_METHODS") = names(kUnfoldingMethods, unfolding_method_name);

  // --- signatures
  py::class_<ShapeSignature, SignaturePtr>(m, "Signature",
                                           R"doc(The Reeb chart signature of a shape (signature()).

Its charts (one per arc of the simplified Reeb graph of the features field), each with its kind,
area share, normalized f interval and area-distortion profile along f; the graph's nodes; a D2
shape distribution. to_bytes() is the blob the shape library stores; Signature.from_bytes() reads
one back (bit for bit); pickling goes through them.)doc")
      .def_property_readonly(
          "charts", [](const ShapeSignature& s) { return s.charts.size(); }, "the number of charts")
      .def_property_readonly(
          "kinds",
          [](const ShapeSignature& s) {
            std::vector<std::string> k;
            for (const ChartSignature& c : s.charts) k.emplace_back(chart_kind_name(c.kind));
            return k;
          },
          "per chart, \"disk\", \"annulus\" or \"other\"")
      .def_property_readonly(
          "on_boundary",
          [](const ShapeSignature& s) {
            std::vector<bool> b;
            for (const ChartSignature& c : s.charts) b.push_back(c.on_boundary);
            return b;
          },
          "per chart, whether it touches a boundary edge of the input (left out of partial queries)")
      .def_property_readonly(
          "area_ratio",
          [](py::object self) {
            return member_view(self.cast<const ShapeSignature&>().charts, &ChartSignature::area_ratio, self);
          },
          "per chart, its area / the shape's area (float64 view; they sum to 1)")
      .def_property_readonly(
          "f_lower",
          [](py::object self) {
            return member_view(self.cast<const ShapeSignature&>().charts, &ChartSignature::f_lower, self);
          },
          "per chart, f of its lower node, normalized to [0, 1] (float64 view)")
      .def_property_readonly(
          "f_upper",
          [](py::object self) {
            return member_view(self.cast<const ShapeSignature&>().charts, &ChartSignature::f_upper, self);
          },
          "per chart, f of its upper node, normalized to [0, 1] (float64 view)")
      .def_property_readonly(
          "arcs",
          [](py::object self) {
            return member_view(self.cast<const ShapeSignature&>().charts, &ChartSignature::arc, self);
          },
          "per chart, its arc of the simplified graph (uint32 view)")
      .def_property_readonly(
          "lower_nodes",
          [](py::object self) {
            return member_view(self.cast<const ShapeSignature&>().charts, &ChartSignature::lower_node, self);
          },
          "per chart, its arc's lower node (uint32 view)")
      .def_property_readonly(
          "upper_nodes",
          [](py::object self) {
            return member_view(self.cast<const ShapeSignature&>().charts, &ChartSignature::upper_node, self);
          },
          "per chart, its arc's upper node (uint32 view)")
      .def_property_readonly(
          "distortion", [](const ShapeSignature& s) { return distortion_array(s); },
          "(charts, bins) float32, a new array: per chart, log2 of the unfolding's area distortion in "
          "each of `bins` equal parts of its f range")
      .def_property_readonly(
          "d2", [](py::object self) { return vector_view(self.cast<const ShapeSignature&>().d2, self); },
          "the D2 shape distribution (float32 view, d2_bins values summing to 1)")
      .def_property_readonly(
          "node_f",
          [](py::object self) { return vector_view(self.cast<const ShapeSignature&>().node_f, self); },
          "per node of the simplified graph, its normalized f (float64 view)")
      .def_readonly("node_count", &ShapeSignature::node_count, "nodes of the simplified graph")
      .def_readonly("genus_loops", &ShapeSignature::genus_loops, "independent loops of the simplified graph")
      .def_readonly("area", &ShapeSignature::area, "the surface area of the input")
      .def_readonly("faces", &ShapeSignature::faces, "the input's faces")
      .def("to_bytes", &signature_bytes, "the signature blob (as the shape library stores it; version 1)")
      .def_static("from_bytes", &signature_from_bytes, py::arg("data"),
                  "a Signature from its blob; InputError \"signature blob: byte N: what\" when malformed")
      .def(
          "__eq__",
          [](const ShapeSignature& a, py::handle other) {
            if (!py::isinstance<ShapeSignature>(other)) return false;
            const ShapeSignature& b = other.cast<const ShapeSignature&>();
            py::gil_scoped_release release;
            return encode_signature(a) == encode_signature(b);
          },
          py::is_operator())
      .def(py::pickle([](const ShapeSignature& s) { return py::make_tuple(signature_bytes(s)); },
                      [](const py::tuple& t) {
                        if (t.size() != 1) throw InputError("Signature: bad pickled state");
                        return signature_from_bytes(t[0].cast<py::bytes>());
                      }))
      .def("__repr__", [](const ShapeSignature& s) { return signature_repr(s); });

  const SignatureParams sd;
  m.def(
      "signature",
      [](py::handle mesh, const std::string& unfold, std::uint32_t bins, std::uint32_t d2_bins,
         std::uint32_t d2_points, std::uint64_t d2_seed) {
        const SignatureParams p = signature_params(unfold, bins, d2_bins, d2_points, d2_seed);
        return std::make_shared<ShapeSignature>(charts_of(mesh, p, "signature").signature);
      },
      py::arg("mesh"), py::kw_only(),
      py::arg("unfold") = std::string(unfolding_method_name(sd.unfold.method)),
      py::arg("bins") = sd.distortion_bins, py::arg("d2_bins") = sd.d2_bins,
      py::arg("d2_points") = sd.d2_points, py::arg("d2_seed") = sd.d2_seed,
      R"doc(The Reeb chart signature of a mesh (a Mesh or a mesh file), as `reebshape index add` computes it.

unfold: how a chart is mapped onto its planar domain: tutte, mean-value or harmonic.
bins: distortion bins per chart. d2_bins, d2_points, d2_seed: the D2 distribution's histogram bins,
  random surface points and seed (deterministic).
The defaults are the library's (SignatureParams) and the shape library's: only signatures computed
with them can be compared with a library's. Raises InputError naming the file on bad input.)doc");
  m.def(
      "charts",
      [](py::handle mesh, const std::string& unfold, std::uint32_t bins, std::uint32_t d2_bins,
         std::uint32_t d2_points, std::uint64_t d2_seed) {
        const SignatureParams p = signature_params(unfold, bins, d2_bins, d2_points, d2_seed);
        ShapeCharts c = charts_of(mesh, p, "charts");
        const auto faces = static_cast<py::ssize_t>(c.face_chart.size());
        return py::make_tuple(std::make_shared<ShapeSignature>(std::move(c.signature)),
                              owning_array(std::move(c.face_chart), {faces}));
      },
      py::arg("mesh"), py::kw_only(),
      py::arg("unfold") = std::string(unfolding_method_name(sd.unfold.method)),
      py::arg("bins") = sd.distortion_bins, py::arg("d2_bins") = sd.d2_bins,
      py::arg("d2_points") = sd.d2_points, py::arg("d2_seed") = sd.d2_seed,
      "(Signature, face_chart): the signature() and, per triangle, its chart (uint32, a new array; INVALID "
      "for a face in no chart), for pictures of matched charts. Options as signature().");

  // --- matching
  py::class_<ShapeMatch>(m, "Match", "The distance between two signatures and the charts matched (match()).")
      .def_readonly("distance", &ShapeMatch::distance, "the shape distance (0 for identical shapes)")
      .def_property_readonly(
          "pairs", [](py::object self) { return pairs_view(self.cast<const ShapeMatch&>().pairs, self); },
          "(k, 2) uint32 view: (query chart, target chart) of each matched pair, by query chart")
      .def_property_readonly(
          "pair_distances",
          [](py::object self) { return pair_distances_view(self.cast<const ShapeMatch&>().pairs, self); },
          "(k,) float64 view: each pair's chart distance")
      .def("__len__", [](const ShapeMatch& s) { return s.pairs.size(); })
      .def("__repr__", [](const ShapeMatch& s) {
        return fmt::format("<reebshape.Match distance {:.6g}, {} chart pairs>", s.distance, s.pairs.size());
      });

  const MatchArgs a = match_args();
  m.def(
      "match",
      [](const ShapeSignature& query, const ShapeSignature& target, const std::string& method, bool partial,
         double signature_scale, double attribute_weight, double global_weight) {
        const MatchParams p = match_params(method, partial, signature_scale, attribute_weight, global_weight);
        py::gil_scoped_release release;
        return match_shapes(query, target, p);
      },
      py::arg("query"), py::arg("target"), py::kw_only(), a.method, a.partial, a.signature_scale,
      a.attribute_weight, a.global_weight,
      (std::string("The distance from query to target (Signatures) and the chart pairs matched: a Match.\n") +
       kMatchDoc)
          .c_str());
  m.def(
      "distance",
      [](const ShapeSignature& query, const ShapeSignature& target, const std::string& method, bool partial,
         double signature_scale, double attribute_weight, double global_weight) {
        const MatchParams p = match_params(method, partial, signature_scale, attribute_weight, global_weight);
        py::gil_scoped_release release;
        return shape_distance(query, target, p);
      },
      py::arg("query"), py::arg("target"), py::kw_only(), a.method, a.partial, a.signature_scale,
      a.attribute_weight, a.global_weight,
      (std::string("The distance alone (as match(...).distance, without the pairs).\n") + kMatchDoc).c_str());

  // --- the shape library's records
  py::class_<AddOutcome>(m, "AddOutcome", "What Library.add did with one file.")
      .def_readonly("id", &AddOutcome::id, "the shape's id (the file's stem)")
      .def_readonly("path", &AddOutcome::path, "the file, absolute, as recorded")
      .def_property_readonly(
          "status", [](const AddOutcome& o) { return std::string(add_status_name(o.status)); },
          "added, updated, unchanged or failed")
      .def_readonly("record_changed", &AddOutcome::record_changed,
                    "unchanged file whose class or path changed")
      .def_readonly("input_error", &AddOutcome::input_error, "failed on bad input (not an internal error)")
      .def_readonly("message", &AddOutcome::message, "failed: the CLI's one line naming the file")
      .def_readonly("faces", &AddOutcome::faces)
      .def_readonly("charts", &AddOutcome::charts)
      .def_readonly("seconds", &AddOutcome::seconds, "reading, hashing and the signature")
      .def("__repr__", [](const AddOutcome& o) {
        return fmt::format("<reebshape.AddOutcome {} {}{}>", o.id, add_status_name(o.status),
                           o.message.empty() ? "" : ": " + o.message);
      });
  py::class_<ShapeRecord>(m, "ShapeRecord", "A shape of the library (Library.list()).")
      .def_readonly("id", &ShapeRecord::id)
      .def_readonly("cls", &ShapeRecord::cls, "its class (\"\" for none)")
      .def_readonly("path", &ShapeRecord::path, "the file as recorded")
      .def_readonly("content_hash", &ShapeRecord::content_hash, "fnv1a64 of the file's bytes")
      .def_readonly("faces", &ShapeRecord::faces)
      .def_readonly("charts", &ShapeRecord::charts)
      .def_readonly("seconds", &ShapeRecord::seconds, "reading the mesh and computing its signature")
      .def_readonly("added", &ShapeRecord::added, "UTC time of the last add or update (ISO 8601)")
      .def("__repr__", [](const ShapeRecord& r) {
        return fmt::format("<reebshape.ShapeRecord {} ({}), {} faces, {} charts>", r.id,
                           r.cls.empty() ? "-" : r.cls, r.faces, r.charts);
      });
  py::class_<QueryHit>(m, "QueryHit", "A result of Library.query(), nearest first.")
      .def_readonly("id", &QueryHit::id)
      .def_readonly("cls", &QueryHit::cls, "its class (\"\" for none)")
      .def_readonly("path", &QueryHit::path, "its mesh file as recorded")
      .def_readonly("distance", &QueryHit::distance, "the shape distance from the query")
      .def_property_readonly(
          "pairs", [](py::object self) { return pairs_view(self.cast<const QueryHit&>().pairs, self); },
          "(k, 2) uint32 view: (query chart, this shape's chart)")
      .def_property_readonly(
          "pair_distances",
          [](py::object self) { return pair_distances_view(self.cast<const QueryHit&>().pairs, self); },
          "(k,) float64 view: each pair's chart distance")
      .def("__repr__", [](const QueryHit& h) {
        return fmt::format("<reebshape.QueryHit {} ({}) distance {:.6g}>", h.id, h.cls.empty() ? "-" : h.cls,
                           h.distance);
      });

  // --- the shape library
  const RankParams rd;
  const AddParams ad;
  py::class_<PyLibrary, LibraryPtr>(m, "Library",
                                    R"doc(A shape library: signatures in an SQLite file (`reebshape index`).

Library(path, mode="r"): "r" reads an existing library (several readers and a writer may share
it), "rw" writes an existing one, "create" creates it when absent (as `index add`). A context
manager: closed on exit. Calls on one Library run one at a time, without the GIL.
Raises InputError "PATH: what" (the CLI's message) for a file that is not a shape library.)doc")
      .def(py::init(&open_entry), py::arg("path"), py::arg("mode") = "r")
      .def("add", &add_entry, py::arg("paths"), py::arg("classes") = py::none(), py::kw_only(),
           py::arg("jobs") = ad.jobs, py::arg("batch") = ad.batch,
           R"doc(Adds mesh files (a path or a list), as `reebshape index add`: signatures computed `jobs` at a
time (0: all cores), written `batch` shapes a transaction; a file already there with the same
bytes is not recomputed. classes: None (a new shape has none; a known one keeps its own), a class
for every file, or a dict of id (file stem) -> class. Returns an AddOutcome per file, in order;
a file that fails is reported there (status "failed", message), not raised.)doc")
      .def("query", &query_entry, py::arg("query"), py::kw_only(), py::arg("top") = rd.top,
           py::arg("prefilter") = rd.prefilter, a.method, a.partial, a.signature_scale, a.attribute_weight,
           a.global_weight,
           (std::string(
                R"doc(The library's shapes ranked by their distance to `query`, as `reebshape index query`:
a list of QueryHit, nearest first (ties by id).

query: a mesh file (when one exists at that path), else the id of a shape of the library (left
  out of the results); or a Signature; or a Mesh (its signature computed with the defaults).
top: results kept (0: all). prefilter: match exactly only the N shapes nearest by D2 (0: all).)doc") +
            kMatchDoc)
               .c_str())
      .def("matrix", &matrix_entry, py::kw_only(), a.method, a.partial, a.signature_scale, a.attribute_weight,
           a.global_weight,
           (std::string("(ids, distances): every pairwise distance, row = query, as `reebshape index matrix` "
                        "(distances: an (N, N) float64 array, ids in the library's order).\n") +
            kMatchDoc)
               .c_str())
      .def(
          "list", [](PyLibrary& l) { return with_library(l, [](ShapeLibrary& s) { return s.list(); }); },
          "every ShapeRecord, by id (as `reebshape index list`)")
      .def("remove", &remove_entry, py::arg("ids"),
           "removes shapes by id (one or a list), all or none (InputError on an unknown id); returns the ids "
           "removed")
      .def("info", &info_entry, py::kw_only(), py::arg("integrity_check") = true,
           "counts, classes, sizes, integrity and signature parameters: the dict of `reebshape index info "
           "--json`")
      .def(
          "signature",
          [](PyLibrary& l, const std::string& id) {
            LibraryQuery q = with_library(l, [&](ShapeLibrary& s) { return query_from_library(s, id); });
            return std::make_shared<ShapeSignature>(std::move(q.signature));
          },
          py::arg("id"), "the stored Signature of shape `id` (InputError \"PATH: no shape ID\")")
      .def_property_readonly(
          "signature_params",
          [](PyLibrary& l) {
            const std::string text = with_library(l, [](ShapeLibrary& s) { return s.signature_params(); });
            return py::module_::import("json").attr("loads")(text);
          },
          "the parameters its signatures were computed with (dict)")
      .def_readonly("path", &PyLibrary::path, "the file, as given")
      .def_property_readonly(
          "mode", [](const PyLibrary& l) { return std::string(mode_name(l.mode)); },
          "\"r\", \"rw\" or \"create\"")
      .def_property_readonly(
          "closed",
          [](PyLibrary& l) {
            py::gil_scoped_release release;
            const std::lock_guard lock(l.mutex);
            return !l.library.has_value();
          },
          "whether close() was called")
      .def(
          "close",
          [](PyLibrary& l) {
            py::gil_scoped_release release;
            const std::lock_guard lock(l.mutex);
            l.library.reset();
          },
          "closes the connection (again: nothing)")
      .def("__enter__", [](py::object self) { return self; })
      .def("__exit__",
           [](PyLibrary& l, py::args) {
             py::gil_scoped_release release;
             const std::lock_guard lock(l.mutex);
             l.library.reset();
           })
      .def("__len__", [](PyLibrary& l) { return with_library(l, [](ShapeLibrary& s) { return s.size(); }); })
      .def("__contains__",
           [](PyLibrary& l, const std::string& id) {
             return with_library(l, [&](ShapeLibrary& s) { return s.find(id).has_value(); });
           })
      .def("__repr__", [](PyLibrary& l) {
        py::gil_scoped_release release;
        const std::lock_guard lock(l.mutex);
        if (!l.library) return fmt::format("<reebshape.Library {} (closed)>", l.path);
        return fmt::format("<reebshape.Library {} ({} shapes, mode {})>", l.path, l.library->size(),
                           mode_name(l.mode));
      });
}
