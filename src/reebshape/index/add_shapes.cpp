#include "reebshape/index/add_shapes.hpp"

#include <algorithm>
#include <chrono>
#include <fstream>
#include <iterator>
#include <map>
#include <new>

#include <fmt/format.h>
#include <tbb/parallel_pipeline.h>
#include <tbb/task_arena.h>

#include "reebshape/common/error.hpp"
#include "reebshape/common/parallel.hpp"
#include "reebshape/io/read_mesh.hpp"

namespace reebshape {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

/// What the parallel stage leaves for the writing stage, per file.
struct Computed {
  AddOutcome outcome;
  std::optional<ShapeWrite> write;  ///< nothing to write for a failure or an unchanged record
};

/// A message that names the file (the readers' do; a signature's may not).
std::string naming(const std::string& path, const std::string& message) {
  return message.starts_with(path) ? message : fmt::format("{}: {}", path, message);
}

Computed compute(const MeshToAdd& mesh, const std::string& id, const std::map<std::string, ShapeRecord>& stored,
                 const SignatureParams& params) {
  const Clock::time_point start = Clock::now();
  Computed c;
  AddOutcome& o = c.outcome;
  o.id = id;
  o.path = fs::absolute(mesh.path).lexically_normal().string();
  const std::string shown = mesh.path.string();
  try {
    const std::string hash = file_content_hash(mesh.path);
    const auto it = stored.find(id);
    const ShapeRecord* old = it == stored.end() ? nullptr : &it->second;
    ShapeRecord record;
    record.id = id;
    record.cls = mesh.cls ? *mesh.cls : (old ? old->cls : std::string());
    record.path = o.path;
    record.content_hash = hash;
    if (old && old->content_hash == hash) {
      o.status = AddStatus::unchanged;
      o.faces = old->faces;
      o.charts = old->charts;
      if (old->cls != record.cls || old->path != record.path) {
        o.record_changed = true;
        c.write = ShapeWrite{std::move(record), std::nullopt};
      }
    } else {
      const Mesh m = read_mesh(mesh.path).mesh;
      ShapeSignature signature = compute_shape_signature(m, params);
      o.status = old ? AddStatus::updated : AddStatus::added;
      o.faces = signature.faces;
      o.charts = static_cast<std::uint32_t>(signature.charts.size());
      record.faces = o.faces;
      record.charts = o.charts;
      record.seconds = seconds_since(start);
      c.write = ShapeWrite{std::move(record), std::move(signature)};
    }
  } catch (const InputError& e) {
    o.status = AddStatus::failed;
    o.input_error = true;
    o.message = naming(shown, e.what());
  } catch (const Error& e) {
    o.status = AddStatus::failed;
    o.message = naming(shown, e.what());
  } catch (const std::bad_alloc&) {
    o.status = AddStatus::failed;
    o.message = fmt::format("{}: out of memory", shown);
  } catch (const std::exception& e) {
    o.status = AddStatus::failed;
    o.message = fmt::format("{}: internal error: {}", shown, e.what());
  }
  o.seconds = seconds_since(start);
  return c;
}

}  // namespace

std::string_view add_status_name(AddStatus status) {
  switch (status) {
    case AddStatus::added: return "added";
    case AddStatus::updated: return "updated";
    case AddStatus::unchanged: return "unchanged";
    case AddStatus::failed: return "failed";
  }
  return "?";
}

std::string file_content_hash(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(fmt::format("{}: cannot open", path.string()));
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw InputError(fmt::format("{}: cannot read", path.string()));
  return content_hash(std::string_view(bytes));
}

