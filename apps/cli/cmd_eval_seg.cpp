// `reebshape eval-seg --meshes DIR --human DIR --candidate DIR ...`: the Princeton 3D Mesh Segmentation
// Benchmark (Chen, Golovinskiy, Funkhouser 2009) over a folder of models. Each candidate (a folder of
// <id>.seg) and each baseline (people leave-one-out, one segment) is scored against every human
// segmentation of each model (seg_metrics.hpp); a table per class and overall, and a JSON file
// ("reebshape.eval-seg/1"). Definitions and edge cases: docs/segmentation_metrics.md.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/task_arena.h>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "reebshape/common/error.hpp"
#include "reebshape/io/csv.hpp"
#include "reebshape/io/element_files.hpp"
#include "reebshape/io/read_mesh.hpp"
#include "reebshape/io/write_mesh.hpp"
#include "reebshape/mesh/polygon_labels.hpp"
#include "reebshape/mesh/topology.hpp"
#include "reebshape/eval/seg_metrics.hpp"

namespace reebshape::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct EvalOptions {
  std::string meshes, human, classes, output;
  std::vector<std::string> candidates, names, baselines;
  int jobs = 0;
  bool no_cd = false;
};

/// One row of scores being evaluated: a candidate folder or a baseline.
struct Entry {
  std::string name, kind, source;  // kind: "candidate", "human", "one-segment"
};

/// One model's result for one entry.
struct ModelScore {
  bool missing = false;  ///< candidate has no <id>.seg (or the model has too few humans for the baseline)
  std::string why;       ///< when missing
  AveragedScores scores;
  double segments = kNaN;  ///< segments of the candidate (mean over humans for the human baseline)
};

struct Model {
  std::string id, cls;
  fs::path mesh;
  std::vector<fs::path> humans;
};

/// classes.csv: "model_id,class" lines, an optional header (first line starting with "model_id").
std::map<std::string, std::string> read_classes(const std::string& path) {
  std::map<std::string, std::string> out;
  for (const CsvRow& row : read_csv(path).rows) {
    if (row.line == 1 && row.cells[0] == "model_id") continue;
    if (row.cells.size() != 2 || row.cells[0].empty() || row.cells[1].empty())
      throw_at_line(path, row.line, "expected \"model_id,class\"");
    out[row.cells[0]] = row.cells[1];
  }
  return out;
}

/// Labels per triangle of the mesh: a .seg file holds one label per face of the file (per polygon).
std::vector<std::int32_t> read_labels(const fs::path& path, const Mesh& mesh) {
  return triangle_labels(mesh, read_face_labels(path, source_face_count(mesh)));
}

std::vector<ModelScore> evaluate_model(const Model& model, const std::vector<Entry>& entries,
                                       const SegMetricParams& params) {
  LoadedMesh loaded = read_mesh(model.mesh);
  const Mesh& mesh = loaded.mesh;
  const Topology topology = compute_topology(mesh);
  std::vector<std::vector<std::int32_t>> humans;
  for (const fs::path& p : model.humans) humans.push_back(read_labels(p, mesh));

  std::vector<ModelScore> out(entries.size());
  for (std::size_t e = 0; e < entries.size(); ++e) {
    const Entry& entry = entries[e];
    ModelScore& m = out[e];
    if (entry.kind == "human") {
      if (humans.size() < 2) {
        m.missing = true;
        m.why = "fewer than two human segmentations";
        continue;
      }
      m.scores = human_baseline(mesh, topology, humans, params);
      double segments = 0;
      for (const auto& h : humans) segments += static_cast<double>(count_segments(h));
      m.segments = segments / static_cast<double>(humans.size());
    } else if (entry.kind == "one-segment") {
      const std::vector<std::int32_t> one(mesh.face_count(), 0);
      m.scores = score_against_references(mesh, topology, one, humans, params);
      m.segments = 1;
    } else {
      const fs::path seg = fs::path(entry.source) / (model.id + ".seg");
      if (!fs::exists(seg)) {
        m.missing = true;
        m.why = "no " + seg.filename().string();
        continue;
      }
      const std::vector<std::int32_t> labels = read_labels(seg, mesh);
      m.scores = score_against_references(mesh, topology, labels, humans, params);
      m.segments = static_cast<double>(count_segments(labels));
    }
  }
  return out;
}

