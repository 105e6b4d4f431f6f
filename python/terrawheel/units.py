# SPDX-License-Identifier: MIT
"""Conversions between SI and the paper's units (kN, cm, kPa, cm/s, N/cm^(n+1)).

Every conversion is the compiled one of the C++ core (``terrawheel/units.hpp``); the constant conversions accept
scalars or numpy arrays. The paper's slip-sinkage law (eq. 23) gives s_s in cm from p in kPa and j in cm.
"""

import math

from ._core import units as _units
from ._signatures import public

cm = _units.cm
kN = _units.kN
kPa = _units.kPa

kc_from_paper = public(_units.kc_from_paper)
kc_to_paper = public(_units.kc_to_paper)
kphi_from_paper = public(_units.kphi_from_paper)
kphi_to_paper = public(_units.kphi_to_paper)
lam_from_paper = public(_units.lam_from_paper)
lam_to_paper = public(_units.lam_to_paper)
c0_from_paper = public(_units.c0_from_paper)
c0_to_paper = public(_units.c0_to_paper)
terrain_from_paper = public(_units.terrain_from_paper)
terrain_to_paper = public(_units.terrain_to_paper)
wheel_from_paper = public(_units.wheel_from_paper)
wheel_to_paper = public(_units.wheel_to_paper)

# How the paper shows each SI unit of `terrawheel.result_fields`: (unit, factor from SI).
_PAPER_DISPLAY = {
    "-": ("%", 100.0),
    "N": ("kN", 1.0 / kN),
    "N m": ("kN cm", 1.0 / (kN * cm)),
    "W": ("kN cm/s", 1.0 / (kN * cm)),
    "m": ("cm", 1.0 / cm),
    "m/s": ("cm/s", 1.0 / cm),
    "Pa": ("kPa", 1.0 / kPa),
    "rad": ("deg", 180.0 / math.pi),
}


def paper_display(unit):
    """How the paper shows a quantity of an SI unit.

    Parameters
    ----------
    unit : str
        An SI unit of `terrawheel.result_fields`: "-", "N", "N m", "W", "m", "m/s", "Pa" or "rad".

    Returns
    -------
    tuple of (str, float)
        The paper's unit (%, kN, kN cm, kN cm/s, cm, cm/s, kPa, deg) and the factor that converts a value
        from SI to it.

    Raises
    ------
    KeyError
        For any other unit.
    """
    return _PAPER_DISPLAY[unit]


__all__ = [
    "c0_from_paper",
    "c0_to_paper",
    "cm",
    "kN",
    "kPa",
    "kc_from_paper",
    "kc_to_paper",
    "kphi_from_paper",
    "kphi_to_paper",
    "lam_from_paper",
    "lam_to_paper",
    "paper_display",
    "terrain_from_paper",
    "terrain_to_paper",
    "wheel_from_paper",
    "wheel_to_paper",
]
