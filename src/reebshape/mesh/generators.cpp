#include "reebshape/mesh/generators.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <unordered_map>

#include "reebshape/common/error.hpp"
#include "reebshape/mesh/topology.hpp"

namespace reebshape {
namespace {

using u32 = std::uint32_t;
using u64 = std::uint64_t;

constexpr double kTwoPi = 2 * std::numbers::pi;

void require(bool ok, const std::string& what) {
  if (!ok) throw Error(what);
}

void finish(Mesh& mesh) {
  mesh.polygon_count = static_cast<u32>(mesh.triangles.size());
}

// Splits the quad a b c d (counter-clockwise) into two triangles.
void add_quad(Mesh& mesh, u32 a, u32 b, u32 c, u32 d) {
  mesh.triangles.push_back({a, b, c});
  mesh.triangles.push_back({a, c, d});
}

}  // namespace

Mesh make_sphere(int subdivisions) {
  require(subdivisions >= 0 && subdivisions <= 10, "sphere subdivisions must be in 0..10");
  const double phi = (1 + std::sqrt(5.0)) / 2;
  Mesh mesh;
  mesh.positions = {{-1, phi, 0},  {1, phi, 0},  {-1, -phi, 0}, {1, -phi, 0}, {0, -1, phi},  {0, 1, phi},
                    {0, -1, -phi}, {0, 1, -phi}, {phi, 0, -1},  {phi, 0, 1},  {-phi, 0, -1}, {-phi, 0, 1}};
  for (Vec3& p : mesh.positions) p = normalized(p);
  mesh.triangles = {{0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                    {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
                    {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (Triangle& t : mesh.triangles) {  // outward whatever the table's convention
    const Vec3 a = mesh.positions[t[0]], b = mesh.positions[t[1]], c = mesh.positions[t[2]];
    if (dot(cross(b - a, c - a), a + b + c) < 0) std::swap(t[1], t[2]);
  }
  // Midpoint subdivision: one new vertex per edge (ids from the topology's sorted edges, so
  // vertices are shared), projected to the sphere; each face becomes four, same orientation.
  for (int level = 0; level < subdivisions; ++level) {
    const Topology topo = compute_topology(mesh);
    const u32 base = static_cast<u32>(mesh.positions.size());
    for (const auto& e : topo.edges)
      mesh.positions.push_back(normalized(mesh.positions[e[0]] + mesh.positions[e[1]]));
    std::vector<Triangle> faces;
    faces.reserve(4 * mesh.triangles.size());
    for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
      const Triangle& t = mesh.triangles[f];
      const u32 m0 = base + topo.face_edges[f][0], m1 = base + topo.face_edges[f][1],
                m2 = base + topo.face_edges[f][2];
      faces.push_back({t[0], m0, m2});
      faces.push_back({m0, t[1], m1});
      faces.push_back({m2, m1, t[2]});
      faces.push_back({m0, m1, m2});
    }
    mesh.triangles = std::move(faces);
  }
  finish(mesh);
  return mesh;
}

Mesh make_torus(int n, int m, double R, double r) {
  require(n >= 3 && m >= 3, "torus needs n >= 3 and m >= 3");
  require(R > r && r > 0, "torus needs R > r > 0");
  Mesh mesh;
  mesh.positions.reserve(static_cast<std::size_t>(n) * m);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) {
      const double u = kTwoPi * i / n, v = kTwoPi * j / m;
      const double w = R + r * std::cos(v);
      mesh.positions.push_back({w * std::cos(u), w * std::sin(u), r * std::sin(v)});
    }
  // (d/du x d/dv) points outward, so (i, j) -> (i+1, j) -> (i+1, j+1) is counter-clockwise.
  const auto vid = [n, m](int i, int j) { return static_cast<u32>((i % n) * m + (j % m)); };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) add_quad(mesh, vid(i, j), vid(i + 1, j), vid(i + 1, j + 1), vid(i, j + 1));
  finish(mesh);
  return mesh;
}

Mesh make_genus_surface(int genus, int resolution) {
  require(genus >= 0 && resolution >= 1, "genus surface needs genus >= 0 and resolution >= 1");
  const long long nx = 2LL * genus + 1, ny = 3, nz = 1, res = resolution;
  // Lattice coordinates (in 1/resolution units) are packed 21 bits each for the vertex dedup.
  require((nx * res) < (1LL << 21) && ny * res < (1LL << 21), "genus surface too large");
  const auto solid = [&](long long x, long long y, long long z) {
    if (x < 0 || y < 0 || z < 0 || x >= nx || y >= ny || z >= nz) return false;
    return !(y == 1 && x % 2 == 1);
  };
  // Corners of the fine quads as packed lattice points, four per quad, counter-clockwise seen
  // from outside (from the solid voxel towards the empty one).
  std::vector<u64> corners;
  const auto pack = [](long long x, long long y, long long z) {
    return static_cast<u64>(x) << 42 | static_cast<u64>(y) << 21 | static_cast<u64>(z);
  };
  for (long long x = 0; x < nx; ++x)
    for (long long y = 0; y < ny; ++y)
      for (long long z = 0; z < nz; ++z) {
        if (!solid(x, y, z)) continue;
        const long long cell[3] = {x, y, z};
        for (int axis = 0; axis < 3; ++axis)
          for (int side = 0; side < 2; ++side) {
            long long nb[3] = {x, y, z};
            nb[axis] += side ? 1 : -1;
            if (solid(nb[0], nb[1], nb[2])) continue;
            // Tangent axes u, v with e_u x e_v = e_axis; the face plane sits at cell + side.
            const int u = (axis + 1) % 3, v = (axis + 2) % 3;
            for (long long i = 0; i < res; ++i)
              for (long long j = 0; j < res; ++j) {
                long long q[4][3];
                const long long du[4] = {i, i + 1, i + 1, i}, dv[4] = {j, j, j + 1, j + 1};
                for (int k = 0; k < 4; ++k) {
                  q[k][axis] = (cell[axis] + side) * res;
                  q[k][u] = cell[u] * res + du[k];
                  q[k][v] = cell[v] * res + dv[k];
                }
                const int order_pos[4] = {0, 1, 2, 3}, order_neg[4] = {0, 3, 2, 1};
                const int* order = side ? order_pos : order_neg;
                for (int k = 0; k < 4; ++k)
                  corners.push_back(pack(q[order[k]][0], q[order[k]][1], q[order[k]][2]));
              }
          }
      }
  std::vector<u64> unique = corners;
  std::sort(unique.begin(), unique.end());
  unique.erase(std::unique(unique.begin(), unique.end()), unique.end());
  Mesh mesh;
  mesh.positions.reserve(unique.size());
  const Vec3 centre{nx / 2.0, ny / 2.0, nz / 2.0};
  const u64 mask = (u64{1} << 21) - 1;
  for (const u64 key : unique) {
    const Vec3 p{static_cast<double>(key >> 42), static_cast<double>((key >> 21) & mask),
                 static_cast<double>(key & mask)};
    mesh.positions.push_back(p / static_cast<double>(res) - centre);
  }
  const auto vertex = [&](u64 key) {
    return static_cast<u32>(std::lower_bound(unique.begin(), unique.end(), key) - unique.begin());
  };
  mesh.triangles.reserve(corners.size() / 2);
  for (std::size_t q = 0; q < corners.size(); q += 4)
    add_quad(mesh, vertex(corners[q]), vertex(corners[q + 1]), vertex(corners[q + 2]),
             vertex(corners[q + 3]));
  finish(mesh);
  return mesh;
}

Mesh make_cylinder(int n, int m) {
  require(n >= 3 && m >= 1, "cylinder needs n >= 3 and m >= 1");
  Mesh mesh;
  for (int j = 0; j <= m; ++j)
    for (int i = 0; i < n; ++i) {
      const double a = kTwoPi * i / n;
      mesh.positions.push_back({std::cos(a), std::sin(a), -1.0 + 2.0 * j / m});
    }
  // (d/dangle x d/dz) points outward.
  const auto vid = [n](int i, int j) { return static_cast<u32>(j * n + i % n); };
  for (int j = 0; j < m; ++j)
    for (int i = 0; i < n; ++i) add_quad(mesh, vid(i, j), vid(i + 1, j), vid(i + 1, j + 1), vid(i, j + 1));
  finish(mesh);
  return mesh;
}

Mesh make_disk(int rings, int sectors) {
  require(rings >= 1 && sectors >= 3, "disk needs rings >= 1 and sectors >= 3");
  Mesh mesh;
  mesh.positions.push_back({0, 0, 0});
  for (int k = 1; k <= rings; ++k)
    for (int i = 0; i < sectors; ++i) {
      const double a = kTwoPi * i / sectors, rad = static_cast<double>(k) / rings;
      mesh.positions.push_back({rad * std::cos(a), rad * std::sin(a), 0});
    }
  const auto vid = [sectors](int k, int i) { return static_cast<u32>(1 + (k - 1) * sectors + i % sectors); };
  for (int i = 0; i < sectors; ++i) mesh.triangles.push_back({0, vid(1, i), vid(1, i + 1)});
  for (int k = 1; k < rings; ++k)
    for (int i = 0; i < sectors; ++i)
      add_quad(mesh, vid(k, i), vid(k + 1, i), vid(k + 1, i + 1), vid(k, i + 1));
  finish(mesh);
  return mesh;
}

Mesh make_mobius(int n, int m) {
  require(n >= 3 && m >= 1, "Möbius strip needs n >= 3 and m >= 1");
  Mesh mesh;
  const double half_width = 0.4;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j <= m; ++j) {
      const double u = kTwoPi * i / n, s = -half_width + 2 * half_width * j / m;
      const double w = 1 + s * std::cos(u / 2);
      mesh.positions.push_back({w * std::cos(u), w * std::sin(u), s * std::sin(u / 2)});
    }
  // Going once around flips the strip: column n is column 0 read backwards.
  const auto vid = [n, m](int i, int j) {
    return i == n ? static_cast<u32>(m - j) : static_cast<u32>(i * (m + 1) + j);
  };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) add_quad(mesh, vid(i, j), vid(i + 1, j), vid(i + 1, j + 1), vid(i, j + 1));
  finish(mesh);
  return mesh;
}

