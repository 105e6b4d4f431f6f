// SPDX-License-Identifier: MIT
// Zero heap allocations per steady-state solve.
//
// Replaces the global operator new/delete (every form) with counting versions and, with glibc, also counts
// malloc/calloc/realloc, which the SUNDIALS C code (KINSOL, N_Vector, dense matrix) would use. A Solver is
// built and warmed up, then every phase below must allocate nothing:
//   warm      1000 try_solve calls with slip moving in small steps (fixed load)
//   load      1000 try_solve calls with slip and load both moving
//   cold      100 reset() + try_solve: the rest state and a direct solve or continuation
//   newload   100 reset() + try_solve with a new load each time
//   fold      20 try_solve at slips 0.60..0.79, past the end of the branch (no equilibrium): the failure path
//   table     1000 TabulatedWheel::evaluate at slips of both halves, past the end and outside the box, and 100
//             towed(); then the batch evaluate() of 1000 points on one thread (the table built before counting)
// Exit status 0 when every count is zero and every solve that should converge did.
//
// A plain executable with no test framework, so that it can also be dropped into tests/cpp as
// test_allocation.cpp (that directory's CMake globs test_*.cpp and runs each as a ctest test).

#include <atomic>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <new>

#include <terrawheel/presets.hpp>
#include <terrawheel/solver.hpp>
#include <terrawheel/tabulated_wheel.hpp>
#include <vector>

