#include "reebshape/fields/blas_info.hpp"

#include <cholmod.h>
#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <system_error>

namespace reebshape {
namespace {

// The object that defines dgemm_ for CHOLMOD: the global scope first (how the dynamic linker
// binds libcholmod's references), then libcholmod's own dependencies (when it was loaded with
// RTLD_LOCAL, as a Python extension module's dependencies are).
void* blas_handle() {
  void* gemm = dlsym(RTLD_DEFAULT, "dgemm_");
  if (!gemm) {
    Dl_info self{};
    if (dladdr(reinterpret_cast<void*>(&cholmod_start), &self) && self.dli_fname)
      if (void* cholmod = dlopen(self.dli_fname, RTLD_LAZY | RTLD_NOLOAD)) {
        gemm = dlsym(cholmod, "dgemm_");
        dlclose(cholmod);
      }
  }
  Dl_info where{};
  if (!gemm || !dladdr(gemm, &where) || !where.dli_fname) return nullptr;
  return dlopen(where.dli_fname, RTLD_LAZY | RTLD_NOLOAD);  // already loaded: only a reference
}

// A function of the loaded OpenBLAS, or null.
template <class F>
F openblas_function(const char* name) {
  void* handle = blas_handle();
  if (!handle) return nullptr;
  void* f = dlsym(handle, name);
  dlclose(handle);  // the library stays loaded: CHOLMOD needs it
  return reinterpret_cast<F>(f);
}

BlasInfo detect_blas() {
  BlasInfo info;
  void* handle = blas_handle();
  if (!handle) return info;  // statically linked or absent: nothing known against it
  Dl_info where{};
  if (void* gemm = dlsym(handle, "dgemm_"); gemm && dladdr(gemm, &where) && where.dli_fname) {
    std::error_code error;
    const auto path = std::filesystem::canonical(where.dli_fname, error);
    info.library = error ? where.dli_fname : path.string();
  }
  // dlsym on a handle also searches its dependencies: Debian's OpenBLAS libblas.so.3 is a thin
  // library over libopenblas.so.0, which defines these.
  using GetConfig = char* (*)();
  using GetParallel = int (*)();
  const auto config = reinterpret_cast<GetConfig>(dlsym(handle, "openblas_get_config"));
  const auto parallel = reinterpret_cast<GetParallel>(dlsym(handle, "openblas_get_parallel"));
  if (config) info.openblas_config = config();
  if (parallel) {
    info.openblas_parallel = parallel();
    info.thread_safe = info.openblas_parallel != 0;
  }
  dlclose(handle);
  return info;
}

}  // namespace

const BlasInfo& blas_info() {
  static const BlasInfo info = detect_blas();
  return info;
}

std::string blas_description(const BlasInfo& info) {
  std::string out = !info.openblas_config.empty() ? info.openblas_config
                    : !info.library.empty()       ? info.library
                                                  : std::string("unknown BLAS");
  if (info.openblas_parallel > 0)
    if (const auto threads = openblas_function<int (*)()>("openblas_get_num_threads"))
      out += ", " + std::to_string(threads()) + (threads() == 1 ? " thread" : " threads");
  if (!info.thread_safe) out += ", calls serialized";
  return out;
}

bool limit_openblas_threads(int n) {
  if (blas_info().openblas_parallel <= 0 || n < 1) return false;
  for (const char* chosen : {"OPENBLAS_NUM_THREADS", "GOTO_NUM_THREADS", "OMP_NUM_THREADS"})
    if (std::getenv(chosen)) return false;
  const auto set = openblas_function<void (*)(int)>("openblas_set_num_threads");
  if (!set) return false;
  set(n);
  return true;
}

std::unique_lock<std::mutex> lock_blas_if_unsafe() {
  static std::mutex mutex;  // process-wide, like the BLAS state it protects
  if (blas_info().thread_safe) return {};
  return std::unique_lock<std::mutex>(mutex);
}

}  // namespace reebshape