Mesh make_bowtie() {
  Mesh mesh;
  mesh.positions = {{0, 0, 0}, {-1, -1, 0}, {-1.2, 0, 0}, {-1, 1, 0}, {1, 1, 0}, {1.2, 0, 0}, {1, -1, 0}};
  mesh.triangles = {{0, 1, 2}, {0, 2, 3}, {0, 4, 5}, {0, 5, 6}};
  finish(mesh);
  return mesh;
}

Mesh make_nonmanifold_edge() {
  Mesh mesh;
  mesh.positions = {{0, 0, 0}, {1, 0, 0}, {0.5, 1, 0}, {0.5, -0.5, 0.8}, {0.5, -0.5, -0.8}};
  mesh.triangles = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}};
  finish(mesh);
  return mesh;
}

Mesh merge_meshes(const std::vector<Mesh>& parts) {
  Mesh out;
  bool identity = true;
  for (const Mesh& p : parts) identity = identity && p.triangle_polygon.empty();
  u32 polygon_base = 0;
  for (const Mesh& p : parts) {
    const u32 base = static_cast<u32>(out.positions.size());
    out.positions.insert(out.positions.end(), p.positions.begin(), p.positions.end());
    for (std::size_t t = 0; t < p.triangles.size(); ++t) {
      const Triangle& tri = p.triangles[t];
      out.triangles.push_back({tri[0] + base, tri[1] + base, tri[2] + base});
      if (!identity) out.triangle_polygon.push_back(polygon_base + p.polygon_of(t));
    }
    // An empty map means polygon t is triangle t, so the part has at least face_count polygons.
    polygon_base += p.triangle_polygon.empty()
                        ? std::max<u32>(p.polygon_count, static_cast<u32>(p.face_count()))
                        : p.polygon_count;
  }
  out.polygon_count = polygon_base;
  return out;
}

