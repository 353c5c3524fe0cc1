// CGAL 5.5's mean curvature flow skeleton (Tagliasacchi et al. 2012;
// CGAL/Mean_curvature_flow_skeletonization.h), the peer of `reebshape skeleton`, on one mesh.
// bench/run_skeleton.sh runs this next to `reebshape skeleton` on the same files and prints the
// markdown table; this program only times CGAL.
//
//   bench_skeleton_cgal MESH [--repeat N]     (N = 1 by default; 0: read and check only)
//
// The mesh is read by reebshape's own reader (so both sides see the same data; .off .obj .ply
// .stl, optionally .gz) and copied into a CGAL::Surface_mesh<Simple_cartesian<double>::Point_3>
// (the type of CGAL's MCF_Skeleton_sm_example.cpp). Each repetition runs the whole
// `CGAL::extract_mean_curvature_flow_skeleton(mesh, skeleton)` with default parameters into a new
// Skeleton, each in a child process forked after reading (so every run starts from the same
// state). Prints one JSON line:
//   {"mesh":..., "faces":..., "vertices":..., "read_seconds":..., "convert_seconds":...,
//    "seconds":[...], "median":..., "cpu_seconds":[...], "cpu_median":...,
//    "skeleton_vertices":..., "skeleton_edges":..., "peak_rss_mb":...}
// (seconds: wall clock of each call; cpu_seconds: user + system CPU time of the process during
// it; read/convert: reebshape's reader, then the copy into the Surface_mesh.)
// CGAL needs a closed triangle mesh: when the mesh has boundary edges, non-manifold edges or
// vertices, is not orientable, or CGAL refuses a face, the line is {"mesh":..., "error":...} and
// the exit status is 0 (so a script can go on). Unreferenced vertices are dropped (they are not
// part of the surface; CGAL would keep them as isolated vertices).
#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/helpers.h>
#include <CGAL/extract_mean_curvature_flow_skeleton.h>

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "cgal_surface_mesh.hpp"
#include "proc_status.hpp"
#include "reebshape/io/read_mesh.hpp"
#include "reebshape/mesh/analysis.hpp"
#include "reebshape/mesh/topology.hpp"

namespace {

using Kernel = CGAL::Simple_cartesian<double>;
using SurfaceMesh = CGAL::Surface_mesh<Kernel::Point_3>;
using Skeletonization = CGAL::Mean_curvature_flow_skeletonization<SurfaceMesh>;
using Skeleton = Skeletonization::Skeleton;
using Clock = std::chrono::steady_clock;

double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", c);
      out += buf;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

using reebshape::bench::status_kb;

/// User + system CPU seconds of this process so far.
double cpu_seconds() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
}

/// The median as JSON ("null" for no runs).
std::string median(std::vector<double> v) {
  if (v.empty()) return "null";
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return std::to_string(n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]));
}

/// The JSON line of a mesh CGAL cannot take (faces < 0: not read).
int fail(const std::string& mesh, long long faces, const std::string& what) {
  const std::string f = faces < 0 ? "" : ",\"faces\":" + std::to_string(faces);
  std::printf("{\"mesh\":%s%s,\"error\":%s}\n", json_string(mesh).c_str(), f.c_str(),
              json_string(what).c_str());
  return 0;
}

/// Why CGAL's skeletonization cannot take this mesh, or "" if it can.
std::string closed_manifold_problem(const reebshape::Mesh& mesh) {
  if (mesh.face_count() == 0) return "no faces";
  const reebshape::Topology topology = reebshape::compute_topology(mesh);
  const reebshape::MeshReport r = reebshape::analyze_mesh(mesh, topology);
  std::string what;
  auto add = [&](std::size_t n, const char* name) {
    if (n == 0) return;
    if (!what.empty()) what += ", ";
    what += std::to_string(n) + " " + name;
  };
  add(r.boundary_edges, "boundary edges");
  add(r.non_manifold_edges, "non-manifold edges");
  add(r.non_manifold_vertices, "non-manifold vertices");
  std::size_t improper = 0;
  for (const reebshape::Triangle& t : mesh.triangles) improper += !reebshape::is_proper(t);
  add(improper, "faces with a repeated vertex");
  if (!r.orientable) add(1, "non-orientable component(s)");
  if (what.empty()) return "";
  return "not a closed manifold triangle mesh (CGAL's skeletonization needs one): " + what;
}

}  // namespace

