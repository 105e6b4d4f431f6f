# SPDX-License-Identifier: MIT
"""The plate-test laws of Muro (1993), eqs. 17, 19 and 23, in SI units.

Every law is the compiled one of the C++ core (``terrawheel/laws.hpp``), the implementation the wheel model uses;
each accepts floats or numpy arrays (broadcast as in numpy) by keyword:

>>> from terrawheel import laws
>>> k = laws.size_effect(kc=6.0e4, kphi=2.05e6, b=[0.05, 0.1])     # k = kc/b + kphi (eq. 17)
>>> p = laws.loading_pressure(z=0.02, k=k, n=0.809)                 # p = k z^n [Pa]
"""

from ._core import laws as _laws
from ._signatures import public

size_effect = public(_laws.size_effect)
velocity_factor = public(_laws.velocity_factor)
loading_pressure = public(_laws.loading_pressure)
unloading_pressure = public(_laws.unloading_pressure)
shear_fraction = public(_laws.shear_fraction)
shear_stress = public(_laws.shear_stress)
slip_sinkage = public(_laws.slip_sinkage)

__all__ = [
    "loading_pressure",
    "shear_fraction",
    "shear_stress",
    "size_effect",
    "slip_sinkage",
    "unloading_pressure",
    "velocity_factor",
]