Mesh translated(Mesh mesh, Vec3 offset) {
  for (Vec3& p : mesh.positions) p += offset;
  return mesh;
}

Mesh make_revolution(const std::function<double(double)>& radius, double length, int rings, int sectors) {
  require(rings >= 1 && sectors >= 3, "revolution needs rings >= 1 and sectors >= 3");
  require(std::isfinite(length) && length > 0, "revolution needs a finite length > 0");
  // The profile is sampled densely at z = length sin^2(pi t / 2), which crowds samples at the poles
  // where a rounded end has r ~ sqrt(z): there r(t) is smooth in t, so chords measure arc length well.
  const int dense = std::max(4096, 16 * (rings + 1));
  const auto z_of = [&](double t) {
    const double s = std::sin(std::numbers::pi * t / 2);
    return length * s * s;
  };
  const auto r_of = [&](double t) {
    if (t <= 0 || t >= 1) return 0.0;  // the poles
    const double r = radius(z_of(t));
    require(std::isfinite(r) && r > 0, "revolution radius must be > 0 strictly inside (0, length)");
    return r;
  };
  std::vector<double> arc(dense + 1, 0.0);
  double prev_r = 0, prev_z = 0;
  for (int m = 1; m <= dense; ++m) {
    const double t = static_cast<double>(m) / dense, r = r_of(t), z = z_of(t);
    arc[m] = arc[m - 1] + std::hypot(r - prev_r, z - prev_z);
    prev_r = r;
    prev_z = z;
  }
  Mesh mesh;
  mesh.positions.reserve(static_cast<std::size_t>(rings) * sectors + 2);
  mesh.positions.push_back({0, 0, 0});
  for (int k = 1; k <= rings; ++k) {
    const double target = arc[dense] * k / (rings + 1);
    const auto it = std::upper_bound(arc.begin(), arc.end(), target);
    const int m = std::clamp(static_cast<int>(it - arc.begin()) - 1, 0, dense - 1);
    const double span = arc[m + 1] - arc[m];
    const double frac = span > 0 ? std::clamp((target - arc[m]) / span, 0.0, 1.0) : 0.0;
    const double t = std::clamp((m + frac) / dense, 1e-12, 1 - 1e-12);
    const double z = z_of(t), r = r_of(t);
    for (int i = 0; i < sectors; ++i) {
      const double a = kTwoPi * i / sectors;
      mesh.positions.push_back({r * std::cos(a), r * std::sin(a), z});
    }
  }
  mesh.positions.push_back({0, 0, length});
  // As make_cylinder: (d/dangle x d/dz) points outward; the pole fans close the ends.
  const u32 top = static_cast<u32>(mesh.positions.size() - 1);
  const auto vid = [sectors](int k, int i) { return static_cast<u32>(1 + (k - 1) * sectors + i % sectors); };
  for (int i = 0; i < sectors; ++i) mesh.triangles.push_back({0, vid(1, i + 1), vid(1, i)});
  for (int k = 1; k < rings; ++k)
    for (int i = 0; i < sectors; ++i)
      add_quad(mesh, vid(k, i), vid(k, i + 1), vid(k + 1, i + 1), vid(k + 1, i));
  for (int i = 0; i < sectors; ++i) mesh.triangles.push_back({vid(rings, i), vid(rings, i + 1), top});
  finish(mesh);
  return mesh;
}

