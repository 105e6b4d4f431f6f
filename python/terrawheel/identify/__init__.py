# SPDX-License-Identifier: MIT
"""Terrain constants from plate tests (docs/identification.md).

One fit per test of the paper, each from a table (CSV file with units in its header, pandas DataFrame, mapping of
columns, or SI arrays by keyword), each returning the constants in SI with their covariance:

- `fit_plate`: quasi-static plate loading/unloading -> kc1, kphi1, n1, kc2, kphi2, n2 (and V0, its metadata);
- `fit_dynamic`: plate loading at several speeds -> lam, kappa (the quasi-static covariance propagated);
- `fit_traction`: plate traction -> ca, tan_phi, a (eq. 19);
- `fit_slip_sinkage`: slip sinkage -> c0, c1, c2 (eq. 23).

`assemble_terrain` makes a `Terrain` of them (or merges them into a base terrain) with the joint covariance, and
`TerrainFit.write` a TOML terrain file with a provenance note; `write_report` a Markdown report with figures.
`synthetic` makes plate tests from known constants. `calibrate` fits chosen constants to measured wheel data (Td,
Qd, the rut depth s, the wheel's own sinkage or theta_f against slip at given loads) with the solver's exact
sensitivities, within plausible bounds, optionally from several starts, reporting what the data do not determine
(a pinned end of the equilibrium branch, flagged constants); `rank_readings` ranks the readings of the paper by the
cost each reaches; `cross_validate` predicts held-out slips with each calibrated model and with linear
interpolation of the data, and `rank_models` ranks them. Needs scipy (the ``identify`` extra); figures need
matplotlib.
"""

from . import synthetic
from .dynamic import DynamicFit, fit_dynamic
from .crossval import Candidate, CrossValidation, cross_validate, muro_readings, rank_models
from .errors import BranchEndWarning, IdentificationError, NotIdentifiableWarning
from .fit import FitResult
from .plate import PlateFit, fit_plate
from .report import write_report
from .slip_sinkage import SlipSinkageFit, fit_slip_sinkage
from .table import parse_quantity
from .terrain import TerrainFit, assemble_terrain
from .traction import TractionFit, fit_traction
from .wheel import BranchEnd, RankedReading, WheelCalibration, calibrate, load_wheel_data, rank_readings

__all__ = [
    "BranchEnd",
    "BranchEndWarning",
    "Candidate",
    "CrossValidation",
    "DynamicFit",
    "FitResult",
    "IdentificationError",
    "NotIdentifiableWarning",
    "PlateFit",
    "RankedReading",
    "SlipSinkageFit",
    "TerrainFit",
    "TractionFit",
    "WheelCalibration",
    "assemble_terrain",
    "calibrate",
    "cross_validate",
    "fit_dynamic",
    "fit_plate",
    "fit_slip_sinkage",
    "fit_traction",
    "load_wheel_data",
    "muro_readings",
    "parse_quantity",
    "rank_models",
    "rank_readings",
    "synthetic",
    "write_report",
]
