// SPDX-License-Identifier: MIT
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <sys/resource.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <terrawheel/presets.hpp>
#include <terrawheel/solver.hpp>
#include <terrawheel/sweep.hpp>

using namespace terrawheel;

namespace {

struct Pair {
  double slip, load;
};

/// A vehicle-like sequence for one wheel: slip drifting up and down through the branch, the load changing every
/// step, two slips far past the end of the branch and one invalid input.
std::vector<Pair> sequence(int seed, int n) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> jitter(-1.0, 1.0);
  std::vector<Pair> out;
  double slip = 0.01 * (seed % 5);
  for (int k = 0; k < n; ++k) {
    slip += 0.012 * jitter(rng) + 0.004;
    slip = std::min(std::max(slip, 0.0), 0.25);
    out.push_back({slip, 1520.0 * (1.0 + 0.15 * std::sin(0.3 * k + seed)) + 5.0 * jitter(rng)});
  }
  out[n / 3] = {0.7, 1520.0};         // no equilibrium
  out[n / 3 + 1] = {0.05, 1480.0};    // back on the branch after a failure
  out[2 * n / 3] = {0.1, -1.0};       // invalid input
  out[n - 2] = {0.9, 1700.0};         // no equilibrium again
  return out;
}

std::vector<Result> run(Solver& solver, const std::vector<Pair>& pairs) {
  std::vector<Result> out;
  out.reserve(pairs.size());
  for (const Pair& p : pairs) out.push_back(solver.try_solve(p.slip, p.load));
  return out;
}

std::uint64_t bits(double x) {
  std::uint64_t u;
  std::memcpy(&u, &x, sizeof u);
  return u;
}

/// Empty if a and b are bitwise identical in every output, else the first difference.
std::string difference(const Result& a, const Result& b) {
  if (a.status != b.status) return std::string("status ") + to_string(a.status) + " vs " + to_string(b.status);
  for (const ResultField& f : result_fields)
    if (bits(a.*f.member) != bits(b.*f.member))
      return std::string(f.name) + " " + std::to_string(a.*f.member) + " vs " + std::to_string(b.*f.member);
  for (int k = 0; k < 3; ++k)
    if (bits(a.residual[k]) != bits(b.residual[k])) return "residual[" + std::to_string(k) + "]";
  if (bits(a.last_solved_slip) != bits(b.last_solved_slip)) return "last_solved_slip";
  if (a.iterations != b.iterations) return "iterations";
  if (a.evaluations != b.evaluations) return "evaluations";
  if (a.kinsol_flag != b.kinsol_flag) return "kinsol_flag";
  return "";
}

void check_identical(const std::vector<Result>& a, const std::vector<Result>& b, const char* what) {
  REQUIRE(a.size() == b.size());
  int differing = 0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    const std::string d = difference(a[k], b[k]);
    if (!d.empty() && differing++ < 5) FAIL_CHECK(what << ": point " << k << " differs: " << d);
  }
  CHECK(differing == 0);
}

/// Runs every sequence on its own thread with its own Solver (constructed on that thread), all starting together.
std::vector<std::vector<Result>> run_threaded(const Wheel& wheel, const Terrain& terrain,
                                              const NumericalOptions& numerics,
                                              const std::vector<std::vector<Pair>>& sequences) {
  const int n = static_cast<int>(sequences.size());
  std::vector<std::vector<Result>> out(n);
  std::atomic<int> ready{0};
  std::vector<std::thread> pool;
  for (int t = 0; t < n; ++t) {
    pool.emplace_back([&, t] {
      ready.fetch_add(1);
      while (ready.load() < n) std::this_thread::yield();  // construct the Solvers concurrently, too
      Solver solver(wheel, terrain, ModelOptions{}, numerics);
      out[t] = run(solver, sequences[t]);
    });
  }
  for (auto& th : pool) th.join();
  return out;
}

}  // namespace

#if defined(__SANITIZE_ADDRESS__)
#define TERRAWHEEL_TEST_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define TERRAWHEEL_TEST_ASAN 1
#endif
#endif

// First in the file: no thread has run yet, so no stack of a finished thread is cached for a new one to reuse.
TEST_CASE("the thread pool does the work of the threads it cannot start on the calling thread") {
  std::array<std::atomic<int>, 4> done{};
  std::array<std::atomic<bool>, 4> on_caller{};
  const std::thread::id caller = std::this_thread::get_id();
  auto work = [&](int k) {
    on_caller[k] = std::this_thread::get_id() == caller;
    done[k] += 1;
  };
  [[maybe_unused]] bool limited = false;  // read only where the address space can be limited
#ifndef TERRAWHEEL_TEST_ASAN  // AddressSanitizer needs address space of its own for every thread
  // no address space left for a thread's stack: starting a thread throws std::system_error
  rlimit old{};
  REQUIRE(getrlimit(RLIMIT_AS, &old) == 0);
  long pages = 0;
  if (std::FILE* f = std::fopen("/proc/self/statm", "r")) {
    if (std::fscanf(f, "%ld", &pages) != 1) pages = 0;
    std::fclose(f);
  }
  REQUIRE(pages > 0);
  rlimit tight = old;
  tight.rlim_cur = static_cast<rlim_t>(pages) * static_cast<rlim_t>(sysconf(_SC_PAGESIZE)) + (1u << 20);
  limited = setrlimit(RLIMIT_AS, &tight) == 0;
#endif
  detail::run_workers(4, work);
#ifndef TERRAWHEEL_TEST_ASAN
  if (limited) REQUIRE(setrlimit(RLIMIT_AS, &old) == 0);
  CHECK(limited);
  CHECK(on_caller[1]);  // no thread could be started: worker 1 ran on the calling thread
#endif
  for (int k = 0; k < 4; ++k) CHECK(done[k] == 1);
  CHECK(on_caller[0]);
}

