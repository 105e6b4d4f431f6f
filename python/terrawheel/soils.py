# SPDX-License-Identifier: MIT
"""Bekker-Wong soils: TOML files (with Project Chrono SCM's names), the soil library, and the bridge to Muro's
15 constants (`Terrain.from_bekker`, `Terrain.to_bekker`). docs/soils.md says what each mapping assumes and why.

>>> import terrawheel as tw
>>> tw.soils.names()[:3]
('dry_sand', 'sandy_loam_llo_15', 'sandy_loam_michigan_11')
>>> record = tw.soils.get("dry_sand")          # record.soil, record.source, record.measured, record.assumed
>>> terrain = tw.Terrain.from_bekker(record.soil, wheel)   # terrain.assumptions: every constant not measured
"""

import math
import sys
from dataclasses import dataclass, field
from importlib import resources
from typing import Mapping, Optional, Tuple

from . import presets as _presets
from ._core import BekkerSoil, ReeceSoil, Terrain, Wheel

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - exercised on Python < 3.11 only
    import tomli as tomllib

#: Our field name -> Project Chrono SCM's name (SCMTerrain::SetSoilParameters); Chrono gives Mohr_friction in
#: degrees, every other value in SI as here.
CHRONO_NAMES = {
    "n": "Bekker_n",
    "kc": "Bekker_Kc",
    "kphi": "Bekker_Kphi",
    "cohesion": "Mohr_cohesion",
    "friction_angle": "Mohr_friction",
    "shear_deformation_modulus": "Janosi_shear",
}
_FORMS = {"bekker": BekkerSoil, "reece": ReeceSoil}
#: Units of a file with ``units = "textbook"`` (as Wong's tables print them), as factors to SI, per field.
_TEXTBOOK = {"kc": 1e3, "kphi": 1e3, "k1": 1e3, "k2": 1e3, "cohesion": 1e3, "friction_angle": math.pi / 180.0,
             "shear_deformation_modulus": 1e-2, "n": 1.0}


class SoilFileError(ValueError):
    """A soil file or mapping that cannot be read; the message names the file, the key and what was expected."""


def form_of(soil):
    """'bekker' or 'reece'."""
    for name, cls in _FORMS.items():
        if isinstance(soil, cls):
            return name
    raise TypeError(f"soil must be a BekkerSoil or a ReeceSoil, not {type(soil).__name__}")


def soil_from_dict(mapping, units="si", where="soil"):
    """A BekkerSoil or ReeceSoil from a mapping: ``form`` ('bekker', the default, or 'reece') and the fields by our
    names, or (Bekker form) by Chrono SCM's names in Chrono's units (`CHRONO_NAMES`).

    Parameters
    ----------
    mapping : Mapping
    units : {'si', 'textbook'}
        'textbook': kN/m^(n+1), kN/m^(n+2), kPa, degrees, cm, as Wong's tables (Chrono names are always Chrono's
        units).
    where : str
        What to call the mapping in error messages.

    Raises
    ------
    SoilFileError
        For an unknown form, unit system or key, a quantity given twice or missing.
    ValueError
        For a value out of range (naming the field).
    """
    values = dict(mapping)
    form = values.pop("form", "bekker")
    if form not in _FORMS:
        raise SoilFileError(f"{where}: form = {form!r} is invalid: must be one of {tuple(_FORMS)}")
    if units not in ("si", "textbook"):
        raise SoilFileError(f"{where}: units = {units!r} is invalid: must be 'si' or 'textbook'")
    cls = _FORMS[form]
    chrono = {value: key for key, value in CHRONO_NAMES.items()}
    fields = {}
    for key, value in values.items():
        if key in chrono and form == "bekker":
            ours = chrono[key]
            converted = math.radians(value) if ours == "friction_angle" else value
        elif key in cls.fields:
            ours = key
            converted = value * _TEXTBOOK[key] if units == "textbook" else value
        else:
            names = cls.fields + (tuple(chrono) if form == "bekker" else ())
            raise SoilFileError(f"{where}: unknown key {key!r} for a {form} soil (expected one of {names})")
        if ours in fields:
            raise SoilFileError(f"{where}: {ours} is given twice (by our name and by Chrono's {CHRONO_NAMES[ours]})")
        if not isinstance(value, (int, float)) or isinstance(value, bool):
            raise SoilFileError(f"{where}: {key} = {value!r} is not a number")
        fields[ours] = float(converted)
    missing = [name for name in cls.fields if name not in fields]
    if missing:
        raise SoilFileError(f"{where}: missing {', '.join(missing)} (a {form} soil needs {', '.join(cls.fields)})")
    return cls(**fields)


