# SPDX-License-Identifier: MIT
"""The Wong-Reece (1967) rigid wheel, driven and braked, on a Bekker-Wong soil, beside Muro's model.

>>> import terrawheel as tw
>>> wheel = tw.Wheel(load=80.0, radius=0.157, width=0.165, peripheral_speed=0.05)
>>> model = tw.WongReece(wheel, tw.soils.get("dry_sand").soil)
>>> r = model.solve(0.2)                 # drawbar pull r.td [N], torque r.qd [N m], r.wheel_sinkage [m]
>>> sweep = model.sweep([-0.3, 0.0, 0.3])  # braked, free and driven

The interface is that of `terrawheel.Solver` where the quantities are the same (`solve`, `try_solve`, `sweep`,
`solve_batch`; `td`, `qd`, `theta_f`, `wheel_sinkage`, `s`, `status`); the equations and options are in
docs/wong_reece.md.
"""

import math
import os

import numpy as np

from . import _core
from ._core import BekkerSoil, ReeceSoil, Sensitivities, SkidTransition, Status, WongReeceOptions, status_text

#: Names of the scalar outputs of a WongReeceResult, one array each in a WongReeceSweep.
FIELDS = tuple(field.name for field in _core.wong_reece_fields)
#: SI unit of each field.
UNITS = {field.name: field.unit for field in _core.wong_reece_fields}
#: Outputs with sensitivities.
OUTPUTS = tuple(_core.wong_reece_outputs)


class WongReeceSweep:
    """Points of a sweep or batch, in the order of the slips given: one float array per name of `FIELDS`
    (NaN where a point failed), ``status`` (`Status` codes), ``iterations`` and, with sensitivities, ``sensitivity``
    of shape (n, len(OUTPUTS), len(parameters)) and `derivative`."""

    def __init__(self, arrays, parameters):
        arrays = dict(arrays)
        self.sensitivity = arrays.pop("sensitivity", None)
        self.parameters = tuple(parameters)
        self._arrays = arrays
        self.__dict__.update(arrays)

    def __len__(self):
        return len(self.status)

    @property
    def converged(self):
        """numpy.ndarray of bool: True where the point converged."""
        return self.status == int(Status.CONVERGED)

    @property
    def status_text(self):
        """list of str: a short description of each point's status."""
        return [status_text(Status(int(code))) for code in self.status]

    def derivative(self, output, wrt):
        """d(output)/d(wrt) at every point, e.g. ``derivative("td", "kphi")``.

        Parameters
        ----------
        output : str
            One of `OUTPUTS`.
        wrt : str
            One of ``parameters``: slip, load, the soil's constants (by its form's names), c1, c2.

        Raises
        ------
        ValueError
            If the sweep has no sensitivities, or for an unknown name.
        """
        if self.sensitivity is None:
            raise ValueError("this sweep has no sensitivities: run it with sensitivities=Sensitivities.OPERATING_POINT "
                             "(or ALL)")
        return self.sensitivity[:, _index(OUTPUTS, output, "output"), _index(self.parameters, wrt, "wrt")]

    def to_dict(self):
        """dict of numpy.ndarray: the arrays by name."""
        return dict(self._arrays)


def _index(names, name, what):
    if name not in names:
        raise ValueError(f"{what} = {name!r} is invalid: must be one of {tuple(names)}")
    return names.index(name)


