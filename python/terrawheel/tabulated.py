# SPDX-License-Identifier: MIT
"""TabulatedWheel: the equilibrium branch of one Solver tabulated over a box of slip x load x peripheral speed."""

from dataclasses import dataclass

import numpy as np

from . import _core
from ._core import Status, TableBox, TableResolution


@dataclass(frozen=True)
class TabulatedValues:
    """Td, Qd and s of a TabulatedWheel at an array of operating points, with their derivatives.

    Every array has the broadcast shape of the inputs; the derivatives have one more axis of length 3: d/d(slip,
    load, peripheral speed), the columns of `Result.sensitivity`. NaN where ``status`` is not CONVERGED.
    """

    status: np.ndarray  #: `Status` codes: CONVERGED, the branch's end past it, INVALID_INPUT outside the box
    td: np.ndarray  #: effective driving force Td [N]
    qd: np.ndarray  #: driving torque Qd [N m]
    s: np.ndarray  #: total sinkage s [m]
    dtd: np.ndarray  #: dTd/d(slip, load, peripheral speed) [N, -, N s/m]
    dqd: np.ndarray  #: dQd/d(slip, load, peripheral speed) [N m, m, N m s/m]
    ds: np.ndarray  #: ds/d(slip, load, peripheral speed) [m, m/N, s]
    last_solved_slip: np.ndarray  #: past the end of the branch: the tabulated end

    @property
    def converged(self):
        """numpy.ndarray of bool: where the table has a value."""
        return self.status == int(Status.CONVERGED)


class TabulatedWheel:
    """Td, Qd and the total sinkage s of one wheel on one terrain, tabulated for fast evaluation.

    Built once from a Solver over a `TableBox` of slip, load and peripheral speed (about a second for the
    defaults), then evaluated in a fraction of a microsecond per point, to about 1e-6 of each field's scale
    (W for Td, W R for Qd, R for s) inside the box the defaults are made for (docs/model.md, "Tabulated wheel").
    The end of the equilibrium branch is a boundary of the box: past it the status names the end, and nothing is
    ever extrapolated. Tables are saved to and loaded from a versioned binary file; `wheel`, `terrain`,
    `options` and `numerics` say what a loaded table was built for.

    Use `TabulatedWheel.build` or `TabulatedWheel.load`; evaluation is thread-safe.
    """

    def __init__(self, core):
        if not isinstance(core, _core.TabulatedWheel):
            raise TypeError("use TabulatedWheel.build(solver, box) or TabulatedWheel.load(path)")
        self._core = core

    @classmethod
    def build(cls, solver, box, resolution=None, threads=1):
        """Tabulates a Solver's problem over a box.

        Parameters
        ----------
        solver : Solver
            The wheel, terrain, options and numerics to tabulate (its load and speed are not used).
        box : TableBox
            The slips, loads and peripheral speeds to cover.
        resolution : TableResolution, optional
            Points per dimension; the defaults meet 1e-6 of scale over 0.9-1.1 W and a factor 2 in speed on the
            paper's wheel.
        threads : int, default 1
            Worker threads of the build.

        Returns
        -------
        TabulatedWheel

        Raises
        ------
        ValueError
            For an invalid box or resolution, or a box over which the branch ends in different ways (the message
            gives the smallest end slip, for a slip_max below it).
        NoEquilibriumError
            If some load and speed of the box have no branch at all.
        """
        core = getattr(solver, "_core", solver)
        return cls(_core.TabulatedWheel.build(core, box, resolution or TableResolution(), threads))

    @classmethod
    def load(cls, path):
        """Reads a table written by `save`.

        Raises
        ------
        TableFileError
            For a missing, truncated, corrupt or foreign file, or one of another format version.
        """
        return cls(_core.TabulatedWheel.load(str(path)))

    def save(self, path):
        """Writes the table to `path` (format: docs/model.md, "Tabulated wheel"). Raises TableFileError."""
        self._core.save(str(path))

    def to_bytes(self):
        """bytes: the file's contents."""
        return self._core.to_bytes()

    @classmethod
    def from_bytes(cls, data):
        """A table from the contents of a table file (the inverse of `to_bytes`)."""
        return cls(_core.TabulatedWheel.from_bytes(data))

    def __reduce__(self):
        return (TabulatedWheel.from_bytes, (self.to_bytes(),))

    def evaluate(self, slip, load, peripheral_speed):
        """Td, Qd, s and their derivatives at operating points (numpy arrays or scalars, broadcast together).

        The loop runs without the GIL.

        Returns
        -------
        TabulatedValues
        """
        x, w, v = np.broadcast_arrays(*(np.asarray(a, dtype=float) for a in (slip, load, peripheral_speed)))
        shape = x.shape
        flat = [np.ascontiguousarray(a).reshape(-1) for a in (x, w, v)]
        out = self._core.evaluate(*flat)
        return TabulatedValues(
            status=out["status"].reshape(shape),
            td=out["td"].reshape(shape),
            qd=out["qd"].reshape(shape),
            s=out["s"].reshape(shape),
            dtd=out["dtd"].reshape(shape + (3,)),
            dqd=out["dqd"].reshape(shape + (3,)),
            ds=out["ds"].reshape(shape + (3,)),
            last_solved_slip=out["last_solved_slip"].reshape(shape),
        )

    def top_slip(self, load, peripheral_speed):
        """float: the largest slip with a value at (load, peripheral speed): min(slip_max, the branch's end)."""
        return self._core.top_slip(load, peripheral_speed)

    @property
    def end(self):
        """Status: how the branch ends within the box (CONVERGED: it reaches slip_max at every load and speed)."""
        return Status(int(self._core.end))

    @property
    def box(self):
        """TableBox: the box tabulated."""
        return self._core.box

    @property
    def resolution(self):
        """TableResolution: the resolution it was built with."""
        return self._core.resolution

    @property
    def wheel(self):
        """Wheel: the wheel tabulated."""
        return self._core.wheel

    @property
    def terrain(self):
        """Terrain: the terrain tabulated."""
        return self._core.terrain

    @property
    def options(self):
        """ModelOptions: the readings of the paper tabulated."""
        return self._core.options

    @property
    def numerics(self):
        """NumericalOptions: the numerical settings of the solves."""
        return self._core.numerics

    @property
    def shape(self):
        """tuple: distinct loads, speeds and slip nodes solved."""
        return (self._core.load_points, self._core.speed_points, self._core.slip_nodes)

    def __repr__(self):
        b = self.box
        return (f"TabulatedWheel(slip <= {b.slip_max:g}, load {b.load_min:g}-{b.load_max:g} N, "
                f"speed {b.speed_min:g}-{b.speed_max:g} m/s, end {self.end.name}, points {self.shape})")