def soil_to_dict(soil, chrono_names=False):
    """The soil as a mapping in SI (``form`` first), or with Chrono SCM's names and units (Bekker form only)."""
    form = form_of(soil)
    values = soil.to_dict()
    if not chrono_names:
        return {"form": form, **values}
    if form != "bekker":
        raise ValueError("Chrono SCM's names are those of Bekker's form: convert a Reece soil first")
    return {CHRONO_NAMES[key]: math.degrees(value) if key == "friction_angle" else value
            for key, value in values.items()}


def load_soil(path):
    """A soil from a TOML file: ``units = "si"`` or ``"textbook"`` and a ``[soil]`` table (`soil_from_dict`).

    Raises
    ------
    SoilFileError
        For an unreadable file, a missing ``units`` or ``[soil]``, or a bad key.
    """
    try:
        with open(path, "rb") as stream:
            document = tomllib.load(stream)
    except (OSError, tomllib.TOMLDecodeError) as error:
        raise SoilFileError(f"{path}: {error}") from error
    if "units" not in document:
        raise SoilFileError(f"{path}: missing top-level units = \"si\" or \"textbook\"")
    if not isinstance(document.get("soil"), dict):
        raise SoilFileError(f"{path}: missing table [soil]")
    return soil_from_dict(document["soil"], document["units"], where=f"{path}: [soil]")


def save_soil(path, soil, chrono_names=False):
    """Write a soil as TOML in SI (``units = "si"``), with our names or Chrono SCM's (read back by `load_soil`)."""
    values = soil_to_dict(soil, chrono_names)
    lines = ["# terrawheel soil (docs/soils.md)", 'units = "si"', "", "[soil]"]
    for key, value in values.items():
        lines.append(f'{key} = "{value}"' if isinstance(value, str) else f"{key} = {float(value)!r}")
    with open(path, "w", encoding="utf-8") as stream:
        stream.write("\n".join(lines) + "\n")


@dataclass(frozen=True)
class SoilRecord:
    """One soil of the library.

    Attributes
    ----------
    name, title : str
    soil : BekkerSoil or ReeceSoil
        SI units.
    source : str
        Citation (author, year, title, table).
    measured : tuple of str
        The fields the source gives.
    assumed : dict
        Field -> why its value is assumed here.
    terrain, wheel : Terrain or None, Wheel or None
        Muro's constants and the tested wheel, where the source gives them (the paper's soil).
    """

    name: str
    title: str
    soil: object
    source: str
    measured: Tuple[str, ...]
    assumed: Mapping[str, str] = field(default_factory=dict)
    terrain: Optional[Terrain] = None
    wheel: Optional[Wheel] = None


def _library():
    with (resources.files(__package__) / "data" / "soils.toml").open("rb") as stream:
        document = tomllib.load(stream)
    out = {}
    for name, entry in document["soil"].items():
        entry = dict(entry)
        table = document[entry.pop("table")]
        title, assumed = entry.pop("title"), entry.pop("assumed", {})
        out[name] = SoilRecord(name, title, soil_from_dict(entry, document["units"], where=f"soils.toml: {name}"),
                               table["source"], tuple(table["measured"]), dict(assumed))
    wheel, terrain = _presets.muro1993()
    out["muro1993"] = SoilRecord(
        "muro1993", "The sand of Muro (1993), Table 1, with its 15 constants", to_bekker(terrain),
        "T. Muro, Tractive performance of a driven rigid wheel on soft ground based on the analysis of soil-wheel "
        "interaction, J. Terramechanics 30(5), 351-369, 1993, Table 1",
        ("n", "kc", "kphi", "cohesion", "friction_angle", "shear_deformation_modulus"),
        {"friction_angle": "Muro's tan(phi) is the soil-wheel friction, read here as the soil's",
         "cohesion": "Muro's ca is the soil-wheel adhesion, read here as the soil's cohesion"},
        terrain, wheel)
    return out


_LIBRARY = None


def _records():
    global _LIBRARY
    if _LIBRARY is None:
        _LIBRARY = _library()
    return _LIBRARY


def names():
    """tuple of str: the soils of the library, in the order of data/soils.toml, the paper's soil last."""
    return tuple(_records())


def get(name):
    """The SoilRecord of a soil of the library.

    Raises
    ------
    KeyError
        Naming the soil and listing the library.
    """
    try:
        return _records()[name]
    except KeyError:
        raise KeyError(f"no soil {name!r} in the library: one of {names()}") from None


# ----------------------------------------------------------------------------------------------------------------
# The bridge to Muro's constants (docs/soils.md, "The bridge")

