// CGAL 5.5's SDF segmentation (Triangulated Surface Mesh Segmentation, CGAL/mesh_segmentation.h;
// Shapira et al. 2008, the Shape Diameter Function), the baseline of `reebshape segment-all` on the
// Princeton segmentation benchmark. bench/run_segmentation.sh runs it over the benchmark models.
//
//   seg_cgal_sdf --out DIR [--clusters 5] [--smoothing-lambda 0.26] [--jobs 2] [--times T.csv]
//                MESH_OR_FOLDER...
//
// Each argument is a mesh file (.off .obj .ply .stl, optionally .gz) or a folder, which stands for
// the mesh files directly in it, sorted by name. For each mesh:
//   - it is read by reebshape's reader (reebshape::read_mesh), so face i is the file's face i: the
//     benchmark's .seg files index the OFF file's faces in order. A file with a polygon that is not
//     a triangle is refused (the reader would split it and the labels would no longer be the
//     file's faces);
//   - it is copied into a CGAL::Surface_mesh<Epick::Point_3> (the type of CGAL's
//     segmentation_from_sdf_values_SM_example.cpp), dropping unreferenced vertices; the copy is
//     checked to have exactly the file's faces, same vertices in the same cyclic order, in the same
//     order, else the mesh fails (a face with a repeated vertex, or one Surface_mesh refuses: a
//     non-manifold edge or vertex, or a face oriented against its neighbours);
//   - CGAL::sdf_values(mesh, sdf) then CGAL::segmentation_from_sdf_values(mesh, sdf, ids,
//     clusters, lambda), all other parameters CGAL's defaults (cone angle 2/3 pi, 25 rays,
//     postprocessing on; segment ids, not cluster ids);
//   - DIR/<stem>.seg gets one 0-based segment id per face, one per line, in face order, written
//     atomically (reebshape::write_face_labels: a temporary file renamed over the target).
// Meshes run in parallel, --jobs of them at a time (std::thread; default 2), each on one thread:
// CGAL 5.5's SDF and graph-cut code has no parallel path (no TBB in Surface_mesh_segmentation), and
// its random numbers come from CGAL::Random members seeded with CGAL_DEFAULT_SEED, so runs are
// reproducible and independent across threads.
//
// --times T.csv (written atomically at the end, rows in argument order) has per mesh:
//   mesh, faces, seconds (sdf_seconds + segmentation_seconds: wall clock of the two CGAL calls,
//   reading and copying excluded), sdf_seconds, segmentation_seconds, cpu_seconds (CPU time of the
//   thread during the two calls: what the wall clock would be on an idle core), segments,
//   small_segments (segments whose area is under 1 % of the mesh's area), error (empty when the
//   mesh succeeded). Faces is empty when the file could not be read.
// A mesh that fails is reported on stderr with its name and skipped (no .seg is written); the exit
// status is 1 if any mesh failed, 2 on a usage error, 0 otherwise. Progress goes to stderr.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/helpers.h>
#include <CGAL/mesh_segmentation.h>

#include <time.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "cgal_surface_mesh.hpp"
#include "reebshape/io/element_files.hpp"
#include "reebshape/io/read_mesh.hpp"
#include "reebshape/io/write_mesh.hpp"
#include "reebshape/mesh/mesh.hpp"

