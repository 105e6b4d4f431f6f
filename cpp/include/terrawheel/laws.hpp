// SPDX-License-Identifier: MIT
#pragma once
/// \file laws.hpp
/// The plate-test laws of the paper, one implementation for the wheel model and for the identification of the
/// constants from plate tests: the size effect and the velocity factor of eq. 17, the loading and unloading
/// pressures of a plate, Janosi-Hanamoto shear (eq. 19) and the slip-sinkage law (eq. 23).
///
/// Each law is a function template generic in every scalar: double, or a detail::Dual<N> of the engine (dual.hpp)
/// for exact derivatives with respect to the state or to the terrain constants. SI units throughout.

#include <cmath>
#include <type_traits>

#include "terrawheel/detail/dual.hpp"

namespace terrawheel {
namespace detail {

/// Clamped power x^e, 0 for x <= 0: round-off can make a base that is zero in exact arithmetic slightly negative,
/// and the plate laws have no meaning for a negative sinkage, speed or pressure.
template <class T, class E>
auto cpow(const T& x, const E& e) noexcept {
  using std::pow;
  using R = std::decay_t<decltype(pow(x, e))>;
  return x > 0.0 ? R(pow(x, e)) : R(0.0);
}

/// cpow(x, e) from p = x^e at the values, computed by the caller (for a batch of nodes at once, node_math.hpp):
/// p for doubles, with its gradient for duals (pow_given, dual.hpp).
template <class T, class E>
T cpow_given(const T& x, const E& e, double p) noexcept {
  return x > 0.0 ? T(pow_given(x, e, p)) : T(0.0);
}
/// cpow(x, a) * cpow(y, b) with one exp and two logs in place of two pows (half the cost).
template <class X, class A, class Y, class B>
auto cpow_product(const X& x, const A& a, const Y& y, const B& b) noexcept {
  using std::exp;
  using std::log;
  using R = std::decay_t<decltype(exp(a * log(x) + b * log(y)))>;
  return x > 0.0 && y > 0.0 ? R(exp(a * log(x) + b * log(y))) : R(0.0);
}

}  // namespace detail

namespace laws {

/// Size effect (eq. 17): the modulus k = kc/b + kphi of a plate of width b (for the wheel, its contact length).
template <class Kc, class Kphi, class B>
auto size_effect(const Kc& kc, const Kphi& kphi, const B& b) noexcept {
  return kc / b + kphi;
}

/// Velocity factor of eq. 17, F(V) = (1 + lam V^kappa) / (1 + lam V0^kappa): the loading pressure at speed V
/// relative to the quasi-static test at V0. V is clamped at 0 (a plate that does not advance loads quasi-statically
/// at the lowest rate).
template <class V, class Lam, class Kappa, class V0>
auto velocity_factor(const V& speed, const Lam& lam, const Kappa& kappa, const V0& v0) noexcept {
  return (1.0 + lam * detail::cpow(speed, kappa)) / (1.0 + lam * detail::cpow(v0, kappa));
}

/// Loading pressure of a plate (eq. 17): F k z^n at sinkage z (clamped at 0), modulus k = kc/b + kphi and
/// velocity factor F (1 for the quasi-static test).
template <class Z, class K, class N, class F = double>
auto loading_pressure(const Z& z, const K& k, const N& n, const F& factor = 1.0) noexcept {
  return factor * k * detail::cpow(z, n);
}

/// Unloading pressure of a plate (eq. 17): p_max - k2 (z_max - z)^n2 from the turning point (z_max, p_max),
/// clamped at 0 (the soil takes no tension). k2 = kc2/b + kphi2, times a velocity factor where one applies.
template <class Z, class ZM, class PM, class K, class N>
auto unloading_pressure(const Z& z, const ZM& z_max, const PM& p_max, const K& k2, const N& n2) noexcept {
  const auto p = p_max - k2 * detail::cpow(z_max - z, n2);
  using R = std::decay_t<decltype(p)>;
  return p > 0.0 ? p : R(0.0);
}

/// The shear fraction below from e = exp(-a |j|), computed by the caller: 1 - e for j >= 0, e - 1 for j < 0.
template <class J, class E>
auto shear_fraction_of(const J& j, const E& e) noexcept {
  using R = std::decay_t<decltype(1.0 - e)>;
  return j >= 0.0 ? R(1.0 - e) : R(e - 1.0);
}

/// Fraction 1 - exp(-a j) of the shear strength mobilised at the shear displacement j (eq. 19); for j < 0 (a
/// braked wheel's rim slides backwards over the soil) the same law on |j| with the sign of j: -(1 - exp(a j)).
template <class J, class A>
auto shear_fraction(const J& j, const A& a) noexcept {
  using std::abs;
  using std::exp;
  return shear_fraction_of(j, exp(-a * abs(j)));
}

/// Janosi-Hanamoto shear stress (eq. 19): (ca + sigma tan_phi)(1 - exp(-a j)) at normal stress sigma and shear
/// displacement j (signed as shear_fraction).
template <class J, class S, class Ca, class Tp, class A>
auto shear_stress(const J& j, const S& sigma, const Ca& ca, const Tp& tan_phi, const A& a) noexcept {
  return (ca + sigma * tan_phi) * shear_fraction(j, a);
}

/// Slip sinkage (eq. 23): s = c0 p^c1 j^c2 under the pressure p after the slip displacement j (both clamped at
/// 0); c0 in m Pa^-c1 m^-c2 (units.hpp converts the paper's value).
template <class J, class P, class C0, class C1, class C2>
auto slip_sinkage(const J& j, const P& p, const C0& c0, const C1& c1, const C2& c2) noexcept {
  return c0 * detail::cpow(p, c1) * detail::cpow(j, c2);
}

}  // namespace laws
}  // namespace terrawheel
