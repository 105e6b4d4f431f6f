// SPDX-License-Identifier: MIT
#pragma once
/// \file detail/node_math.hpp
/// The transcendental functions of the quadrature nodes, a batch at a time: sin and cos of the nodes' angles and
/// the powers and exponentials of the plate laws (eqs. 17, 19). Compiled in the library (cpp/src/node_math.cpp) as
/// loops the compiler turns into vector instructions, for the baseline (SSE2) and for AVX2, picked once at run time:
/// the same operations in the same order in both (no fused multiply-add), so every x86-64 machine gives the same
/// bits. sin, cos and exp are within 1 unit in the last place of the correctly rounded value, x^e within 3 for
/// |e| <= 3 and 5 for |e| <= 10 (tests/cpp/test_node_math.cpp); arguments outside the kernels' ranges (and NaN),
/// and x^e where e log x is far from the nearest multiple of log 2, take the C library's functions.

namespace terrawheel {
namespace detail {

/// The most values one call takes (callers split longer batches).
inline constexpr int node_batch = 32;

/// s[i] = sin(x[i]), c[i] = cos(x[i]) for i < n <= node_batch.
void node_sincos(const double* x, double* s, double* c, int n) noexcept;
/// out[i] = x[i]^e for x[i] > 0 and 0 otherwise (the clamped power cpow of laws.hpp), i < n <= node_batch.
void node_cpow(const double* x, double e, double* out, int n) noexcept;
/// out[i] = exp(x[i]) for i < n <= node_batch.
void node_exp(const double* x, double* out, int n) noexcept;

}  // namespace detail
}  // namespace terrawheel
