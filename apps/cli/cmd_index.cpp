// `reebshape index add|query|matrix|list|remove|info DB ...`: the shape library (an SQLite file of
// Reeb chart signatures, src/reebshape/index; schema and guarantees in docs/retrieval.md).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <tbb/global_control.h>

#include "commands.hpp"
#include "reebshape/common/error.hpp"
#include "reebshape/index/add_shapes.hpp"
#include "reebshape/index/library_query.hpp"
#include "reebshape/index/shape_library.hpp"
#include "reebshape/io/distance_matrix.hpp"
#include "reebshape/io/read_mesh.hpp"
#include "reebshape/io/write_mesh.hpp"
#include "reebshape/retrieval/ranking.hpp"
#if REEBSHAPE_HAVE_RENDER
#include "reebshape/render/montage.hpp"
#include "render_options.hpp"
#endif

namespace reebshape::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const std::vector<std::string> kMethods = {"reeb-pattern", "hungarian", "hba", "d2"};

MatchMethod method_of(const std::string& name) {
  const std::optional<MatchMethod> m = parse_match_method(name);
  if (!m) throw InputError(fmt::format("--method: unknown method \"{}\"", name));
  return *m;
}

json number(double v) {
  return std::isfinite(v) ? json(v) : json(nullptr);
}

struct AddOptions {
  std::string db, cls, classes;
  std::vector<std::string> meshes;
  int jobs = 0;
  std::size_t batch = 8;
};

int run_add(const AddOptions& o, const Context& ctx) {
  std::map<std::string, std::string> classes;
  if (!o.classes.empty())
    for (ModelClass& c : read_model_classes(o.classes)) classes[c.id] = std::move(c.cls);
  std::vector<MeshToAdd> meshes;
  for (const std::string& m : o.meshes) {
    MeshToAdd add{m, std::nullopt};
    if (!o.cls.empty()) add.cls = o.cls;
    if (!o.classes.empty()) {
      const auto it = classes.find(mesh_stem(m));
      if (it != classes.end()) add.cls = it->second;
      else ctx.log->warn("{}: no class in {}", m, o.classes);
    }
    meshes.push_back(std::move(add));
  }

  ShapeLibrary library = open_library(o.db, OpenMode::create);
  // -j above the cores: allowed (as --threads allows it), without TBB's warning that it is not.
  std::optional<tbb::global_control> allow;
  if (o.jobs > 0 && static_cast<std::size_t>(o.jobs) >
                        tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism))
    allow.emplace(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(o.jobs));
  AddParams params;
  params.jobs = o.jobs;
  params.batch = o.batch;
  Progress progress(ctx, "index add", meshes.size());
  const auto observer = [&](const AddOutcome& r, std::size_t done, std::size_t) {
    if (r.status == AddStatus::failed) {
      progress.finish();  // the bar would overwrite the line
      std::fprintf(stderr, "reebshape: %s\n", r.message.c_str());
    } else {
      ctx.log->info("{} {} ({} faces, {} charts, {:.3f} s)", add_status_name(r.status), r.id, r.faces, r.charts,
                    r.seconds);
    }
    progress.update(done, r.id);
  };
  const AddSummary s = add_meshes(library, meshes, params, observer);
  progress.finish();
  const std::size_t computed = s.added + s.updated;
  fmt::print("{}: {} added, {} updated, {} unchanged, {} failed; {} shapes in the library; {:.1f} s ({:.2f} shapes/s "
             "computed), {} transactions\n",
             o.db, s.added, s.updated, s.unchanged, s.failed, library.size(), s.seconds,
             s.seconds > 0 ? static_cast<double>(computed) / s.seconds : 0.0, s.transactions);
  bool bad_input = false, internal = false;
  for (const AddOutcome& r : s.outcomes)
    if (r.status == AddStatus::failed) (r.input_error ? bad_input : internal) = true;
  return bad_input ? 2 : internal ? 1 : 0;
}

/// The matching options of `query` and `matrix`, with the library's defaults (MatchParams{}).
struct MatchOptions {
  std::string method{match_method_name(MatchParams{}.method)};
  MatchParams params;
  MatchParams resolved() const {
    MatchParams p = params;
    p.method = method_of(method);
    return p;
  }
};

void add_match_options(CLI::App* cmd, MatchOptions& o) {
  cmd->add_option("--method", o.method, "reeb-pattern (default), hungarian, hba, d2")->check(CLI::IsMember(kMethods));
  cmd->add_flag("--partial", o.params.partial, "partial similarity: the query may be a part of a shape");
  cmd->add_option("--signature-scale", o.params.signature_scale, "chart signature distance scale (default 4)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--attribute-weight", o.params.attribute_weight,
                  "weight of the HBA attributes in the chart cost, 0..1 (default 0.3)")
      ->check(CLI::Range(0.0, 1.0));
  cmd->add_option("--global-weight", o.params.global_weight,
                  "weight of the D2 distance added to the parts' distance, 0..1 (default 0.4)")
      ->check(CLI::Range(0.0, 1.0));
}