/// Means of the per-model numbers over a set of models (CD over the models where it is defined).
struct Summary {
  std::size_t models = 0, missing = 0, cd_undefined_models = 0;
  double ri = kNaN, gce = kNaN, lce = kNaN, hamming = kNaN, rm = kNaN, rf = kNaN, cd = kNaN,
         cd_segeval = kNaN, segments = kNaN;
};

Summary summarize(const std::vector<const ModelScore*>& scores) {
  Summary s;
  double ri = 0, gce = 0, lce = 0, h = 0, rm = 0, rf = 0, cd = 0, cds = 0, seg = 0;
  std::size_t cd_n = 0;
  for (const ModelScore* m : scores) {
    if (m->missing) {
      ++s.missing;
      continue;
    }
    ++s.models;
    const SegmentationScores& x = m->scores.mean;
    ri += x.rand_index_error;
    gce += x.gce;
    lce += x.lce;
    h += x.hamming;
    rm += x.hamming_rm;
    rf += x.hamming_rf;
    seg += m->segments;
    if (std::isnan(x.cut_discrepancy)) {
      ++s.cd_undefined_models;
    } else {
      cd += x.cut_discrepancy;
      cds += x.cut_discrepancy_segeval;
      ++cd_n;
    }
  }
  if (s.models > 0) {
    const double n = static_cast<double>(s.models);
    s.ri = ri / n, s.gce = gce / n, s.lce = lce / n, s.hamming = h / n, s.rm = rm / n, s.rf = rf / n;
    s.segments = seg / n;
  }
  if (cd_n > 0) s.cd = cd / static_cast<double>(cd_n), s.cd_segeval = cds / static_cast<double>(cd_n);
  return s;
}

/// The mean over classes of the class means (each class counts once).
Summary mean_of_classes(const std::vector<Summary>& classes) {
  Summary s;
  const auto mean = [&](auto field) {
    double sum = 0;
    std::size_t n = 0;
    for (const Summary& c : classes)
      if (!std::isnan(c.*field)) sum += c.*field, ++n;
    return n ? sum / static_cast<double>(n) : kNaN;
  };
  for (const Summary& c : classes) {
    s.models += c.models;
    s.missing += c.missing;
    s.cd_undefined_models += c.cd_undefined_models;
  }
  s.ri = mean(&Summary::ri), s.gce = mean(&Summary::gce), s.lce = mean(&Summary::lce);
  s.hamming = mean(&Summary::hamming), s.rm = mean(&Summary::rm), s.rf = mean(&Summary::rf);
  s.cd = mean(&Summary::cd), s.cd_segeval = mean(&Summary::cd_segeval), s.segments = mean(&Summary::segments);
  return s;
}

json number(double v) {
  return std::isfinite(v) ? json(v) : json(nullptr);
}

json summary_json(const Summary& s) {
  return json{{"models", s.models},
              {"missing", s.missing},
              {"cd_undefined_models", s.cd_undefined_models},
              {"rand_index_error", number(s.ri)},
              {"gce", number(s.gce)},
              {"lce", number(s.lce)},
              {"hamming", number(s.hamming)},
              {"hamming_rm", number(s.rm)},
              {"hamming_rf", number(s.rf)},
              {"cut_discrepancy", number(s.cd)},
              {"cut_discrepancy_segeval", number(s.cd_segeval)},
              {"segments", number(s.segments)}};
}

std::string cell(double v) {
  return std::isnan(v) ? std::string("-") : fmt::format("{:.3f}", v);
}

void print_row(const std::string& label, const Summary& s) {
  fmt::print("  {:<16} {:>6} {:>7} {:>7} {:>7} {:>7} {:>7} {:>7} {:>7} {:>7} {:>6}\n", label, s.models,
             s.missing, cell(s.ri), cell(s.gce), cell(s.lce), cell(s.hamming), cell(s.rm), cell(s.rf),
             cell(s.cd), s.segments >= 0 ? fmt::format("{:.1f}", s.segments) : "-");
}

}  // namespace

