# SPDX-License-Identifier: MIT
"""The paper's example case: T. Muro (1993), Table 1, from the C++ core (``terrawheel/presets.hpp``)."""

from importlib import resources

from ._core import PaperSpeed
from ._core import presets as _presets
from ._signatures import public

energy_consistent_speed_cm_s = _presets.energy_consistent_speed_cm_s
muro1993_wheel = public(_presets.muro1993_wheel)
muro1993_terrain = public(_presets.muro1993_terrain)
muro1993_wheel_paper_units = public(_presets.muro1993_wheel_paper_units)
muro1993_terrain_paper_units = public(_presets.muro1993_terrain_paper_units)


def muro1993(peripheral_speed=PaperSpeed.PRINTED):
    """The paper's wheel and terrain, in SI units.

    Parameters
    ----------
    peripheral_speed : PaperSpeed, default PaperSpeed.PRINTED
        ``PRINTED`` takes the printed 7.07 cm/s; ``ENERGY_CONSISTENT`` the speed that the paper's energies imply
        (docs/model.md, A3).

    Returns
    -------
    tuple of (Wheel, Terrain)
        W = 1.52 kN, R = 16 cm, B = 9.5 cm and the soil of Table 1.
    """
    return muro1993_wheel(peripheral_speed), muro1993_terrain()


def muro1993_file():
    """The shipped parameter file of the paper's case (in the paper's units).

    Returns
    -------
    importlib.resources.abc.Traversable
        ``data/muro1993.toml`` of the package; pass it to `terrawheel.load_parameters`.
    """
    return resources.files(__package__) / "data" / "muro1993.toml"


__all__ = [
    "PaperSpeed",
    "energy_consistent_speed_cm_s",
    "muro1993",
    "muro1993_file",
    "muro1993_terrain",
    "muro1993_terrain_paper_units",
    "muro1993_wheel",
    "muro1993_wheel_paper_units",
]
