/// \file
/// Which BLAS the Cholesky factorizations run on, found at run time, and whether it may be called
/// from several threads at once (the single-threaded OpenBLAS may not).
///
/// Inputs: the process (the libblas.so.3 it loaded, found with dlsym).
/// Outputs: BlasInfo, a one-line description, and a lock to hold around BLAS calls when they must
/// be serialized.
/// Throws: nothing.
/// Cost: a few dlsym calls on the first call, cached after; an uncontended lock is ~20 ns.
#pragma once

#include <mutex>
#include <string>

namespace reebshape {

/// CHOLMOD calls whatever libblas.so.3 the process loaded: on Debian the system alternative
/// (reference BLAS, OpenBLAS serial or pthread, ...) or LD_LIBRARY_PATH picks it after the build.
/// Most are thread safe (the reference BLAS, OpenBLAS built with threads, MKL, ATLAS, BLIS); the
/// single-threaded OpenBLAS 0.3.x is not unless built with USE_LOCKING=1, which Debian's
/// libopenblas0-serial 0.3.21 is not (concurrent factorizations fail or return wrong factors), and
/// which nothing in the library reports, so every single-threaded OpenBLAS counts as unsafe.
struct BlasInfo {
  std::string library;          ///< the file defining dgemm_, symlinks resolved; empty if not found
  std::string openblas_config;  ///< openblas_get_config(), empty when not OpenBLAS
  int openblas_parallel = -1;   ///< openblas_get_parallel(): 0 serial, 1 pthreads, 2 OpenMP; -1 not OpenBLAS
  bool thread_safe = true;      ///< false: BLAS calls from several threads must be serialized
};

/// Detected on the first call (a few dlsym calls), then cached for the process.
const BlasInfo& blas_info();

/// One line for logs and reports: the OpenBLAS configuration (and its thread count) or the
/// library's path, and ", calls serialized" when they are.
std::string blas_description(const BlasInfo& info);

/// Asks a threaded OpenBLAS for n threads, unless OPENBLAS_NUM_THREADS, GOTO_NUM_THREADS or
/// OMP_NUM_THREADS chose already. Under TBB's own threads a threaded OpenBLAS oversubscribes the
/// cores (its threads also spin between calls): on a 300k-face mesh it costs twice the CPU time
/// of one BLAS thread (docs/benchmarks.md). It changes the BLAS of the whole process, so the
/// library never calls it: programs that own their process (the CLI) may. Returns whether it did.
bool limit_openblas_threads(int n);

/// A process-wide lock when the BLAS is not thread safe, an empty one otherwise. Hold it around
/// every call that reaches the BLAS (CHOLMOD's numeric factorization and solves): one lock for all
/// solvers, since the BLAS's unprotected state is global. Uncontended cost: ~20 ns.
std::unique_lock<std::mutex> lock_blas_if_unsafe();

}  // namespace reebshape
