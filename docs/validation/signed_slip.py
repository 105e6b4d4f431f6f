# SPDX-License-Identifier: MIT
"""Td(i) and Qd/R(i) of the paper's case over the signed slip range [-1, 1) (docs/model.md, "Braking").

Run from the repository root with terrawheel installed: ``python docs/validation/signed_slip.py`` writes
docs/validation/signed_slip.png.
"""

import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import terrawheel as tw  # noqa: E402


def main():
    solver = tw.Solver(*tw.presets.muro1993())
    slips = np.concatenate([np.linspace(-1.0, 0.0, 201), np.linspace(0.0, 0.999, 200)[1:]])
    sweep = solver.sweep(slips, threads=1)
    ok = sweep.converged
    fig, ax = plt.subplots(figsize=(7.0, 4.2))
    ax.axhline(0.0, color="0.7", lw=0.8)
    ax.axvline(0.0, color="0.7", lw=0.8)
    ax.plot(slips[ok], sweep.td[ok] / 1e3, label="Td")
    ax.plot(slips[ok], sweep.driving_force[ok] / 1e3, label="Qd/R")
    end = sweep.last_solved_slip[~ok]
    if end.size:
        ax.axvline(end[0], color="C3", ls=":", lw=1.0, label=f"branch end ({sweep.status_text[int(np.argmax(~ok))]})")
    ax.set_xlabel("signed slip i = (R omega - V) / max(V, R omega)")
    ax.set_ylabel("force [kN]")
    ax.set_title("Paper's case (Table 1): braking (i < 0, u = V) and driving (i > 0, u = R omega)")
    ax.legend()
    ax.grid(alpha=0.3)
    fig.tight_layout()
    out = pathlib.Path(__file__).with_name("signed_slip.png")
    fig.savefig(out, dpi=110)
    print(out)


if __name__ == "__main__":
    main()