struct QueryOptions {
  std::string db, query;
  std::size_t top = 10, prefilter = RankParams{}.prefilter;
  MatchOptions match;
  bool json = false;
  std::string png;
  std::size_t png_results = 4;
#if REEBSHAPE_HAVE_RENDER
  PictureOptions picture{.view = "iso", .size = "360x360"};
#endif
};

json query_json(const QueryResult& r, const std::string& db) {
  json hits = json::array();
  for (std::size_t k = 0; k < r.hits.size(); ++k) {
    const QueryHit& h = r.hits[k];
    json pairs = json::array();
    for (const ChartPair& p : h.pairs)
      pairs.push_back({{"query_chart", p.query_chart}, {"target_chart", p.target_chart}, {"distance", number(p.distance)}});
    hits.push_back({{"rank", k + 1},
                    {"id", h.id},
                    {"class", h.cls},
                    {"path", h.path},
                    {"distance", number(h.distance)},
                    {"pairs", std::move(pairs)}});
  }
  return {{"format", "reebshape.index-query/1"},
          {"library", db},
          {"query",
           {{"id", r.query.id},
            {"path", r.query.path},
            {"in_library", r.query.in_library},
            {"charts", r.query.signature.charts.size()},
            {"seconds", r.query.seconds}}},
          {"method", match_method_name(r.params.match.method)},
          {"partial", r.params.match.partial},
          {"prefilter", r.params.prefilter},
          {"candidates", r.candidates},
          {"matched", r.matched},
          {"seconds", {{"load", r.load_seconds}, {"rank", r.rank_seconds}}},
          {"results", std::move(hits)}};
}

