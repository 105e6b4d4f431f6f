# SPDX-License-Identifier: MIT
"""Results of a sweep over slip (or of a batch of slip/load pairs) as numpy arrays."""

import math
from typing import NamedTuple, Optional

import numpy as np

from ._core import (Status, __version__, diagnostic_fields, result_fields, sensitivity_outputs, sensitivity_parameters,
                    status_text)

#: Names of the scalar outputs, one array each (from the C++ ``terrawheel::result_fields``).
FIELDS = tuple(field.name for field in result_fields)
#: SI unit of each field.
UNITS = {field.name: field.unit for field in result_fields}
#: Per-point diagnostics besides the fields.
DIAGNOSTICS = ("status", "warnings", "iterations", "evaluations", "kinsol_flag", "last_solved_slip", "residual")
#: Column names of the three equilibrium residuals (vertical force /W, exit condition /R, Td consistency /W).
RESIDUAL_COLUMNS = ("residual_vertical", "residual_exit", "residual_td")


def describe_inputs(wheel, terrain, options, numerics=None):
    """The inputs of a solve as plain data, as CSV, JSON and `SweepResult.to_dataframe` record them.

    Parameters
    ----------
    wheel : Wheel
    terrain : Terrain
    options : ModelOptions
    numerics : NumericalOptions, optional

    Returns
    -------
    dict
        'terrawheel' (the version), 'wheel' and 'terrain' (field -> SI value; unknown optional fields left
        out), 'input_units' (the SI unit of
        each), 'options' (field -> value name, e.g. 'MAX_DEFORMATION', or number) and 'numerics' if given.
    """
    def known(record):  # an unknown (NaN) optional field is left out, as in a parameter file
        return {key: value for key, value in record.to_dict().items() if not math.isnan(value)}

    out = {
        "terrawheel": __version__,
        "wheel": known(wheel),
        "terrain": known(terrain),
        "input_units": {"wheel": dict(wheel.units), "terrain": dict(terrain.units)},
        "options": {name: getattr(value, "name", value) for name, value in options.to_dict().items()},
    }
    if numerics is not None:
        out["numerics"] = numerics.to_dict()
    return out


class Optimum(NamedTuple):
    """A maximum along slip, refined between the grid points around the best one.

    Attributes
    ----------
    slip : float
        Slip ratio i_d at the maximum.
    td : float
        Effective driving force Td there [N].
    e4 : float
        Effective drawbar pull energy per second E4 there [W].
    """

    slip: float
    td: float
    e4: float


