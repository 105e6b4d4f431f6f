// SPDX-License-Identifier: MIT
#pragma once
/// \file detail/inline.hpp
/// TERRAWHEEL_HOT: a function inlined at every call. For the per-node functions of the quadrature: inlined into the
/// loop over nodes, the compiler drops the fields of their results that an integrand does not read, which in dual
/// numbers is a sixth of the work (GCC does not inline them on its own at their size).

#if defined(__GNUC__) || defined(__clang__)
#define TERRAWHEEL_HOT inline __attribute__((always_inline))
#elif defined(_MSC_VER)
#define TERRAWHEEL_HOT __forceinline
#else
#define TERRAWHEEL_HOT inline
#endif