AddSummary add_meshes(ShapeLibrary& library, std::span<const MeshToAdd> meshes, const AddParams& params,
                      const AddObserver& observer) {
  const Clock::time_point start = Clock::now();
  require_same_params(library, params.signature);

  // Ids up front: one file per id (the same path twice counts once).
  std::vector<std::size_t> todo;
  std::vector<std::string> ids(meshes.size());
  std::map<std::string, std::size_t> first_of;
  for (std::size_t i = 0; i < meshes.size(); ++i) {
    ids[i] = mesh_stem(meshes[i].path);
    const auto [it, inserted] = first_of.emplace(ids[i], i);
    if (inserted) {
      todo.push_back(i);
      continue;
    }
    const fs::path& other = meshes[it->second].path;
    if (fs::absolute(other).lexically_normal() != fs::absolute(meshes[i].path).lexically_normal())
      throw InputError(fmt::format("{} and {}: the same id \"{}\" (a shape's id is its file stem)", other.string(),
                                   meshes[i].path.string(), ids[i]));
  }
  std::map<std::string, ShapeRecord> stored;
  for (ShapeRecord& r : library.list()) stored.emplace(r.id, std::move(r));

  AddSummary summary;
  summary.outcomes.resize(todo.size());
  std::vector<Computed> computed(todo.size());
  std::vector<ShapeWrite> pending;
  Clock::time_point last_commit = Clock::now();
  const std::size_t batch = std::max<std::size_t>(params.batch, 1);
  const auto flush = [&] {
    if (!pending.empty()) {
      library.add_or_update(pending);
      ++summary.transactions;
      pending.clear();
    }
    last_commit = Clock::now();
  };

  // A pipeline, not parallel.hpp's loops: results are written as they come, in any order, while
  // the next signatures are computed. TBB is not instrumented, so the hand-offs are told to
  // ThreadSanitizer as parallel.hpp does: set-up -> every stage; file k's computation -> its
  // write; each serial stage's run -> its next run; the last write -> what follows.
  const int jobs = params.jobs > 0 ? params.jobs : tbb::this_task_arena::max_concurrency();
  char fork = 0, input = 0, output = 0;
  detail::happens_before(&fork);
  tbb::task_arena arena(jobs);
  arena.execute([&] {
    std::size_t next = 0, done = 0;
    const auto produce = [&](tbb::flow_control& control) -> std::size_t {
      detail::happens_after(&fork);
      detail::happens_after(&input);
      if (next == todo.size()) control.stop();
      const std::size_t k = next++;
      detail::happens_before(&input);
      return k;
    };
    const auto work = [&](std::size_t k) {
      detail::happens_after(&fork);
      const std::size_t i = todo[k];
      computed[k] = compute(meshes[i], ids[i], stored, params.signature);
      detail::happens_before(&computed[k]);
      return k;
    };
    // One call at a time touches the connection and the batch.
    const auto write = [&](std::size_t k) {
      detail::happens_after(&fork);
      detail::happens_after(&computed[k]);
      detail::happens_after(&output);
      Computed& c = computed[k];
      if (c.write) pending.push_back(std::move(*c.write));
      c.write.reset();
      summary.outcomes[k] = std::move(c.outcome);
      ++done;
      if (observer) observer(summary.outcomes[k], done, todo.size());
      if (pending.size() >= batch || seconds_since(last_commit) >= params.batch_seconds) flush();
      detail::happens_before(&output);
    };
    tbb::parallel_pipeline(static_cast<std::size_t>(2 * jobs),
                           tbb::make_filter<void, std::size_t>(tbb::filter_mode::serial_in_order, produce) &
                               tbb::make_filter<std::size_t, std::size_t>(tbb::filter_mode::parallel, work) &
                               tbb::make_filter<std::size_t, void>(tbb::filter_mode::serial_out_of_order, write));
  });
  detail::happens_after(&output);
  flush();

  for (const AddOutcome& o : summary.outcomes) {
    switch (o.status) {
      case AddStatus::added: ++summary.added; break;
      case AddStatus::updated: ++summary.updated; break;
      case AddStatus::unchanged: ++summary.unchanged; break;
      case AddStatus::failed: ++summary.failed; break;
    }
  }
  summary.seconds = seconds_since(start);
  return summary;
}

}  // namespace reebshape
