# SPDX-License-Identifier: MIT
"""Test data with units: CSV files, pandas DataFrames or mappings of columns, read into SI arrays and curves.

A column is named ``name [unit]``, e.g. ``sinkage [cm]`` or ``pressure [kPa]``; names are case-insensitive and
a space or an underscore may separate their words. A constant of a whole file may be given instead of a column in
a comment line above the CSV header, ``# plate width [cm] = 10``; other comment lines (``# synthetic data ...``)
are kept as the file's notes. Keyword arrays (`load` without a source) are SI without units, as the rest of the
API.

Rows are in the order they were measured. A *curve* is a contiguous run of rows of one source with the same
``curve`` label (an optional column) and the same per-curve quantities (the plate width, the loading speed, the
normal stress or the pressure of the test).
"""

import csv
import math
import os
import re
from dataclasses import dataclass, field
from typing import Dict, List, Mapping, Tuple

import numpy as np

from .. import units as _units
from .errors import IdentificationError

#: Kind of quantity -> accepted units -> factor to SI.
UNITS = {
    "length": {"m": 1.0, "cm": _units.cm, "mm": 1e-3},
    "stress": {"Pa": 1.0, "kPa": _units.kPa, "MPa": 1e6, "N/m^2": 1.0, "N/cm^2": 1e4},
    "speed": {"m/s": 1.0, "cm/s": _units.cm, "mm/s": 1e-3},
    "force": {"N": 1.0, "kN": 1e3},
    "torque": {"N m": 1.0, "N*m": 1.0, "N cm": _units.cm, "kN m": 1e3, "kN cm": 1e3 * _units.cm},
    "angle": {"rad": 1.0, "deg": math.pi / 180.0},
    "ratio": {"-": 1.0, "%": 0.01},
}

#: Column key -> (kind of quantity, SI unit, lower limit, whether the limit itself is allowed).
COLUMNS = {
    "sinkage": ("length", "m", 0.0, True),
    "pressure": ("stress", "Pa", -math.inf, True),
    "plate_width": ("length", "m", 0.0, False),
    "loading_speed": ("speed", "m/s", 0.0, False),
    "normal_stress": ("stress", "Pa", 0.0, True),
    "shear_stress": ("stress", "Pa", -math.inf, True),
    "displacement": ("length", "m", 0.0, True),
    # wheel tests (terrawheel.identify.calibrate): the operating point, the measured outputs and their errors
    "slip": ("ratio", "-", 0.0, True),
    "load": ("force", "N", 0.0, False),
    "peripheral_speed": ("speed", "m/s", 0.0, False),
    "td": ("force", "N", -math.inf, True),
    "qd": ("torque", "N m", -math.inf, True),
    "s": ("length", "m", -math.inf, True),
    "wheel_sinkage": ("length", "m", -math.inf, True),
    "theta_f": ("angle", "rad", -math.inf, True),
    "turning_sinkage": ("length", "m", 0.0, False),
    "sigma_pressure": ("stress", "Pa", 0.0, False),
    "sigma_shear_stress": ("stress", "Pa", 0.0, False),
    "sigma_sinkage": ("length", "m", 0.0, False),
    "sigma_td": ("force", "N", 0.0, False),
    "sigma_qd": ("torque", "N m", 0.0, False),
    "sigma_s": ("length", "m", 0.0, False),
    "sigma_wheel_sinkage": ("length", "m", 0.0, False),
    "sigma_theta_f": ("angle", "rad", 0.0, False),
}
#: The optional column of curve labels (no unit).
CURVE = "curve"

_HEADER = re.compile(r"^\s*(?P<name>[^\[\]=]*?)\s*(?:\[(?P<unit>[^\]]*)\])?\s*$")


def _key(name):
    """The column key of a header name: lower case, words joined by underscores."""
    return re.sub(r"[\s_]+", "_", name.strip().lower())