namespace {
std::atomic<bool> counting{false};
std::atomic<long> new_calls{0};     // operator new, any form
std::atomic<long> malloc_calls{0};  // malloc, calloc, realloc (glibc only)

void* counted_new(std::size_t n) {
  if (counting.load(std::memory_order_relaxed)) new_calls.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* counted_new_aligned(std::size_t n, std::align_val_t al) {
  if (counting.load(std::memory_order_relaxed)) new_calls.fetch_add(1, std::memory_order_relaxed);
  const std::size_t a = static_cast<std::size_t>(al);
  if (void* p = std::aligned_alloc(a, (n + a - 1) / a * a)) return p;
  throw std::bad_alloc();
}
}  // namespace

void* operator new(std::size_t n) { return counted_new(n); }
void* operator new[](std::size_t n) { return counted_new(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  try { return counted_new(n); } catch (...) { return nullptr; }
}
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept {
  try { return counted_new(n); } catch (...) { return nullptr; }
}
void* operator new(std::size_t n, std::align_val_t a) { return counted_new_aligned(n, a); }
void* operator new[](std::size_t n, std::align_val_t a) { return counted_new_aligned(n, a); }
void* operator new(std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  try { return counted_new_aligned(n, a); } catch (...) { return nullptr; }
}
void* operator new[](std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  try { return counted_new_aligned(n, a); } catch (...) { return nullptr; }
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }

// glibc: interpose the C allocator too (shared libraries bind to the executable's definitions). Not with a
// sanitizer, which brings its own allocator.
#if defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(memory_sanitizer) || __has_feature(thread_sanitizer)
#define TERRAWHEEL_NO_MALLOC_COUNT 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define TERRAWHEEL_NO_MALLOC_COUNT 1
#endif
#if defined(__GLIBC__) && !defined(TERRAWHEEL_NO_MALLOC_COUNT)
#define TERRAWHEEL_MALLOC_COUNT 1
extern "C" {
void* __libc_malloc(std::size_t) noexcept;
void* __libc_calloc(std::size_t, std::size_t) noexcept;
void* __libc_realloc(void*, std::size_t) noexcept;
void* malloc(std::size_t n) noexcept {
  if (counting.load(std::memory_order_relaxed)) malloc_calls.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(n);
}
void* calloc(std::size_t n, std::size_t size) noexcept {
  if (counting.load(std::memory_order_relaxed)) malloc_calls.fetch_add(1, std::memory_order_relaxed);
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t n) noexcept {
  if (counting.load(std::memory_order_relaxed)) malloc_calls.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(p, n);
}
}
#endif

namespace {
namespace tw = terrawheel;

struct Phase {
  const char* name;
  long calls = 0, converged = 0, expected_converged = 0, news = 0, mallocs = 0;  // expected -1: any
};

template <class Body>
Phase run_phase(const char* name, long calls, long expected_converged, Body&& body) {
  Phase p{name};
  p.calls = calls;
  p.expected_converged = expected_converged;
  const long n0 = new_calls.load(), m0 = malloc_calls.load();
  counting.store(true);
  for (long k = 0; k < calls; ++k) p.converged += body(k) ? 1 : 0;
  counting.store(false);
  p.news = new_calls.load() - n0;
  p.mallocs = malloc_calls.load() - m0;
  return p;
}

// Triangle wave 0..1..0 with `period` steps.
double tri(long k, long period) {
  const long ph = k % period;
  return 2.0 * static_cast<double>(ph < period / 2 ? ph : period - ph) / static_cast<double>(period);
}
}  // namespace

int main() {
  tw::Solver solver(tw::presets::muro1993_wheel(), tw::presets::muro1993_terrain());
  const double w0 = solver.wheel().load;
  for (double s : {0.1, 0.11, 0.12, 0.1, 0.3, 0.5, 0.1}) solver.try_solve(s);  // warm up every path once
  solver.try_solve(0.1, 1.01 * w0);
  solver.reset();
  solver.try_solve(0.1, w0);

  const tw::Wheel& wh = solver.wheel();
  const tw::TabulatedWheel table = tw::TabulatedWheel::build(
      solver.problem(), {0.6, 0.9 * wh.load, 1.1 * wh.load, 0.8 * wh.peripheral_speed, 1.2 * wh.peripheral_speed});
  const long batch = 1000;
  std::vector<double> slips(batch), loads(batch, wh.load), speeds(batch, wh.peripheral_speed), column(3 * batch);
  std::vector<tw::Status> statuses(batch);
  for (long k = 0; k < batch; ++k) slips[k] = -1.0 + 1.7 * static_cast<double>(k) / batch;
  double* c = column.data();
  const tw::TabulatedColumns columns{statuses.data(), c, c, c, c, c, c, c, c, c, c};

  Phase phases[] = {
      run_phase("warm", 1000, 1000, [&](long k) { return solver.try_solve(0.05 + 0.2 * tri(k, 200)).converged(); }),
      run_phase("load", 1000, 1000, [&](long k) {
        return solver.try_solve(0.05 + 0.2 * tri(k, 200), 1200.0 + 600.0 * tri(k, 126)).converged();
      }),
      run_phase("cold", 100, 100, [&](long k) {
        solver.reset();
        return solver.try_solve(0.02 + 0.0025 * static_cast<double>(k)).converged();
      }),
      run_phase("newload", 100, 100, [&](long k) {
        solver.reset();
        return solver.try_solve(0.1, 1200.0 + 6.0 * static_cast<double>(k)).converged();
      }),
      run_phase("fold", 20, -1, [&](long k) {
        solver.reset();  // each call then continues from the rest state until the branch ends
        return solver.try_solve(0.60 + 0.01 * static_cast<double>(k), w0).converged();
      }),
      run_phase("table", 1000 + 100 + 1, -1, [&](long k) {
        const double x = static_cast<double>(k % 1000) / 1000.0;
        if (k < 1000) return table.evaluate(-1.1 + 1.8 * x, wh.load * (0.85 + 0.3 * x), wh.peripheral_speed).ok();
        const double travel = wh.peripheral_speed * (0.8 + 0.004 * static_cast<double>(k - 1000));
        if (k < 1100) return table.towed(travel, wh.load).ok();
        table.evaluate(static_cast<std::size_t>(batch), slips.data(), loads.data(), speeds.data(), columns, 1);
        return statuses[0] == tw::Status::Converged;
      }),
  };

#ifdef TERRAWHEEL_MALLOC_COUNT
  const char* malloc_note = "malloc/calloc/realloc counted";
#else
  const char* malloc_note = "malloc not counted (not glibc, or a sanitizer build)";
#endif
  std::printf("allocations per phase (%s)\n", malloc_note);
  std::printf("%-8s %6s %9s %12s %14s\n", "phase", "calls", "converged", "operator new", "malloc family");
  bool ok = true;
  for (const Phase& p : phases) {
    const bool good =
        p.news == 0 && p.mallocs == 0 && (p.expected_converged < 0 || p.converged == p.expected_converged);
    ok = ok && good;
    std::printf("%-8s %6ld %9ld %12ld %14ld  %s\n", p.name, p.calls, p.converged, p.news, p.mallocs,
                good ? "ok" : "FAIL");
  }
  // The counters themselves must work: one visible allocation of each kind while counting.
  void* (*volatile c_alloc)(std::size_t) = &std::malloc;
  const long n0 = new_calls.load(), m0 = malloc_calls.load();
  counting.store(true);
  void* by_new = ::operator new(16);
  void* by_malloc = c_alloc(16);
  counting.store(false);
  const bool new_seen = new_calls.load() == n0 + 1;
#ifdef TERRAWHEEL_MALLOC_COUNT
  const bool malloc_seen = malloc_calls.load() >= m0 + 1;  // operator new itself goes through malloc
#else
  const bool malloc_seen = m0 >= 0;
#endif
  ::operator delete(by_new);
  std::free(by_malloc);
  if (!new_seen || !malloc_seen) {
    std::printf("the allocation counters do not see %s\n", new_seen ? "malloc" : "operator new");
    ok = false;
  }
  std::printf("%s: zero allocations per steady-state solve\n", ok ? "PASS" : "FAIL");
  return ok ? 0 : 1;
}
