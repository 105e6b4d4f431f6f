# SPDX-License-Identifier: MIT
"""TabulatedWheel: the equilibrium branch of one Solver tabulated over a box of signed slip x load x reference
speed."""

from dataclasses import dataclass

import numpy as np

from . import _core
from ._core import Status, TableBox, TableResolution, status_text


_NUMBERS = (float, int, np.float64)  # the scalar types evaluate() answers without arrays (float first: found first)
_STATUS_TEXT = np.array([status_text(s) for s in Status])  # by Status code


@dataclass(frozen=True)
class TabulatedValues:
    """Td, Qd, s and s0 + s_s of a TabulatedWheel at an array of operating points, with their derivatives.

    Every array has the broadcast shape of the inputs; the derivatives have one more axis of length 3: d/d(slip,
    load, peripheral speed), the columns of `Result.sensitivity`. NaN where ``status`` is not CONVERGED. At one
    point given as three numbers, the fields are numbers and the derivatives 3-tuples.
    """

    __slots__ = ("status", "slip", "td", "qd", "s", "wheel_sinkage", "dtd", "dqd", "ds", "dwheel_sinkage",
                 "last_solved_slip")  # the fields: a point is made in C++ without a __dict__

    status: np.ndarray  #: `Status` codes: CONVERGED, the branch's end past it, INVALID_INPUT outside the box
    slip: np.ndarray  #: the signed slip of the state: the slip asked (evaluate), the towed slip (towed)
    td: np.ndarray  #: effective driving force Td [N]
    qd: np.ndarray  #: driving torque Qd [N m]
    s: np.ndarray  #: total sinkage s [m]
    wheel_sinkage: np.ndarray  #: depth s0 + s_s of the rim's lowest point below the surface [m]
    dtd: np.ndarray  #: dTd/d(slip, load, peripheral speed) [N, -, N s/m]
    dqd: np.ndarray  #: dQd/d(slip, load, peripheral speed) [N m, m, N m s/m]
    ds: np.ndarray  #: ds/d(slip, load, peripheral speed) [m, m/N, s]
    dwheel_sinkage: np.ndarray  #: d(s0 + s_s)/d(slip, load, peripheral speed) [m, m/N, s]
    last_solved_slip: np.ndarray  #: past an end of the branch: the tabulated end (negative on the braked half)

    @classmethod
    def _from_core(cls, out, shape):
        return cls(**{name: out[name].reshape(shape + out[name].shape[1:]) for name in cls.__dataclass_fields__})

    def __getstate__(self):
        return tuple(getattr(self, name) for name in self.__slots__)

    def __setstate__(self, state):
        for name, value in zip(self.__slots__, state):
            object.__setattr__(self, name, value)  # frozen: as the dataclass's __init__ sets them

    @property
    def converged(self):
        """numpy.ndarray of bool: where the table has a value."""
        return self.status == int(Status.CONVERGED)

    @property
    def status_text(self):
        """numpy.ndarray of str: a short description of each status (e.g. 'converged', 'fold'), in the shape of
        ``status`` (as `SweepResult.status_text` and the 'status' category of its DataFrame); a str at one point."""
        return _STATUS_TEXT[self.status] if isinstance(self.status, np.ndarray) else str(_STATUS_TEXT[self.status])


#: How the compiled module makes the TabulatedValues of one point: the class and its slots' descriptors.
_POINT = (TabulatedValues,) + tuple(vars(TabulatedValues)[name] for name in TabulatedValues.__slots__)


