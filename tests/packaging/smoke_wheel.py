# SPDX-License-Identifier: MIT
"""Smoke test of an installed terrawheel wheel (tools/check_dist.sh runs it in a fresh venv, outside the source
tree): the package imported is the installed one, the paper's case solves where the paper's branch says, a fit of a
synthetic plate traction test recovers its constants, and a tabulated wheel answers as the solver does."""

import math
import os
import sys

import numpy as np

import terrawheel as tw
from terrawheel import identify
from terrawheel.identify import synthetic

source_tree = sys.argv[1] if len(sys.argv) > 1 else None
installed = os.path.dirname(tw.__file__)
assert "site-packages" in installed, f"terrawheel imported from {installed}, not from an installed wheel"
assert source_tree is None or not installed.startswith(os.path.abspath(source_tree)), installed
print(f"terrawheel {tw.__version__} from {installed}")

# the paper's case: a driving force at 10 % slip, and the branch's end between 50 and 60 % (docs/validation.md)
wheel, terrain = tw.presets.muro1993()
solver = tw.Solver(wheel, terrain)
r = solver.try_solve(0.10, sensitivities=tw.Sensitivities.OPERATING_POINT)
assert r.converged and r.td > 0.0 and math.isfinite(r.derivative("td", "slip")), r
end = solver.try_solve(0.60)
assert not end.converged and 0.5 < end.last_solved_slip < 0.6, end
print(f"paper's case: Td(10 %) = {r.td:.1f} N, the branch ends at slip {end.last_solved_slip:.4f}")

# a fit from identify: ca, tan_phi and a from a synthetic plate traction test of the paper's sand
data = synthetic.traction_test(terrain, noise=0.002, rng=np.random.default_rng(1))
fit = identify.fit_traction(data)
for name in ("tan_phi", "a"):
    assert abs(fit[name] / getattr(terrain, name) - 1.0) < 0.05, (name, fit[name], getattr(terrain, name))
print(f"fit_traction: tan_phi = {fit['tan_phi']:.4f} (true {terrain.tan_phi:.4f}), a = {fit['a']:.2f} 1/m")

# a tabulated wheel over a small box, against the solver inside it
v = wheel.peripheral_speed
box = tw.TableBox(slip_max=0.3, load_min=0.9 * wheel.load, load_max=1.1 * wheel.load, speed_min=v / 1.2,
                  speed_max=v * 1.2)
table = tw.TabulatedWheel.build(solver, box)
values = table.evaluate(0.1, wheel.load, v)
assert abs(float(values.td) - r.td) < 1e-4 * abs(r.td), (float(values.td), r.td)
print(f"tabulated: Td(10 %) = {float(values.td):.1f} N")
print("smoke test of the installed wheel passed")
