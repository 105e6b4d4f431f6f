# SPDX-License-Identifier: MIT
"""Readings of the paper's ambiguities (docs/model.md, A1-A8) and of its speed (A3): the one-at-a-time
alternatives to a baseline, the full grid of the ranking, and their names."""

import itertools
import math

from .._core import (
    CompactionFactor,
    CompactionSpeed,
    CorrectedEntry,
    EccentricityMoment,
    ModelOptions,
    PaperSpeed,
    ResultantAngle,
    RutPlate,
    SlipSinkage,
    SwitchPoint,
    VelocityEffect,
)
from ..units import cm
from .cases import peripheral_speed_of

#: The two peripheral speeds of A3, by name.
SPEEDS = {"printed": PaperSpeed.PRINTED, "energy-consistent": PaperSpeed.ENERGY_CONSISTENT}
#: N of the literal sum of eq. 29 (A4) in the readings.
LITERAL_SUM_STEPS = (10, 100, 1000)
#: Options of the braked wheel (docs/model.md, "Braking", A9-A10): the paper's results are of driving action, on
#: which they have no effect, so they are no alternative readings of the paper.
BRAKING_OPTIONS = ("skid_sinkage", "braking_efficiency")


def options_with(options, **overrides):
    """A copy of `options` with some fields replaced."""
    d = options.to_dict()
    d.update(overrides)
    return ModelOptions.from_dict(d)


def reading_name(options, speed):
    """The name of a reading: its options that differ from ``ModelOptions()`` and its speed ("default" if none).

    A `compaction_factor` that `CompactionSpeed.NONE` ignores is left out; N is given with the literal sum only.
    """
    default = ModelOptions()
    parts = []
    for name in ModelOptions.fields:
        value = getattr(options, name)
        if name == "slip_sinkage_steps" or value == getattr(default, name):
            continue
        if name == "compaction_factor" and options.compaction_speed == CompactionSpeed.NONE:
            continue
        parts.append(f"{name}={value.name}")
    if options.slip_sinkage == SlipSinkage.LITERAL_SUM:
        parts.append(f"N={options.slip_sinkage_steps}")
    if not math.isclose(speed, peripheral_speed_of(PaperSpeed.PRINTED), rel_tol=1e-12):
        consistent = math.isclose(speed, peripheral_speed_of(PaperSpeed.ENERGY_CONSISTENT), rel_tol=1e-12)
        parts.append("speed=energy-consistent" if consistent else f"speed={speed / cm:.4g} cm/s")
    return ", ".join(parts) if parts else "default"


#: Short column headers: the ambiguity of docs/model.md and the reading.
_SHORT_FIELD = {"switch_point": "A1", "velocity_effect": "A2", "speed": "A3", "slip_sinkage": "A4",
                "compaction_speed": "A5", "compaction_factor": "A5 factor", "rut_plate": "A5 plate",
                "eccentricity_moment": "A6", "resultant_angle": "A7", "corrected_entry": "A8"}
_SHORT_VALUE = {"BOTTOM_DEAD_CENTRE": "BDC", "MAX_STRESS": "max q", "MAX_DEFORMATION": "max d",
                "LOADING_AND_UNLOADING": "both", "LOADING_ONLY": "loading", "LITERAL_SUM": "sum",
                "INTEGRAL": "integral", "LITERAL": "literal", "NONE": "none", "DEPTH_FROM_SURFACE": "depth",
                "DIRECT": "direct", "INVERTED": "inverted",
                "WHEEL_ADVANCE": "2πR(1−i)", "CONTACT_LENGTH": "contact", "MOMENT_BALANCE": "moment",
                "FROM_ECCENTRICITY": "asin", "ZERO": "0", "VERTICAL_TRACTION": "vertical", "WHEEL_DEPTH": "depth",
                "energy-consistent": "27 cm/s", "printed": "7.07 cm/s"}


def short_value(value):
    """A compact spelling of an option value (an enum member or a speed name)."""
    name = getattr(value, "name", value)
    return _SHORT_VALUE.get(name, str(name))


def short_name(name):
    """A compact header for a reading's name, e.g. 'A5 none' for 'compaction_speed=NONE'."""
    parts = []
    for part in name.split(", "):
        if "=" not in part:
            parts.append(part)
            continue
        key, value = part.split("=", 1)
        if key == "N":
            parts.append(f"N={value}")
            continue
        parts.append(f"{_SHORT_FIELD.get(key, key)} {_SHORT_VALUE.get(value, value)}")
    return " + ".join(parts)


