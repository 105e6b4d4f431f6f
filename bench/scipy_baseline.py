# SPDX-License-Identifier: MIT
"""Muro (1993) driven rigid wheel in plain NumPy/SciPy.

A peer baseline and accuracy cross-check for the benchmark suite. It implements the default options of
docs/model.md: switch at theta_dmax (A1), velocity factor on loading only (A2), slip sinkage in integral
form (A4), compaction speed from the surface with the rut-plate k1 (A5), eccentricity of the vertical
traction (A6), theta_ed = asin(ed/R) (A7) and the corrected entry from the wheel depth (A8).

Integrals use adaptive QUADPACK (scipy.integrate.quad) split at the switch angle; the equilibrium in
(theta_f, theta_r, Td) uses MINPACK's hybrid method (scipy.optimize.root, method="hybr").

All quantities are SI: N, m, s, Pa, rad.
"""

import math
import time
from dataclasses import dataclass

import numpy as np
from scipy import integrate, optimize

EPSREL = 1e-13  # relative tolerance of every quadrature
QUAD_LIMIT = 200  # subinterval limit of every quadrature


class OutOfDomain(ValueError):
    """The iterate has left the physical domain (no stress state, or wheel past its axle)."""


class NoEquilibrium(RuntimeError):
    """No equilibrium found at `slip`; `last_slip` is the last slip that solved on the way (or None)."""

    def __init__(self, slip, last_slip, message):
        super().__init__("no equilibrium at slip %.6g (last solved slip: %s): %s" % (slip, last_slip, message))
        self.slip, self.last_slip = slip, last_slip


# ----------------------------------------------------------------------------------------------------------
# Paper case (Table 1), converted to SI as in docs/model.md, "The paper's units"
# ----------------------------------------------------------------------------------------------------------


def paper_case():
    """Wheel and terrain of the paper's Table 1, in SI units."""
    n1, n2, kappa, c1, c2 = 0.809, 0.757, 1.35, 2.065, 1.074
    wheel = {
        "load": 1.52e3,  # 1.52 kN
        "radius": 16.0 * 0.01,  # 16 cm
        "width": 9.5 * 0.01,  # 9.5 cm
        "peripheral_speed": 7.07 * 0.01,  # 7.07 cm/s
    }
    terrain = {
        "kc1": 14.46 * 100.0 ** (n1 + 1),
        "kphi1": 4.95 * 100.0 ** (n1 + 2),
        "n1": n1,
        "kc2": 48.10 * 100.0 ** (n2 + 1),
        "kphi2": 36.47 * 100.0 ** (n2 + 2),
        "n2": n2,
        "lam": 0.18 * 100.0**kappa,
        "kappa": kappa,
        "v0": 0.035 * 0.01,
        "ca": 0.0 * 1000.0,
        "tan_phi": 0.423,
        "a": 1.76 * 100.0,
        "c0": 9.738e-6 * 0.01 * 1000.0 ** (-c1) * 100.0**c2,
        "c1": c1,
        "c2": c2,
    }
    return wheel, terrain


# ----------------------------------------------------------------------------------------------------------
# Kinematics
# ----------------------------------------------------------------------------------------------------------


def wheel_speed(rw, slip):
    # eq. 2: V = R omega (1 - i_d)
    return rw * (1.0 - slip)


def slip_amount(theta, theta_f, R, slip):
    # eq. 4: j_d = R[(theta_f - theta) - (1 - i_d)(sin theta_f - sin theta)]
    return R * ((theta_f - theta) - (1.0 - slip) * (math.sin(theta_f) - math.sin(theta)))


def locus_component(theta, theta_f, R, slip, alpha):
    # eq. 15 (closed form): component of the rolling locus along the resultant force
    return R * (
        math.cos(alpha) * (math.cos(theta) - math.cos(theta_f))
        + math.sin(alpha) * ((math.sin(theta_f) - math.sin(theta)) - (1.0 - slip) * (theta_f - theta))
    )