class WongReece:
    """The Wong-Reece rigid wheel on a Bekker-Wong soil.

    Parameters
    ----------
    wheel : Wheel
        Its load is the default of every call; radius and width enter the model (the width is Bekker's b); the
        model has no rate effect, so the peripheral speed is not used.
    soil : BekkerSoil or ReeceSoil
        The pressure-sinkage form is the soil's.
    c1, c2 : float, default 0.43, 0.32
        theta_m = (c1 + c2 i) theta_f (Wong & Reece 1967, Part I).
    rear_angle_ratio : float, default 0
        theta_r / theta_f: a rear contact behind the bottom-dead-centre.
    skid_transition : SkidTransition, default SLIP_MAGNITUDE
        theta_m under skid (docs/wong_reece.md).
    quadrature_nodes : int, default 32
        Gauss-Legendre nodes per smooth piece of every integral.

    Raises
    ------
    ValueError
        Naming the first invalid field of the wheel, the soil or the options.
    TypeError
        If the soil is neither a BekkerSoil nor a ReeceSoil.
    """

    def __init__(self, wheel, soil, c1=0.43, c2=0.32, rear_angle_ratio=0.0,
                 skid_transition=SkidTransition.SLIP_MAGNITUDE, quadrature_nodes=32):
        options = WongReeceOptions(c1=float(c1), c2=float(c2), rear_angle_ratio=float(rear_angle_ratio),
                                   skid_transition=skid_transition, quadrature_nodes=int(quadrature_nodes))
        if isinstance(soil, BekkerSoil):
            self._core = _core.WongReeceBekker(wheel, soil, options)
        elif isinstance(soil, ReeceSoil):
            self._core = _core.WongReeceReece(wheel, soil, options)
        else:
            raise TypeError(f"soil must be a BekkerSoil or a ReeceSoil, not {type(soil).__name__}")

    @property
    def wheel(self):
        """Wheel: a copy of the wheel."""
        return self._core.wheel

    @property
    def soil(self):
        """BekkerSoil or ReeceSoil: a copy of the soil."""
        return self._core.soil

    @property
    def options(self):
        """WongReeceOptions: c1, c2, the rear angle ratio, the skid transition and the quadrature."""
        return self._core.options

    @property
    def parameters(self):
        """tuple of str: the parameters of the sensitivities: slip, load, the soil's constants, c1, c2."""
        return tuple(self._core.sensitivity_parameters)

    @property
    def constants(self):
        """dict: the constants a calibration may fit (the soil's fields, c1, c2; `parameters` after slip and load)
        with their values."""
        options = self.options
        return {**self.soil.to_dict(), "c1": options.c1, "c2": options.c2}

    def replace(self, **constants):
        """A new WongReece with some of `constants` changed (e.g. ``replace(kphi=2e6, c1=0.3)``).

        Raises
        ------
        TypeError
            For a name that is not one of `constants`.
        ValueError
            For a value out of range (naming the field).
        """
        unknown = [name for name in constants if name not in self.constants]
        if unknown:
            raise TypeError(f"WongReece.replace: unknown constant {unknown[0]!r} (expected one of "
                            f"{tuple(self.constants)})")
        values = {**self.constants, **{name: float(value) for name, value in constants.items()}}
        c1, c2 = values.pop("c1"), values.pop("c2")
        options = self.options
        return WongReece(self.wheel, type(self.soil)(**values), c1=c1, c2=c2,
                         rear_angle_ratio=options.rear_angle_ratio, skid_transition=options.skid_transition,
                         quadrature_nodes=options.quadrature_nodes)

    def solve(self, slip, load=None, sensitivities=Sensitivities.NONE):
        """The wheel at one signed slip.

        Parameters
        ----------
        slip : float
            i = (R omega - V)/max(|V|, |R omega|) in (-1, 1): driven above 0, braked below.
        load : float, optional
            Axle load W [N]; the wheel's if omitted.
        sensitivities : Sensitivities, default NONE
            OPERATING_POINT: derivatives with respect to slip and load; ALL: the soil constants, c1 and c2 too
            (`derivative`).

        Returns
        -------
        WongReeceResult

        Raises
        ------
        ValueError
            For a slip outside (-1, 1) or a load that is not finite and > 0.
        NoEquilibriumError
            With reason SINKS_PAST_RADIUS when the soil cannot carry the load before theta_f = pi/2.
        SolverError
            When the vertical balance does not converge.
        """
        return self._core.solve(slip, load, sensitivities)

    def try_solve(self, slip, load=None, sensitivities=Sensitivities.NONE):
        """As `solve`, but a failure is a Result with its ``status`` and ``reason`` and NaN values."""
        return self._core.try_solve(slip, load, sensitivities)

    def derivative(self, result, output, wrt):
        """d(output)/d(wrt) of one result solved with sensitivities (see `WongReeceSweep.derivative`); NaN where the
        solve did not converge.

        Raises
        ------
        ValueError
            For an unknown name, or a derivative the solve was not asked for (`sensitivities`).
        """
        value = float(result.sensitivity[_index(OUTPUTS, output, "output"), _index(self.parameters, wrt, "wrt")])
        if math.isnan(value) and result.status == Status.CONVERGED:
            raise ValueError(f"d({output})/d({wrt}) was not computed by this solve: request it with "
                             "sensitivities=Sensitivities.OPERATING_POINT (slip, load) or Sensitivities.ALL (also "
                             "the soil's constants)")
        return value

    def sweep(self, slips, threads=None, sensitivities=Sensitivities.NONE):
        """Every slip at the wheel's load; an invalid point is marked ``Status.INVALID_INPUT``, a failed one by
        its status, and the others are kept.

        Returns
        -------
        WongReeceSweep
        """
        slips = _vector(slips, "slips")
        return self.solve_batch(slips, np.full(slips.size, self.wheel.load), threads=threads,
                                sensitivities=sensitivities)

    def solve_batch(self, slips, loads, peripheral_speeds=None, threads=None, sensitivities=Sensitivities.NONE):
        """Independent (slip, load) points, as `terrawheel.Solver.solve_batch`.

        Parameters
        ----------
        slips, loads : array_like
            1-D arrays of equal length.
        peripheral_speeds : array_like, optional
            Accepted for the interface of `terrawheel.Solver.solve_batch`; the model has no rate effect and does
            not use them.
        threads : int, optional
            Worker threads; all hardware threads if omitted. The result does not depend on it.
        sensitivities : Sensitivities, default NONE

        Returns
        -------
        WongReeceSweep
        """
        slips, loads = _vector(slips, "slips"), _vector(loads, "loads")
        if peripheral_speeds is not None and _vector(peripheral_speeds, "peripheral_speeds").size != slips.size:
            raise ValueError("peripheral_speeds must have the length of slips")
        threads = (os.cpu_count() or 1) if threads is None else int(threads)
        arrays = self._core.solve_batch(slips, loads, threads, sensitivities)
        return WongReeceSweep(arrays, self.parameters)

    def __repr__(self):
        return f"WongReece(wheel={self.wheel!r}, soil={self.soil!r}, options={self.options!r})"


def _vector(values, name):
    a = np.asarray(values, dtype=float)
    if a.ndim != 1:
        raise ValueError(f"{name} must be a 1-D array, got shape {a.shape}")
    return a


__all__ = ["FIELDS", "OUTPUTS", "UNITS", "WongReece", "WongReeceSweep"]
