#include "reebshape/segment/creases.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <queue>

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include "reebshape/common/error.hpp"
#include "reebshape/mesh/analysis.hpp"
#include "reebshape/mesh/normals.hpp"
#include "reebshape/mesh/vec3.hpp"

namespace reebshape {
namespace {

using u32 = std::uint32_t;

}  // namespace

CreasePatches crease_patches(const Mesh& mesh, const Topology& topology, const CreaseParams& params) {
  const std::size_t nf = mesh.face_count();
  CreasePatches out;
  std::vector<double> theta;
  out.concavity = face_concavity(mesh, topology, params.concavity, &theta);
  const std::vector<double>& conc = out.concavity;

  // Patches of faces outside the bands, through shared edges.
  std::vector<u32> patch(nf, kInvalid);
  std::vector<double> patch_area;
  std::vector<u32> stack;
  for (std::size_t f0 = 0; f0 < nf; ++f0) {
    if (patch[f0] != kInvalid || conc[f0] > params.threshold) continue;
    const u32 id = static_cast<u32>(patch_area.size());
    patch_area.push_back(0);
    patch[f0] = id;
    stack.assign(1, static_cast<u32>(f0));
    while (!stack.empty()) {
      const u32 x = stack.back();
      stack.pop_back();
      patch_area[id] += triangle_area(mesh, x);
      for (const u32 e : topology.face_edges[x]) {
        if (e == kInvalid) continue;
        for (const u32 y : topology.edge_faces.row(e))
          if (patch[y] == kInvalid && conc[y] <= params.threshold) {
            patch[y] = id;
            stack.push_back(y);
          }
      }
    }
  }
  std::vector<double> component_area(topology.component_count, 0);
  for (std::size_t f = 0; f < nf; ++f) component_area[topology.face_component[f]] += triangle_area(mesh, f);
  std::vector<u32> patch_component(patch_area.size(), 0);
  for (std::size_t f = 0; f < nf; ++f)
    if (patch[f] != kInvalid) patch_component[patch[f]] = topology.face_component[f];
  // Integrated mean curvature of each patch from its inner edges, and its boundary's length.
  std::vector<double> patch_curvature(patch_area.size(), 0), patch_boundary(patch_area.size(), 0);
  for (std::size_t e = 0; e < topology.edges.size(); ++e) {
    const auto faces = topology.edge_faces.row(e);
    const double length = norm(mesh.positions[topology.edges[e][0]] - mesh.positions[topology.edges[e][1]]);
    const bool inner = faces.size() == 2 && patch[faces[0]] == patch[faces[1]] && patch[faces[0]] != kInvalid;
    if (inner) {
      patch_curvature[patch[faces[0]]] -= 0.5 * theta[e] * length;
      continue;
    }
    for (const u32 f : faces)
      if (patch[f] != kInvalid) patch_boundary[patch[f]] += length;
  }
  std::vector<bool> seed(patch_area.size());
  std::vector<std::size_t> seeds(topology.component_count, 0);
  for (std::size_t p = 0; p < patch_area.size(); ++p) {
    seed[p] = patch_area[p] >= params.min_area * component_area[patch_component[p]] &&
              patch_curvature[p] >= params.min_convexity * patch_boundary[p];
    if (seed[p]) ++seeds[patch_component[p]];
  }

  // Components with two seeds or more are flooded from their seeds in increasing concavity
  // (ties by face id: deterministic); the others stay whole.
  std::vector<u32> label(nf, kInvalid);
  using Item = std::pair<double, u32>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> heap;
  const auto push_neighbours = [&](u32 x) {
    for (const u32 e : topology.face_edges[x]) {
      if (e == kInvalid) continue;
      for (const u32 y : topology.edge_faces.row(e))
        if (label[y] == kInvalid) heap.push({conc[y], y});
    }
  };
  for (std::size_t f = 0; f < nf; ++f)
    if (patch[f] != kInvalid && seed[patch[f]] && seeds[topology.face_component[f]] >= 2) label[f] = patch[f];
  for (std::size_t f = 0; f < nf; ++f)
    if (label[f] != kInvalid) push_neighbours(static_cast<u32>(f));
  while (!heap.empty()) {
    const u32 x = heap.top().second;
    heap.pop();
    if (label[x] != kInvalid) continue;
    // The labelled neighbour of lowest concavity claims it (the one whose flood reached it).
    double best = std::numeric_limits<double>::infinity();
    for (const u32 e : topology.face_edges[x]) {
      if (e == kInvalid) continue;
      for (const u32 y : topology.edge_faces.row(e))
        if (label[y] != kInvalid && conc[y] < best) best = conc[y], label[x] = label[y];
    }
    push_neighbours(x);
  }
  // What no flood reached (components left whole; pieces joined to the rest by a vertex only):
  // one label per component, apart from the flooded labels.
  const u32 flooded = static_cast<u32>(patch_area.size());
  for (std::size_t f = 0; f < nf; ++f)
    if (label[f] == kInvalid) label[f] = flooded + topology.face_component[f];
  // Compact in face order.
  std::vector<u32> compact(flooded + topology.component_count, kInvalid);
  out.face_patch.resize(nf);
  for (std::size_t f = 0; f < nf; ++f) {
    if (compact[label[f]] == kInvalid) compact[label[f]] = static_cast<u32>(out.patch_count++);
    out.face_patch[f] = compact[label[f]];
  }
  return out;
}

}  // namespace reebshape