def loading_speed(theta, rw, slip, alpha):
    # eq. 16: Vp = R omega [sin(theta + alpha) - (1 - i_d) sin alpha]
    return rw * (math.sin(theta + alpha) - (1.0 - slip) * math.sin(alpha))


def max_deformation_angle(slip, alpha):
    # eq. 16, Vp = 0: theta_dmax = asin((1 - i_d) sin alpha) - alpha
    return math.asin((1.0 - slip) * math.sin(alpha)) - alpha


def contact_length(R, theta_f, theta_r):
    # size effect of eq. 17: b = R(sin theta_f + sin theta_r)
    return R * (math.sin(theta_f) + math.sin(theta_r))


def static_sinkage(R, theta_f):
    # eq. 12: s0 = R(1 - cos theta_f)
    return R * (1.0 - math.cos(theta_f))


def rebound(R, theta_r):
    # eq. 13: u0 = R(1 - cos theta_r)
    return R * (1.0 - math.cos(theta_r))


# ----------------------------------------------------------------------------------------------------------
# Stresses (eqs. 17-20)
# ----------------------------------------------------------------------------------------------------------


def velocity_factor(v, terrain):
    # eq. 17: F(V) = (1 + lam V^kappa) / (1 + lam V0^kappa), V = max(Vp, 0)
    lam, kappa = terrain["lam"], terrain["kappa"]
    return (1.0 + lam * max(v, 0.0) ** kappa) / (1.0 + lam * terrain["v0"] ** kappa)


def plate_moduli(terrain, b):
    # eq. 17: k1 = kc1/b + kphi1, k2 = kc2/b + kphi2
    return terrain["kc1"] / b + terrain["kphi1"], terrain["kc2"] / b + terrain["kphi2"]


def shear_mobilisation(j, terrain):
    # eq. 19: g = 1 - exp(-a j_d)
    return 1.0 - math.exp(-terrain["a"] * max(j, 0.0))


def normal_stress(q, theta, alpha, g, terrain):
    # eqs. 17-19: q = sigma cos(alpha + theta) + tau sin(alpha + theta), tau = (ca + sigma tan phi) g
    ca, tan_phi = terrain["ca"], terrain["tan_phi"]
    sa, cs = math.sin(alpha + theta), math.cos(alpha + theta)
    den = cs + g * tan_phi * sa
    if den <= 0.0:
        raise OutOfDomain("no stress state at theta = %.6g" % theta)
    return max((q - ca * g * sa) / den, 0.0)


def shear_stress(sigma, g, terrain):
    # eq. 19: tau = (ca + sigma tan phi)(1 - exp(-a j_d))
    return (terrain["ca"] + sigma * terrain["tan_phi"]) * g


def vertical_traction(sigma, tau, theta):
    # eqs. 21, 29: p_v = p cos(theta - delta) = sigma cos theta + tau sin theta
    return sigma * math.cos(theta) + tau * math.sin(theta)


