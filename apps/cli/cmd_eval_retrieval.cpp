// `reebshape eval-retrieval --distances D.csv --classes classes.csv ...`: the retrieval statistics of
// the Princeton Shape Benchmark (Shilane et al. 2004, as its psbTable computes them) for a distance
// matrix: NN, first and second tier, E-measure, DCG per class and overall, the E-measure's cap, a
// precision-recall curve; a table, a JSON file ("reebshape.eval-retrieval/1") and a picture.
// Definitions: retrieval_metrics.hpp and docs/retrieval.md.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "graph_options.hpp"
#include "reebshape/common/error.hpp"
#include "reebshape/eval/retrieval_metrics.hpp"
#include "reebshape/io/csv.hpp"
#include "reebshape/io/distance_matrix.hpp"
#include "reebshape/io/write_mesh.hpp"
#if REEBSHAPE_HAVE_RENDER
#include "reebshape/render/plot.hpp"
#include "reebshape/render/render.hpp"
#endif

namespace reebshape::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct EvalRetrievalOptions {
  std::string distances, classes, queries, output, png;
  std::size_t min_class_size = 2;
};

/// --queries: a file of ids (one per line, or comma-separated) when it names one, else a comma list.
std::vector<std::string> read_queries(const std::string& arg) {
  std::vector<std::string> ids;
  if (fs::is_regular_file(arg)) {
    for (const CsvRow& row : read_csv(arg).rows)
      for (const std::string& cell : row.cells)
        if (!cell.empty()) ids.push_back(cell);
    if (ids.empty()) throw InputError(arg + ": no query ids");
    return ids;
  }
  for (const CsvRow& row : parse_csv(arg, "--queries").rows)
    for (const std::string& cell : row.cells)
      if (!cell.empty()) ids.push_back(cell);
  if (ids.empty()) throw InputError("--queries: no ids (give a file of ids or a comma list)");
  return ids;
}

json number(double v) {
  return std::isfinite(v) ? json(v) : json(nullptr);
}

json scores_json(const RetrievalScores& s, double e_cap) {
  return json{{"nn", number(s.nn)}, {"ft", number(s.ft)},   {"st", number(s.st)},
              {"e", number(s.e)},   {"dcg", number(s.dcg)}, {"e_cap", number(e_cap)}};
}

std::string cell(double v) {
  return std::isnan(v) ? std::string("-") : fmt::format("{:.3f}", v);
}

void print_row(const std::string& label, const std::string& models, std::size_t queries,
               const RetrievalScores& s, double e_cap) {
  fmt::print("  {:<18} {:>6} {:>7} {:>6} {:>6} {:>6} {:>6} {:>6} {:>6}\n", label, models, queries, cell(s.nn),
             cell(s.ft), cell(s.st), cell(s.e), cell(s.dcg), cell(e_cap));
}

}  // namespace