def parse_quantity(text, key):
    """A value with its unit, e.g. ``"0.035 cm/s"``, in SI.

    Parameters
    ----------
    text : str
        A number and a unit of the kind of `key`.
    key : str
        The column key whose kind of quantity the value is (e.g. ``"loading_speed"``).

    Returns
    -------
    float

    Raises
    ------
    IdentificationError
        For a missing or unknown unit or a value that is not a finite number.
    """
    kind = COLUMNS[key][0]
    match = re.match(r"^\s*(?P<value>[-+0-9.eE]+)\s*(?P<unit>\S*)\s*$", str(text))
    if not match:
        raise IdentificationError(f"{key.replace('_', ' ')} = {text!r}: expected a number and a unit "
                                  f"({', '.join(UNITS[kind])})")
    return _convert(float(match.group("value")), match.group("unit"), key, repr(text))


def _convert(value, unit, key, where):
    """value [unit] in SI, with a clear error for a missing or unknown unit."""
    kind = COLUMNS[key][0]
    known = ", ".join(UNITS[kind])
    if not unit:
        raise IdentificationError(f"{where}: the unit of {key.replace('_', ' ')} is missing: write it as "
                                  f"'{key.replace('_', ' ')} [unit]' with a unit of {kind} ({known})")
    if unit not in UNITS[kind]:
        raise IdentificationError(f"{where}: unknown unit {unit!r} for {key.replace('_', ' ')} "
                                  f"(a {kind}: {known})")
    return value * UNITS[kind][unit]


@dataclass
class Table:
    """Test data in SI: one array per column, the curve of each row, and where each row came from.

    Attributes
    ----------
    columns : dict of str to numpy.ndarray
        Column key -> values in SI (`COLUMNS`).
    curve : numpy.ndarray of int
        Index of the curve of each row (0, 1, ...).
    sources : list of str
        One name per source (a file name, ``"DataFrame"``, ``"arrays"``).
    notes : list of str
        Comment lines of the sources.
    origin : list of tuple of (int, int)
        Per row: index into `sources` and the row number in it (1-based, data rows).
    """

    columns: Dict[str, np.ndarray]
    curve: np.ndarray
    sources: List[str]
    notes: List[str] = field(default_factory=list)
    origin: List[Tuple[int, int]] = field(default_factory=list)

    def __len__(self):
        return len(self.curve)

    @property
    def curves(self):
        """The row indices of each curve, in order."""
        return [np.flatnonzero(self.curve == c) for c in range(int(self.curve.max()) + 1)] if len(self) else []

    def where(self, row):
        """'file data row 12' for row `row` (an index into the arrays)."""
        source, number = self.origin[row]
        return f"{self.sources[source]} data row {number}"


def _read_csv(path):
    """(name, header -> list of values, notes) of a CSV file: comment lines, a header, rows of numbers."""
    notes, constants, rows = [], {}, []
    name = os.path.basename(os.fspath(path))
    try:
        with open(path, newline="", encoding="utf-8") as stream:
            lines = stream.read().splitlines()
    except OSError as error:
        raise IdentificationError(f"{path}: cannot read the file: {error.strerror}") from None
    body = []
    for number, line in enumerate(lines, 1):
        text = line.strip()
        if not body and text.startswith("#"):
            comment = text[1:].strip()
            if "=" in comment:
                header, value = comment.split("=", 1)
                try:
                    constants[header.strip()] = float(value)
                except ValueError:
                    raise IdentificationError(f"{name} line {number}: {comment!r}: expected "
                                              f"'name [unit] = number'") from None
            elif comment:
                notes.append(comment)
        elif text:
            body.append(line)
    if not body:
        raise IdentificationError(f"{name}: no header line (e.g. 'sinkage [cm],pressure [kPa]')")
    reader = csv.reader(body)
    header = [h.strip() for h in next(reader)]
    for number, row in enumerate(reader, 1):
        if len(row) != len(header):
            raise IdentificationError(f"{name} data row {number}: {len(row)} values for {len(header)} columns")
        rows.append(row)
    columns = {h: [row[k].strip() for row in rows] for k, h in enumerate(header)}
    for h, value in constants.items():
        columns[h] = value
    return name, columns, notes


def _numbers(values, header, source):
    """The values of a column as floats (strings parsed), with the row of the first that is not a number."""
    if isinstance(values, (int, float, np.number)):
        return float(values)
    try:
        return np.asarray(values, dtype=float).reshape(-1)
    except (TypeError, ValueError):
        pass
    out = []
    for number, value in enumerate(values, 1):
        try:
            out.append(float(value))
        except (TypeError, ValueError):
            raise IdentificationError(f"{source} data row {number}: {header} = {value!r} is not a number") from None
    return np.asarray(out, dtype=float)