@dataclass
class Contact:
    """One contact state: wheel, terrain, slip and the three unknowns, with the derived constants of eq. 17."""

    wheel: dict
    terrain: dict
    slip: float
    theta_f: float
    theta_r: float
    Td: float

    def __post_init__(self):
        W, R = self.wheel["load"], self.wheel["radius"]
        if not (0.0 < self.theta_f < 0.5 * math.pi) or abs(self.Td) >= W:
            raise OutOfDomain("theta_f or Td outside the physical domain")
        self.quad_flags = 0
        self.R = R
        self.B = self.wheel["width"]
        self.rw = self.wheel["peripheral_speed"]
        self.alpha = math.atan(self.Td / W)  # Fig. 6
        self.b = contact_length(R, self.theta_f, self.theta_r)
        if self.b <= 0.0:
            raise OutOfDomain("non-positive contact length")
        self.k1, self.k2 = plate_moduli(self.terrain, self.b)
        self.theta_s = max_deformation_angle(self.slip, self.alpha)  # option A1
        if not (-self.theta_r < self.theta_s < self.theta_f):
            raise OutOfDomain("switch angle outside the contact")
        self.d_s = locus_component(self.theta_s, self.theta_f, R, self.slip, self.alpha)
        self.q_s = self.loading_q(self.theta_s)

    def d(self, theta):
        return locus_component(theta, self.theta_f, self.R, self.slip, self.alpha)

    def loading_q(self, theta):
        # eq. 17, loading branch: q = F(Vp) k1 d^n1
        vp = loading_speed(theta, self.rw, self.slip, self.alpha)
        return velocity_factor(vp, self.terrain) * self.k1 * max(self.d(theta), 0.0) ** self.terrain["n1"]

    def unloading_q(self, theta):
        # eq. 17, unloading branch: q = q_s - k2 (d_s - d)^n2
        return self.q_s - self.k2 * max(self.d_s - self.d(theta), 0.0) ** self.terrain["n2"]

    def q(self, theta):
        return self.loading_q(theta) if theta >= self.theta_s else self.unloading_q(theta)

    def stresses(self, theta):
        """(sigma, tau) at theta, eqs. 17-19."""
        g = shear_mobilisation(slip_amount(theta, self.theta_f, self.R, self.slip), self.terrain)
        sigma = normal_stress(self.q(theta), theta, self.alpha, g, self.terrain)
        return sigma, shear_stress(sigma, g, self.terrain)

    def p_v(self, theta):
        sigma, tau = self.stresses(theta)
        return vertical_traction(sigma, tau, theta)

    def quad(self, f, a, b):
        """Adaptive Gauss-Kronrod on [a, b] at EPSREL; QUADPACK's warnings are counted in quad_flags."""
        res = integrate.quad(f, a, b, epsabs=0.0, epsrel=EPSREL, limit=QUAD_LIMIT, full_output=1)
        if len(res) > 3:
            self.quad_flags += 1
        return res[0]


def contact_integral(c, f):
    """Integral of f over [-theta_r, theta_f], split at the switch theta_s (each piece smooth inside)."""
    return c.quad(f, -c.theta_r, c.theta_s) + c.quad(f, c.theta_s, c.theta_f)


# ----------------------------------------------------------------------------------------------------------
# Forces, sinkage, eccentricity
# ----------------------------------------------------------------------------------------------------------


def vertical_load(c):
    # eq. 21: W = B R int (sigma cos theta + tau sin theta) dtheta
    return c.B * c.R * contact_integral(c, c.p_v)


def driving_torque(c):
    # eq. 22: Qd = B R^2 int tau dtheta
    return c.B * c.R**2 * contact_integral(c, lambda th: c.stresses(th)[1])


def exit_mismatch(c):
    # eq. 17 at theta = -theta_r, q = 0: d(-theta_r) - [d_s - (q_s/k2)^(1/n2)]
    return c.d(-c.theta_r) - (c.d_s - (max(c.q_s, 0.0) / c.k2) ** (1.0 / c.terrain["n2"]))


def ground_slip(c):
    # eq. 28: j_s = R(sin theta_f + sin theta_r) i_d / (1 - i_d)
    return c.b * c.slip / (1.0 - c.slip)


def slip_sinkage(c):
    # eq. 29, option A4 (integral): s_s = c0 j_s^c2 int_0^1 p_v(theta(t))^c1 c2 t^(c2-1) dt,
    # theta(t) = theta_f - t (theta_f + theta_r); integrated in theta
    ter = c.terrain
    j_s = ground_slip(c)
    if j_s <= 0.0:
        return 0.0
    span = c.theta_f + c.theta_r
    c1, c2 = ter["c1"], ter["c2"]

    def f(theta):
        t = max((c.theta_f - theta) / span, 0.0)
        return max(c.p_v(theta), 0.0) ** c1 * c2 * t ** (c2 - 1.0) / span

    return ter["c0"] * j_s**c2 * contact_integral(c, f)


def total_sinkage(s0, u0, ss):
    # eq. 30: s = s0 - u0 + s_s
    return s0 - u0 + ss


