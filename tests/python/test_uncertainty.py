# SPDX-License-Identifier: MIT
"""Uncertainty bands: Monte Carlo (seeded, reproducible) and linearised with the exact sensitivities agree at a
1 % spread of the constants, and part at larger spreads (docs/identification.md, "Uncertainty")."""

import numpy as np
import pytest

import terrawheel as tw
from terrawheel import uncertainty

#: The constants of the paper's terrain spread in these tests: all but ca (0 there: nothing to spread) and c1, the
#: exponent of the pressure in Pa of eq. 23, on which the slip sinkage depends as p^c1 = exp(c1 ln p) with
#: ln p ~ 10: 1 % of c1 moves the slip sinkage by 20 %, far from linear (test_c1_is_not_linear_at_one_per_cent).
SPREAD = ("kc1", "kphi1", "n1", "kc2", "kphi2", "n2", "lam", "kappa", "tan_phi", "a", "c0", "c2")
SLIPS = np.array([0.02, 0.1, 0.2, 0.3])


@pytest.fixture(scope="module")
def solver():
    return tw.Solver(*tw.presets.muro1993())


def bands(solver, spread, draws, seed=1):
    cov = uncertainty.relative_covariance(solver.terrain, spread, SPREAD)
    return (uncertainty.monte_carlo(solver, cov, SLIPS, draws=draws, seed=seed, threads=2),
            uncertainty.linearised(solver, cov, SLIPS, threads=2))


def test_draws_are_seeded(solver):
    cov = uncertainty.relative_covariance(solver.terrain, 0.05, ("tan_phi", "a"))
    a = uncertainty.draw_terrains(solver.terrain, cov, 50, seed=7)
    b = uncertainty.draw_terrains(solver.terrain, cov, 50, seed=7)
    c = uncertainty.draw_terrains(solver.terrain, cov, 50, seed=8)
    assert list(a) == ["tan_phi", "a"]  # only the constants with a variance
    np.testing.assert_array_equal(a["tan_phi"], b["tan_phi"])
    assert not np.array_equal(a["tan_phi"], c["tan_phi"])
    assert np.std(a["tan_phi"]) / solver.terrain.tan_phi == pytest.approx(0.05, rel=0.3)


def test_monte_carlo_and_linearised_agree_at_one_per_cent(solver):
    mc, lin = bands(solver, 0.01, draws=1000)
    assert mc.converged.min() == 1000
    z = uncertainty.compare(mc, lin)
    for out in mc.outputs:
        assert np.all(np.abs(z[out]["mean"]) < 3.0), (out, z[out]["mean"])
        assert np.all(np.abs(z[out]["std"]) < 3.0), (out, z[out]["std"])
        assert np.all(lin.std[out] > 0.0)
    # the bands are the quantiles about the nominal value
    np.testing.assert_allclose(lin.quantiles["td"][1], lin.nominal["td"])
    assert np.all(mc.quantiles["td"][0] < mc.quantiles["td"][2])


def test_they_part_at_twenty_per_cent(solver):
    mc, lin = bands(solver, 0.2, draws=300)
    z = uncertainty.compare(mc, lin)
    worst = max(np.nanmax(np.abs(z[out][kind])) for out in mc.outputs for kind in ("mean", "std"))
    assert worst > 5.0
    # near the end of the branch some draws have no equilibrium at all
    assert mc.converged[-1] < 300


def test_c1_is_not_linear_at_one_per_cent(solver):
    cov = uncertainty.relative_covariance(solver.terrain, 0.01, ("c1",))
    slips = SLIPS[-1:]
    z = uncertainty.compare(uncertainty.monte_carlo(solver, cov, slips, draws=1000, seed=1, threads=2),
                            uncertainty.linearised(solver, cov, slips))["td"]
    assert z["mean"][0] < -3.0 and z["std"][0] > 3.0  # the Monte Carlo Td is lower and wider than linearised


def test_inputs_are_checked(solver):
    cov = uncertainty.relative_covariance(solver.terrain, 0.01, ("tan_phi",))
    with pytest.raises(ValueError, match="shape"):
        uncertainty.linearised(solver, cov[:3, :3], SLIPS)
    with pytest.raises(ValueError, match="draws"):
        uncertainty.monte_carlo(solver, cov, SLIPS, draws=1)
    with pytest.raises(ValueError, match="output 'sinkage' is invalid"):
        uncertainty.linearised(solver, cov, SLIPS, outputs=("sinkage",))
    with pytest.raises(ValueError, match="not a terrain constant"):
        uncertainty.relative_covariance(solver.terrain, 0.01, ("tanphi",))
    bad = cov.copy()
    bad[0, 0] = -1.0
    with pytest.raises(ValueError, match="positive semi-definite"):
        uncertainty.linearised(solver, bad, SLIPS)