def _from_mapping(name, mapping, notes, si, allowed=None):
    """Column key -> SI values (or labels for the curve column) of one source; `allowed`: the test's columns."""
    out = {}
    for header, values in mapping.items():
        match = _HEADER.match(str(header))
        if not match:
            raise IdentificationError(f"{name}: cannot read the column name {header!r} (expected 'name [unit]')")
        key, unit = _key(match.group("name")), (match.group("unit") or "").strip()
        if key == CURVE:
            out[key] = [str(v) for v in values] if not isinstance(values, (str, int, float)) else str(values)
            continue
        if key not in COLUMNS or (allowed is not None and key not in allowed):
            known = ", ".join(k.replace("_", " ") for k in (allowed if allowed is not None else (*COLUMNS, CURVE)))
            raise IdentificationError(f"{name}: unknown column {header!r} (the columns of this test: {known})")
        if key in out:
            raise IdentificationError(f"{name}: column {key.replace('_', ' ')!r} given twice")
        numbers = _numbers(values, header, name)
        out[key] = numbers if si else _convert(numbers, unit, key, f"{name}: column {header!r}")
    return out


def _assemble(parsed, per_curve=()):
    """One Table from (name, columns, notes) of each source; curves split at every change of label or of a
    per-curve quantity."""
    columns: Dict[str, List[np.ndarray]] = {}
    curve, origin, sources, notes = [], [], [], []
    next_curve = 0
    for index, (name, data, source_notes) in enumerate(parsed):
        sources.append(name)
        notes += [f"{name}: {note}" for note in source_notes]
        lengths = {len(v) for v in data.values() if not np.isscalar(v)}
        if len(lengths) > 1:
            raise IdentificationError(f"{name}: the columns have different lengths {sorted(lengths)}")
        if not lengths:
            raise IdentificationError(f"{name}: no rows of data")
        rows = lengths.pop()
        if rows == 0:
            raise IdentificationError(f"{name}: no rows of data")
        full = {k: (np.full(rows, v, dtype=object if k == CURVE else float) if np.isscalar(v) else np.asarray(v))
                for k, v in data.items()}
        keys = [tuple(full[k][r] for k in (CURVE, *per_curve) if k in full) for r in range(rows)]
        for r in range(rows):
            if r == 0 or keys[r] != keys[r - 1]:
                next_curve += 1
            curve.append(next_curve - 1)
            origin.append((index, r + 1))
        for k, v in full.items():
            columns.setdefault(k, []).append(v)
    for k in columns:
        missing = [name for name, data, _ in parsed if k not in data]
        if missing:
            raise IdentificationError(f"{', '.join(missing)}: no column {k.replace('_', ' ')!r} (the other "
                                      f"sources have it)")
    merged = {k: np.concatenate(v) for k, v in columns.items()}
    return Table({k: v.astype(float) for k, v in merged.items() if k != CURVE}, np.asarray(curve, dtype=int),
                 sources, notes, origin)


def _source(item, allowed=None):
    """(name, column -> values, notes) of one source: a CSV path, a DataFrame or a mapping with units."""
    if isinstance(item, (str, os.PathLike)):
        name, columns, notes = _read_csv(item)
        return name, _from_mapping(name, columns, notes, si=False, allowed=allowed), notes
    if hasattr(item, "columns") and hasattr(item, "to_dict"):  # a pandas DataFrame
        mapping = {str(c): item[c].to_numpy() for c in item.columns}
        notes = [str(n) for n in getattr(item, "attrs", {}).get("notes", [])]
        return "DataFrame", _from_mapping("DataFrame", mapping, notes, si=False, allowed=allowed), notes
    if isinstance(item, Mapping):
        return "table", _from_mapping("table", dict(item), [], si=False, allowed=allowed), []
    raise IdentificationError(f"cannot read test data from a {type(item).__name__}: expected a CSV file name, a "
                              f"pandas DataFrame or a mapping of 'name [unit]' columns")


