# SPDX-License-Identifier: MIT
"""The wheel models a calibration can fit, behind one interface: Muro's (a `Terrain` and `ModelOptions`) and
Wong and Reece's (a `terrawheel.WongReece` on a Bekker or Reece soil, when the build has it).

A family knows its fittable constants and their plausible bounds, builds the model of trial values (None for
values outside the valid ranges), gives d output / d constant of a batch of solves, and probes one operating point
(for the end of the branch).
"""

import math

import numpy as np

from .._core import ModelOptions, NumericalOptions, Status, Terrain, sensitivity_parameters
from ..solver import Solver

#: Muro's fittable constants: the terrain constants of the sensitivities.
MURO_CONSTANTS = tuple(sensitivity_parameters[3:])
#: Plausible range (SI) of each of Muro's constants: the bounds of a calibration (docs/identification.md,
#: "Bounds"). Wide enough for the published soils from snow to clay (Wong, Theory of Ground Vehicles, Table 2.3;
#: Muro's Table 1), narrow enough that a fit cannot run to a meaningless value (a friction angle of 89 degrees, a
#: Janosi modulus of a kilometre).
MURO_BOUNDS = {
    "kc1": (1e-2, 1e7), "kphi1": (1e2, 1e10), "n1": (0.05, 2.0),
    "kc2": (1e-2, 1e8), "kphi2": (1e2, 1e11), "n2": (0.05, 2.0),
    "lam": (1e-9, 1e9), "kappa": (0.01, 3.0), "v0": (1e-7, 1.0),
    "ca": (1e-3, 1e6), "tan_phi": (0.02, 1.5), "a": (1.0, 1e5),
    "c0": (1e-60, 1e10), "c1": (0.01, 5.0), "c2": (0.01, 5.0),
}
#: Plausible range (SI) of each constant of the Wong-Reece model: the soil's (Bekker's kc and Reece's k1 are
#: fitted as logarithms, so only their positive values: a soil with a negative kc is fitted with kc held) and the
#: coefficients of theta_m = (c1 + c2 i) theta_f.
WONG_REECE_BOUNDS = {
    "n": (0.05, 2.0), "kc": (1e-2, 1e7), "kphi": (1e2, 1e10), "k1": (1e-2, 1e7), "k2": (1e2, 1e10),
    "cohesion": (1e-3, 1e6), "friction_angle": (0.02, 1.2), "shear_deformation_modulus": (1e-5, 1.0),
    "c1": (0.01, 0.95), "c2": (0.01, 0.95),
}


class Muro:
    """Muro's model: a terrain's constants under a reading of the paper."""

    kind = "muro"
    constants = MURO_CONSTANTS
    bounds = MURO_BOUNDS

    def __init__(self, wheel, terrain, options=None, numerics=None):
        self.wheel, self.base = wheel, terrain
        self.options = ModelOptions() if options is None else options
        self.numerics = NumericalOptions() if numerics is None else numerics

    def value(self, name):
        return float(getattr(self.base, name))

    def parameters(self, names, values):
        """The terrain of the fitted values, or None if it is invalid."""
        fields = self.base.to_dict()
        fields.update(zip(names, (float(v) for v in values)))
        try:
            return Terrain(**fields)
        except ValueError:
            return None

    def build(self, names, values):
        """A Solver of the fitted values, or None."""
        terrain = self.parameters(names, values)
        return None if terrain is None else Solver(self.wheel, terrain, self.options, self.numerics)

    def derivative(self, sweep, output, name):
        """d output / d constant of a sweep: the solver's, and for the wheel's own sinkage s0 + s_s, with
        s0 = R(1 - cos theta_f) (eq. 12), d s0 = R sin(theta_f) d theta_f."""
        if output != "wheel_sinkage":
            return sweep.derivative(output, name)
        return (self.wheel.radius * np.sin(sweep.theta_f) * sweep.derivative("theta_f", name)
                + sweep.derivative("ss", name))

    @staticmethod
    def probe(model, slip, load, speed):
        """(converged, status, the slip where the branch ends or NaN) of one solve."""
        r = model.try_solve(slip, load, speed)
        return r.converged, r.status, float(r.last_solved_slip)


class WongReece:
    """The Wong-Reece model: a soil's constants and c1, c2, from a `terrawheel.WongReece` (its soil and options are
    the base; the wheel is the tested one)."""

    kind = "wong-reece"
    bounds = WONG_REECE_BOUNDS

    def __init__(self, wheel, model):
        self.template = _on_wheel(model, wheel)
        self.wheel, self.base, self.options = wheel, model.soil, model.options
        self.constants = tuple(model.constants)

    def value(self, name):
        return float(self.template.constants[name])

    def parameters(self, names, values):
        """(soil, c1, c2) of the fitted values, or None if they are invalid."""
        model = self.build(names, values)
        return None if model is None else (model.soil, model.options.c1, model.options.c2)

    def build(self, names, values):
        """The WongReece of the fitted values, or None if they are invalid."""
        try:
            return self.template.replace(**{n: float(v) for n, v in zip(names, values)})
        except ValueError:
            return None

    @staticmethod
    def derivative(sweep, output, name):
        return sweep.derivative(output, name)

    @staticmethod
    def probe(model, slip, load, speed):
        r = model.try_solve(slip, load)
        return int(r.status) == int(Status.CONVERGED), r.status, float(getattr(r, "last_solved_slip", math.nan))


def _on_wheel(model, wheel):
    """The Wong-Reece model with its soil and options on another wheel."""
    from ..wong_reece import WongReece as Model

    o = model.options
    return Model(wheel, model.soil, o.c1, o.c2, o.rear_angle_ratio, o.skid_transition, o.quadrature_nodes)


def family_of(wheel, base, options=None, numerics=None):
    """The family of a base model: a Terrain (Muro's, with `options`) or a `terrawheel.WongReece`."""
    if isinstance(base, Terrain):
        return Muro(wheel, base, options, numerics)
    if hasattr(base, "soil") and hasattr(base, "parameters"):
        return WongReece(wheel, base)
    raise TypeError(f"the base model must be a Terrain (Muro's model) or a terrawheel.WongReece, not a "
                    f"{type(base).__name__}")


__all__ = ["MURO_BOUNDS", "MURO_CONSTANTS", "WONG_REECE_BOUNDS", "Muro", "WongReece", "family_of"]