def compaction_resistance(c, s, bottom):
    # eq. 31, option A5 (depth from the surface, size effect of the rut plate of length 2 pi R (1 - i_d)):
    # Lcd = B k1' int_0^s F(R omega sin theta_z) z^n1 dz, cos theta_z = 1 - (bottom - z)/R,
    # bottom = s0 + s_s the depth of the rim's lowest point
    if s <= 0.0:
        return 0.0
    R, n1 = c.R, c.terrain["n1"]

    def f(z):
        cz = min(max(1.0 - (bottom - z) / R, -1.0), 1.0)
        vz = c.rw * math.sqrt(max(1.0 - cz * cz, 0.0))
        return velocity_factor(vz, c.terrain) * max(z, 0.0) ** n1

    k1_rut, _ = plate_moduli(c.terrain, 2.0 * math.pi * R * (1.0 - c.slip))
    return c.B * k1_rut * c.quad(f, 0.0, s)


def eccentricity_no_slip(c):
    # eq. 32, option A6: ed0 = (B R^2 / W) int p_v sin theta dtheta
    W = c.wheel["load"]
    return c.B * c.R**2 / W * contact_integral(c, lambda th: c.p_v(th) * math.sin(th))


def eccentricity(c, ed0, s0, ss):
    # eq. 33, option A8: ed = (sin theta_f' + sin theta_r)(R sin theta_r + ed0)/(sin theta_f + sin theta_r)
    #                         - R sin theta_r,  theta_f' = acos(1 - (s0 + s_s)/R)
    R = c.R
    arg = 1.0 - (s0 + ss) / R
    if arg <= -1.0:
        raise OutOfDomain("s0 + s_s beyond the wheel diameter")
    theta_fc = math.acos(min(arg, 1.0))
    sr = math.sin(c.theta_r)
    ed = (math.sin(theta_fc) + sr) * (R * sr + ed0) / (math.sin(c.theta_f) + sr) - R * sr
    return ed, theta_fc


def resultant_angle(ed, R):
    # eq. 35, option A7: theta_ed = asin(ed / R)
    if abs(ed) >= R:
        raise OutOfDomain("eccentricity beyond the radius")
    return math.asin(ed / R)


def effective_driving_force(Qd, R, theta_ed, Lcd):
    # eq. 35: Td = (Qd/R) cos theta_ed - Lcd
    return Qd / R * math.cos(theta_ed) - Lcd


def reaction_height(W, ed, Lcd):
    # eq. 37: l_d = N ed / Lcd, N = W (eq. 34)
    return W * ed / Lcd if Lcd != 0.0 else float("nan")


def energies(Qd, Lcd, Td, rw, R, slip):
    # eqs. 39-43: E1 = Qd omega, E2 = Lcd V, E3 = Qd omega i_d, E4 = Td V, Ed = Td R(1 - i_d)/Qd
    omega = rw / R
    V = wheel_speed(rw, slip)
    E1, E2, E3, E4 = Qd * omega, Lcd * V, Qd * omega * slip, Td * V
    return E1, E2, E3, E4, (Td * R * (1.0 - slip) / Qd if Qd != 0.0 else float("nan"))


# ----------------------------------------------------------------------------------------------------------
# Equilibrium (eqs. 21, 17 at the exit, 35)
# ----------------------------------------------------------------------------------------------------------