#: kc2 = UNLOADING_RATIO kc1, kphi2 = UNLOADING_RATIO kphi1, n2 = n1: Bekker-Wong soils have no unloading curve;
#: the paper's sand has kc2/kc1 = 3.3 and kphi2/kphi1 = 7.4, about 5 on average.
UNLOADING_RATIO = 5.0
#: The slip-sinkage law of the paper's sand (c1, c2), with c0 scaled to the wheel's pressure (`slip_sinkage_c0`).
_PAPER = _presets.muro1993_terrain()
_PAPER_WHEEL = _presets.muro1993_wheel()
SIZE_EFFECTS = ("plate", "wheel_width")


def rigid_wheel_sinkage(soil, wheel):
    """Bekker's rigid-wheel sinkage z0 = [3W / ((3 - n)(kc + b kphi) sqrt(2R))]^(2/(2n+1)) [m] (Bekker 1969;
    Wong 2008, Sec. 2.4), with b the wheel's width; a Reece soil through its k at b."""
    if form_of(soil) == "reece":
        k = (soil.k1 + wheel.width * soil.k2) / wheel.width ** soil.n
    else:
        k = soil.kc / wheel.width + soil.kphi
    return (3.0 * wheel.load / ((3.0 - soil.n) * k * wheel.width * math.sqrt(2.0 * wheel.radius))) ** (
        2.0 / (2.0 * soil.n + 1.0))


def reference_pressure(soil, wheel):
    """k z0^n: the soil's pressure at the depth of Bekker's rigid-wheel sinkage [Pa]."""
    z0 = rigid_wheel_sinkage(soil, wheel)
    if form_of(soil) == "reece":
        return (soil.k1 + wheel.width * soil.k2) * (z0 / wheel.width) ** soil.n
    return (soil.kc / wheel.width + soil.kphi) * z0 ** soil.n


def slip_sinkage_c0(soil, wheel):
    """c0 of the paper's slip-sinkage law s_s = c0 p^c1 j^c2 scaled so that the wheel on `soil` sinks by slip at
    its own reference pressure as the paper's wheel does at the paper's: c0 (p_paper / p_wheel)^c1."""
    p_paper = reference_pressure(to_bekker(_PAPER), _PAPER_WHEEL)
    return _PAPER.c0 * (p_paper / reference_pressure(soil, wheel)) ** _PAPER.c1


class BridgedTerrain(Terrain):
    """A Terrain made by `Terrain.from_bekker`: the 15 constants, and the record of how each was obtained.

    Attributes
    ----------
    soil : BekkerSoil or ReeceSoil
    wheel : Wheel or None
    assumptions : dict
        Constant -> how it was obtained ('from the soil: ...', 'given', or the assumption and its reason).
    """

    def __init__(self, soil, wheel, assumptions, **constants):
        super().__init__(**constants)
        self.soil, self.wheel, self.assumptions = soil, wheel, dict(assumptions)

    def plain(self):
        """Terrain: the constants alone."""
        return Terrain(**self.to_dict())


