// Retrieval at library scale: a shape library of N variants of the development shapes (random
// rotation, scale ×0.2–5, a 1-to-4 remeshing for a third of them, 0.3 % normal noise for half),
// then queries against it, timed after their own signature, with and without the D2 prefilter.
// Also what the prefilter costs in NN / FT on the development shapes themselves.
//
//   bench_retrieval SHAPES_DIR DB [--count N] [--queries Q] [--prefilter K ...]
//   bench_retrieval SHAPES_DIR --unfoldings   (the three unfoldings compared on the 200; no library)
//   bench_retrieval SHAPES_DIR --partial      (parts of 40 shapes, cut by a plane, as partial queries)
// SHAPES_DIR is shapes-dev's shapes/ folder (meshes/<id>.off, classes.csv). The library is built
// once (resumable: variants already in DB are kept) in batches of 100, one transaction each.
// Output: a Markdown table on stdout (docs/benchmarks.md, "Retrieval at scale").
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <random>
#include <set>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <oneapi/tbb/parallel_for.h>

#include "reebshape/common/error.hpp"
#include "reebshape/eval/retrieval_metrics.hpp"
#include "reebshape/eval/shape_variants.hpp"
#include "reebshape/index/shape_library.hpp"
#include "reebshape/io/distance_matrix.hpp"
#include "reebshape/io/read_mesh.hpp"
#include "reebshape/mesh/analysis.hpp"
#include "reebshape/mesh/submesh.hpp"
#include "reebshape/retrieval/ranking.hpp"

namespace fs = std::filesystem;
using namespace reebshape;

