# SPDX-License-Identifier: MIT
"""Synthetic plate tests and wheel tests: the curves a terrain's laws (or the wheel model) give, with Gaussian
measurement errors.

For round-trip tests of the fits, for planning a test (how many plates, speeds, points does a constant need), and
for the example. Each function returns a table (a dict of ``name [unit]`` columns in SI) that every fit reads, and
`write_csv` writes it in the units of a laboratory. The errors are independent, normal, of one standard deviation
``noise`` times the largest value of the measured quantity in the test (a transducer of fixed resolution).
"""

import csv
import os

import numpy as np

from .. import laws
from .table import COLUMNS, UNITS, _HEADER, _key


def _noisy(values, noise, rng):
    """values plus normal errors of standard deviation noise * max|values|."""
    return values + rng.normal(0.0, noise * float(np.max(np.abs(values))), values.shape)


def plate_test(terrain, widths=(0.05, 0.1, 0.2), depths=(0.03, 0.05), points=25, noise=0.01, rng=None):
    """Quasi-static plate loading to each depth and unloading from it, on plates of each width.

    Parameters
    ----------
    terrain : Terrain
        kc1, kphi1, n1, kc2, kphi2, n2 and v0 (SI).
    widths : sequence of float
        Plate widths [m].
    depths : sequence of float
        Largest sinkage of the curves [m]; each width is loaded once to each depth, then unloaded until the
        pressure has fallen to a tenth of its largest value.
    points : int
        Points of each loading and of each unloading branch.
    noise : float
        Standard deviation of the pressure errors, as a fraction of the largest pressure of the test.
    rng : numpy.random.Generator, optional

    Returns
    -------
    dict
        ``sinkage [m]``, ``pressure [Pa]``, ``plate width [m]``, ``curve``, ``loading speed [m/s]`` (V0).
    """
    rng = np.random.default_rng() if rng is None else rng
    z, p, b, curve = [], [], [], []
    for width in widths:
        k1 = laws.size_effect(kc=terrain.kc1, kphi=terrain.kphi1, b=width)
        k2 = laws.size_effect(kc=terrain.kc2, kphi=terrain.kphi2, b=width)
        for depth in depths:
            up = np.linspace(depth / points, depth, points)
            pm = float(laws.loading_pressure(z=depth, k=k1, n=terrain.n1))
            rebound = depth - (0.9 * pm / k2) ** (1.0 / terrain.n2)  # where p = pm / 10
            down = np.linspace(depth, rebound, points + 1)[1:]
            z += [up, down]
            p += [laws.loading_pressure(z=up, k=k1, n=terrain.n1),
                  laws.unloading_pressure(z=down, z_max=depth, p_max=pm, k2=k2, n2=terrain.n2)]
            b.append(np.full(2 * points, width))
            curve.append(np.full(2 * points, f"b{width * 100:g}cm-z{depth * 100:g}cm"))
    p = _noisy(np.concatenate(p), noise, rng)
    return {"sinkage [m]": np.concatenate(z), "pressure [Pa]": p, "plate width [m]": np.concatenate(b),
            "curve": np.concatenate(curve), "loading speed [m/s]": terrain.v0}


def dynamic_test(terrain, speeds=(0.01, 0.03, 0.1, 0.3), width=0.1, depth=0.05, points=25, noise=0.01, rng=None):
    """Plate loading at each loading speed.

    Parameters
    ----------
    terrain : Terrain
        kc1, kphi1, n1, lam, kappa, v0 (SI).
    speeds : sequence of float
        Loading speeds [m/s].
    width, depth : float
        Plate width and largest sinkage [m].
    points : int
        Points per curve.
    noise : float
        Standard deviation of the pressure errors, as a fraction of the largest pressure.
    rng : numpy.random.Generator, optional

    Returns
    -------
    dict
        ``sinkage [m]``, ``pressure [Pa]``, ``loading speed [m/s]``, ``plate width [m]``.
    """
    rng = np.random.default_rng() if rng is None else rng
    k1 = laws.size_effect(kc=terrain.kc1, kphi=terrain.kphi1, b=width)
    z = np.tile(np.linspace(depth / points, depth, points), len(speeds))
    v = np.repeat(np.asarray(speeds, dtype=float), points)
    f = laws.velocity_factor(v=v, lam=terrain.lam, kappa=terrain.kappa, v0=terrain.v0)
    p = _noisy(laws.loading_pressure(z=z, k=k1, n=terrain.n1, factor=f), noise, rng)
    return {"sinkage [m]": z, "pressure [Pa]": p, "loading speed [m/s]": v, "plate width [m]": width}


def traction_test(terrain, normal_stresses=(10e3, 20e3, 40e3), displacement=0.06, points=30, noise=0.01, rng=None):
    """Plate traction at each normal stress.

    Parameters
    ----------
    terrain : Terrain
        ca, tan_phi, a (SI).
    normal_stresses : sequence of float
        [Pa].
    displacement : float
        Largest shear displacement [m].
    points : int
        Points per curve.
    noise : float
        Standard deviation of the shear-stress errors, as a fraction of the largest shear stress.
    rng : numpy.random.Generator, optional

    Returns
    -------
    dict
        ``displacement [m]``, ``shear stress [Pa]``, ``normal stress [Pa]``.
    """
    rng = np.random.default_rng() if rng is None else rng
    j = np.tile(np.linspace(displacement / points, displacement, points), len(normal_stresses))
    sigma = np.repeat(np.asarray(normal_stresses, dtype=float), points)
    tau = _noisy(laws.shear_stress(j=j, sigma=sigma, ca=terrain.ca, tan_phi=terrain.tan_phi, a=terrain.a), noise,
                 rng)
    return {"displacement [m]": j, "shear stress [Pa]": tau, "normal stress [Pa]": sigma}