TEST_CASE("8 threads with one Solver each give bitwise the results of the same sequences solved serially") {
  const Wheel wheel = presets::muro1993_wheel();
  const Terrain terrain = presets::muro1993_terrain();
  constexpr int threads = 8, length = 40;
  std::vector<std::vector<Pair>> sequences;
  for (int t = 0; t < threads; ++t) sequences.push_back(sequence(t, length));

  // a quadrature order nothing else in this process uses: the threads build its shared rule concurrently
  for (const NumericalOptions numerics : {NumericalOptions{19}, NumericalOptions{}}) {
    CAPTURE(numerics.quadrature_nodes);
    const auto parallel = run_threaded(wheel, terrain, numerics, sequences);
    int converged = 0, no_equilibrium = 0, invalid = 0;
    for (int t = 0; t < threads; ++t) {
      Solver solver(wheel, terrain, ModelOptions{}, numerics);
      const std::vector<Result> serial = run(solver, sequences[t]);
      check_identical(parallel[t], serial, ("thread " + std::to_string(t)).c_str());
      for (const Result& r : serial) {
        converged += r.converged();
        no_equilibrium += terrawheel::no_equilibrium(r.status);
        invalid += r.status == Status::InvalidInput;
      }
    }
    // the sequences exercise the warm start, the failure paths and the recovery after them
    CHECK(converged == threads * (length - 3));
    CHECK(no_equilibrium == 2 * threads);
    CHECK(invalid == threads);
  }
}

TEST_CASE("the same sequence on 8 threads at once gives 8 identical results") {
  const std::vector<Pair> seq = sequence(3, 30);
  const auto parallel =
      run_threaded(presets::muro1993_wheel(), presets::muro1993_terrain(), NumericalOptions{},
                   std::vector<std::vector<Pair>>(8, seq));
  for (int t = 1; t < 8; ++t) check_identical(parallel[t], parallel[0], ("thread " + std::to_string(t)).c_str());
}

TEST_CASE("one Solver shared by threads, one of them resetting it, answers every call as a new Solver would") {
  const Problem pb{presets::muro1993_wheel(), presets::muro1993_terrain()};
  std::vector<double> slips;
  for (int k = 0; k <= 60; ++k) slips.push_back(0.01 * k);
  std::vector<Result> cold;
  for (double i : slips) cold.push_back(Solver(pb).try_solve(i));
  Solver shared(pb);
  std::atomic<int> wrong{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < 3; ++t)
    threads.emplace_back([&, t] {
      std::mt19937 rng(50 + t);
      for (int n = 0; n < 300; ++n) {
        if (t == 0 && rng() % 4 == 0) shared.reset();  // reset() is serialised with the other threads' calls
        const std::size_t k = rng() % slips.size();
        const Result r = shared.try_solve(slips[k]);
        const bool same = r.status == cold[k].status &&
                          (!r.converged() || std::abs(r.td - cold[k].td) <= 1e-9 * pb.wheel.load);
        wrong += !same;
      }
    });
  for (auto& th : threads) th.join();
  CHECK(wrong == 0);
}

TEST_CASE("solve_batch gives identical results on 1 and 2 threads") {
  const Problem pb{presets::muro1993_wheel(), presets::muro1993_terrain()};
  std::vector<double> slips, loads;
  for (int k = 0; k < 100; ++k) {  // several blocks of 16, a partial last block, failures inside blocks
    slips.push_back(k % 37 == 20 ? 0.7 : 0.0025 * (k % 97));
    loads.push_back(1520.0 + 200.0 * std::sin(0.7 * k));
  }
  const std::vector<Result> one = solve_batch(pb, slips, loads, 1);
  const std::vector<Result> two = solve_batch(pb, slips, loads, 2);
  check_identical(one, two, "solve_batch 1 vs 2 threads");
  check_identical(one, solve_batch(pb, slips, loads, 8), "solve_batch 1 vs 8 threads");
  int converged = 0, failed = 0;
  for (const Result& r : one) (r.converged() ? converged : failed)++;
  CHECK(converged == 97);
  CHECK(failed == 3);
  CHECK((one[20].status == Status::TractionLimit || one[20].status == Status::SinksPastRadius));
  // the serial batch is the sweep's block rule: every block of 16 starts from the rest state
  Solver solver(pb.wheel, pb.terrain);
  std::vector<Result> blocks;
  for (std::size_t k = 0; k < slips.size(); ++k) {
    if (k % sweep_block == 0) solver.reset();
    blocks.push_back(solver.try_solve(slips[k], loads[k]));
  }
  check_identical(one, blocks, "solve_batch vs blocks solved by hand");
}

TEST_CASE("the thread pool joins every thread before a worker's exception propagates") {
  std::array<std::atomic<int>, 4> done{};
  auto work = [&](int k) {
    if (k == 2) throw std::runtime_error("worker 2 failed");
    std::this_thread::sleep_for(std::chrono::milliseconds(50));  // still running when worker 2 throws
    done[k] = 1;
  };
  CHECK_THROWS_WITH_AS(detail::run_workers(4, work), "worker 2 failed", std::runtime_error);
  CHECK(done[0] + done[1] + done[3] == 3);  // the others finished: their threads were joined, not abandoned
  CHECK(done[2] == 0);
}