namespace {

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

ShapeVariantParams variant_params(std::size_t i, std::size_t bases) {
  std::mt19937_64 rng(0x5eed0000 + i);
  std::uniform_real_distribution<double> log_scale(std::log(0.2), std::log(5.0));
  const std::size_t round = i / bases;
  return {.rotate = true, .scale = std::exp(log_scale(rng)), .subdivisions = round % 3 == 1 ? 1 : 0,
          .noise = round % 2 == 1 ? 0.003 : 0.0};
}

/// Every development shape a query against the other 199, signatures computed with each
/// unfolding, for the matchings that use the signatures.
int compare_unfoldings(const fs::path& shapes) {
  const std::vector<ModelClass> classes = read_model_classes(shapes / "classes.csv");
  std::vector<Mesh> meshes(classes.size());
  tbb::parallel_for(std::size_t{0}, classes.size(), [&](std::size_t i) {
    meshes[i] = read_mesh(shapes / "meshes" / (classes[i].id + ".off")).mesh;
  });
  std::printf("| unfolding | matching | NN | FT | ST | DCG | median s per signature |\n|---|---|---|---|---|---|---|\n");
  for (UnfoldingMethod unfold : {UnfoldingMethod::tutte, UnfoldingMethod::mean_value, UnfoldingMethod::harmonic}) {
    SignatureParams params;
    params.unfold.method = unfold;
    std::vector<ShapeEntry> entries(classes.size());
    std::vector<double> seconds(classes.size());
    tbb::parallel_for(std::size_t{0}, classes.size(), [&](std::size_t i) {
      const auto t = std::chrono::steady_clock::now();
      entries[i] = {classes[i].id, classes[i].cls, compute_shape_signature(meshes[i], params)};
      seconds[i] = seconds_since(t);
    });
    for (MatchMethod method : {MatchMethod::reeb_pattern, MatchMethod::hungarian}) {
      const RetrievalEvaluation e = evaluate_retrieval(distance_matrix(entries, {.method = method}), classes);
      std::printf("| %s | %s | %.3f | %.3f | %.3f | %.3f | %.3f |\n", std::string(unfolding_method_name(unfold)).c_str(),
                  std::string(match_method_name(method)).c_str(), e.overall.nn, e.overall.ft, e.overall.st,
                  e.overall.dcg, median(seconds));
    }
  }
  return 0;
}

/// Every fifth development shape cut by a plane across its longest side (the part below 70 % or
/// 50 % of its extent kept: a mesh with a boundary where it was cut), queried with --partial
/// against the 200: where its source shape ranks, and whether the top result is of its class.
int partial_queries(const fs::path& shapes) {
  const std::vector<ModelClass> classes = read_model_classes(shapes / "classes.csv");
  std::vector<Mesh> meshes(classes.size());
  std::vector<ShapeEntry> entries(classes.size());
  tbb::parallel_for(std::size_t{0}, classes.size(), [&](std::size_t i) {
    meshes[i] = read_mesh(shapes / "meshes" / (classes[i].id + ".off")).mesh;
    entries[i] = {classes[i].id, classes[i].cls, compute_shape_signature(meshes[i])};
  });
  std::printf("| part kept | matching | source ranked first | source in the top 10 | median rank of the source | top result of the class |\n"
              "|---|---|---|---|---|---|\n");
  for (const double keep : {0.7, 0.5}) {
    std::vector<std::size_t> queries;
    for (std::size_t i = 0; i < classes.size(); i += 5) queries.push_back(i);
    std::vector<ShapeSignature> parts(queries.size());
    tbb::parallel_for(std::size_t{0}, queries.size(), [&](std::size_t k) {
      const Mesh& m = meshes[queries[k]];
      const Bounds b = referenced_bounds(m);
      int axis = 0;
      for (int a = 1; a < 3; ++a)
        if (b.max[a] - b.min[a] > b.max[axis] - b.min[axis]) axis = a;
      const double cut = b.min[axis] + keep * (b.max[axis] - b.min[axis]);
      std::vector<std::uint32_t> faces;
      for (std::uint32_t f = 0; f < m.face_count(); ++f) {
        const Triangle& t = m.triangles[f];
        if (m.positions[t[0]][axis] + m.positions[t[1]][axis] + m.positions[t[2]][axis] < 3 * cut) faces.push_back(f);
      }
      parts[k] = compute_shape_signature(extract_submesh(m, faces));
    });
    for (const MatchMethod method : {MatchMethod::reeb_pattern, MatchMethod::hungarian}) {
      std::vector<double> ranks;
      std::size_t first = 0, top10 = 0, same_class = 0;
      for (std::size_t k = 0; k < queries.size(); ++k) {
        const Ranking r = rank_shapes(parts[k], entries, {.top = 0, .match = {.method = method, .partial = true}});
        for (std::size_t j = 0; j < r.results.size(); ++j)
          if (r.results[j].entry == queries[k]) ranks.push_back(static_cast<double>(j + 1));
        first += ranks.back() == 1;
        top10 += ranks.back() <= 10;
        same_class += entries[r.results[0].entry].cls == entries[queries[k]].cls;
      }
      std::printf("| %.0f %% | %s | %zu / %zu | %zu / %zu | %.0f | %zu / %zu |\n", 100 * keep,
                  std::string(match_method_name(method)).c_str(), first, queries.size(), top10, queries.size(),
                  median(ranks), same_class, queries.size());
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: bench_retrieval SHAPES_DIR DB [--count N] [--queries Q] [--prefilter K ...]\n"
                         "       bench_retrieval SHAPES_DIR --unfoldings | --partial\n");
    return 2;
  }
  if (std::string(argv[2]) == "--unfoldings") return compare_unfoldings(argv[1]);
  if (std::string(argv[2]) == "--partial") return partial_queries(argv[1]);
  const fs::path shapes = argv[1], db = argv[2];
  std::size_t count = 10000, queries = 40;
  std::vector<std::size_t> prefilters;
  for (int a = 3; a < argc; ++a) {
    const std::string arg = argv[a];
    if (arg == "--count" && a + 1 < argc) count = std::stoul(argv[++a]);
    else if (arg == "--queries" && a + 1 < argc) queries = std::stoul(argv[++a]);
    else if (arg == "--prefilter" && a + 1 < argc) prefilters.push_back(std::stoul(argv[++a]));
  }
  if (prefilters.empty()) prefilters = {0, 1000, 300};
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // each table row as it is measured (runs are long)
  try {
    const std::vector<ModelClass> classes = read_model_classes(shapes / "classes.csv");
    std::vector<Mesh> meshes(classes.size());
    tbb::parallel_for(std::size_t{0}, classes.size(), [&](std::size_t i) {
      meshes[i] = read_mesh(shapes / "meshes" / (classes[i].id + ".off")).mesh;
    });
    const SignatureParams params;

    // The development shapes' own signatures: the queries, and the prefilter's cost in NN/FT.
    auto t0 = std::chrono::steady_clock::now();
    std::vector<ShapeEntry> dev(classes.size());
    std::vector<double> dev_seconds(classes.size());
    tbb::parallel_for(std::size_t{0}, classes.size(), [&](std::size_t i) {
      const auto t = std::chrono::steady_clock::now();
      dev[i] = {classes[i].id, classes[i].cls, compute_shape_signature(meshes[i], params)};
      dev_seconds[i] = seconds_since(t);
    });
    std::fprintf(stderr, "development signatures: %.1f s wall, median %.3f s per shape\n", seconds_since(t0),
                 median(dev_seconds));

    // The library.
    ShapeLibrary library = open_library(db, OpenMode::create, {.signature = params});
    std::set<std::string> have;
    for (const ShapeRecord& r : library.list()) have.insert(r.id);
    std::vector<std::size_t> todo;
    for (std::size_t i = 0; i < count; ++i)
      if (!have.count(fmt::format("v{:05}", i))) todo.push_back(i);
    t0 = std::chrono::steady_clock::now();
    for (std::size_t begin = 0; begin < todo.size(); begin += 100) {
      const std::size_t end = std::min(todo.size(), begin + 100);
      std::vector<ShapeWrite> writes(end - begin);
      tbb::parallel_for(begin, end, [&](std::size_t k) {
        const std::size_t i = todo[k], base = i % classes.size();
        const auto t = std::chrono::steady_clock::now();
        const Mesh variant = make_shape_variant(meshes[base], variant_params(i, classes.size()), i);
        ShapeSignature sig = compute_shape_signature(variant, params);
        ShapeWrite& w = writes[k - begin];
        w.record = {.id = fmt::format("v{:05}", i), .cls = classes[base].cls, .path = classes[base].id + ".off (variant)",
                    .content_hash = fmt::format("variant:{}", i), .faces = static_cast<std::uint32_t>(variant.face_count()),
                    .charts = static_cast<std::uint32_t>(sig.charts.size()), .seconds = seconds_since(t), .added = {}};
        w.signature = std::move(sig);
      });
      library.add_or_update(writes);
      std::fprintf(stderr, "\rlibrary: %zu / %zu variants (%.0f s)", begin + (end - begin), todo.size(), seconds_since(t0));
    }
    if (!todo.empty()) std::fprintf(stderr, "\n");
    const double add_seconds = seconds_since(t0);

    t0 = std::chrono::steady_clock::now();
    const std::vector<ShapeEntry> entries = library.load_signatures();
    const double load_seconds = seconds_since(t0);
    const LibraryInfo info = library.info(false);

    std::printf("| library | shapes | bytes per shape | load (s) |\n|---|---|---|---|\n");
    std::printf("| %s | %zu | %.0f | %.2f |\n\n", db.filename().string().c_str(), entries.size(), info.bytes_per_shape,
                load_seconds);
    if (!todo.empty())
      std::printf("Indexed %zu variants in %.0f s: %.2f shapes/s on this machine.\n\n", todo.size(), add_seconds,
                  static_cast<double>(todo.size()) / add_seconds);

    // Query time after the query's own signature, per prefilter; NN (class of the top result).
    std::printf("| prefilter (D2-nearest kept) | median ms per query | p90 ms | NN in the library |\n|---|---|---|---|\n");
    for (std::size_t k : prefilters) {
      std::vector<double> ms;
      std::size_t hits = 0;
      for (std::size_t q = 0; q < queries; ++q) {
        const ShapeEntry& query = dev[(q * 37) % dev.size()];
        const auto t = std::chrono::steady_clock::now();
        const Ranking r = rank_shapes(query.signature, entries, {.top = 10, .prefilter = k});
        ms.push_back(1e3 * seconds_since(t));
        hits += !r.results.empty() && entries[r.results[0].entry].cls == query.cls;
      }
      std::sort(ms.begin(), ms.end());
      std::printf("| %s | %.1f | %.1f | %.2f |\n", k == 0 ? "none (all)" : std::to_string(k).c_str(), median(ms),
                  ms[std::min(ms.size() - 1, ms.size() * 9 / 10)], static_cast<double>(hits) / static_cast<double>(queries));
    }

    // The prefilter's cost on the development shapes: every shape a query against the other 199,
    // candidates outside the D2-nearest K ranked after the others (at +inf).
    std::printf("\n| prefilter on the 200 (K of 199) | NN | FT | ST | DCG |\n|---|---|---|---|---|\n");
    for (std::size_t k : {std::size_t{0}, std::size_t{100}, std::size_t{50}, std::size_t{20}}) {
      DistanceMatrix m;
      for (const ShapeEntry& e : dev) m.ids.push_back(e.id);
      m.values.assign(dev.size() * dev.size(), 0.0);
      tbb::parallel_for(std::size_t{0}, dev.size(), [&](std::size_t i) {
        std::vector<ShapeEntry> others;
        std::vector<std::size_t> index;
        for (std::size_t j = 0; j < dev.size(); ++j)
          if (j != i) others.push_back(dev[j]), index.push_back(j);
        const Ranking r = rank_shapes(dev[i].signature, others, {.top = 0, .prefilter = k});
        for (std::size_t j = 0; j < dev.size(); ++j) m.values[i * dev.size() + j] = j == i ? 0.0 : 1e30;
        for (const RankedShape& s : r.results) m.values[i * dev.size() + index[s.entry]] = s.distance;
      });
      const RetrievalEvaluation e = evaluate_retrieval(m, classes);
      std::printf("| %s | %.3f | %.3f | %.3f | %.3f |\n", k == 0 ? "none" : std::to_string(k).c_str(), e.overall.nn,
                  e.overall.ft, e.overall.st, e.overall.dcg);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_retrieval: %s\n", e.what());
    return 2;
  }
  return 0;
}