class TabulatedWheel:
    """Td, Qd, the total sinkage s and the wheel's depth s0 + s_s of one wheel on one terrain, tabulated.

    Built once from a Solver over a `TableBox` of signed slip (slip_min to slip_max; by default the braked half
    down to the locked wheel, -1), load and reference speed (the Solver's peripheral_speed: R omega when driving,
    V when braking), then evaluated in a fraction of a microsecond per point, to about 1e-6 of each field's scale
    (W for Td, W R for Qd, R for the sinkages) inside the box the defaults are made for (docs/model.md, "Tabulated
    wheel"). The driving and the braked half are tabulated apart from slip 0, where the slip derivatives step;
    -0.0 is the braked half's 0. Both ends of the equilibrium branch are boundaries of the box: past one the status
    names it, and nothing is ever extrapolated. `towed` locates the free-rolling state (Qd = 0) on the table.
    Tables are saved to and loaded from a versioned binary file; `wheel`, `terrain`, `options` and `numerics` say
    what a loaded table was built for.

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
            The signed slips (slip_min, by default -1, to slip_max), loads and reference speeds to cover.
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
            For an invalid box or resolution, or a box over which a half's branch ends in different ways (the
            message gives the end slip nearest 0, for a slip_max below it or a slip_min above it).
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
            For a missing, truncated, corrupt or foreign file, or one of another format version (version 1 files,
            without the braked half, are not read: rebuild them).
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

    def evaluate(self, slip, load, peripheral_speed, threads=None):
        """Td, Qd, s, s0 + s_s and their derivatives at operating points (numpy arrays or scalars, broadcast
        together): signed slip, load and reference speed. The loop runs without the GIL, on `threads` workers
        (1 = serial; all hardware threads if omitted) where there are enough points to share (2048 per worker),
        with the same answers whatever their number. Given three numbers (float, int or numpy.float64), the fields
        are numbers and the derivatives 3-tuples, and no array is built (the call a simulator makes per wheel and
        time step).

        Returns
        -------
        TabulatedValues
        """
        if type(slip) in _NUMBERS and type(load) in _NUMBERS and type(peripheral_speed) in _NUMBERS:
            return _core._evaluate_point(self._core, slip, load, peripheral_speed, _POINT)  # made in C++
        x, w, v = np.broadcast_arrays(*(np.asarray(a, dtype=float) for a in (slip, load, peripheral_speed)))
        flat = [np.ascontiguousarray(a).reshape(-1) for a in (x, w, v)]
        return TabulatedValues._from_core(self._core.evaluate(*flat, threads), x.shape)

    def towed(self, travel_speed, load, threads=None):
        """The towed (free-rolling) states, Qd = 0, at travel speeds V and loads W (numpy arrays or scalars,
        broadcast together), located on the table: Newton's method on the interpolant in slip with its own slip
        derivative, bracketed in [bottom_slip(W, V), 0] (Qd >= 0 at slip 0, so the state is braked and its
        reference speed is V). The table's answer at the root, the towed slip in ``slip``; the rolling resistance
        is ``-td``. Outside the box INVALID_INPUT; where Qd stays > 0 down to the braked end, that end's status.
        Given two numbers, the fields are numbers, as in `evaluate`; `threads` as there.

        Returns
        -------
        TabulatedValues
        """
        if type(travel_speed) in _NUMBERS and type(load) in _NUMBERS:
            return _core._towed_point(self._core, travel_speed, load, _POINT)
        v, w = np.broadcast_arrays(*(np.asarray(a, dtype=float) for a in (travel_speed, load)))
        flat = [np.ascontiguousarray(a).reshape(-1) for a in (v, w)]
        return TabulatedValues._from_core(self._core.towed(*flat, threads), v.shape)

    def top_slip(self, load, peripheral_speed):
        """float: the largest slip with a value at (load, peripheral speed): min(slip_max, the branch's end)."""
        return self._core.top_slip(load, peripheral_speed)

    def bottom_slip(self, load, peripheral_speed):
        """float: the smallest slip with a value at (load, peripheral speed): max(slip_min, the braked end)."""
        return self._core.bottom_slip(load, peripheral_speed)

    @property
    def end(self):
        """Status: how the branch ends within the box (CONVERGED: it reaches slip_max at every load and speed)."""
        return Status(int(self._core.end))

    @property
    def braked_end(self):
        """Status: how the braked half ends within the box (CONVERGED: it reaches slip_min everywhere)."""
        return Status(int(self._core.braked_end))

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
        """tuple: distinct loads, speeds and slip nodes solved (both halves; slip 0 is a node of each)."""
        return (self._core.load_points, self._core.speed_points, self._core.slip_nodes)

    def __repr__(self):
        b = self.box
        return (f"TabulatedWheel(slip {b.slip_min:g} to {b.slip_max:g}, load {b.load_min:g}-{b.load_max:g} N, "
                f"speed {b.speed_min:g}-{b.speed_max:g} m/s, ends {self.end.name} and {self.braked_end.name} "
                f"(braked), points {self.shape})")