std::function<double(double)> capsule_profile(double radius, double length) {
  require(std::isfinite(radius) && std::isfinite(length) && radius > 0 && length >= 2 * radius,
          "capsule needs radius > 0 and length >= 2 * radius");
  return [radius, length](double z) {
    const double d = z < radius ? radius - z : (z > length - radius ? z - (length - radius) : 0.0);
    return std::sqrt(std::max(0.0, radius * radius - d * d));
  };
}

std::function<double(double)> necked_capsule_profile(double radius, double length, double neck_z,
                                                     double neck_depth, double neck_width) {
  require(std::isfinite(neck_z) && neck_depth >= 0 && neck_depth < 1 && neck_width > 0 &&
              std::isfinite(neck_width),
          "necked capsule needs 0 <= neck_depth < 1 and neck_width > 0");
  return [capsule = capsule_profile(radius, length), neck_z, neck_depth, neck_width](double z) {
    const double u = (z - neck_z) / neck_width;
    return capsule(z) * (1 - neck_depth * std::exp(-u * u));
  };
}

std::function<double(double)> cone_profile(double radius, double length) {
  require(std::isfinite(radius) && std::isfinite(length) && radius > 0 && length > 2 * radius,
          "cone needs length > 2 * radius > 0");
  const double sin_a = radius / (length - radius);
  const double tan_a = sin_a / std::sqrt(1 - sin_a * sin_a);
  const double z_tangent = radius * (1 + sin_a);
  return [radius, length, tan_a, z_tangent](double z) {
    if (z >= z_tangent) return std::max(0.0, (length - z) * tan_a);
    const double d = z - radius;
    return std::sqrt(std::max(0.0, radius * radius - d * d));
  };
}

Mesh make_capsule(double radius, double length, int rings, int sectors) {
  return make_revolution(capsule_profile(radius, length), length, rings, sectors);
}

Mesh make_necked_capsule(double radius, double length, double neck_z, double neck_depth, double neck_width,
                         int rings, int sectors) {
  return make_revolution(necked_capsule_profile(radius, length, neck_z, neck_depth, neck_width), length,
                         rings, sectors);
}

Mesh make_cone(double radius, double length, int rings, int sectors) {
  return make_revolution(cone_profile(radius, length), length, rings, sectors);
}

}  // namespace reebshape
