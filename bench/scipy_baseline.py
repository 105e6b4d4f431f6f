# SPDX-License-Identifier: MIT
"""Muro (1993) driven rigid wheel in plain NumPy/SciPy: the peer baseline of the benchmark suite.

The same model as the engine at its default readings (docs/model.md): switch at theta_dmax (A1), velocity factor
on loading only (A2), slip sinkage in integral form (A4), no velocity factor in eq. 31 and the rut plate of length
2 pi R (1 - i_d) (A5), eccentricity of the vertical traction (A6), theta_ed = asin(ed/R) (A7) and the corrected
entry from the wheel depth (A8); for soils without adhesion (ca = 0, as in the paper's case), where sigma is never
clamped inside the contact and the contact splits into two smooth pieces at the switch.

Written as a numpy programmer would: every integral is a fixed Gauss-Legendre rule with the end-point-smoothing
map x = 35t^4 - 84t^5 + 70t^6 - 20t^7 on each piece, all integrands evaluated on one vectorised array of nodes;
the rest state by brentq (theta_r from the exit condition, theta_f from the vertical balance), the equilibrium in
x = (theta_f, theta_r, Td/W) by MINPACK's hybrid method (scipy.optimize.root, "hybr") from a secant predictor along
the sweep. SI units throughout.
"""

import math

import numpy as np
from scipy import optimize

NODES = 24  # per smooth piece, as the engine's default
RESIDUAL_TOL = 1e-12  # accepted max-norm of the scaled residuals (the engine's default: 1e-11)


def paper_case():
    """Wheel and terrain of the paper's Table 1, in SI (docs/model.md, "The paper's units")."""
    n1, n2, kappa, c1, c2 = 0.809, 0.757, 1.35, 2.065, 1.074
    wheel = {"load": 1.52e3, "radius": 0.16, "width": 0.095, "peripheral_speed": 0.0707}
    terrain = {
        "kc1": 14.46 * 100.0 ** (n1 + 1), "kphi1": 4.95 * 100.0 ** (n1 + 2), "n1": n1,
        "kc2": 48.10 * 100.0 ** (n2 + 1), "kphi2": 36.47 * 100.0 ** (n2 + 2), "n2": n2,
        "lam": 0.18 * 100.0**kappa, "kappa": kappa, "v0": 0.035 * 0.01,
        "ca": 0.0, "tan_phi": 0.423, "a": 1.76 * 100.0,
        "c0": 9.738e-6 * 0.01 * 1000.0 ** (-c1) * 100.0**c2, "c1": c1, "c2": c2,
    }  # fmt: skip
    return wheel, terrain


def smoothed_rule(n):
    """n Gauss-Legendre nodes and weights on [0, 1] composed with the end-point-smoothing map."""
    t, w = np.polynomial.legendre.leggauss(n)
    t, w = 0.5 * (t + 1.0), 0.5 * w
    return t**4 * (35.0 + t * (-84.0 + t * (70.0 - 20.0 * t))), w * 140.0 * t**3 * (1.0 - t) ** 3


def cpow(x, e):
    """x^e, 0 for x <= 0 (the plate laws have no meaning for a negative base); e > 0."""
    return np.maximum(x, 0.0) ** e