def slip_sinkage_test(terrain, pressures=(20e3, 30e3, 45e3), displacement=(0.01, 0.05), points=20, noise=0.005,
                      rng=None):
    """Slip sinkage under each pressure.

    Parameters
    ----------
    terrain : Terrain
        c0, c1, c2 (SI).
    pressures : sequence of float
        Plate pressures [Pa].
    displacement : tuple of (float, float)
        First and last slip displacement [m].
    points : int
        Points per curve.
    noise : float
        Standard deviation of the sinkage errors, as a fraction of the largest sinkage.
    rng : numpy.random.Generator, optional

    Returns
    -------
    dict
        ``displacement [m]``, ``sinkage [m]``, ``pressure [Pa]``.
    """
    rng = np.random.default_rng() if rng is None else rng
    j = np.tile(np.linspace(*displacement, points), len(pressures))
    p = np.repeat(np.asarray(pressures, dtype=float), points)
    s = _noisy(laws.slip_sinkage(j=j, p=p, c0=terrain.c0, c1=terrain.c1, c2=terrain.c2), noise, rng)
    return {"displacement [m]": j, "sinkage [m]": s, "pressure [Pa]": p}


def wheel_test(wheel, terrain, slips=(0.02, 0.05, 0.08, 0.12, 0.16, 0.2), loads=None, sigmas=None, options=None,
               rng=None):
    """Wheel tests: the outputs the wheel model gives at each slip and load, with normal errors of given sigmas.

    Parameters
    ----------
    wheel : Wheel
        The tested wheel (its load is the default of `loads`).
    terrain : Terrain
    slips : sequence of float
        Slip ratios of each load.
    loads : sequence of float, optional
        Axle loads [N]; the wheel's if omitted.
    sigmas : mapping of str to float, optional
        Output (td, qd, s, wheel_sinkage, theta_f) -> standard deviation of its errors (SI); default
        ``{"td": 2.0, "s": 2e-4}``.
    options : ModelOptions, optional
    rng : numpy.random.Generator, optional

    Returns
    -------
    dict
        ``slip [-]``, ``load [N]``, one column per output and its ``sigma <output>`` constant.

    Raises
    ------
    ValueError
        If the model has no equilibrium at one of the operating points.
    """
    from ..solver import Solver

    rng = np.random.default_rng() if rng is None else rng
    sigmas = {"td": 2.0, "s": 2e-4} if sigmas is None else dict(sigmas)
    loads = (wheel.load,) if loads is None else tuple(loads)
    slip = np.tile(np.asarray(slips, dtype=float), len(loads))
    load = np.repeat(np.asarray(loads, dtype=float), len(slips))
    solver = Solver(wheel, terrain) if options is None else Solver(wheel, terrain, options)
    sweep = solver.solve_batch(slip, load, threads=1)
    if not sweep.converged.all():
        k = int(np.flatnonzero(~sweep.converged)[0])
        raise ValueError(f"no equilibrium at slip {slip[k]:g}, load {load[k]:g} N ({sweep.status_text[k]}): choose "
                         f"operating points on the branch")
    units = {"td": "N", "qd": "N m", "s": "m", "wheel_sinkage": "m", "theta_f": "rad"}
    table = {"slip [-]": slip, "load [N]": load}
    for name, sigma in sigmas.items():
        label = name.replace("_", " ")
        table[f"{label} [{units[name]}]"] = getattr(sweep, name) + rng.normal(0.0, sigma, slip.shape)
        table[f"sigma {label} [{units[name]}]"] = float(sigma)
    return table


def write_csv(path, table, units=None, notes=(), digits=6):
    """Write a synthetic table as CSV: per-test constants as ``# name [unit] = value`` lines, then the columns.

    Parameters
    ----------
    path : str or os.PathLike
    table : dict
        ``name [m]``-style SI columns (scalars: constants of the file), as the functions above return.
    units : dict of str to str, optional
        Column key -> unit to write it in (e.g. ``{"sinkage": "cm", "pressure": "kPa"}``); SI otherwise.
    notes : sequence of str
        Comment lines at the top (say that the data are synthetic).
    digits : int
        Significant digits of the values.
    """
    units = units or {}
    columns, constants = [], []
    for header, values in table.items():
        key = _key(_HEADER.match(header).group("name"))
        if key == "curve":
            columns.append(("curve", np.asarray(values)))
            continue
        unit = units.get(key, COLUMNS[key][1])
        converted = np.asarray(values, dtype=float) / UNITS[COLUMNS[key][0]][unit]
        name = f"{key.replace('_', ' ')} [{unit}]"
        (constants if converted.ndim == 0 else columns).append((name, converted))
    with open(os.fspath(path), "w", newline="", encoding="utf-8") as stream:
        for note in notes:
            stream.write(f"# {note}\n")
        for name, value in constants:
            stream.write(f"# {name} = {float(value):.{digits}g}\n")
        writer = csv.writer(stream, lineterminator="\n")
        writer.writerow([name for name, _ in columns])
        for row in zip(*(values for _, values in columns)):
            writer.writerow([v if isinstance(v, str) else f"{float(v):.{digits}g}" for v in row])


__all__ = ["dynamic_test", "plate_test", "slip_sinkage_test", "traction_test", "wheel_test", "write_csv"]