namespace {

namespace fs = std::filesystem;
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using SurfaceMesh = CGAL::Surface_mesh<Kernel::Point_3>;
using VertexIndex = SurfaceMesh::Vertex_index;
using FaceIndex = SurfaceMesh::Face_index;
using Clock = std::chrono::steady_clock;

double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

/// CPU seconds of the calling thread so far (the wall clock overstates a run when the machine is
/// shared; this does not).
double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

struct Options {
  fs::path out;
  std::size_t clusters = 5;
  double lambda = 0.26;
  unsigned jobs = 2;
  fs::path times;
  std::vector<fs::path> meshes;
};

struct Result {
  std::size_t faces = 0;
  double sdf_seconds = 0, segmentation_seconds = 0, cpu_seconds = 0;
  std::size_t segments = 0, small_segments = 0;
  std::string error;  // empty: success
  bool read = false;  // the file was read (faces is known)
};

constexpr const char* kUsage =
    "usage: seg_cgal_sdf --out DIR [--clusters 5] [--smoothing-lambda 0.26] [--jobs 2] [--times T.csv]\n"
    "                    MESH_OR_FOLDER...\n";

bool is_mesh_file(const fs::path& p) {
  fs::path q = p;
  if (q.extension() == ".gz") q = q.stem();
  const std::string e = q.extension().string();
  return e == ".off" || e == ".obj" || e == ".ply" || e == ".stl";
}

/// "1" for "1.off" and "1.off.gz".
std::string stem_of(const fs::path& p) {
  fs::path q = p.filename();
  if (q.extension() == ".gz") q = q.stem();
  return q.stem().string();
}

/// Copies the mesh into `sm` with face i = triangle i; "" on success, else why not.
std::string to_surface_mesh(const reebshape::Mesh& mesh, SurfaceMesh& sm) {
  if (mesh.face_count() == 0) return "no faces";
  if (!mesh.triangle_polygon.empty() || mesh.polygon_count != mesh.face_count())
    return "the file has polygons that are not triangles (" + std::to_string(mesh.polygon_count) +
           " polygons, " + std::to_string(mesh.face_count()) +
           " triangles): labels would not index the file's faces";
  for (std::size_t f = 0; f < mesh.face_count(); ++f)
    if (!reebshape::is_proper(mesh.triangles[f]))
      return "face " + std::to_string(f) + " has a repeated vertex";
  for (const reebshape::Vec3& p : mesh.positions)
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
      return "a vertex has a non-finite coordinate";
  std::size_t first_refused = 0;
  std::vector<VertexIndex> vmap;
  const std::size_t refused = reebshape::bench::copy_to_surface_mesh(mesh, sm, &first_refused, &vmap);
  if (refused > 0)
    return "CGAL's Surface_mesh refused " + std::to_string(refused) + " of " +
           std::to_string(mesh.face_count()) + " faces (first: face " + std::to_string(first_refused) +
           "; a non-manifold edge or vertex, or inconsistent orientation): its face order would "
           "not be the file's";
  // The face order check: Surface_mesh face i must be triangle i, same vertices, same cycle.
  if (sm.number_of_faces() != mesh.face_count())
    return "the Surface_mesh has " + std::to_string(sm.number_of_faces()) + " faces, the file " +
           std::to_string(mesh.face_count());
  for (std::size_t f = 0; f < mesh.face_count(); ++f) {
    const FaceIndex fi(static_cast<SurfaceMesh::size_type>(f));
    const reebshape::Triangle& t = mesh.triangles[f];
    std::vector<VertexIndex> got;
    for (const VertexIndex v : CGAL::vertices_around_face(sm.halfedge(fi), sm)) got.push_back(v);
    bool same = got.size() == 3;
    if (same) {
      const auto at = std::find(got.begin(), got.end(), vmap[t[0]]);
      same = at != got.end();
      if (same) {
        std::rotate(got.begin(), at, got.end());
        same = got[1] == vmap[t[1]] && got[2] == vmap[t[2]];
      }
    }
    if (!same)
      return "Surface_mesh face " + std::to_string(f) + " is not the file's face " + std::to_string(f);
  }
  if (!CGAL::is_triangle_mesh(sm)) return "not a triangle mesh after conversion";
  return "";
}

Result run_one(const fs::path& path, const Options& opt) {
  Result r;
  reebshape::Mesh mesh;
  try {
    mesh = reebshape::read_mesh(path).mesh;
  } catch (const std::exception& e) {
    r.error = std::string("read: ") + e.what();
    return r;
  }
  r.faces = mesh.face_count();
  r.read = true;
  SurfaceMesh sm;
  if (std::string problem = to_surface_mesh(mesh, sm); !problem.empty()) {
    r.error = std::move(problem);
    return r;
  }
  try {
    auto sdf = sm.add_property_map<FaceIndex, double>("f:sdf", 0.0).first;
    auto ids = sm.add_property_map<FaceIndex, std::size_t>("f:segment", 0).first;
    const double c0 = thread_cpu_seconds();
    const auto t0 = Clock::now();
    CGAL::sdf_values(sm, sdf);
    r.sdf_seconds = since(t0);
    const auto t1 = Clock::now();
    r.segments = CGAL::segmentation_from_sdf_values(sm, sdf, ids, opt.clusters, opt.lambda);
    r.segmentation_seconds = since(t1);
    r.cpu_seconds = thread_cpu_seconds() - c0;

    std::vector<std::int32_t> labels(mesh.face_count());
    std::vector<double> segment_area(r.segments, 0.0);
    double total = 0;
    for (std::size_t f = 0; f < mesh.face_count(); ++f) {
      const std::size_t id = ids[FaceIndex(static_cast<SurfaceMesh::size_type>(f))];
      if (id >= r.segments)
        throw std::runtime_error("CGAL gave face " + std::to_string(f) + " segment " + std::to_string(id) +
                                 " of " + std::to_string(r.segments));
      labels[f] = static_cast<std::int32_t>(id);
      const reebshape::Triangle& t = mesh.triangles[f];
      const reebshape::Vec3 &a = mesh.positions[t[0]], &b = mesh.positions[t[1]], &c = mesh.positions[t[2]];
      const double ux = b.x - a.x, uy = b.y - a.y, uz = b.z - a.z;
      const double vx = c.x - a.x, vy = c.y - a.y, vz = c.z - a.z;
      const double cx = uy * vz - uz * vy, cy = uz * vx - ux * vz, cz = ux * vy - uy * vx;
      const double area = 0.5 * std::sqrt(cx * cx + cy * cy + cz * cz);
      segment_area[id] += area;
      total += area;
    }
    for (const double a : segment_area) r.small_segments += a < 0.01 * total;
    reebshape::write_face_labels(opt.out / (stem_of(path) + ".seg"), labels);
  } catch (const std::exception& e) {
    r.error = std::string("CGAL segmentation: ") + e.what();
  }
  return r;
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"') out += '"';
    out += c == '\n' || c == '\r' ? ' ' : c;
  }
  return out + "\"";
}