class Model:
    """One wheel on one terrain: residuals and outputs of a trial state (eqs. 4, 12-35)."""

    def __init__(self, wheel, terrain, nodes=NODES):
        if terrain["ca"] != 0.0:
            raise ValueError("the baseline covers soils without adhesion (ca = 0)")
        self.w, self.t = wheel, terrain
        self.x01, self.w01 = smoothed_rule(nodes)
        self.inv_static = 1.0 / (1.0 + terrain["lam"] * terrain["v0"] ** terrain["kappa"])

    def evaluate(self, slip, theta_f, theta_r, td):
        """Forces and the scaled residuals (vertical force / W, exit condition / R, eq. 35 / W), or None outside
        the physical domain."""
        W, R, B, rw = self.w["load"], self.w["radius"], self.w["width"], self.w["peripheral_speed"]
        t = self.t
        if not (0.0 < theta_f < 0.5 * math.pi and -theta_f < theta_r < 0.5 * math.pi and abs(td) < W):
            return None
        alpha = math.atan(td / W)  # Fig. 6
        ca, sa, keep = math.cos(alpha), math.sin(alpha), 1.0 - slip
        sf, cf = math.sin(theta_f), math.cos(theta_f)
        b = R * (sf + math.sin(theta_r))  # size effect: contact length
        k1, k2 = t["kc1"] / b + t["kphi1"], t["kc2"] / b + t["kphi2"]  # eq. 17
        theta_s = math.asin(keep * sa) - alpha  # eq. 16 at Vp = 0 (A1)
        if not (-theta_r < theta_s < theta_f):
            return None

        def locus(th):  # eq. 15, closed form
            return R * (ca * (np.cos(th) - cf) + sa * ((sf - np.sin(th)) - keep * (theta_f - th)))

        d_s = max(float(locus(theta_s)), 0.0)
        q_s = k1 * d_s ** t["n1"] * self.inv_static  # Vp = 0 at the switch: F = 1 / (1 + lam V0^kappa) * 1

        # nodes of both pieces, [-theta_r, theta_s] and [theta_s, theta_f], in one array
        h1, h2 = theta_s + theta_r, theta_f - theta_s
        th = np.concatenate((-theta_r + h1 * self.x01, theta_s + h2 * self.x01))
        wt = np.concatenate((h1 * self.w01, h2 * self.w01))
        s, c = np.sin(th), np.cos(th)
        d = R * (ca * (c - cf) + sa * ((sf - s) - keep * (theta_f - th)))
        vp = rw * (s * ca + c * sa - keep * sa)  # eq. 16
        jd = np.maximum(R * ((theta_f - th) - keep * (sf - s)), 0.0)  # eq. 4
        n = len(self.x01)  # the first n nodes unload, the others load
        q = np.empty_like(th)
        q[n:] = (1.0 + t["lam"] * cpow(vp[n:], t["kappa"])) * self.inv_static * k1 * cpow(d[n:], t["n1"])
        q[:n] = np.maximum(q_s - k2 * cpow(d_s - d[:n], t["n2"]), 0.0)
        g = 1.0 - np.exp(-t["a"] * jd)  # eq. 19
        cos_at, sin_at = c * ca - s * sa, s * ca + c * sa  # of alpha + theta
        den = cos_at + g * t["tan_phi"] * sin_at
        if not (den > 0.0).all():
            return None
        sigma = np.maximum(q / den, 0.0)  # eq. 18 with ca = 0
        tau = sigma * t["tan_phi"] * g
        pv = sigma * c + tau * s  # p cos(theta - delta)
        span = theta_f + theta_r

        load = B * R * (wt @ pv)  # eq. 21
        torque = B * R * R * (wt @ tau)  # eq. 22
        ed0 = B * R * R * (wt @ (pv * s)) / W  # eq. 32 (A6)
        js = b * slip / (1.0 - slip)  # eq. 28
        sink = wt @ (cpow(pv, t["c1"]) * cpow((theta_f - th) / span, t["c2"] - 1.0))
        ss = t["c0"] * t["c2"] * (js ** t["c2"] if js > 0.0 else 0.0) / span * sink  # eq. 29 (A4)
        s0, u0 = R * (1.0 - cf), R * (1.0 - math.cos(theta_r))  # eqs. 12, 13
        sinkage = s0 - u0 + ss  # eq. 30
        if not (s0 + ss < R):
            return None
        k1p = t["kc1"] / (2.0 * math.pi * R * keep) + t["kphi1"]  # A5: the rut plate
        lcd = B * k1p * max(sinkage, 0.0) ** (t["n1"] + 1.0) / (t["n1"] + 1.0)  # eq. 31, no velocity factor
        theta_fc = math.acos(min(max(1.0 - (s0 + ss) / R, -1.0), 1.0))  # A8
        sr = math.sin(theta_r)
        ed = (math.sin(theta_fc) + sr) * (R * sr + ed0) / (sf + sr) - R * sr  # eq. 33
        theta_ed = math.asin(min(max(ed / R, -1.0), 1.0))  # eq. 35 (A7)
        td_model = torque / R * math.cos(theta_ed) - lcd
        exit_res = (float(locus(-theta_r)) - (d_s - (q_s / k2) ** (1.0 / t["n2"]))) / R  # q(-theta_r) = 0
        res = (load / W - 1.0, exit_res, (td - td_model) / W)
        if not all(math.isfinite(r) for r in res):
            return None
        return {"slip": slip, "load": W, "theta_f": theta_f, "theta_r": theta_r, "td": td, "s": sinkage,
                "torque": torque, "compaction": lcd, "ed": ed, "residual": res}

    def residual(self, slip, x):
        out = self.evaluate(slip, x[0], x[1], x[2] * self.w["load"])
        return np.full(3, 1e3) if out is None else np.array(out["residual"])  # outside: a large residual

    def rest_state(self):
        """(theta_f, theta_r) at slip 0, alpha = 0: theta_r from the exit condition for each theta_f, theta_f
        from the vertical balance (the paper's flow chart), both by brentq."""

        def exit_angle(theta_f):
            def g(theta_r):
                out = self.evaluate(0.0, theta_f, theta_r, 0.0)
                return out["residual"][1] if out else -1.0  # outside: exit behind the switch, theta_r too small

            return optimize.brentq(g, 1e-9, 0.5 * math.pi - 1e-9, xtol=1e-15)

        def load_mismatch(theta_f):
            return self.evaluate(0.0, theta_f, exit_angle(theta_f), 0.0)["residual"][0]

        theta_f = optimize.brentq(load_mismatch, 1e-3, 1.5, xtol=1e-15)
        return theta_f, exit_angle(theta_f)

    def correct(self, slip, x0):
        """The equilibrium at `slip` from the start x0 = (theta_f, theta_r, Td/W), or None."""
        sol = optimize.root(lambda x: self.residual(slip, x), x0, method="hybr", options={"xtol": 1e-14})
        out = self.evaluate(slip, sol.x[0], sol.x[1], sol.x[2] * self.w["load"])
        if out is None or max(abs(r) for r in out["residual"]) > RESIDUAL_TOL:
            return None
        out["nfev"] = sol.nfev
        return out

    def solve(self, slip):
        """Cold: the rest state, the equilibrium at slip 0 from it, then directly (or in halving steps) to `slip`."""
        tf, tr = self.rest_state()
        start = self.correct(0.0, np.array([tf, tr, 0.0]))
        if start is None or slip == 0.0:
            return start
        return self.continuation(start, slip)

    def continuation(self, start, slip, min_step=1e-4):
        current, step = start, slip - start["slip"]
        while current["slip"] != slip:
            target = slip if abs(slip - current["slip"]) <= abs(step) else current["slip"] + step
            nxt = self.correct(target, state(current))
            if nxt is None:
                step *= 0.5
                if abs(step) < min_step:
                    return None
            else:
                current, step = nxt, 2.0 * step
        return current

    def sweep(self, slips):
        """Every slip in increasing order: the first cold, each other from the previous equilibria."""
        first = self.solve(slips[0])
        return [first] + self.sweep_from(first, slips[1:])

    def sweep_from(self, start, slips):
        """The equilibria at `slips` (increasing, above start's), each from a secant predictor through the two
        previous equilibria (from `start` alone for the first)."""
        rows = [start]
        for slip in slips:
            prev = rows[-1]
            if prev is None:
                rows.append(None)
                continue
            x0 = state(prev)
            if len(rows) > 1 and rows[-2] is not None:
                x0 = x0 + (x0 - state(rows[-2])) * (slip - prev["slip"]) / (prev["slip"] - rows[-2]["slip"])
            rows.append(self.correct(slip, x0) or self.continuation(prev, slip))
        return rows[1:]


def state(row):
    """x = (theta_f, theta_r, Td/W) of a solution."""
    return np.array([row["theta_f"], row["theta_r"], row["td"] / row["load"]])