Runner add_eval_retrieval_command(CLI::App& app, const Context& ctx) {
  auto o = std::make_shared<EvalRetrievalOptions>();
  app.add_option("--distances", o->distances, "distance matrix CSV: header id,<id1>,...; rows <id>,<d...>")
      ->required();
  app.add_option("--classes", o->classes, "CSV of model_id,class (every id of the matrix needs one)")
      ->required();
  app.add_option("--queries", o->queries, "score these queries only: a file of ids, or a comma list");
  app.add_option("-o,--output", o->output, "write the results as JSON (reebshape.eval-retrieval/1)");
  app.add_option("--min-class-size", o->min_class_size,
                 "skip the queries of smaller classes (default 2: singletons only; psbTable's means: 3)");
#if REEBSHAPE_HAVE_RENDER
  app.add_option("--png", o->png, "picture of the precision-recall curve");
#endif
  return [o, &ctx]() {
    Stopwatch clock;
    check_output_dir(o->output);
    check_output_dir(o->png);
    const DistanceMatrix matrix = read_distance_matrix(o->distances);
    const std::vector<ModelClass> classes = read_model_classes(o->classes);
    RetrievalParams params;
    params.min_class_size = o->min_class_size;
    if (!o->queries.empty()) params.queries = read_queries(o->queries);
    log_step(ctx, "read", clock);
    const RetrievalEvaluation ev = evaluate_retrieval(matrix, classes, params);
    if (ev.per_query.empty())
      throw InputError(
          fmt::format("{}: no query to score ({} model(s); every query's class has fewer than {})",
                      o->distances, matrix.size(), std::max<std::size_t>(o->min_class_size, 2)));
    const double seconds = clock.seconds();

    fmt::print("{} models, {} classes, {} queries ({} skipped), E over the top {}, {:.2f} s\n", matrix.size(),
               ev.per_class.size(), ev.per_query.size(), ev.skipped.size(), ev.e_cutoff, seconds);
    fmt::print("  {:<18} {:>6} {:>7} {:>6} {:>6} {:>6} {:>6} {:>6} {:>6}\n", "class", "models", "queries",
               "NN", "FT", "ST", "E", "DCG", "E cap");
    for (const ClassRetrieval& c : ev.per_class)
      print_row(c.name, std::to_string(c.count), c.queries, c.scores, c.e_cap);
    std::size_t scored_classes = 0;
    for (const ClassRetrieval& c : ev.per_class) scored_classes += c.queries > 0;
    print_row("mean of " + plural(scored_classes, "class", "classes"), "", ev.per_query.size(), ev.macro,
              ev.e_cap_macro);
    print_row("mean of queries", "", ev.per_query.size(), ev.overall, ev.e_cap);
    if (!ev.skipped.empty()) {
      std::string list;
      for (std::size_t i = 0; i < ev.skipped.size() && i < 10; ++i)
        list += (i ? ", " : "") + matrix.ids[ev.skipped[i]];
      fmt::print("  skipped: {} query(ies) of classes with fewer than {} models: {}{}\n", ev.skipped.size(),
                 std::max<std::size_t>(o->min_class_size, 2), list, ev.skipped.size() > 10 ? ", ..." : "");
    }

    // Everything is computed before anything is written, so a failure leaves no partial output.
    std::string png;
#if REEBSHAPE_HAVE_RENDER
    if (!o->png.empty()) {
      PlotParams plot;
      plot.title = fmt::format("precision-recall, {} queries", ev.per_query.size());
      plot.x_label = "recall";
      plot.y_label = "precision (interpolated)";
      // Room above the line of a perfect ranking (precision 1), which would lie on the frame.
      plot.x_min = 0, plot.x_max = 1, plot.y_min = 0, plot.y_max = 1.05;
      PlotSeries series;
      series.label = fmt::format("mean of queries (DCG {:.3f})", ev.overall.dcg);
      series.x = ev.pr_curve.recall;
      series.y = ev.pr_curve.precision;
      series.markers = true;
      plot.series.push_back(std::move(series));
      const std::vector<std::uint8_t> bytes = encode_png(render_plot(plot));
      png.assign(reinterpret_cast<const char*>(bytes.data()), bytes.size());
    }
#endif
    if (!o->output.empty()) {
      json jclasses = json::array();
      for (const ClassRetrieval& c : ev.per_class) {
        json j{{"class", c.name}, {"models", c.count}, {"queries", c.queries}};
        j.update(scores_json(c.scores, c.e_cap));
        jclasses.push_back(std::move(j));
      }
      json jqueries = json::array();
      for (const QueryRetrieval& q : ev.per_query) {
        json j{{"id", matrix.ids[q.model]}, {"class", ev.per_class[q.cls].name}};
        j.update(scores_json(q.scores, q.e_cap));
        jqueries.push_back(std::move(j));
      }
      json skipped = json::array();
      for (const std::size_t row : ev.skipped) skipped.push_back(matrix.ids[row]);
      json precision = json::array();
      for (const double p : ev.pr_curve.precision) precision.push_back(number(p));
      const json out{{"format", "reebshape.eval-retrieval/1"},
                     {"distances", o->distances},
                     {"classification", o->classes},
                     {"models", matrix.size()},
                     {"queries", ev.per_query.size()},
                     {"skipped_queries", std::move(skipped)},
                     {"min_class_size", std::max<std::size_t>(o->min_class_size, 2)},
                     {"e_cutoff", ev.e_cutoff},
                     {"seconds", seconds},
                     {"overall", scores_json(ev.overall, ev.e_cap)},
                     {"macro", scores_json(ev.macro, ev.e_cap_macro)},
                     {"classes", std::move(jclasses)},
                     {"per_query", std::move(jqueries)},
                     {"pr_curve",
                      {{"interpolation", "max precision at recall >= r"},
                       {"recall", ev.pr_curve.recall},
                       {"precision", std::move(precision)}}}};
      write_file_atomically(o->output, out.dump(1) + "\n");
    }
    if (!png.empty()) write_file_atomically(o->png, png);
    return 0;
  };
}

}  // namespace reebshape::cli