def from_bekker(soil, wheel=None, size_effect="plate", **overrides):
    """Muro's 15 constants from a Bekker-Wong soil, every assumption recorded (docs/soils.md, "The bridge").

    Parameters
    ----------
    soil : BekkerSoil or ReeceSoil
    wheel : Wheel, optional
        Scales the slip sinkage to its pressure; required for ``size_effect='wheel_width'`` and for a Reece soil
        with n != 1.
    size_effect : {'plate', 'wheel_width'}
        'plate' (default): kc1 = kc and kphi1 = kphi, each model dividing kc by its own plate size (Bekker's wheel by
        its width, Muro's by the contact length in eq. 17 and by the rut plate of A5 in eq. 31). 'wheel_width':
        kc1 = 0, kphi1 = kc/B + kphi, so that Muro's k1 equals Bekker's k of this wheel at every contact length.
    **overrides
        Any Terrain field, taken as given instead of the mapping (recorded as 'given').

    Returns
    -------
    BridgedTerrain

    Raises
    ------
    TypeError
        For an unknown override or soil type.
    ValueError
        For a size effect that needs a wheel without one, a Reece soil with n != 1 under 'plate', or a constant
        out of range (e.g. a soil without friction: tan_phi must be > 0 in Muro's model).
    """
    form = form_of(soil)
    unknown = [key for key in overrides if key not in Terrain.fields]
    if unknown:
        raise TypeError(f"Terrain.from_bekker: unknown override {unknown[0]!r} (expected Terrain fields: "
                        f"{', '.join(Terrain.fields)})")
    if size_effect not in SIZE_EFFECTS:
        raise ValueError(f"size_effect = {size_effect!r} is invalid: must be one of {SIZE_EFFECTS}")
    if size_effect == "wheel_width" and wheel is None:
        raise ValueError("size_effect = 'wheel_width' needs the wheel (its width is Bekker's b)")
    notes = {}
    if size_effect == "plate":
        if form == "reece" and soil.n != 1.0:
            raise ValueError(f"a Reece soil maps onto kc1/b + kphi1 exactly only when n = 1 (n = {soil.n}): use "
                             "size_effect='wheel_width' with the wheel")
        kc, kphi = (soil.k1, soil.k2) if form == "reece" else (soil.kc, soil.kphi)
        notes["kc1"] = f"from the soil: kc{' = k1 (Reece, n = 1)' if form == 'reece' else ''}, divided by Muro's plate"
        notes["kphi1"] = f"from the soil: kphi{' = k2 (Reece, n = 1)' if form == 'reece' else ''}"
    else:
        b = wheel.width
        kc = 0.0
        kphi = ((soil.k1 + b * soil.k2) / b ** soil.n) if form == "reece" else soil.kc / b + soil.kphi
        notes["kc1"] = "0: the size effect frozen at the wheel's width (size_effect='wheel_width')"
        notes["kphi1"] = f"from the soil: k at b = the wheel's width {b} m"
    constants = {
        "kc1": kc, "kphi1": kphi, "n1": soil.n,
        "kc2": UNLOADING_RATIO * kc, "kphi2": UNLOADING_RATIO * kphi, "n2": soil.n,
        "lam": 0.0, "kappa": 1.0, "v0": _PAPER.v0,
        "ca": soil.cohesion, "tan_phi": math.tan(soil.friction_angle), "a": 1.0 / soil.shear_deformation_modulus,
        "c0": _PAPER.c0 if wheel is None else slip_sinkage_c0(soil, wheel), "c1": _PAPER.c1, "c2": _PAPER.c2,
    }
    notes.update({
        "n1": "from the soil: n",
        "kc2": f"assumed: {UNLOADING_RATIO} kc1 (UNLOADING_RATIO; the paper's sand: 3.3)",
        "kphi2": f"assumed: {UNLOADING_RATIO} kphi1 (UNLOADING_RATIO; the paper's sand: 7.4)",
        "n2": "assumed: n1 (the paper's sand: n2/n1 = 0.94)",
        "lam": "assumed: 0, the rate law off (Bekker-Wong soils have none)",
        "kappa": "no effect with lam = 0",
        "v0": "no effect with lam = 0 (the paper's value)",
        "ca": "from the soil: cohesion c (the rim shears the soil: adhesion = cohesion)",
        "tan_phi": "from the soil: tan(friction_angle) (the rim shears the soil)",
        "a": "from the soil: 1/K (eq. 19 is Janosi-Hanamoto's law with a = 1/K)",
        "c0": ("assumed: the paper's sand's c0 (no wheel given)" if wheel is None else
               "assumed: the paper's sand's c0 scaled by (p_paper/p_wheel)^c1 to the wheel's reference pressure "
               "k z0^n (slip_sinkage_c0)"),
        "c1": "assumed: the paper's sand's c1",
        "c2": "assumed: the paper's sand's c2",
    })
    for key, value in overrides.items():
        constants[key] = float(value)
        notes[key] = "given"
    return BridgedTerrain(soil, wheel, notes, **constants)


def to_bekker(terrain):
    """The loading and shear part of a Terrain as a BekkerSoil: n = n1, kc = kc1, kphi = kphi1, cohesion = ca,
    friction_angle = atan(tan_phi), K = 1/a (Muro's unloading, rate and slip-sinkage constants have no Bekker-Wong
    counterpart and are dropped)."""
    return BekkerSoil(n=terrain.n1, kc=terrain.kc1, kphi=terrain.kphi1, cohesion=terrain.ca,
                      friction_angle=math.atan(terrain.tan_phi), shear_deformation_modulus=1.0 / terrain.a)


# Terrain.from_bekker / terrain.to_bekker(): the bridge read as methods of the bound record
Terrain.from_bekker = staticmethod(from_bekker)
Terrain.to_bekker = to_bekker

__all__ = [
    "BridgedTerrain", "CHRONO_NAMES", "SIZE_EFFECTS", "SoilFileError", "SoilRecord", "UNLOADING_RATIO", "form_of",
    "from_bekker", "get", "load_soil", "names", "reference_pressure", "rigid_wheel_sinkage", "save_soil",
    "slip_sinkage_c0", "soil_from_dict", "soil_to_dict", "to_bekker",
]