bool parse_args(int argc, char** argv, Options& opt) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> const char* { return i + 1 < argc ? argv[++i] : nullptr; };
    if (a == "-h" || a == "--help") {
      std::fputs(kUsage, stdout);
      std::exit(0);
    } else if (a == "--out" || a == "--times") {
      const char* v = value();
      if (!v) return false;
      (a == "--out" ? opt.out : opt.times) = v;
    } else if (a == "--clusters" || a == "--jobs") {
      const char* v = value();
      if (!v) return false;
      char* end = nullptr;
      const long n = std::strtol(v, &end, 10);
      if (*end != '\0' || n < 1) return false;
      if (a == "--clusters")
        opt.clusters = static_cast<std::size_t>(n);
      else
        opt.jobs = static_cast<unsigned>(n);
    } else if (a == "--smoothing-lambda") {
      const char* v = value();
      if (!v) return false;
      char* end = nullptr;
      opt.lambda = std::strtod(v, &end);
      if (*end != '\0' || !std::isfinite(opt.lambda) || opt.lambda < 0) return false;
    } else if (a.rfind("--", 0) == 0) {
      return false;
    } else {
      std::error_code ec;
      if (fs::is_directory(a, ec)) {
        std::vector<fs::path> found;
        for (const fs::directory_entry& e : fs::directory_iterator(a))
          if (e.is_regular_file() && is_mesh_file(e.path())) found.push_back(e.path());
        std::sort(found.begin(), found.end());
        opt.meshes.insert(opt.meshes.end(), found.begin(), found.end());
      } else {
        opt.meshes.push_back(a);
      }
    }
  }
  return !opt.out.empty() && !opt.meshes.empty();
}

}  // namespace

int main(int argc, char** argv) {
  Options opt;
  if (!parse_args(argc, argv, opt)) {
    std::fputs(kUsage, stderr);
    return 2;
  }
  std::error_code ec;
  fs::create_directories(opt.out, ec);
  if (ec) {
    std::fprintf(stderr, "seg_cgal_sdf: cannot create %s: %s\n", opt.out.c_str(), ec.message().c_str());
    return 2;
  }

  const std::size_t n = opt.meshes.size();
  std::vector<Result> results(n);
  std::atomic<std::size_t> next{0}, done{0};
  std::mutex print;
  auto worker = [&] {
    for (std::size_t i; (i = next.fetch_add(1)) < n;) {
      results[i] = run_one(opt.meshes[i], opt);
      const Result& r = results[i];
      const std::size_t k = ++done;
      const std::lock_guard<std::mutex> lock(print);
      if (r.error.empty())
        std::fprintf(
            stderr,
            "seg_cgal_sdf [%zu/%zu] %s: %zu faces, %zu segments (%zu under 1 %% of the area), %.3f s\n", k, n,
            opt.meshes[i].c_str(), r.faces, r.segments, r.small_segments,
            r.sdf_seconds + r.segmentation_seconds);
      else
        std::fprintf(stderr, "seg_cgal_sdf [%zu/%zu] %s: FAILED: %s\n", k, n, opt.meshes[i].c_str(),
                     r.error.c_str());
    }
  };
  const auto t0 = Clock::now();
  const unsigned jobs = static_cast<unsigned>(std::min<std::size_t>(opt.jobs, n));
  std::vector<std::thread> threads;
  for (unsigned j = 1; j < jobs; ++j) threads.emplace_back(worker);
  worker();
  for (std::thread& t : threads) t.join();
  const double wall = since(t0);

  std::size_t failed = 0;
  for (const Result& r : results) failed += !r.error.empty();
  if (!opt.times.empty()) {
    std::string csv =
        "mesh,faces,seconds,sdf_seconds,segmentation_seconds,cpu_seconds,segments,small_segments,error\n";
    char buf[256];
    for (std::size_t i = 0; i < n; ++i) {
      const Result& r = results[i];
      csv += csv_field(opt.meshes[i].string());
      if (r.error.empty())
        std::snprintf(buf, sizeof buf, ",%zu,%.6f,%.6f,%.6f,%.6f,%zu,%zu,", r.faces,
                      r.sdf_seconds + r.segmentation_seconds, r.sdf_seconds, r.segmentation_seconds,
                      r.cpu_seconds, r.segments, r.small_segments);
      else if (r.read)
        std::snprintf(buf, sizeof buf, ",%zu,,,,,,,", r.faces);
      else
        std::snprintf(buf, sizeof buf, ",,,,,,,,");
      csv += buf;
      csv += csv_field(r.error) + "\n";
    }
    try {
      reebshape::write_file_atomically(opt.times, csv);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "seg_cgal_sdf: %s\n", e.what());
      return 1;
    }
  }
  std::fprintf(stderr, "seg_cgal_sdf: %zu meshes, %zu failed, %.1f s wall clock on %u threads\n", n, failed,
               wall, jobs);
  return failed > 0 ? 1 : 0;
}
