/// \file
/// Internal to the library (namespace detail): its parallel loops, in one place (oneTBB underneath).
///
/// Contract: every block of a loop writes only its own items (or its own thread's workspace, fully
/// reset per item): no reduction across blocks, no shared accumulator, no packed bits shared
/// between items (std::vector<bool>). Then results are the same bits whatever the number of
/// threads, the partitioning or the schedule (tests/skeleton/determinism_test.cpp checks it).
///
/// Under ThreadSanitizer the fork and the join of each loop are announced to it: Debian's oneTBB
/// is not instrumented, so TSan cannot see that the work before a loop happens before its blocks
/// and the blocks before the code after it. The blocks get no edge between them, so a race between
/// two blocks is still reported (the REEBSHAPE_TSAN build, tests/tsan/).
/// Header only; used by the modules that link TBB (fields and those above it).
#pragma once

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>

#include <cstddef>

#if defined(__SANITIZE_THREAD__)
#define REEBSHAPE_TSAN_ANNOTATIONS 1
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer)
#define REEBSHAPE_TSAN_ANNOTATIONS 1
#endif
#endif

#ifdef REEBSHAPE_TSAN_ANNOTATIONS
extern "C" void __tsan_acquire(void* addr);
extern "C" void __tsan_release(void* addr);
#endif

namespace reebshape::detail {

/// What this thread did so far happens before what follows happens_after(sync) on any thread.
inline void happens_before([[maybe_unused]] void* sync) {
#ifdef REEBSHAPE_TSAN_ANNOTATIONS
  __tsan_release(sync);
#endif
}
inline void happens_after([[maybe_unused]] void* sync) {
#ifdef REEBSHAPE_TSAN_ANNOTATIONS
  __tsan_acquire(sync);
#endif
}

/// body(begin, end) over blocks of [0, n) of about `grain` items, in parallel (see the contract
/// above). Throws what a body throws.
template <class Body>
void parallel_blocks(std::size_t n, std::size_t grain, const Body& body) {
  char fork = 0, join = 0;  // TSan sync addresses, distinct so that blocks stay unordered
  happens_before(&fork);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, grain),
                    [&](const tbb::blocked_range<std::size_t>& range) {
                      happens_after(&fork);
                      body(range.begin(), range.end());
                      happens_before(&join);
                    });
  happens_after(&join);
}

/// Runs the functions side by side (tbb::parallel_invoke), with the same contract.
template <class... F>
void parallel_invoke(const F&... functions) {
  char fork = 0, join = 0;
  happens_before(&fork);
  tbb::parallel_invoke([&] {
    happens_after(&fork);
    functions();
    happens_before(&join);
  }...);
  happens_after(&join);
}

}  // namespace reebshape::detail