class SweepResult:
    """The points of a sweep or batch, in the order of the slips given.

    Attributes
    ----------
    <field> : numpy.ndarray
        One float array per name of `FIELDS` (SI units, see `UNITS`); NaN where the point failed.
    status : numpy.ndarray
        `Status` codes (int).
    iterations, evaluations, kinsol_flag : numpy.ndarray
        Solver counters per point (int).
    warnings : numpy.ndarray
        `Warning` flags of each converged point (int).
    last_solved_slip : numpy.ndarray
        For points past the end of the equilibrium branch, the slip where it ends.
    residual : numpy.ndarray
        The three equilibrium residuals per point, shape (n, 3).
    optimum : Optimum or None
        The argmax of E4 (the paper's optimum slip; Td_opt = ``optimum.td``); None for a batch or when no point
        converged.
    td_max : Optimum or None
        The argmax of Td; None for a batch or when no point converged.
    sensitivity : numpy.ndarray or None
        With sensitivities requested, d(output)/d(parameter) per point, shape (n, len(sensitivity_outputs),
        len(sensitivity_parameters)); see `derivative`.
    inputs : dict or None
        The wheel, terrain and options solved (`describe_inputs`), when the solver gave them.
    """

    def __init__(self, arrays, inputs=None):
        """Wrap the arrays returned by the compiled ``Solver.sweep`` or ``Solver.solve_batch``.

        Parameters
        ----------
        arrays : dict
            One array per name of `FIELDS` and `DIAGNOSTICS`, and optionally 'optimum' and 'td_max'
            ((slip, td, e4) tuples or None).
        inputs : dict, optional
            What was solved, as `describe_inputs` gives it.
        """
        arrays = dict(arrays)
        optimum, td_max = arrays.pop("optimum", None), arrays.pop("td_max", None)
        self.optimum: Optional[Optimum] = None if optimum is None else Optimum(*optimum)
        self.td_max: Optional[Optimum] = None if td_max is None else Optimum(*td_max)
        self.sensitivity = arrays.pop("sensitivity", None)
        self.inputs = inputs
        self._arrays = {name: arrays[name] for name in FIELDS + DIAGNOSTICS}
        self.__dict__.update(self._arrays)

    def derivative(self, output, wrt):
        """d(output)/d(wrt) at every point, e.g. ``derivative("td", "slip")`` [N per unit slip].

        Parameters
        ----------
        output : str
            One of ``terrawheel.sensitivity_outputs``.
        wrt : str
            One of ``terrawheel.sensitivity_parameters`` (slip, load, peripheral_speed, the terrain constants).

        Returns
        -------
        numpy.ndarray
            NaN where a point did not converge or the derivative was not requested.

        Raises
        ------
        ValueError
            If the sweep was run without sensitivities, or for an unknown name.
        """
        if self.sensitivity is None:
            raise ValueError("this sweep has no sensitivities: run it with sensitivities=Sensitivities.OPERATING_POINT "
                             "(or ALL)")
        for name, names, what in ((output, sensitivity_outputs, "output"), (wrt, sensitivity_parameters, "wrt")):
            if name not in names:
                raise ValueError(f"{what} = {name!r} is invalid: must be one of {names}")
        return self.sensitivity[:, sensitivity_outputs.index(output), sensitivity_parameters.index(wrt)]

    def __len__(self):
        return len(self.status)

    @property
    def converged(self):
        """numpy.ndarray of bool: True where the point converged."""
        return self.status == Status.CONVERGED

    @property
    def status_text(self):
        """list of str: a short description of each point's status (e.g. 'traction limit')."""
        return [status_text(Status(int(code))) for code in self.status]

    def to_dict(self):
        """The arrays by name.

        Returns
        -------
        dict of numpy.ndarray
            Every name of `FIELDS` and `DIAGNOSTICS` ('residual' has shape (n, 3)).
        """
        return dict(self._arrays)

    def _columns(self):
        """Flat columns: the fields, the diagnostics, and the residual split into `RESIDUAL_COLUMNS`."""
        columns = {name: values for name, values in self._arrays.items() if name != "residual"}
        columns.update(zip(RESIDUAL_COLUMNS, self.residual.T))
        return columns

    def to_records(self):
        """The points as a numpy structured array.

        Returns
        -------
        numpy.ndarray
            One record per point, with the columns of `to_dataframe`.
        """
        columns = self._columns()
        dtype = [(name, values.dtype) for name, values in columns.items()]
        out = np.empty(len(self), dtype=dtype)
        for name, values in columns.items():
            out[name] = values
        return out

    def to_dataframe(self):
        """The points as a pandas DataFrame (pandas is imported only here).

        Returns
        -------
        pandas.DataFrame
            One row per point; columns: `FIELDS`, the diagnostics, and the residual as `RESIDUAL_COLUMNS`;
            'status' is categorical, by its text ('converged', 'traction limit', ...). ``df.attrs`` carries
            'units' (column -> SI unit), 'fields' (field -> unit, symbol, description) and 'inputs' (`inputs`).

        Raises
        ------
        ImportError
            If pandas is not installed.
        """
        try:
            import pandas as pd
        except ImportError as error:
            raise ImportError(
                "SweepResult.to_dataframe needs pandas: pip install pandas (or terrawheel[pandas])"
            ) from error
        df = pd.DataFrame(self._columns())
        df["status"] = pd.Categorical(self.status_text, categories=[status_text(s) for s in Status])
        df.attrs["units"] = {name: UNITS.get(name, "-") for name in df.columns if name in UNITS or
                             name in RESIDUAL_COLUMNS}
        df.attrs["fields"] = {f.name: {"unit": f.unit, "symbol": f.symbol, "description": f.description}
                              for f in result_fields}
        df.attrs["fields"].update({f.name: {"unit": f.unit, "description": f.description}
                                   for f in diagnostic_fields if f.name in df.columns})
        df.attrs["inputs"] = self.inputs
        return df

    def __repr__(self):
        opt = "" if self.optimum is None else f", optimum slip={self.optimum.slip:.4g}"
        return f"SweepResult({len(self)} points, {int(np.count_nonzero(self.converged))} converged{opt})"


__all__ = ["DIAGNOSTICS", "FIELDS", "Optimum", "RESIDUAL_COLUMNS", "SweepResult", "UNITS", "describe_inputs"]