def evaluate(wheel, terrain, slip, theta_f, theta_r, Td):
    """All outputs of the model at one state (not necessarily an equilibrium)."""
    c = Contact(wheel, terrain, slip, theta_f, theta_r, Td)
    W, R, rw = wheel["load"], wheel["radius"], wheel["peripheral_speed"]
    W_calc = vertical_load(c)
    Qd = driving_torque(c)
    s0 = static_sinkage(R, theta_f)
    u0 = rebound(R, theta_r)
    ss = slip_sinkage(c)
    s = total_sinkage(s0, u0, ss)
    Lcd = compaction_resistance(c, s, s0 + ss)
    ed0 = eccentricity_no_slip(c)
    ed, theta_fc = eccentricity(c, ed0, s0, ss)
    theta_ed = resultant_angle(ed, R)
    Td_35 = effective_driving_force(Qd, R, theta_ed, Lcd)
    E1, E2, E3, E4, Ed = energies(Qd, Lcd, Td, rw, R, slip)
    V = wheel_speed(rw, slip)
    return {
        "slip": slip,
        "theta_f": theta_f,
        "theta_r": theta_r,
        "theta_s": c.theta_s,
        "Td": Td,
        "Qd": Qd,
        "driving_force": Qd / R,
        "Lcd": Lcd,
        "s0": s0,
        "u0": u0,
        "ss": ss,
        "s": s,
        "ed0": ed0,
        "ed": ed,
        "theta_ed": theta_ed,
        "ld": reaction_height(W, ed, Lcd),
        "theta_f_corrected": theta_fc,
        "E1": E1,
        "E2": E2,
        "E3": E3,
        "E4": E4,
        "Ed": Ed,
        "alpha": c.alpha,
        "b": c.b,
        "k1": c.k1,
        "k2": c.k2,
        "W_computed": W_calc,
        "residuals": (
            (W_calc - W) / W,
            exit_mismatch(c) / R,
            (Td - Td_35) / W,
        ),
        "energy_residual": E1 - E2 - E3 - E4,
        "energy_identity": V * Qd / R * (1.0 - math.cos(theta_ed)),
        "quad_flags": c.quad_flags,
    }


def residuals(wheel, terrain, slip, theta_f, theta_r, Td):
    """Scaled residuals: vertical force / W, exit condition / R, eq. 35 / W."""
    return evaluate(wheel, terrain, slip, theta_f, theta_r, Td)["residuals"]


def rest_state(wheel, terrain):
    """(theta_f, theta_r) at i_d = 0, alpha = 0: eq. 21 and the exit condition, by bracketing."""
    R, W = wheel["radius"], wheel["load"]

    def exit_angle(theta_f):
        def g(theta_r):
            return exit_mismatch(Contact(wheel, terrain, 0.0, theta_f, theta_r, 0.0)) / R

        return optimize.brentq(g, 1e-9, 0.5 * math.pi - 1e-9, xtol=1e-15, rtol=4 * np.finfo(float).eps)

    def load_mismatch(theta_f):
        theta_r = exit_angle(theta_f)
        return vertical_load(Contact(wheel, terrain, 0.0, theta_f, theta_r, 0.0)) / W - 1.0

    theta_f = optimize.brentq(load_mismatch, 1e-3, 1.5, xtol=1e-14, rtol=4 * np.finfo(float).eps)
    return theta_f, exit_angle(theta_f)


_BIG = 1e3  # residual returned outside the physical domain


def _solve_from(wheel, terrain, slip, x0, rtol):
    W = wheel["load"]

    def fun(x):
        try:
            return np.array(residuals(wheel, terrain, slip, x[0], x[1], x[2] * W))
        except OutOfDomain:
            return np.full(3, _BIG)

    sol = optimize.root(fun, np.asarray(x0, dtype=float), method="hybr", options={"xtol": rtol})
    x = [float(v) for v in sol.x]
    try:
        out = evaluate(wheel, terrain, slip, x[0], x[1], x[2] * W)
    except OutOfDomain:
        return None, sol
    if max(abs(r) for r in out["residuals"]) > 1e-9:
        return None, sol
    out["nfev"] = sol.nfev
    return out, sol


