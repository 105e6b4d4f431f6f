# SPDX-License-Identifier: MIT
"""TOML parameter files for the wheel and the terrain.

A file has a ``[wheel]`` and/or a ``[terrain]`` table with every field of `Wheel` / `Terrain`, and a required
top-level ``units = "si"`` (N, m, Pa, m/s) or ``units = "paper"`` (kN, cm, kPa, cm/s, N/cm^(n+1), as in the
paper's Table 1): a file that does not say its units is refused, since the same numbers read in the other system
give a wheel a hundred times too large or too small, and a plausible-looking answer::

    units = "paper"

    [wheel]
    load = 1.52              # kN
    radius = 16.0            # cm
    width = 9.5              # cm
    peripheral_speed = 7.07  # cm/s

A field that may be unknown (the terrain's ``rate_speed_min`` and ``rate_speed_max``, NaN when unknown) may be
left out, and `save_parameters` leaves it out when it is NaN.
"""

import difflib
import math
import os
import re
import sys

from ._core import Terrain, Wheel
from . import presets as _presets
from . import units as _units

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - exercised on Python < 3.11 only
    import tomli as tomllib

#: Table name -> (record type, converter from the paper's units, converter to the paper's units).
_TABLES = {
    "wheel": (Wheel, _units.wheel_from_paper, _units.wheel_to_paper),
    "terrain": (Terrain, _units.terrain_from_paper, _units.terrain_to_paper),
}
_UNIT_SYSTEMS = ("si", "paper")
_MISSING_FIELD = re.compile(r"missing field '(\w+)'")
_TOP_LEVEL = ("units",) + tuple(_TABLES)


class ParameterFileError(ValueError):
    """A parameter file that cannot be read: the message names the file, the key, the value and what was expected.

    Attributes
    ----------
    path : str
        The file.
    key : str or None
        The offending key, where there is one.
    value : object
        Its value in the file (None if missing or not applicable).
    """

    def __init__(self, path, message, key=None, value=None):
        super().__init__(f"{path}: {message}")
        self.path = str(path)
        self.key = key
        self.value = value


def _optional_fields(example):
    """The fields the core lets a record of `example`'s type leave out (they keep their default, NaN: unknown)."""
    values = example.to_dict()

    def optional(key):
        try:
            type(example).from_dict({k: v for k, v in values.items() if k != key})
        except ValueError as error:
            return not _MISSING_FIELD.search(str(error))
        return True

    return tuple(key for key in values if optional(key))


#: Table name -> the fields it may leave out.
_OPTIONAL = {
    "wheel": _optional_fields(_presets.muro1993_wheel()),
    "terrain": _optional_fields(_presets.muro1993_terrain()),
}


def _suggestion(key, valid):
    """' (did you mean ...?)' for the closest valid key, or ''."""
    close = difflib.get_close_matches(key, valid, n=1)
    return f"; did you mean {close[0]!r}?" if close else ""


def _read_table(path, document, name, unit_system):
    """The record of table `name` (SI), or None if the file has no such table."""
    if name not in document:
        return None
    cls, from_paper, _ = _TABLES[name]
    table = document[name]
    if not isinstance(table, dict):
        raise ParameterFileError(path, f"{name} = {table!r}: expected a table [{name}]", name, table)
    units = cls.paper_units if unit_system == "paper" else cls.units
    for key, value in table.items():
        if key not in cls.fields:
            raise ParameterFileError(
                path,
                f"[{name}] unknown key {key!r} = {value!r}{_suggestion(key, cls.fields)} "
                f"(expected keys: {', '.join(cls.fields)})",
                key,
                value,
            )
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ParameterFileError(
                path, f"[{name}] {key} = {value!r}: expected a number [{units[key]}]", key, value
            )
    required = [key for key in cls.fields if key not in _OPTIONAL[name]]
    missing = [key for key in required if key not in table]
    if missing:
        optional = f"; it may also have {', '.join(_OPTIONAL[name])}" if _OPTIONAL[name] else ""
        raise ParameterFileError(
            path,
            f"[{name}] missing key {missing[0]!r} [{units[missing[0]]}] "
            f"(a [{name}] table needs {', '.join(required)}{optional})",
            missing[0],
        )
    try:
        record = cls(**{key: float(value) for key, value in table.items()})
    except ValueError as error:  # the C++ validate() message: "wheel.radius = -1 is invalid: must be ..."
        match = re.match(rf"{name}\.(\w+) = ", str(error))
        key = match.group(1) if match else None
        raise ParameterFileError(path, f"{error} ({unit_system} units)", key, table.get(key)) from None
    return from_paper(record) if unit_system == "paper" else record