def alternative_readings(options=None, peripheral_speed=PaperSpeed.PRINTED):
    """Every alternative reading of the paper's ambiguities, one at a time against a baseline.

    Each enumerated field of `ModelOptions` takes each of its other values, the velocity factor of eq. 31 as one
    field (`GRID_AXES` "compaction": no factor, or a speed with a direct or inverted factor); the literal sum of
    eq. 29 is taken with each N of `LITERAL_SUM_STEPS`; the peripheral speed takes the other of the printed and
    the energy-consistent value.

    Returns
    -------
    list of (str, ModelOptions, float)
        Name, options and R omega [m/s] of each reading.
    """
    options = ModelOptions() if options is None else options
    speed = peripheral_speed_of(peripheral_speed)
    out = []

    def add(o):
        out.append((reading_name(o, speed), o, speed))

    for name in ModelOptions.fields:
        current = getattr(options, name)
        if name in ("slip_sinkage_steps", "compaction_factor") or name in BRAKING_OPTIONS:
            continue
        if name == "compaction_speed":
            factor = None if current == CompactionSpeed.NONE else options.compaction_factor
            for overrides in GRID_AXES["compaction"]:
                a5, f = overrides["compaction_speed"], overrides["compaction_factor"]
                if (a5, None if a5 == CompactionSpeed.NONE else f) != (current, factor):
                    add(options_with(options, **overrides))
            continue
        for value in type(current):
            if name == "slip_sinkage" and value == SlipSinkage.LITERAL_SUM:
                for steps in LITERAL_SUM_STEPS:
                    if value != current or steps != options.slip_sinkage_steps:
                        add(options_with(options, slip_sinkage=value, slip_sinkage_steps=steps))
            elif value != current:
                add(options_with(options, **{name: value}))
    for other in SPEEDS.values():
        v = peripheral_speed_of(other)
        if not math.isclose(v, speed, rel_tol=1e-12):
            out.append((reading_name(options, v), options, v))
    return out


def _axis(name, values):
    """One axis of the grid: each value of one option, as the overrides of `ModelOptions`."""
    return tuple({name: v} for v in values)


#: The axes of the ranking's grid, stage 1, each a tuple of overrides of ``ModelOptions()`` ("speed": of the
#: peripheral speed, by name of `SPEEDS`): every reading that changes the equilibrium beyond ed (the literal sum of
#: eq. 29 with N = 10 and 100; N = 1000, which costs seconds per reading, in stage 2).
GRID_AXES = {
    "switch_point": _axis("switch_point", SwitchPoint),
    "velocity_effect": _axis("velocity_effect", VelocityEffect),
    "slip_sinkage": ({"slip_sinkage": SlipSinkage.INTEGRAL, "slip_sinkage_steps": 100},) + tuple(
        {"slip_sinkage": SlipSinkage.LITERAL_SUM, "slip_sinkage_steps": n} for n in LITERAL_SUM_STEPS[:-1]),
    "compaction": ({"compaction_speed": CompactionSpeed.NONE, "compaction_factor": CompactionFactor.DIRECT},) + tuple(
        {"compaction_speed": speed, "compaction_factor": factor}
        for speed in (CompactionSpeed.DEPTH_FROM_SURFACE, CompactionSpeed.LITERAL) for factor in CompactionFactor),
    "rut_plate": _axis("rut_plate", RutPlate),
    "resultant_angle": _axis("resultant_angle", ResultantAngle),
    "speed": _axis("speed", SPEEDS),
}
#: Stage 2 takes the best STAGE2_TOP readings of stage 1 with every other reading of eqs. 32 and 33 (A6, A8; they
#: act on the equilibrium only through theta_ed = asin(ed/R) of A7), and the best STAGE2_TOP readings of stage 1
#: with the literal sum of eq. 29 with N = 1000 instead of their N.
STAGE2_AXES = {"eccentricity_moment": tuple(EccentricityMoment), "corrected_entry": tuple(CorrectedEntry)}
STAGE2_TOP = 20


def grid_fields():
    """The options of `ModelOptions` that the grid varies (stage 1 or 2): with `BRAKING_OPTIONS`, every field."""
    stage1 = {name for axis in GRID_AXES.values() for overrides in axis for name in overrides}
    return (stage1 - {"speed"}) | set(STAGE2_AXES)


def grid_stage1():
    """The readings of stage 1 of the grid (A6 and A8 at ``ModelOptions()``).

    Returns
    -------
    list of (str, ModelOptions, float)
        Name, options and R omega [m/s].
    """
    out = []
    for combination in itertools.product(*GRID_AXES.values()):
        overrides = {k: v for part in combination for k, v in part.items()}
        v = peripheral_speed_of(SPEEDS[overrides.pop("speed")])
        o = options_with(ModelOptions(), **overrides)
        out.append((reading_name(o, v), o, v))
    return out


def grid_stage2(best, best_literal_sum):
    """Stage 2 of the grid: the A6 x A8 variants of some readings and the N = 1000 variants of others.

    Parameters
    ----------
    best : list of (str, ModelOptions, float)
        Readings to vary in A6 and A8 (every other combination of the two).
    best_literal_sum : list of (str, ModelOptions, float)
        Readings with the literal sum of eq. 29, to take with N = 1000 (once each, whatever their N).

    Returns
    -------
    list of (str, str, ModelOptions, float)
        The name of the reading varied, and the name, options and R omega [m/s] of the variant.
    """
    out, seen = [], set()
    for parent, options, speed in best:
        for a6, a8 in itertools.product(*STAGE2_AXES.values()):
            if (a6, a8) == (options.eccentricity_moment, options.corrected_entry):
                continue
            o = options_with(options, eccentricity_moment=a6, corrected_entry=a8)
            out.append((parent, reading_name(o, speed), o, speed))
    for parent, options, speed in best_literal_sum:
        o = options_with(options, slip_sinkage_steps=LITERAL_SUM_STEPS[-1])
        name = reading_name(o, speed)
        if name not in seen:
            seen.add(name)
            out.append((parent, name, o, speed))
    return out


__all__ = ["GRID_AXES", "LITERAL_SUM_STEPS", "SPEEDS", "STAGE2_AXES", "STAGE2_TOP", "alternative_readings",
           "grid_stage1", "grid_stage2", "options_with", "reading_name", "short_name", "short_value"]