def solve(wheel, terrain, slip, guess=None, rtol=1e-12):
    """Equilibrium (theta_f, theta_r, Td) at one slip ratio.

    guess: optional (theta_f, theta_r, Td) start; without it the start is the rest state (i_d = 0, alpha = 0),
    and if that fails the slip is reached by continuation from 0. Raises NoEquilibrium when none is found.
    """
    W = wheel["load"]
    if guess is not None:
        out, sol = _solve_from(wheel, terrain, slip, (guess[0], guess[1], guess[2] / W), rtol)
        if out is None:
            raise NoEquilibrium(slip, None, sol.message)
        return out
    theta_f0, theta_r0 = rest_state(wheel, terrain)
    out, sol = _solve_from(wheel, terrain, slip, (theta_f0, theta_r0, 0.0), rtol)
    if out is not None:
        return out
    start = solve(wheel, terrain, 0.0, guess=(theta_f0, theta_r0, 0.0), rtol=rtol)
    return _continuation(wheel, terrain, start, slip, rtol)


def _continuation(wheel, terrain, start, slip, rtol=1e-12, min_step=1e-4):
    """From the equilibrium `start` to `slip`, halving the step when a solve fails."""
    current, step = start, slip - start["slip"]
    while current["slip"] != slip:
        target = slip if abs(slip - current["slip"]) <= abs(step) else current["slip"] + step
        guess = (current["theta_f"], current["theta_r"], current["Td"])
        try:
            current = solve(wheel, terrain, target, guess=guess, rtol=rtol)
            step *= 2.0
        except NoEquilibrium as e:
            step *= 0.5
            if abs(step) < min_step:
                raise NoEquilibrium(slip, current["slip"], str(e)) from None
    return current


def sweep(wheel, terrain, slips):
    """solve() over slips, each started from the previous equilibrium (with step halving on failure)."""
    results = []
    for slip in slips:
        results.append(_continuation(wheel, terrain, results[-1], slip) if results else solve(wheel, terrain, slip))
    return results


def _print_table(wheel, terrain, slips):
    header = ("i_d", "theta_f", "theta_r", "Td [N]", "Qd/R [N]", "Lcd [N]", "s [mm]", "ed [mm]", "E4 [W]", "time [s]")
    print("%5s %9s %9s %10s %9s %9s %8s %8s %9s %9s" % header)
    rows, times = [], []
    for slip in slips:
        t0 = time.perf_counter()
        try:
            r = _continuation(wheel, terrain, rows[-1], slip) if rows else solve(wheel, terrain, slip)
        except NoEquilibrium as e:
            print("%5.2f no equilibrium (the branch ends after slip %.4f)" % (slip, e.last_slip))
            continue
        times.append(time.perf_counter() - t0)
        rows.append(r)
        print(
            "%5.2f %9.6f %9.6f %10.4f %9.4f %9.4f %8.4f %8.4f %9.5f %9.3f"
            % (r["slip"], r["theta_f"], r["theta_r"], r["Td"], r["driving_force"], r["Lcd"],
               r["s"] * 1e3, r["ed"] * 1e3, r["E4"], times[-1])
        )  # fmt: skip
    return rows, times


if __name__ == "__main__":
    wheel, terrain = paper_case()
    t0 = time.perf_counter()
    tf, tr = rest_state(wheel, terrain)
    t_rest = time.perf_counter() - t0
    print("rest state (i_d = 0, alpha = 0): theta_f = %.6f, theta_r = %.6f rad (%.3f s)" % (tf, tr, t_rest))

    rows, times = _print_table(wheel, terrain, [0.0, 0.05, 0.1, 0.2, 0.3, 0.4])
    worst = max(abs(x) for r in rows for x in r["residuals"])
    print("quadratures flagged by QUADPACK at the solutions: %d" % sum(r["quad_flags"] for r in rows))
    energy = max(abs(r["energy_residual"] - r["energy_identity"]) / r["E1"] for r in rows)
    print("max scaled residual: %.1e" % worst)
    print("max |E1 - E2 - E3 - E4 - V (Qd/R)(1 - cos theta_ed)| / E1: %.1e" % energy)
    print("mean time per solve (continuation from the previous row): %.3f s" % (sum(times[1:]) / len(times[1:])))

    t0 = time.perf_counter()
    solve(wheel, terrain, 0.1)
    print("time per solve (i_d = 0.1 from the rest state): %.3f s" % (time.perf_counter() - t0))