int main(int argc, char** argv) {
  std::string path;
  int repeat = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--repeat" && i + 1 < argc) {
      repeat = std::atoi(argv[++i]);
    } else if (a == "-h" || a == "--help") {
      std::printf("usage: bench_skeleton_cgal MESH [--repeat N]\n");
      return 0;
    } else if (path.empty() && a.rfind("--", 0) != 0) {
      path = a;
    } else {
      std::fprintf(stderr, "usage: bench_skeleton_cgal MESH [--repeat N]\n");
      return 2;
    }
  }
  if (path.empty() || repeat < 0) {
    std::fprintf(stderr, "usage: bench_skeleton_cgal MESH [--repeat N]   (N >= 0)\n");
    return 2;
  }

  // Reading: reebshape's reader, then the copy into a Surface_mesh, timed apart.
  reebshape::Mesh mesh;
  const auto t_read = Clock::now();
  try {
    mesh = reebshape::read_mesh(path).mesh;
  } catch (const std::exception& e) {
    return fail(path, -1, std::string("read: ") + e.what());
  }
  const double read_seconds = since(t_read);

  const auto faces = static_cast<long long>(mesh.face_count());
  if (const std::string problem = closed_manifold_problem(mesh); !problem.empty())
    return fail(path, faces, problem);

  const auto t_convert = Clock::now();
  SurfaceMesh sm;
  const std::size_t refused = reebshape::bench::copy_to_surface_mesh(mesh, sm);
  const double convert_seconds = since(t_convert);
  if (refused > 0)
    return fail(path, faces,
                "CGAL's Surface_mesh refused " + std::to_string(refused) + " faces (non-manifold)");
  if (!CGAL::is_closed(sm) || !CGAL::is_triangle_mesh(sm))
    return fail(path, faces, "not a closed triangle mesh after conversion");

  // Each run in a child forked from this state: the same input every time, the memory peak is
  // the run's own and a crash is reported instead of ending the program. (CGAL's result is not
  // fully reproducible even so: on the grid-like generated surfaces the skeleton's vertex count
  // varies by a few percent between runs, apparently with the memory layout.)
  std::vector<double> seconds, cpu;
  std::size_t skel_vertices = 0, skel_edges = 0;
  long peak_kb = status_kb("VmHWM");
  for (int r = 0; r < repeat; ++r) {
    int fds[2];
    if (pipe(fds) != 0) return fail(path, faces, "pipe failed");
    std::fflush(stdout);
    std::fflush(stderr);
    const pid_t pid = fork();
    if (pid < 0) return fail(path, faces, "fork failed");
    if (pid == 0) {
      close(fds[0]);
      Skeleton skeleton;
      const double c0 = cpu_seconds();
      const auto t0 = Clock::now();
      CGAL::extract_mean_curvature_flow_skeleton(sm, skeleton);
      const double wall = since(t0), used = cpu_seconds() - c0;
      char buf[256];
      const int n = std::snprintf(buf, sizeof buf, "%.9f %.9f %zu %zu %ld\n", wall, used,
                                  static_cast<std::size_t>(boost::num_vertices(skeleton)),
                                  static_cast<std::size_t>(boost::num_edges(skeleton)), status_kb("VmHWM"));
      _exit(write(fds[1], buf, static_cast<std::size_t>(n)) == n ? 0 : 1);
    }
    close(fds[1]);
    std::string out;
    char buf[256];
    for (ssize_t n; (n = read(fds[0], buf, sizeof buf)) > 0;) out.append(buf, static_cast<std::size_t>(n));
    close(fds[0]);
    int status = 0;
    waitpid(pid, &status, 0);
    double wall = 0, used = 0;
    long kb = 0;
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 ||
        std::sscanf(out.c_str(), "%lf %lf %zu %zu %ld", &wall, &used, &skel_vertices, &skel_edges, &kb) != 5)
      return fail(path, faces,
                  WIFSIGNALED(status) ? "CGAL run killed by signal " + std::to_string(WTERMSIG(status))
                                      : "CGAL run failed (exit " + std::to_string(WEXITSTATUS(status)) + ")");
    seconds.push_back(wall);
    cpu.push_back(used);
    peak_kb = std::max(peak_kb, kb);
    std::fprintf(stderr, "bench_skeleton_cgal %s: run %d/%d %.3f s (%zu skeleton vertices)\n", path.c_str(),
                 r + 1, repeat, seconds.back(), skel_vertices);
  }

  auto list = [](const std::vector<double>& v) {
    std::string out;
    for (const double x : v) {
      if (!out.empty()) out += ',';
      out += std::to_string(x);
    }
    return out;
  };
  std::printf(
      "{\"mesh\":%s,\"faces\":%zu,\"vertices\":%zu,\"read_seconds\":%.6f,\"convert_seconds\":%.6f,"
      "\"seconds\":[%s],\"median\":%s,\"cpu_seconds\":[%s],\"cpu_median\":%s,\"skeleton_vertices\":%zu,"
      "\"skeleton_edges\":%zu,"
      "\"peak_rss_mb\":%.1f}\n",
      json_string(path).c_str(), mesh.face_count(), static_cast<std::size_t>(sm.number_of_vertices()),
      read_seconds, convert_seconds, list(seconds).c_str(), median(seconds).c_str(), list(cpu).c_str(),
      median(cpu).c_str(), skel_vertices, skel_edges, static_cast<double>(peak_kb) / 1024.0);
  return 0;
}