#if REEBSHAPE_HAVE_RENDER
/// The query and its first results side by side, each chart of the query in its own colour and
/// every chart matched to it in that colour (like figure 9 of Tierny et al. 2009); charts left
/// unmatched are grey. The meshes are read again from their recorded paths and their charts
/// recomputed (deterministic, so chart indices are those of the stored signatures).
void write_query_picture(const QueryResult& r, const QueryOptions& o) {
  const auto charts_of = [](const std::string& path, std::size_t expected) {
    const Mesh mesh = read_mesh(path).mesh;
    ShapeCharts charts = compute_shape_charts(mesh);
    if (charts.signature.charts.size() != expected)
      throw InputError(fmt::format("{}: {} charts now, {} in the library: the file changed since it was indexed",
                                   path, charts.signature.charts.size(), expected));
    return std::pair{mesh, std::move(charts.face_chart)};
  };
  RenderParams params;
  apply_picture_options(o.picture, params);
  params.show_legend = false;
  std::vector<MontageTile> tiles;
  {
    auto [mesh, face_chart] = charts_of(r.query.path, r.query.signature.charts.size());
    params.face_labels.assign(face_chart.begin(), face_chart.end());  // chart c has colour c
    for (std::int32_t& l : params.face_labels) l = l == static_cast<std::int32_t>(kInvalid) ? -1 : l;
    tiles.push_back({render_mesh(mesh, params), fmt::format("query {}", r.query.id)});
  }
  for (std::size_t k = 0; k < r.hits.size() && k < o.png_results; ++k) {
    const QueryHit& h = r.hits[k];
    const Mesh mesh = read_mesh(h.path).mesh;
    const ShapeCharts target = compute_shape_charts(mesh);
    std::vector<std::int32_t> colour(target.signature.charts.size(), -1);
    for (const ChartPair& p : h.pairs)
      if (p.target_chart < colour.size()) colour[p.target_chart] = static_cast<std::int32_t>(p.query_chart);
    params.face_labels.assign(mesh.face_count(), -1);
    for (std::size_t f = 0; f < mesh.face_count(); ++f)
      if (target.face_chart[f] != kInvalid) params.face_labels[f] = colour[target.face_chart[f]];
    tiles.push_back({render_mesh(mesh, params), fmt::format("{}. {} ({}) {:.4f}", k + 1, h.id, h.cls.empty() ? "-" : h.cls, h.distance)});
  }
  const std::vector<std::uint8_t> png = encode_png(render_montage(tiles));
  write_file_atomically(o.png, std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
}
#endif

int run_query(const QueryOptions& o, const Context& ctx) {
  const ShapeLibrary library = open_library(o.db, OpenMode::read_only);
  // A mesh file when there is one by that name, else a shape of the library.
  LibraryQuery query;
  if (is_mesh_path(o.query) && fs::exists(o.query)) {
    query = query_from_mesh(library, o.query);
  } else if (library.find(o.query)) {
    query = query_from_library(library, o.query);
  } else if (is_mesh_path(o.query)) {
    throw InputError(fmt::format("{}: no such file", o.query));
  } else {
    throw InputError(fmt::format("{}: no shape {} (and no mesh file of that name)", o.db, o.query));
  }
  RankParams params;
  params.top = o.top;
  params.match = o.match.resolved();
  params.prefilter = o.prefilter;
  const QueryResult r = query_library(library, std::move(query), params);
  ctx.log->info("signature: {:.3f} s, load: {:.3f} s, rank: {:.3f} s", r.query.seconds, r.load_seconds,
                r.rank_seconds);
#if REEBSHAPE_HAVE_RENDER
  if (!o.png.empty()) write_query_picture(r, o);
#endif
  if (o.json) {
    fmt::print("{}\n", query_json(r, o.db).dump(1));
    return 0;
  }
  fmt::print("query {} ({} charts{}), {} against {} shapes ({} matched){}\n", r.query.id,
             r.query.signature.charts.size(), r.query.in_library ? ", from the library" : "",
             match_method_name(params.match.method), r.candidates, r.matched, params.match.partial ? ", partial" : "");
  fmt::print("{:>4}  {:>10}  {:<24} {:<16} {}\n", "rank", "distance", "id", "class", "chart pairs (query:target)");
  for (std::size_t k = 0; k < r.hits.size(); ++k) {
    const QueryHit& h = r.hits[k];
    std::string pairs;
    for (const ChartPair& p : h.pairs) pairs += fmt::format("{}{}:{}", pairs.empty() ? "" : " ", p.query_chart, p.target_chart);
    fmt::print("{:>4}  {:>10.6f}  {:<24} {:<16} {}\n", k + 1, h.distance, h.id, h.cls.empty() ? "-" : h.cls,
               pairs.empty() ? "-" : pairs);
  }
  return 0;
}

struct MatrixOptions {
  std::string db, output;
  MatchOptions match;
};

int run_matrix(const MatrixOptions& o, const Context& ctx) {
  Stopwatch clock;
  const ShapeLibrary library = open_library(o.db, OpenMode::read_only);
  const std::vector<ShapeEntry> entries = library.load_signatures();
  if (entries.empty()) throw InputError(fmt::format("{}: no shapes", o.db));
  log_step(ctx, "load", clock);
  const DistanceMatrix m = distance_matrix(entries, o.match.resolved());
  write_distance_matrix(o.output, m);
  fmt::print("{}: {}x{} distances ({}) written to {} in {:.1f} s\n", o.db, m.size(), m.size(),
             match_method_name(o.match.resolved().method), o.output, clock.seconds());
  return 0;
}

int run_list(const std::string& db) {
  const ShapeLibrary library = open_library(db, OpenMode::read_only);
  const std::vector<ShapeRecord> records = library.list();
  fmt::print("{:<24} {:<16} {:>8} {:>6} {:>8}  {}\n", "id", "class", "faces", "charts", "seconds", "path");
  for (const ShapeRecord& r : records)
    fmt::print("{:<24} {:<16} {:>8} {:>6} {:>8.3f}  {}\n", r.id, r.cls.empty() ? "-" : r.cls, r.faces, r.charts,
               r.seconds, r.path);
  return 0;
}

int run_remove(const std::string& db, const std::vector<std::string>& ids) {
  ShapeLibrary library = open_library(db, OpenMode::read_write);
  // All or nothing: an unknown id removes nothing.
  for (const std::string& id : ids)
    if (!library.find(id)) throw InputError(fmt::format("{}: no shape {}", db, id));
  const std::vector<std::string> removed = library.remove(ids);
  fmt::print("{}: removed {} shape(s); {} left\n", db, removed.size(), library.size());
  return 0;
}

int run_info(const std::string& db, bool as_json) {
  const ShapeLibrary library = open_library(db, OpenMode::read_only);
  const LibraryInfo i = library.info(true);
  if (as_json) {
    json classes = json::object();
    for (const auto& [cls, n] : i.classes) classes[cls] = n;
    const json j = {{"format", std::string(kLibraryFormat)},
                    {"path", i.path},
                    {"schema_version", i.schema_version},
                    {"shapes", i.shapes},
                    {"classes", std::move(classes)},
                    {"file_bytes", i.file_bytes},
                    {"wal_bytes", i.wal_bytes},
                    {"page_size", i.page_size},
                    {"pages", i.pages},
                    {"free_pages", i.free_pages},
                    {"signature_bytes", i.signature_bytes},
                    {"bytes_per_shape", i.bytes_per_shape},
                    {"integrity", i.integrity},
                    {"signature_params", json::parse(i.signature_params, nullptr, false)}};
    fmt::print("{}\n", j.dump(1));
    return 0;
  }
  fmt::print("{}: {} schema {}\n", i.path, kLibraryFormat, i.schema_version);
  fmt::print("shapes: {}\n", i.shapes);
  std::string classes;
  for (const auto& [cls, n] : i.classes) classes += fmt::format("{}{} {}", classes.empty() ? "" : ", ", cls.empty() ? "-" : cls, n);
  fmt::print("classes: {} ({})\n", i.classes.size(), classes.empty() ? "none" : classes);
  fmt::print("size: {} bytes ({} in the WAL), {:.0f} bytes per shape, signatures {} bytes\n", i.file_bytes,
             i.wal_bytes, i.bytes_per_shape, i.signature_bytes);
  fmt::print("integrity: {}\n", i.integrity);
  fmt::print("signature parameters: {}\n", i.signature_params);
  return 0;
}

}  // namespace

