# SPDX-License-Identifier: MIT
"""terrawheel: tractive performance of a driven rigid wheel on soft ground, after T. Muro (1993).

>>> import terrawheel as tw
>>> wheel, terrain = tw.presets.muro1993()
>>> solver = tw.Solver(wheel, terrain)
>>> result = solver.solve(0.1)            # slip ratio 10 %
>>> sweep = solver.sweep([0.0, 0.1, 0.2])  # a SweepResult of numpy arrays

Every quantity is SI (N, m, s, Pa, rad); `terrawheel.units` converts the paper's units.
"""

from . import _core, laws, plot, presets, units
from ._core import (
    BekkerSoil,
    ReeceSoil,
    SkidTransition,
    WongReeceOptions,
    WongReeceResult,
    Domain,
    ModelOptions,
    NoEquilibriumError,
    NumericalOptions,
    PaperSpeed,
    Result,
    ResultField,
    DiagnosticField,
    Sensitivities,
    SolverError,
    Status,
    TableBox,
    TableFileError,
    TableResolution,
    Warning,
    Terrain,
    Wheel,
    default_low_speed,
    min_entry_angle,
    result_fields,
    diagnostic_fields,
    sensitivity_outputs,
    sensitivity_parameters,
    motion_parameters,
)
from .params import ParameterFileError, load_parameters, load_terrain, load_wheel, save_parameters
from .solver import Solver
from .sweep import Optimum, SweepResult
from .tabulated import TabulatedValues, TabulatedWheel
from . import soils  # noqa: E402 (adds Terrain.from_bekker and Terrain.to_bekker)
from .wong_reece import WongReece, WongReeceSweep
from ._signatures import public

# Python functions of this module (help() and the stubs read them as such), calling the core
no_equilibrium = public(_core.no_equilibrium)
slip_ratio = public(_core.slip_ratio)
status_text = public(_core.status_text)

__version__ = _core.__version__

__all__ = [
    "BekkerSoil",
    "ReeceSoil",
    "SkidTransition",
    "WongReece",
    "WongReeceOptions",
    "WongReeceResult",
    "WongReeceSweep",
    "soils",
    "Domain",
    "ModelOptions",
    "NoEquilibriumError",
    "NumericalOptions",
    "Optimum",
    "PaperSpeed",
    "ParameterFileError",
    "ResultField",
    "DiagnosticField",
    "Result",
    "Solver",
    "Sensitivities",
    "SolverError",
    "Status",
    "SweepResult",
    "TableBox",
    "TableFileError",
    "TableResolution",
    "TabulatedValues",
    "TabulatedWheel",
    "Terrain",
    "Warning",
    "Wheel",
    "__version__",
    "load_parameters",
    "load_terrain",
    "laws",
    "load_wheel",
    "plot",
    "presets",
    "min_entry_angle",
    "no_equilibrium",
    "result_fields",
    "diagnostic_fields",
    "sensitivity_outputs",
    "sensitivity_parameters",
    "motion_parameters",
    "save_parameters",
    "slip_ratio",
    "default_low_speed",
    "status_text",
    "units",
]

# the enum of each reading of ModelOptions, from its field table (written by tools/gen_stubs.py)
from ._core import (
    SwitchPoint,
    VelocityEffect,
    SlipSinkage,
    CompactionSpeed,
    CompactionFactor,
    RutPlate,
    EccentricityMoment,
    ResultantAngle,
    CorrectedEntry,
    SkidSinkage,
    BrakingEfficiency,
)

__all__ += [
    "SwitchPoint",
    "VelocityEffect",
    "SlipSinkage",
    "CompactionSpeed",
    "CompactionFactor",
    "RutPlate",
    "EccentricityMoment",
    "ResultantAngle",
    "CorrectedEntry",
    "SkidSinkage",
    "BrakingEfficiency",
]
# end of the readings
