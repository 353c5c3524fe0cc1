// Topology from a face list: counting sorts keyed by vertex id, so everything is O(n) except
// tiny per-vertex sorts, and the result is the same for the same input (no hashing).
#include "reebshape/mesh/topology.hpp"

#include <algorithm>
#include <string>

#include "reebshape/common/error.hpp"
#include "reebshape/mesh/memory.hpp"
#include "reebshape/mesh/union_find.hpp"

namespace reebshape {
namespace {

using u32 = std::uint32_t;
using u64 = std::uint64_t;

// Buckets of the counting sorts are about as large as a vertex degree: insertion sort wins.
void sort_small(u64* first, u64* last) {
  if (last - first < 2) return;  // also an empty bucket's null data(): null + 1 is undefined
  if (last - first > 24) {
    std::sort(first, last);
    return;
  }
  for (u64* i = first + 1; i < last; ++i) {
    const u64 x = *i;
    u64* j = i;
    for (; j > first && *(j - 1) > x; --j) *j = *(j - 1);
    *j = x;
  }
}

// counts[i] -> offsets (size n + 1), exclusive prefix sum.
std::vector<u32> prefix_offsets(std::span<const u32> counts) {
  std::vector<u32> offsets = detail::huge_vector<u32>(counts.size() + 1, 0);
  u64 sum = 0;
  for (std::size_t i = 0; i < counts.size(); ++i) {
    offsets[i] = static_cast<u32>(sum);
    sum += counts[i];
  }
  offsets[counts.size()] = static_cast<u32>(sum);
  return offsets;
}

// Scratch for the per-vertex fan computation, reused across vertices.
struct FanScratch {
  std::vector<u32> parent;
  std::vector<u64> items;
};

// Splits the faces around v into fans: proper faces joined across the edges at v that have
// exactly two faces. Afterwards scratch.parent[i] (after find_root) is the smallest local index
// (so the lowest face id) of the fan of vertex_faces.row(v)[i]; a face with a repeated id is a
// fan of its own. Returns the number of fans made of proper faces.
std::size_t fans_at(u32 v, const Mesh& mesh, const Topology& topo, FanScratch& s) {
  const auto faces = topo.vertex_faces.row(v);
  const std::size_t d = faces.size();
  s.parent.resize(d);
  detail::make_sets(s.parent);
  s.items.clear();
  for (std::size_t i = 0; i < d; ++i) {
    const Triangle& t = mesh.triangles[faces[i]];
    if (!is_proper(t)) continue;
    const int k = t[0] == v ? 0 : (t[1] == v ? 1 : 2);
    const auto& fe = topo.face_edges[faces[i]];
    s.items.push_back(u64{fe[k]} << 32 | i);            // side v -> next
    s.items.push_back(u64{fe[(k + 2) % 3]} << 32 | i);  // side previous -> v
  }
  sort_small(s.items.data(), s.items.data() + s.items.size());
  for (std::size_t i = 0; i + 1 < s.items.size(); ++i) {
    const u32 e = static_cast<u32>(s.items[i] >> 32);
    if (e != static_cast<u32>(s.items[i + 1] >> 32)) continue;
    if (topo.edge_faces.row(e).size() != 2) continue;  // no joining across non-manifold edges
    // The smaller index is the root: fan label = lowest face.
    detail::unite_lowest(s.parent, static_cast<u32>(s.items[i]), static_cast<u32>(s.items[i + 1]));
  }
  std::size_t fans = 0;
  for (std::size_t i = 0; i < d; ++i)
    if (detail::find_root(s.parent, static_cast<u32>(i)) == i && is_proper(mesh.triangles[faces[i]])) ++fans;
  return fans;
}

// True if the proper faces around v form a single fan, i.e. are connected across the manifold
// edges at v (half_edge_twin). A small union-find over v's own row of faces: all loads are
// independent, unlike a walk around v, whose every step waits for the previous one.
bool single_fan(u32 v, const Mesh& mesh, const Topology& topo, std::vector<u32>& parent) {
  const auto faces = topo.vertex_faces.row(v);
  const std::size_t d = faces.size();
  parent.resize(d);
  detail::make_sets(parent);
  std::size_t fans = 0;
  for (std::size_t i = 0; i < d; ++i) {
    const u32 f = faces[i];
    const Triangle& t = mesh.triangles[f];
    if (!is_proper(t)) continue;
    ++fans;
    const int c = t[0] == v ? 0 : (t[1] == v ? 1 : 2);
    for (const int side : {c, (c + 2) % 3}) {  // the two sides of f at v
      const u32 h = topo.half_edge_twin[3 * f + side];
      if (h == kInvalid || h / 3 < f) continue;  // each shared edge once, from its lower face
      const u32 j = static_cast<u32>(std::lower_bound(faces.begin(), faces.end(), h / 3) - faces.begin());
      if (detail::unite_lowest(parent, static_cast<u32>(i), j)) --fans;
    }
  }
  return fans <= 1;  // zero: only faces with a repeated id, an empty link
}

// Vertex-sized temporaries share one buffer (fresh memory is costly to touch; see memory.hpp).
struct Scratch {
  explicit Scratch(std::size_t nv) : buffer(detail::huge_vector<u32>(2 * nv, 0)), n(nv) {}
  std::span<u32> first() { return {buffer.data(), n}; }
  std::span<u32> second() { return {buffer.data() + n, n}; }
  std::vector<u32> buffer;
  std::size_t n;
};

void build_vertex_faces(const Mesh& mesh, Topology& topo, Scratch& scratch) {
  const std::size_t nv = mesh.vertex_count(), nf = mesh.face_count();
  const std::span<u32> counts = scratch.first();
  std::fill(counts.begin(), counts.end(), 0);
  for (const Triangle& t : mesh.triangles) {
    ++counts[t[0]];
    if (t[1] != t[0]) ++counts[t[1]];
    if (t[2] != t[0] && t[2] != t[1]) ++counts[t[2]];
  }
  topo.vertex_faces.offsets = prefix_offsets(counts);
  detail::reserve_huge(topo.vertex_faces.values, topo.vertex_faces.offsets[nv]);
  topo.vertex_faces.values.resize(topo.vertex_faces.offsets[nv]);
  const std::span<u32> fill = counts;  // reused as the write cursor of each row
  std::copy(topo.vertex_faces.offsets.begin(), topo.vertex_faces.offsets.end() - 1, fill.begin());
  for (std::size_t f = 0; f < nf; ++f) {  // faces in order: rows come out ascending
    const Triangle& t = mesh.triangles[f];
    topo.vertex_faces.values[fill[t[0]]++] = static_cast<u32>(f);
    if (t[1] != t[0]) topo.vertex_faces.values[fill[t[1]]++] = static_cast<u32>(f);
    if (t[2] != t[0] && t[2] != t[1]) topo.vertex_faces.values[fill[t[2]]++] = static_cast<u32>(f);
  }
}

// Edges, then the non-manifold edges and vertices. Edges are made per lower vertex a, in
// ascending a: the half-edges whose lower end is a are among a's faces (vertex_faces); keyed
// (upper << 32 | 3 * face + side) and sorted locally, they give the edges in lexicographic order
// and each edge's faces ascending. This is the bucket of a counting sort, built on the fly: no
// global sort and no half-edge array.
void build_edges(const Mesh& mesh, Topology& topo) {
  const std::size_t nv = mesh.vertex_count(), nf = mesh.face_count();
  std::size_t sides = 0;
  for (const Triangle& t : mesh.triangles) sides += (t[0] != t[1]) + (t[1] != t[2]) + (t[2] != t[0]);
  topo.face_edges = detail::huge_vector<std::array<u32, 3>>(nf, {kInvalid, kInvalid, kInvalid});
  topo.half_edge_twin = detail::huge_vector<u32>(3 * nf, kInvalid);
  topo.edges.clear();
  detail::reserve_huge(topo.edges, sides / 2 + 1);
  topo.edge_faces.offsets.clear();
  detail::reserve_huge(topo.edge_faces.offsets, sides / 2 + 2);
  topo.edge_faces.offsets.push_back(0);
  topo.edge_faces.values.clear();
  detail::reserve_huge(topo.edge_faces.values, sides);
  std::vector<u64> bucket;
  std::vector<u32> parent;
  std::vector<std::uint8_t> bad = detail::huge_vector<std::uint8_t>(nv, 0);  // on a non-manifold edge
  topo.non_manifold_edges.clear();
  topo.non_manifold_vertices.clear();
  for (u32 a = 0; a < nv; ++a) {
    bucket.clear();
    for (const u32 f : topo.vertex_faces.row(a)) {
      const Triangle& t = mesh.triangles[f];
      for (u32 k = 0; k < 3; ++k) {
        const u32 x = t[k], y = t[(k + 1) % 3];
        if (x == y || std::min(x, y) != a) continue;
        bucket.push_back(u64{std::max(x, y)} << 32 | (3 * f + k));
      }
    }
    u64* const first = bucket.data();
    u64* const last = first + bucket.size();
    sort_small(first, last);
    for (u64* run = first; run < last;) {
      const u32 b = static_cast<u32>(*run >> 32);
      const u32 id = static_cast<u32>(topo.edges.size());
      topo.edges.push_back({a, b});
      u32 last_face = kInvalid;
      u64* const run_begin = run;
      for (; run < last && static_cast<u32>(*run >> 32) == b; ++run) {
        const u32 slot = static_cast<u32>(*run);
        const u32 f = slot / 3;
        topo.face_edges[f][slot % 3] = id;
        // A face with a repeated id has both sides a->b and b->a: list it once.
        if (f != last_face) topo.edge_faces.values.push_back(f);
        last_face = f;
      }
      // Two half-edges of two different faces: both faces are proper (a face with a repeated
      // id puts two half-edges on its edge), so this is a manifold edge.
      if (run - run_begin == 2) {
        const u32 h0 = static_cast<u32>(run_begin[0]), h1 = static_cast<u32>(run_begin[1]);
        if (h0 / 3 != h1 / 3) topo.half_edge_twin[h0] = h1, topo.half_edge_twin[h1] = h0;
      }
      topo.edge_faces.offsets.push_back(static_cast<u32>(topo.edge_faces.values.size()));
      if (topo.edge_faces.offsets.back() - topo.edge_faces.offsets[id] > 2) {
        topo.non_manifold_edges.push_back(id);
        bad[a] = bad[b] = 1;
      }
    }
    // Every edge at a is known now (those to lower vertices came earlier), and a's faces are
    // still in cache: classify a here rather than in a second pass over the faces.
    // Without non-manifold edges every link node has degree <= 2, so the link is one cycle or
    // one path exactly when the proper faces form a single fan.
    if (!topo.vertex_faces.row(a).empty() && (bad[a] || !single_fan(a, mesh, topo, parent)))
      topo.non_manifold_vertices.push_back(a);
  }
}

void build_vertex_vertices(const Mesh& mesh, Topology& topo, Scratch& scratch) {
  const std::size_t nv = mesh.vertex_count();
  // Row v gets the lower neighbours first (edges (a, v), a < v, come before (v, b)), each group
  // in the edges' lexicographic order: rows are ascending without a sort.
  const std::span<u32> counts = scratch.first();
  std::fill(counts.begin(), counts.end(), 0);
  for (const auto& e : topo.edges) ++counts[e[0]], ++counts[e[1]];
  topo.vertex_vertices.offsets = prefix_offsets(counts);
  detail::reserve_huge(topo.vertex_vertices.values, topo.vertex_vertices.offsets[nv]);
  topo.vertex_vertices.values.resize(topo.vertex_vertices.offsets[nv]);
  const std::span<u32> fill = counts;
  std::copy(topo.vertex_vertices.offsets.begin(), topo.vertex_vertices.offsets.end() - 1, fill.begin());
  for (const auto& e : topo.edges) {
    topo.vertex_vertices.values[fill[e[0]]++] = e[1];
    topo.vertex_vertices.values[fill[e[1]]++] = e[0];
  }
}

void build_components(const Mesh& mesh, Topology& topo, Scratch& scratch) {
  const std::size_t nv = mesh.vertex_count(), nf = mesh.face_count();
  // Union-find over vertices (in the shared scratch buffer).
  const std::span<u32> parent = scratch.first();
  detail::make_sets(parent);
  const auto find = [&](u32 x) { return detail::find_root(parent, x); };
  for (const Triangle& t : mesh.triangles)
    detail::unite_lowest(parent, t[0], t[1]), detail::unite_lowest(parent, t[0], t[2]);
  // Components are numbered in the order of their lowest face.
  const std::span<u32> label = scratch.second();
  std::fill(label.begin(), label.end(), kInvalid);
  topo.face_component = detail::huge_vector<u32>(nf, 0);
  u32 count = 0;
  for (std::size_t f = 0; f < nf; ++f) {
    const u32 r = find(mesh.triangles[f][0]);
    if (label[r] == kInvalid) label[r] = count++;
    topo.face_component[f] = label[r];
  }
  topo.component_count = count;
  topo.vertex_component = detail::huge_vector<u32>(nv, 0);
  for (u32 v = 0; v < nv; ++v)
    topo.vertex_component[v] = topo.vertex_faces.row(v).empty() ? kInvalid : label[find(v)];
}

// Pairs the boundary edge ends at each vertex, then follows the pairs. End 2j of boundary edge j
// sits at its first vertex in its face's direction ("out"), end 2j + 1 at its second ("in").
void build_boundary_loops(const Mesh& mesh, Topology& topo, FanScratch& scratch, Scratch& vertex_scratch) {
  const std::size_t nv = mesh.vertex_count();
  topo.boundary_edges.clear();
  for (u32 e = 0; e < topo.edges.size(); ++e)
    if (topo.edge_faces.row(e).size() == 1) topo.boundary_edges.push_back(e);
  const std::size_t nb = topo.boundary_edges.size();
  topo.boundary_loops.clear();
  topo.boundary_loop_closed.clear();
  if (nb == 0) return;

  std::vector<u32> end_vertex(2 * nb);
  for (std::size_t j = 0; j < nb; ++j) {
    const u32 e = topo.boundary_edges[j];
    const u32 f = topo.edge_faces.row(e)[0];
    const Triangle& t = mesh.triangles[f];
    // The first side of f on e gives the direction (a face with a repeated id has both).
    int k = 0;
    while (topo.face_edges[f][k] != e) ++k;
    end_vertex[2 * j] = t[k];
    end_vertex[2 * j + 1] = t[(k + 1) % 3];
  }
  // Ends grouped by vertex (counting sort; ends of a vertex ascending).
  const std::span<u32> counts = vertex_scratch.first();
  std::fill(counts.begin(), counts.end(), 0);
  for (const u32 v : end_vertex) ++counts[v];
  const std::vector<u32> offsets = prefix_offsets(counts);
  std::vector<u32> ends(2 * nb);
  {
    std::vector<u32> fill(offsets.begin(), offsets.end() - 1);
    for (u32 x = 0; x < 2 * nb; ++x) ends[fill[end_vertex[x]]++] = x;
  }

  std::vector<u32> partner(2 * nb, kInvalid);
  std::vector<u64> seq;
  for (u32 v = 0; v < nv; ++v) {
    const u32* first = ends.data() + offsets[v];
    const std::size_t n = offsets[v + 1] - offsets[v];
    if (n < 2) continue;
    if (n == 2) {  // the simple case, whatever the directions (a Möbius seam has two "in")
      partner[first[0]] = first[1];
      partner[first[1]] = first[0];
      continue;
    }
    // Cyclic sequence: per fan (by lowest face), its "out" ends then its "in" ends. Pairing
    // seq[1]-seq[2], seq[3]-seq[4], ..., seq[n-1]-seq[0] joins the "in" end of each fan to the
    // "out" end of the next one, i.e. across the gap between them.
    fans_at(v, mesh, topo, scratch);
    const auto faces = topo.vertex_faces.row(v);
    seq.clear();
    for (std::size_t i = 0; i < n; ++i) {
      const u32 x = first[i];
      const u32 f = topo.edge_faces.row(topo.boundary_edges[x / 2])[0];
      const u32 local = static_cast<u32>(std::lower_bound(faces.begin(), faces.end(), f) - faces.begin());
      const u32 fan = detail::find_root(scratch.parent, local);
      seq.push_back(u64{fan} << 33 | u64{x & 1} << 32 | x);
    }
    std::sort(seq.begin(), seq.end());
    for (std::size_t i = 1; i + 1 < n; i += 2) {
      const u32 a = static_cast<u32>(seq[i]), b = static_cast<u32>(seq[i + 1]);
      partner[a] = b;
      partner[b] = a;
    }
    if (n % 2 == 0) {
      const u32 a = static_cast<u32>(seq[n - 1]), b = static_cast<u32>(seq[0]);
      partner[a] = b;
      partner[b] = a;
    }  // odd: seq[0] stays unpaired and ends an open chain
  }

  std::vector<std::uint8_t> used(nb, 0);
  // Walks from end x across its edge and on through the pairs. Returns true if it came back.
  auto walk = [&](u32 x, std::vector<u32>& loop) {
    const u32 start = x;
    for (;;) {
      loop.push_back(end_vertex[x]);
      used[x / 2] = 1;
      const u32 p = partner[x ^ 1u];
      if (p == kInvalid) {
        loop.push_back(end_vertex[x ^ 1u]);
        return false;
      }
      if (p == start) return true;
      x = p;
    }
  };
  // Open chains first, from their lower unpaired end, so no walk starts in the middle of one.
  for (u32 x = 0; x < 2 * nb; ++x)
    if (partner[x] == kInvalid && !used[x / 2]) {
      topo.boundary_loops.emplace_back();
      walk(x, topo.boundary_loops.back());
      topo.boundary_loop_closed.push_back(false);
    }
  for (u32 j = 0; j < nb; ++j)
    if (!used[j]) {
      topo.boundary_loops.emplace_back();
      walk(2 * j, topo.boundary_loops.back());
      topo.boundary_loop_closed.push_back(true);
    }
}

}  // namespace

std::size_t Topology::boundary_edge_count() const {
  return boundary_edges.size();
}

std::uint32_t Topology::find_edge(std::uint32_t a, std::uint32_t b) const {
  if (a > b) std::swap(a, b);
  const std::array<u32, 2> key{a, b};
  const auto it = std::lower_bound(edges.begin(), edges.end(), key);
  return it != edges.end() && *it == key ? static_cast<u32>(it - edges.begin()) : kInvalid;
}

Topology compute_topology(const Mesh& mesh) {
  const std::size_t nv = mesh.vertex_count(), nf = mesh.face_count();
  // Ids are 32-bit with kInvalid reserved, and a half-edge is addressed as 3 * face + side.
  if (nv >= kInvalid || nf > (u64{kInvalid} - 3) / 3)
    throw Error("mesh too large for 32-bit ids: " + std::to_string(nv) + " vertices, " + std::to_string(nf) +
                " faces");
  for (std::size_t f = 0; f < nf; ++f)
    for (const u32 v : mesh.triangles[f])
      if (v >= nv)
        throw Error("face " + std::to_string(f) + " uses vertex " + std::to_string(v) + " but there are " +
                    std::to_string(nv) + " vertices");

  Topology topo;
  topo.vertex_count = nv;
  topo.face_count = nf;
  Scratch scratch(nv);
  build_vertex_faces(mesh, topo, scratch);
  build_edges(mesh, topo);
  build_vertex_vertices(mesh, topo, scratch);
  build_components(mesh, topo, scratch);
  FanScratch fan_scratch;
  build_boundary_loops(mesh, topo, fan_scratch, scratch);

  topo.orientation = orient_patches(mesh, topo);
  const PatchOrientation& po = topo.orientation;
  topo.component_orientable.assign(topo.component_count, true);
  for (std::size_t p = 0; p < po.patch_orientable.size(); ++p)
    if (!po.patch_orientable[p])
      topo.component_orientable[topo.face_component[po.patch_first_face[p]]] = false;
  return topo;
}

PatchOrientation orient_patches(const Mesh& mesh, const Topology& topo) {
  const std::size_t nf = mesh.face_count();
  PatchOrientation out;
  out.face_patch = detail::huge_vector<u32>(nf, kInvalid);
  out.flip = detail::huge_vector<std::uint8_t>(nf, 0);
  std::vector<u32> queue;
  detail::reserve_huge(queue, nf);
  for (u32 seed = 0; seed < nf; ++seed) {
    if (out.face_patch[seed] != kInvalid || !is_proper(mesh.triangles[seed])) continue;
    const u32 patch = static_cast<u32>(out.patch_first_face.size());
    out.patch_first_face.push_back(seed);
    bool ok = true;
    out.face_patch[seed] = patch;
    queue.assign(1, seed);
    for (std::size_t qi = 0; qi < queue.size(); ++qi) {
      const u32 g = queue[qi];
      const Triangle& tg = mesh.triangles[g];
      for (int k = 0; k < 3; ++k) {
        const u32 twin = topo.half_edge_twin[3 * g + k];
        if (twin == kInvalid) continue;  // not a manifold edge
        const u32 h = twin / 3;
        const int kh = static_cast<int>(twin % 3);
        const Triangle& th = mesh.triangles[h];
        // Consistent orientations traverse a shared edge in opposite directions.
        const bool up_g = (tg[k] < tg[(k + 1) % 3]) != (out.flip[g] != 0);
        const bool up_h_raw = th[kh] < th[(kh + 1) % 3];
        const std::uint8_t want = up_h_raw == up_g ? 1 : 0;
        if (out.face_patch[h] == kInvalid) {
          out.face_patch[h] = patch;
          out.flip[h] = want;
          queue.push_back(h);
        } else if (out.flip[h] != want) {
          ok = false;
        }
      }
    }
    out.patch_orientable.push_back(ok);
  }
  return out;
}

}  // namespace reebshape