Runner add_index_command(CLI::App& app, const Context& ctx) {
  app.require_subcommand(1);

  auto add = std::make_shared<AddOptions>();
  CLI::App* add_cmd = app.add_subcommand("add", "add meshes (signatures computed in parallel); same file twice: no-op");
  add_cmd->add_option("db", add->db, "the library (created if absent)")->required();
  add_cmd->add_option("meshes", add->meshes, "mesh files (id = file stem)")->required();
  auto* cls = add_cmd->add_option("--class", add->cls, "class of every mesh given");
  add_cmd->add_option("--classes", add->classes, "CSV of model_id,class")->excludes(cls);
  add_cmd->add_option("-j,--jobs", add->jobs, "signatures computed at once (default: all cores)")
      ->check(CLI::NonNegativeNumber);
  add_cmd->add_option("--batch", add->batch, "shapes per transaction (default 8)")->check(CLI::PositiveNumber);

  auto query = std::make_shared<QueryOptions>();
  CLI::App* query_cmd = app.add_subcommand("query", "rank the library's shapes by their distance to a mesh or a shape");
  query_cmd->add_option("db", query->db, "the library")->required();
  query_cmd->add_option("query", query->query, "a mesh file, or the id of a shape of the library")->required();
  query_cmd->add_option("--top", query->top, "results shown (0: all; default 10)");
  add_match_options(query_cmd, query->match);
  query_cmd->add_option("--prefilter", query->prefilter,
                        fmt::format("match exactly only the N shapes nearest by D2 (0: all; default {})", RankParams{}.prefilter));
  query_cmd->add_flag("--json", query->json, "print the results as JSON (reebshape.index-query/1)");
#if REEBSHAPE_HAVE_RENDER
  query_cmd->add_option("--png", query->png,
                        "picture: the query and its first results, matched charts in the same colour");
  query_cmd->add_option("--png-results", query->png_results, "results in the picture (default 4)")
      ->check(CLI::Range(1, 16));
  add_picture_options(*query_cmd, query->picture, "--png ");
#endif

  auto matrix = std::make_shared<MatrixOptions>();
  CLI::App* matrix_cmd = app.add_subcommand("matrix", "all pairwise distances as CSV (row = query)");
  matrix_cmd->add_option("db", matrix->db, "the library")->required();
  matrix_cmd->add_option("-o,--output", matrix->output, "distances.csv to write")->required();
  add_match_options(matrix_cmd, matrix->match);

  auto db = std::make_shared<std::string>();
  auto ids = std::make_shared<std::vector<std::string>>();
  auto info_json = std::make_shared<bool>(false);
  CLI::App* list_cmd = app.add_subcommand("list", "the library's shapes");
  list_cmd->add_option("db", *db, "the library")->required();
  CLI::App* remove_cmd = app.add_subcommand("remove", "remove shapes by id (all or none)");
  remove_cmd->add_option("db", *db, "the library")->required();
  remove_cmd->add_option("ids", *ids, "shape ids")->required();
  CLI::App* info_cmd = app.add_subcommand("info", "counts, classes, size on disk, integrity, parameters");
  info_cmd->add_option("db", *db, "the library")->required();
  info_cmd->add_flag("--json", *info_json, "as JSON");

  return [=, &ctx]() -> int {
    if (add_cmd->parsed()) return run_add(*add, ctx);
    if (query_cmd->parsed()) return run_query(*query, ctx);
    if (matrix_cmd->parsed()) return run_matrix(*matrix, ctx);
    if (list_cmd->parsed()) return run_list(*db);
    if (remove_cmd->parsed()) return run_remove(*db, *ids);
    if (info_cmd->parsed()) return run_info(*db, *info_json);
    return 2;
  };
}

}  // namespace reebshape::cli