def load_parameters(path):
    """Read a wheel and/or a terrain from a TOML parameter file.

    Parameters
    ----------
    path : str or os.PathLike
        The file; it says ``units = "si"`` or ``units = "paper"``.

    Returns
    -------
    tuple of (Wheel or None, Terrain or None)
        In SI units; None for a table the file does not have.

    Raises
    ------
    ParameterFileError
        If the file cannot be read, is not valid TOML (the message gives the line), does not say its units, has
        no table, an unknown, missing or non-numeric key, or a value out of range.
    """
    path = os.fspath(path)
    try:
        with open(path, "rb") as stream:
            document = tomllib.load(stream)
    except OSError as error:
        raise ParameterFileError(path, f"cannot read the file: {error.strerror}") from None
    except tomllib.TOMLDecodeError as error:
        raise ParameterFileError(path, f"invalid TOML: {error}") from None
    for key, value in document.items():
        if key not in _TOP_LEVEL:
            raise ParameterFileError(
                path,
                f"unknown top-level key {key!r}{_suggestion(key, _TOP_LEVEL)} "
                f"(expected units, [wheel], [terrain])",
                key,
                value,
            )
    if "units" not in document:
        raise ParameterFileError(
            path, 'no units: add units = "si" (N, m, Pa, m/s) or units = "paper" (kN, cm, kPa, cm/s) at the top',
            "units")
    unit_system = document["units"]
    if unit_system not in _UNIT_SYSTEMS:
        raise ParameterFileError(path, f"units = {unit_system!r}: expected \"si\" or \"paper\"", "units", unit_system)
    if not any(name in document for name in _TABLES):
        raise ParameterFileError(path, "no [wheel] or [terrain] table")
    return tuple(_read_table(path, document, name, unit_system) for name in _TABLES)


def load_wheel(path):
    """Read the ``[wheel]`` table of a parameter file.

    Parameters
    ----------
    path : str or os.PathLike

    Returns
    -------
    Wheel
        In SI units.

    Raises
    ------
    ParameterFileError
        As `load_parameters`, or if the file has no ``[wheel]`` table.
    """
    wheel, _ = load_parameters(path)
    if wheel is None:
        raise ParameterFileError(os.fspath(path), "no [wheel] table")
    return wheel


def load_terrain(path):
    """Read the ``[terrain]`` table of a parameter file.

    Parameters
    ----------
    path : str or os.PathLike

    Returns
    -------
    Terrain
        In SI units.

    Raises
    ------
    ParameterFileError
        As `load_parameters`, or if the file has no ``[terrain]`` table.
    """
    _, terrain = load_parameters(path)
    if terrain is None:
        raise ParameterFileError(os.fspath(path), "no [terrain] table")
    return terrain


def save_parameters(path, wheel=None, terrain=None, units="si", notes=()):
    """Write a wheel and/or a terrain to a TOML parameter file that `load_parameters` reads back.

    Parameters
    ----------
    path : str or os.PathLike
        The file (overwritten).
    wheel : Wheel, optional
        In SI units.
    terrain : Terrain, optional
        In SI units.
    units : {"si", "paper"}, default "si"
        The units written in the file; SI values read back exactly. A NaN (unknown) optional field is left out.
    notes : sequence of str, optional
        Comment lines written under the title (e.g. where the constants come from).

    Raises
    ------
    ValueError
        If neither `wheel` nor `terrain` is given, or `units` is not "si" or "paper".
    """
    if units not in _UNIT_SYSTEMS:
        raise ValueError(f"units = {units!r}: expected \"si\" or \"paper\"")
    records = {name: record for name, record in (("wheel", wheel), ("terrain", terrain)) if record is not None}
    if not records:
        raise ValueError("save_parameters needs a wheel or a terrain")
    title = "SI units" if units == "si" else "the paper's units (kN, cm, kPa, cm/s)"
    lines = [f"# terrawheel parameters, in {title}"] + [f"# {note}".rstrip() for note in notes] + [f'units = "{units}"']
    for name, record in records.items():
        cls, _, to_paper = _TABLES[name]
        if units == "paper":
            record = to_paper(record)
        unit_of = cls.paper_units if units == "paper" else cls.units
        lines += ["", f"[{name}]"]
        for key, value in record.to_dict().items():
            if math.isnan(value):  # an unknown optional field: left out, read back as NaN
                continue
            lines.append(f"{key + ' = ' + repr(float(value)):<30} # [{unit_of[key]}]")
    with open(os.fspath(path), "w", encoding="utf-8") as stream:
        stream.write("\n".join(lines) + "\n")


__all__ = ["ParameterFileError", "load_parameters", "load_terrain", "load_wheel", "save_parameters"]
