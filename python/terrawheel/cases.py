# SPDX-License-Identifier: MIT
"""Batches of cases, each with its own wheel, terrain and operating point: parameter studies and Monte Carlo
ensembles.

A case is a row of a table of columns (`CASE_COLUMNS`): its slip (required), load and peripheral speed (the
wheel's if omitted), the wheel's radius and width, and any of the 15 terrain constants; a column left out keeps
the base wheel's or terrain's value. Every case is solved as a new `Solver` of its own problem would solve it:
the state of the equilibrium branch followed in slip from rest (docs/model.md). Consecutive rows with the same
wheel and terrain share a solver, so group the slips of one terrain together.

The cases are handed to the threads in blocks of `SWEEP_BLOCK` rows, each block from new solvers: the results do
not depend on the thread count, nor on splitting the table at multiples of `SWEEP_BLOCK` (what
`terrawheel.cluster` does to spread a batch over the workers of a cluster).
"""

import numpy as np

from . import _core
from ._core import Sensitivities
from .sweep import SweepResult, describe_inputs

#: The columns a case may set: slip, load, peripheral_speed, radius, width, then the terrain constants.
CASE_COLUMNS = tuple(_core.case_columns)
#: Rows per block of the threads; a split of a batch at a multiple of it leaves every result unchanged.
SWEEP_BLOCK = int(_core.sweep_block)


def columns_of(cases):
    """The columns of a table of cases as a dict of 1-D float arrays.

    Parameters
    ----------
    cases : mapping or pandas.DataFrame
        Column name (`CASE_COLUMNS`) -> values.

    Returns
    -------
    dict of str to numpy.ndarray
    """
    if hasattr(cases, "columns") and hasattr(cases, "to_numpy"):  # a pandas DataFrame
        return {str(name): np.asarray(cases[name].to_numpy(), dtype=float) for name in cases.columns}
    return {str(name): np.asarray(values, dtype=float) for name, values in dict(cases).items()}


def solve_cases(wheel, terrain, cases, options=None, numerics=None, threads=None,
                sensitivities=Sensitivities.NONE, progress=None):
    """Solve every case of a table on several threads, with the serial result.

    Parameters
    ----------
    wheel : Wheel
        The base wheel: its load and peripheral speed are the defaults of the operating point, its radius and
        width those of the cases without the columns.
    terrain : Terrain
        The base terrain; a case's terrain columns replace its constants.
    cases : mapping or pandas.DataFrame
        Columns of equal length (`CASE_COLUMNS`), SI; 'slip' is required. A case whose operating point, wheel or
        terrain is out of range is marked ``Status.INVALID_INPUT`` and the others are still solved.
    options : ModelOptions, optional
        The readings of the paper, shared by every case (the defaults if omitted).
    numerics : NumericalOptions, optional
    threads : int, optional
        Worker threads (1 = serial); all hardware threads if omitted.
    sensitivities : Sensitivities, default NONE
        As for `Solver.solve`; ALL gives the derivatives with respect to each case's terrain constants.
    progress : callable, optional
        Called as ``progress(done, total)`` after each chunk of cases.

    Returns
    -------
    SweepResult
        One point per case, in the order of the rows (``optimum`` and ``td_max`` None); its ``inputs`` describe
        the base problem.

    Raises
    ------
    ValueError
        For an unknown column, columns of different lengths, no 'slip' column, or an invalid base problem.
    TypeError
        For a column that is not a 1-D array of numbers.
    """
    options = _core.ModelOptions() if options is None else options
    numerics = _core.NumericalOptions() if numerics is None else numerics
    for record in (wheel, terrain, options, numerics):
        record.validate()
    arrays = _core.solve_cases(wheel, terrain, options, numerics, columns_of(cases), threads, sensitivities,
                               progress)
    return SweepResult(arrays, describe_inputs(wheel, terrain, options, numerics))


__all__ = ["CASE_COLUMNS", "SWEEP_BLOCK", "columns_of", "solve_cases"]