def load(data, required, per_curve=(), optional=(), test=None, signed=(), **values):
    """Read test data and check it: every column present, finite and in its range.

    Every message starts with the name of the test (`test`), and an unknown column is named with the columns of
    this test only.

    Parameters
    ----------
    data : str, os.PathLike, pandas.DataFrame, Mapping, list of them, or None
        The sources (columns named with units); None: the keyword `values` are the columns, in SI.
    required : sequence of str
        Column keys the test needs.
    per_curve : sequence of str
        Keys that are constant along a curve (a change starts a new curve).
    optional : sequence of str
        Further keys the test reads if present.
    test : str, optional
        The name of the test, for messages (e.g. ``"plate"``).
    signed : sequence of str
        Keys whose lower limit the test checks itself (e.g. the slip sinkage, whose readings near zero may be
        slightly negative).
    **values : float or array_like or None
        With `data`: SI constants for columns the sources do not have (e.g. ``plate_width=0.1``); without:
        the SI columns.

    Returns
    -------
    Table

    Raises
    ------
    IdentificationError
        Naming the source, the column and the row: a missing column, a missing or unknown unit, a value that is
        not a finite number or out of range.
    """
    try:
        return _load(data, required, per_curve, optional, signed, values)
    except IdentificationError as error:
        if test is None:
            raise
        raise IdentificationError(f"{test}: {error}") from None


def _load(data, required, per_curve, optional, signed, values):
    values = {k: v for k, v in values.items() if v is not None}
    allowed = (*required, *optional, CURVE)
    if data is None:
        parsed = [("arrays", _from_mapping("arrays", values, [], si=True, allowed=allowed), [])]
    else:
        parsed = [_source(item, allowed) for item in (data if isinstance(data, (list, tuple)) else [data])]
        for key, value in values.items():
            if not np.isscalar(value):
                raise IdentificationError(f"{key} = {value!r}: with a table, give a single SI value per "
                                          f"keyword (per-curve values belong in a column)")
            for _, columns, _ in parsed:
                columns.setdefault(key, float(value))
    table = _assemble(parsed, per_curve)
    for key in required:
        if key not in table.columns:
            found = sorted(set().union(*(set(c) for _, c, _ in parsed))) or ["none"]
            kind, unit = COLUMNS[key][:2]
            raise IdentificationError(
                f"{', '.join(table.sources)}: no column {key.replace('_', ' ')!r} (e.g. "
                f"'{key.replace('_', ' ')} [{unit}]'; units of {kind}: {', '.join(UNITS[kind])}); "
                f"found: {', '.join(k.replace('_', ' ') for k in found)}")
    for key in table.columns:
        if key not in (*required, *optional):
            raise IdentificationError(f"{', '.join(table.sources)}: column {key.replace('_', ' ')!r} is not "
                                      f"part of this test (columns: "
                                      f"{', '.join(k.replace('_', ' ') for k in (*required, *optional))})")
    for key, column in table.columns.items():
        _, unit, lower, closed = COLUMNS[key]
        bad = np.flatnonzero(~np.isfinite(column))
        if bad.size:
            raise IdentificationError(f"{table.where(bad[0])}: {key.replace('_', ' ')} = {float(column[bad[0]])!r} "
                                      f"(values must be finite numbers)")
        bad = np.flatnonzero(column < lower if closed else column <= lower)
        if bad.size and key not in signed:
            sign = ">=" if closed else ">"
            what = "negative sinkage" if key == "sinkage" else f"{key.replace('_', ' ')} out of range"
            raise IdentificationError(f"{table.where(bad[0])}: {what}: {key.replace('_', ' ')} = "
                                      f"{column[bad[0]]:g} {unit} (must be {sign} {lower:g})")
    return table


def distinct(values, rel=1e-9):
    """The distinct values of an array, equal within `rel` counted once, sorted."""
    out = []
    for v in np.sort(np.asarray(values, dtype=float)):
        if not out or abs(v - out[-1]) > rel * max(abs(v), abs(out[-1])):
            out.append(float(v))
    return out


__all__ = ["COLUMNS", "CURVE", "UNITS", "Table", "distinct", "load", "parse_quantity"]
