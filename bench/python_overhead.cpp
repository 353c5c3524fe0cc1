// The C++ side of the Python overhead benchmark (bench/run_python.sh): run_pipeline up to the
// skeleton with the library's defaults (the features field, simplification 0.02), as
// `rs.skeleton(m)` runs it, timed around the call only. Prints one line per measured run:
//   cpp <wall seconds> <process CPU seconds> <PipelineResult::seconds.total>
// (the last is the pipeline's own clock: wall minus it is what the call adds around the work).
// after `--warmup` unmeasured runs (the first run in a process pays for page faults, TBB's
// threads and CHOLMOD's set-up, which the Python process pays too, outside its timings).
//
//   bench_python_overhead MESH [--runs N] [--warmup W]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <exception>
#include <string>

#include "reebshape/io/read_mesh.hpp"
#include "reebshape/pipeline/pipeline.hpp"

int main(int argc, char** argv) {
  using namespace reebshape;
  if (argc < 2) {
    std::fprintf(stderr, "usage: bench_python_overhead MESH [--runs N] [--warmup W]\n");
    return 2;
  }
  int runs = 5, warmup = 1;
  for (int i = 2; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    if (flag == "--runs")
      runs = std::atoi(argv[i + 1]);
    else if (flag == "--warmup")
      warmup = std::atoi(argv[i + 1]);
  }
  try {
    const Mesh mesh = read_mesh(argv[1]).mesh;
    const PipelineParams params;
    std::size_t sink = 0;
    for (int r = 0; r < warmup + runs; ++r) {
      const std::clock_t cpu = std::clock();
      const auto start = std::chrono::steady_clock::now();
      const PipelineResult result = run_pipeline(mesh, params, Stage::skeleton);
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      const double cpu_s = static_cast<double>(std::clock() - cpu) / CLOCKS_PER_SEC;
      sink += result.skeleton->joints.size();
      if (r >= warmup) std::printf("cpp %.6f %.6f %.6f\n", s, cpu_s, result.seconds.total);
      std::fflush(stdout);
    }
    return sink == 0 ? 1 : 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_python_overhead: %s\n", e.what());
    return 1;
  }
}
