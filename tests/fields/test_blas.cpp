// The BLAS found at run time, and heat solvers factorized and queried from several threads at
// once. scripts/test-blas runs this under the reference BLAS and both Debian OpenBLAS builds
// (the single-threaded one fails these without the serialization in blas_info.hpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "reebshape/fields/blas_info.hpp"
#include "reebshape/fields/geodesic_heat.hpp"
#include "reebshape/mesh/generators.hpp"
#include "reebshape/mesh/topology.hpp"

namespace reebshape {
namespace {

TEST(Blas, DetectsTheLoadedLibrary) {
  const BlasInfo& info = blas_info();
  std::printf("[ measured ] BLAS: %s (%s)\n", blas_description(info).c_str(), info.library.c_str());
  EXPECT_FALSE(info.library.empty()) << "CHOLMOD is linked, so some library defines dgemm_";
  EXPECT_EQ(&info, &blas_info()) << "detected once";
  if (info.openblas_parallel < 0) {
    EXPECT_TRUE(info.openblas_config.empty());
    EXPECT_TRUE(info.thread_safe) << "only OpenBLAS's single-threaded build is known unsafe";
  } else {
    EXPECT_NE(info.openblas_config.find("OpenBLAS"), std::string::npos) << info.openblas_config;
    EXPECT_EQ(info.thread_safe, info.openblas_parallel != 0);
    // Debian's serial package says so in its configuration string.
    if (info.openblas_config.find("SINGLE_THREADED") != std::string::npos) {
      EXPECT_FALSE(info.thread_safe);
    }
  }
  EXPECT_EQ(blas_description(info).find("serialized") != std::string::npos, !info.thread_safe);
  EXPECT_EQ(static_cast<bool>(lock_blas_if_unsafe()), !info.thread_safe);
}

// An open cylinder: boundary, so each solver runs all three factorizations (heat, Dirichlet heat,
// Poisson) side by side; 4 solvers at once put up to 2 x 3 of them on the BLAS together.
TEST(Blas, SolversFactorizedAndQueriedInParallelAgree) {
  const Mesh mesh = make_cylinder(160, 100);  // 32k faces
  const Topology topology = compute_topology(mesh);
  HeatGeodesicParams params;
  params.intrinsic_delaunay = false;
  const std::vector<std::uint32_t> sources = {0, static_cast<std::uint32_t>(mesh.vertex_count() / 2)};
  const std::vector<double> expected = HeatGeodesicSolver(mesh, topology, params).distance(sources);
  const double scale = *std::max_element(expected.begin(), expected.end());
  ASSERT_GT(scale, 0);

  constexpr int kThreads = 4;
  std::vector<std::vector<double>> got(kThreads);
  std::vector<std::exception_ptr> errors(kThreads);
  std::vector<std::thread> threads;
  for (int i = 0; i < kThreads; ++i)
    threads.emplace_back([&, i] {
      try {
        const HeatGeodesicSolver solver(mesh, topology, params);
        for (int q = 0; q < 3; ++q) got[i] = solver.distance(sources);
      } catch (...) {
        errors[i] = std::current_exception();
      }
    });
  for (std::thread& t : threads) t.join();
  for (int i = 0; i < kThreads; ++i) {
    if (errors[i]) {
      try {
        std::rethrow_exception(errors[i]);
      } catch (const std::exception& e) {
        ADD_FAILURE() << "solver " << i << ": " << e.what();
      }
      continue;
    }
    ASSERT_EQ(got[i].size(), expected.size());
    double worst = 0;
    for (std::size_t v = 0; v < expected.size(); ++v)
      worst = std::max(worst, std::abs(got[i][v] - expected[v]));
    // A threaded BLAS may block its sums differently from one call to the next; a race is O(1).
    EXPECT_LE(worst, 1e-9 * scale) << "solver " << i;
  }
}

}  // namespace
}  // namespace reebshape
