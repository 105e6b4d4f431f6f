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
`synthetic` makes plate tests from known constants. Needs scipy (the ``identify`` extra); figures need matplotlib.
"""

from . import synthetic
from .dynamic import DynamicFit, fit_dynamic
from .errors import IdentificationError
from .fit import FitResult
from .plate import PlateFit, fit_plate
from .report import write_report
from .slip_sinkage import SlipSinkageFit, fit_slip_sinkage
from .table import parse_quantity
from .terrain import TerrainFit, assemble_terrain
from .traction import TractionFit, fit_traction

__all__ = [
    "DynamicFit",
    "FitResult",
    "IdentificationError",
    "PlateFit",
    "SlipSinkageFit",
    "TerrainFit",
    "TractionFit",
    "assemble_terrain",
    "fit_dynamic",
    "fit_plate",
    "fit_slip_sinkage",
    "fit_traction",
    "parse_quantity",
    "synthetic",
    "write_report",
]