Runner add_eval_seg_command(CLI::App& app, const Context& ctx) {
  auto o = std::make_shared<EvalOptions>();
  app.add_option("--meshes", o->meshes, "folder of <id>.off meshes")->required();
  app.add_option("--human", o->human, "folder of human segmentations <id>/<id>_<k>.seg")->required();
  app.add_option("--candidate", o->candidates, "folder of <id>.seg to score (repeatable)");
  app.add_option("--name", o->names, "a name for each --candidate, in order (default: the folder's name)");
  app.add_option("--classes", o->classes, "CSV of model_id,class (per-class rows)");
  app.add_option("--baseline", o->baselines, "also score a baseline: human (leave one out), one-segment")
      ->check(CLI::IsMember({"human", "one-segment"}));
  app.add_option("-o,--output", o->output, "write the results as JSON (reebshape.eval-seg/1)");
  app.add_option("--jobs", o->jobs, "worker threads (default: all cores)")->check(CLI::NonNegativeNumber);
  app.add_flag("--no-cd", o->no_cd, "skip the cut discrepancy (the slowest metric)");
  return [o, &ctx]() {
    Stopwatch clock;
    require_folder(o->meshes, "--meshes");
    require_folder(o->human, "--human");
    for (const std::string& c : o->candidates) require_folder(c, "--candidate");
    if (o->names.size() > o->candidates.size())
      throw InputError(fmt::format("{} --name for {} --candidate", o->names.size(), o->candidates.size()));
    std::vector<Entry> entries;
    for (std::size_t i = 0; i < o->candidates.size(); ++i) {
      std::string name = i < o->names.size() ? o->names[i] : fs::path(o->candidates[i]).filename().string();
      if (name.empty()) name = fs::path(o->candidates[i]).parent_path().filename().string();
      entries.push_back({name, "candidate", o->candidates[i]});
    }
    for (const std::string& b : o->baselines)
      if (std::none_of(entries.begin(), entries.end(), [&](const Entry& e) { return e.kind == b; }))
        entries.push_back({b == "human" ? "human (leave one out)" : "one segment", b, ""});
    if (entries.empty()) throw InputError("nothing to score: give --candidate or --baseline");
    const std::map<std::string, std::string> classes =
        o->classes.empty() ? std::map<std::string, std::string>{} : read_classes(o->classes);

    // Models: the human folder's subfolders holding .seg files and having a mesh.
    std::vector<Model> models;
    std::size_t without_mesh = 0;
    for (const auto& d : fs::directory_iterator(o->human)) {
      if (!d.is_directory()) continue;
      Model m;
      m.id = d.path().filename().string();
      for (const auto& f : fs::directory_iterator(d.path()))
        if (f.is_regular_file() && f.path().extension() == ".seg") m.humans.push_back(f.path());
      if (m.humans.empty()) continue;
      std::sort(m.humans.begin(), m.humans.end(), [](const fs::path& a, const fs::path& b) {
        const std::string sa = a.stem().string(), sb = b.stem().string();
        return sa.size() != sb.size() ? sa.size() < sb.size() : sa < sb;
      });
      m.mesh = fs::path(o->meshes) / (m.id + ".off");
      if (!fs::exists(m.mesh)) {
        ++without_mesh;
        ctx.log->warn("{}: human segmentations but no mesh {}", m.id, m.mesh.string());
        continue;
      }
      const auto c = classes.find(m.id);
      m.cls = c != classes.end() ? c->second : (classes.empty() ? "all" : "unclassified");
      models.push_back(std::move(m));
    }
    std::sort(models.begin(), models.end(),
              [](const Model& a, const Model& b) { return id_less(a.id, b.id); });
    if (models.empty())
      throw InputError(fmt::format("{}: no model with human segmentations and a mesh", o->human));

    SegMetricParams params;
    params.cut_discrepancy = !o->no_cd;
    std::vector<std::vector<ModelScore>> results(models.size());
    std::vector<std::exception_ptr> errors(models.size());
    std::atomic<std::size_t> done{0};
    std::mutex progress_mutex;
    Progress progress(ctx, "eval-seg", models.size());
    const int jobs = o->jobs > 0 ? o->jobs : tbb::this_task_arena::max_concurrency();
    tbb::task_arena arena(jobs);
    arena.execute([&] {
      tbb::parallel_for(std::size_t{0}, models.size(), [&](std::size_t i) {
        try {
          results[i] = evaluate_model(models[i], entries, params);
        } catch (...) {
          errors[i] = std::current_exception();
        }
        const std::size_t n = ++done;
        std::lock_guard lock(progress_mutex);
        progress.update(n, models[i].id);
      });
    });
    progress.finish();
    for (const auto& e : errors)
      if (e) std::rethrow_exception(e);  // the first bad file in model order
    const double seconds = clock.seconds();

    // Class order: as the models come (by id).
    std::vector<std::string> class_names;
    for (const Model& m : models)
      if (std::find(class_names.begin(), class_names.end(), m.cls) == class_names.end())
        class_names.push_back(m.cls);

    json jentries = json::array();
    fmt::print("{} models ({} with human segmentations but no mesh), {:.1f} s\n", models.size(), without_mesh,
               seconds);
    for (std::size_t e = 0; e < entries.size(); ++e) {
      const Entry& entry = entries[e];
      std::vector<Summary> per_class;
      std::vector<const ModelScore*> all;
      json jclasses = json::array();
      for (const std::string& cls : class_names) {
        std::vector<const ModelScore*> in;
        for (std::size_t i = 0; i < models.size(); ++i)
          if (models[i].cls == cls) in.push_back(&results[i][e]);
        per_class.push_back(summarize(in));
        json j = summary_json(per_class.back());
        j["class"] = cls;
        jclasses.push_back(std::move(j));
      }
      for (std::size_t i = 0; i < models.size(); ++i) all.push_back(&results[i][e]);
      const Summary by_model = summarize(all), by_class = mean_of_classes(per_class);

      fmt::print("\n{}{}\n", entry.name, entry.source.empty() ? "" : " (" + entry.source + ")");
      fmt::print("  {:<16} {:>6} {:>7} {:>7} {:>7} {:>7} {:>7} {:>7} {:>7} {:>7} {:>6}\n", "class", "models",
                 "missing", "1-RI", "GCE", "LCE", "Hamming", "Rm", "Rf", "CD", "segs");
      for (std::size_t c = 0; c < class_names.size(); ++c) print_row(class_names[c], per_class[c]);
      print_row("mean of classes", by_class);
      print_row("mean of models", by_model);
      if (by_model.missing > 0) {
        std::size_t shown = 0;
        std::string list;
        for (std::size_t i = 0; i < models.size() && shown < 10; ++i)
          if (results[i][e].missing) list += (shown++ ? ", " : "") + models[i].id;
        fmt::print("  missing: {} model(s), scored as missing and left out of the means: {}{}\n",
                   by_model.missing, list, by_model.missing > shown ? ", ..." : "");
      }
      if (by_model.cd_undefined_models > 0 && !o->no_cd)
        fmt::print("  CD undefined (only one of the two has a cut) for every pair of {} model(s)\n",
                   by_model.cd_undefined_models);

      json jmodels = json::array();
      for (std::size_t i = 0; i < models.size(); ++i) {
        const ModelScore& m = results[i][e];
        json j{{"id", models[i].id}, {"class", models[i].cls}, {"references", models[i].humans.size()}};
        if (m.missing) {
          j["status"] = "missing";
          j["reason"] = m.why;
        } else {
          const SegmentationScores& x = m.scores.mean;
          j["status"] = "scored";
          j["pairs"] = m.scores.count;
          j["cd_undefined_pairs"] = m.scores.cd_undefined;
          j["segments"] = m.segments;
          j["rand_index_error"] = number(x.rand_index_error);
          j["gce"] = number(x.gce);
          j["lce"] = number(x.lce);
          j["hamming"] = number(x.hamming);
          j["hamming_rm"] = number(x.hamming_rm);
          j["hamming_rf"] = number(x.hamming_rf);
          j["cut_discrepancy"] = number(x.cut_discrepancy);
          j["cut_discrepancy_segeval"] = number(x.cut_discrepancy_segeval);
        }
        jmodels.push_back(std::move(j));
      }
      jentries.push_back(
          json{{"name", entry.name},
               {"kind", entry.kind},
               {"source", entry.source.empty() ? json(nullptr) : json(entry.source)},
               {"overall",
                {{"mean_of_models", summary_json(by_model)}, {"mean_of_classes", summary_json(by_class)}}},
               {"classes", std::move(jclasses)},
               {"models", std::move(jmodels)}});
    }
    if (!o->output.empty()) {
      const json out{{"format", "reebshape.eval-seg/1"},
                     {"meshes", o->meshes},
                     {"human", o->human},
                     {"classes", o->classes.empty() ? json(nullptr) : json(o->classes)},
                     {"weighting", "reference"},
                     {"cut_discrepancy", !o->no_cd},
                     {"models", models.size()},
                     {"models_without_mesh", without_mesh},
                     {"seconds", seconds},
                     {"entries", std::move(jentries)}};
      write_file_atomically(o->output, out.dump(1) + "\n");
    }
    return 0;
  };
}

}  // namespace reebshape::cli
