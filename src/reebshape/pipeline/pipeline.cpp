#include "reebshape/pipeline/pipeline.hpp"

#include <algorithm>
#include <chrono>

#include "reebshape/common/error.hpp"

namespace reebshape {
namespace {

class StepClock {
 public:
  explicit StepClock(const StepObserver& observer) : observer_(observer) {}
  /// Seconds since the last call (or construction), reported to the observer as `step`.
  double lap(std::string_view step) {
    const auto now = std::chrono::steady_clock::now();
    const double s = std::chrono::duration<double>(now - last_).count();
    last_ = now;
    if (observer_) observer_(step, s);
    return s;
  }

 private:
  const StepObserver& observer_;
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

bool has_usable_face(const Mesh& mesh) {
  return std::any_of(mesh.triangles.begin(), mesh.triangles.end(), [](const Triangle& t) {
    return t[0] != t[1] && t[1] != t[2] && t[0] != t[2];
  });
}

}  // namespace

std::string_view stage_name(Stage stage) {
  switch (stage) {
    case Stage::topology:
      return "topology";
    case Stage::field:
      return "field";
    case Stage::graph:
      return "graph";
    case Stage::skeleton:
      return "skeleton";
    case Stage::segmentation:
      return "segmentation";
  }
  return "unknown";
}

ReebSimplifyParams default_skeleton_simplification() {
  ReebSimplifyParams p;
  p.persistence = kSkeletonSimplifyPersistence;
  return p;
}

PipelineResult run_pipeline(const Mesh& mesh, const PipelineParams& params, Stage last,
                            const StepObserver& observer) {
  const auto start = std::chrono::steady_clock::now();
  PipelineResult r;
  StepClock clock(observer);
  const auto done = [&](Stage stage) {
    r.last = stage;
    r.seconds.total = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return stage == last;
  };

  r.topology = compute_topology(mesh);
  r.seconds.topology = clock.lap("topology");
  if (done(Stage::topology)) return r;

  if (!has_usable_face(mesh))
    throw InputError(mesh.face_count() == 0 ? "the mesh has no faces"
                                            : "the mesh has no face with three distinct vertices");
  r.field = compute_field(mesh, r.topology, params.field);
  r.seconds.field = clock.lap("field");
  if (done(Stage::field)) return r;

  r.critical_points = find_critical_points(mesh, r.topology, r.field.field);
  r.seconds.critical_points = clock.lap("critical points");
  r.graph = compute_reeb_graph(mesh, r.topology, r.field.field);
  r.seconds.reeb = clock.lap("reeb graph");
  if (params.simplify.persistence > 0 || params.simplify.min_area > 0) {
    r.simplified = simplify_reeb_graph(r.graph, r.field.field, params.simplify);
    r.seconds.simplify = clock.lap("simplify");
  }
  if (done(Stage::graph)) return r;

  if (r.final_graph().arcs.empty())
    throw InputError("the Reeb graph has no arc (no face spans two values of f)");
  r.skeleton = compute_enhanced_skeleton(mesh, r.topology, r.field.field, r.graph, r.simplification(),
                                         params.skeleton);
  r.seconds.skeleton = clock.lap("skeleton");
  if (done(Stage::skeleton)) return r;

  r.segmentation = segment_mesh(mesh, r.topology, r.field.field, r.graph, r.simplification(), *r.skeleton,
                                params.segmentation);
  r.seconds.segment = clock.lap("segment");
  done(Stage::segmentation);
  return r;
}

const std::vector<std::int32_t>& requested_labels(const Segmentation& s, int level) {
  if (!s.requested_label.empty()) return s.requested_label;
  const std::size_t l = static_cast<std::size_t>(std::clamp<int>(level, 0, static_cast<int>(s.levels.size()) - 1));
  return s.levels[l].face_label;
}

std::size_t segment_count(const std::vector<std::int32_t>& labels) {
  std::int32_t k = 0;
  for (const std::int32_t l : labels) k = std::max(k, l + 1);
  return static_cast<std::size_t>(k);
}

}  // namespace reebshape
