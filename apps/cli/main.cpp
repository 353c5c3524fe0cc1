// reebshape: topological shape analysis of triangle meshes — the command line.
// Exit codes: 0 success, 2 bad input or usage (one line on stderr), 1 any other failure.
#include <cstdio>
#include <exception>
#include <map>
#include <optional>
#include <string>

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include <tbb/global_control.h>
#include <tbb/task_arena.h>

#include "commands.hpp"
#include "context.hpp"
#include "reebshape/common/error.hpp"
#include "reebshape/fields/blas_info.hpp"

// cairo's text rendering makes fontconfig keep its caches for the life of the process; they are
// not leaks of ours, so LeakSanitizer (the sanitizer build of .ci/run) is told to ignore them.
extern "C" const char* __lsan_default_suppressions() {
  return "leak:libfontconfig.so\n";
}

int main(int argc, char** argv) {
  using namespace reebshape;
  cli::Context ctx;
  CLI::App app{"reebshape: enhanced topological skeletons of triangle meshes"};
  app.set_version_flag("--version", "reebshape 0.1.0");
  app.require_subcommand(1);
  app.add_flag("-v,--verbose", ctx.verbosity, "log the timing of each step (-vv: debug)");
  app.add_flag("-q,--quiet", ctx.quiet, "no progress bar, only errors");
  int threads = 0;
  app.add_option("--threads", threads,
                 "threads of the parallel steps (default: all cores); results do not depend on it")
      ->check(CLI::NonNegativeNumber);

  // Subcommands register their options now; the logger they read is set before they run.
  ctx.log = spdlog::stderr_color_st("reebshape");
  std::map<CLI::App*, cli::Runner> runners;
  const auto add = [&](auto&& factory, const char* name, const char* help) {
    CLI::App* sub = app.add_subcommand(name, help);
    runners[sub] = factory(*sub, ctx);
  };
  add(cli::add_info_command, "info", "validate a mesh: topology, defects, genus (--json for a JSON object)");
  add(cli::add_repair_command, "repair", "write a repaired mesh (weld, drop defects, orient)");
  add(cli::add_render_command, "render", "render a mesh to a PNG, optionally coloured by a scalar or labels");
  add(cli::add_field_command, "field",
      "compute a scalar field: height, geodesic distances, feature points, curvature");
  add(cli::add_reeb_command, "reeb",
      "the Reeb graph of a field: JSON, picture, Graphviz, VTK, per-face arcs");
  add(cli::add_skeleton_command, "skeleton",
      "the enhanced topological skeleton: contours, their measures, constrictions, joints and bones");
  add(cli::add_segment_command, "segment",
      "segment a mesh into parts (core, limbs, parts between constrictions) and their hierarchy");
  add(cli::add_segment_all_command, "segment-all", "segment every mesh of a folder (Princeton .seg files)");
  add(cli::add_eval_seg_command, "eval-seg",
      "score segmentations with the Princeton benchmark metrics (Rand Index, GCE, LCE, Hamming, CD)");
  add(cli::add_eval_retrieval_command, "eval-retrieval", "Princeton retrieval scores of a distance matrix");
  add(cli::add_eval_landmarks_command, "eval-landmarks",
      "score the feature points (tips) and articulation contours against hand-placed landmarks");
  add(cli::add_index_command, "index", "the shape library: add, query, matrix, list, remove, info (SQLite)");
  add(cli::add_generate_command, "generate", "write a test surface with known topology");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "reebshape: %s (see --help)\n", e.what());
    return 2;
  }

  // Process-wide, so that every parallel step of the library (and segment-all's arena) honours it.
  std::optional<tbb::global_control> thread_limit;
  if (threads > 0) thread_limit.emplace(tbb::global_control::max_allowed_parallelism, threads);
  // TBB already fills the cores: a threaded OpenBLAS under it would only oversubscribe them.
  limit_openblas_threads(1);

  ctx.log->set_pattern("[%l] %v");
  ctx.log->set_level(ctx.verbosity >= 2   ? spdlog::level::debug
                     : ctx.verbosity == 1 ? spdlog::level::info
                                          : spdlog::level::warn);
  try {
    for (auto& [sub, run] : runners) {
      if (!sub->parsed()) continue;
      if (!thread_limit) return run();
      // In an arena of that size too, so that more threads than cores can be asked for (tests).
      tbb::task_arena arena(threads);
      return arena.execute([&] { return run(); });
    }
    return 2;
  } catch (const InputError& e) {
    std::fprintf(stderr, "reebshape: %s\n", e.what());
    return 2;
  } catch (const Error& e) {
    std::fprintf(stderr, "reebshape: %s\n", e.what());
    return 1;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "reebshape: out of memory\n");
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "reebshape: internal error: %s\n", e.what());
    return 1;
  }
}
