// A counting global allocator for the "no allocation in the step loop" tests. It replaces the
// global operator new/delete of the test executable that includes it (include it in exactly
// one source file of an executable); only the counter is added.
#pragma once

#include <atomic>
#include <cstdlib>
#include <new>

#include "core/simulate.h"

namespace smacfit::testing {
inline std::atomic<long> g_allocations{0};

// An observer that only counts the steps (it must not allocate itself).
class CountingObserver : public StepObserver {
 public:
  void record(const StepRecord&) override { ++count; }
  long count = 0;
};

// A run of `scenario` and the heap allocations it made, from the engine's set-up to its result.
struct CountedRun {
  long allocations = 0;
  SimulationResult result;
};
inline CountedRun run_counting_allocations(const Scenario& scenario,
                                           StepObserver* observer = nullptr) {
  CountedRun run;
  const long before = g_allocations.load();
  run.result = simulate(scenario, observer);
  run.allocations = g_allocations.load() - before;
  return run;
}
}  // namespace smacfit::testing

// Out of line (noinline) so that GCC's -Wmismatched-new-delete does not pair an inlined free()
// with the library's operator new at call sites.
[[gnu::noinline]] void* operator new(std::size_t size) {
  smacfit::testing::g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
[[gnu::noinline]] void* operator new[](std::size_t size) {
  smacfit::testing::g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
[[gnu::noinline]] void operator delete(void* p) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete[](void* p) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete(void* p, std::size_t) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
