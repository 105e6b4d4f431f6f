# SPDX-License-Identifier: MIT
"""Validation on published single-wheel tests (docs/validation-real.md): each data set is calibrated on part of
its slips and predicts the rest, by Muro's model under its default reading and under the reading whose
calibration fits the training slips best, by the Wong-Reece model, and by linear interpolation of the training
data; leave-one-slip-out cross-validation of the same models follows.

    python -m terrawheel.identify.validation_real docs/validation-real        # writes table.md there

`run(directory, fast=True)` does a reduced version (fewer readings, one split) for the tests.
"""

import math
import os
import sys
import warnings
from dataclasses import dataclass, field
from typing import Dict, Tuple

import numpy as np

from .. import presets
from .._core import CompactionSpeed, ModelOptions, RutPlate, SwitchPoint, Terrain, Wheel
from .crossval import INTERPOLATION, Candidate, cross_validate, rank_models
from .errors import IdentificationError, NotIdentifiableWarning
from .table import Table
from .wheel import calibrate, load_wheel_data, rank_readings


@dataclass
class DataSet:
    """A published single-wheel test: its file, the wheel, the starting terrain, the constants fitted and the
    held-out slips of the split."""

    name: str
    file: str
    wheel: Wheel
    base: Terrain
    fit: Tuple[str, ...]
    held_out: Tuple[float, ...]
    start: Dict[str, float] = field(default_factory=dict)
    wong_reece: object = None           # the starting Wong-Reece model (a terrawheel.WongReece)
    wong_reece_fit: Tuple[str, ...] = ()


#: Readings of the paper tried for the "best reading": the defaults and one change each of the options that move
#: the sinkage and the drawbar pull most (docs/validation.md, "The readings").
READINGS = {
    "defaults": ModelOptions(),
    "rut plate = contact length": ModelOptions(rut_plate=RutPlate.CONTACT_LENGTH),
    "compaction at the depth's speed": ModelOptions(compaction_speed=CompactionSpeed.DEPTH_FROM_SURFACE),
    "switch at bottom dead centre": ModelOptions(switch_point=SwitchPoint.BOTTOM_DEAD_CENTRE),
}


def _cmu_base():
    """A starting terrain for the CMU soil bin: the paper's soil with its loading moduli divided by 6 (the static
    sinkage of the 60-times lighter wheel then is 12 mm, as measured about 14) and tan phi 0.2 (Td of the order
    measured); with these the branch reaches every slip of the data. The fit moves them."""
    _, terrain = presets.muro1993()
    fields = terrain.to_dict()
    fields.update(kphi1=terrain.kphi1 / 6.0, kc1=terrain.kc1 / 6.0, tan_phi=0.2)
    return Terrain(**fields)


def data_sets(directory):
    """The data sets of docs/validation-real.md, read from `directory`."""
    from .. import soils
    from ..wong_reece import WongReece

    cmu_wheel = Wheel(radius=0.058, width=0.05, load=24.83, peripheral_speed=0.02)
    return [
        DataSet("CMU smooth wheel (Pavlov)", os.path.join(directory, "cmu-smooth-wheel.csv"), cmu_wheel,
                _cmu_base(), ("kphi1", "tan_phi", "c0"), (0.23, 0.75),
                wong_reece=WongReece(cmu_wheel, soils.get("dry_sand").soil),
                wong_reece_fit=("kphi", "friction_angle", "shear_deformation_modulus")),
    ]


def _predict(calibration, table, rows, outputs):
    """(measured - predicted) / sigma at the rows, NaN where the calibrated model has no equilibrium."""
    c = table.columns
    speed = c.get("peripheral_speed", np.full(len(table), calibration.wheel.peripheral_speed))
    sweep = calibration.model.solve_batch(c["slip"][rows], c["load"][rows], speed[rows], threads=1)
    out = {}
    for o in outputs:
        predicted = np.where(sweep.converged, getattr(sweep, o), math.nan)
        out[o] = (c[o][rows] - predicted) / c.get(f"sigma_{o}", np.ones(len(table)))[rows]
    return out


def evaluate(data_set, readings=READINGS, cross=True, threads=None):
    """The held-out errors of one data set: the split, then (optionally) leave-one-slip-out.

    Returns
    -------
    dict
        'split': model -> {output: sum of squared held-out errors in sigma units, 'total', 'failures',
        'notes'}; 'best': the best reading's name; 'cross': the CrossValidation (or None).
    """
    table = load_wheel_data(data_set.file)
    outputs = tuple(o for o in ("td", "qd", "s", "wheel_sinkage", "theta_f") if o in table.columns)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", NotIdentifiableWarning)
        ranked = rank_readings(data_set.wheel, data_set.base, _training(table, data_set), data_set.fit, readings,
                               start=data_set.start, threads=threads)
    by_name = {r.name: r for r in ranked}
    best = next((r.name for r in ranked if r.calibration is not None), None)
    split = {}
    held = _held_rows(table, data_set)
    for label, name in (("Muro, defaults", "defaults"), (f"Muro, best reading ({best})", best)):
        r = by_name.get(name)
        if r is None or r.calibration is None:
            split[label] = {"failures": int(held.size * len(outputs)), "notes": [r.error if r else "no fit"]}
            continue
        errors = _predict(r.calibration, table, held, outputs)
        split[label] = _summary(errors, r.calibration)
    if data_set.wong_reece is not None:
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", NotIdentifiableWarning)
                wr = calibrate(data_set.wheel, data_set.wong_reece, _training(table, data_set), data_set.wong_reece_fit,
                               threads=threads)
            split["Wong-Reece"] = _summary(_predict(wr, table, held, outputs), wr)
        except IdentificationError as error:
            split["Wong-Reece"] = {"failures": int(held.size * len(outputs)), "notes": [str(error)]}
    if len(outputs) > 1:  # each output alone: which one the model cannot follow
        for output in outputs:
            label = f"Muro, defaults, {output} only"
            try:
                with warnings.catch_warnings():
                    warnings.simplefilter("ignore", NotIdentifiableWarning)
                    alone = calibrate(data_set.wheel, data_set.base, only(_training(table, data_set), (output,)),
                                      data_set.fit, readings["defaults"], start=data_set.start, threads=threads)
                split[label] = _summary(_predict(alone, table, held, (output,)), alone)
            except IdentificationError as error:
                split[label] = {"failures": int(held.size), "notes": [str(error)]}
    from .crossval import interpolate, slip_groups

    group = slip_groups(table.columns["slip"])[0]
    train = np.setdiff1d(np.arange(len(table)), held)
    errors = {o: (table.columns[o][held] - interpolate(table, train, held, o, group))
              / table.columns.get(f"sigma_{o}", np.ones(len(table)))[held] for o in outputs}
    split[INTERPOLATION] = _summary(errors, None)
    validation = None
    if cross:
        candidates = [Candidate("Muro, defaults", data_set.base, data_set.fit, readings["defaults"],
                                {"start": data_set.start})]
        if best and best != "defaults":
            candidates.append(Candidate(f"Muro, {best}", data_set.base, data_set.fit, readings[best],
                                        {"start": data_set.start}))
        if data_set.wong_reece is not None:
            candidates.append(Candidate("Wong-Reece", data_set.wong_reece, data_set.wong_reece_fit))
        validation = cross_validate(data_set.wheel, table, candidates, threads=threads)
    return {"split": split, "best": best, "cross": validation, "outputs": outputs}


def only(table, outputs):
    """The table with the measured outputs `outputs` only (and their sigmas)."""
    drop = [o for o in ("td", "qd", "s", "wheel_sinkage", "theta_f") if o not in outputs]
    keep = {k: v for k, v in table.columns.items() if k not in drop and k.replace("sigma_", "", 1) not in drop}
    return Table(keep, table.curve, table.sources, table.notes, table.origin)


def curves(data_set, readings=READINGS, threads=None):
    """Markdown: per slip group, the measured means of each output against Muro's model calibrated on every slip
    (default reading), to show which output the model follows."""
    from .crossval import slip_groups

    table = load_wheel_data(data_set.file)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", NotIdentifiableWarning)
        fit = calibrate(data_set.wheel, data_set.base, table, data_set.fit, readings["defaults"],
                        start=data_set.start, threads=threads)
    c = table.columns
    group, means = slip_groups(c["slip"])
    outputs = tuple(o for o in ("td", "qd", "s", "wheel_sinkage", "theta_f") if o in c)
    rows = [int(np.flatnonzero(group == g)[0]) for g in range(means.size)]
    speed = c.get("peripheral_speed", np.full(len(table), data_set.wheel.peripheral_speed))
    sweep = fit.model.solve_batch(means, c["load"][rows], speed[rows], threads=1)
    scale = {"td": 1.0, "qd": 1.0, "s": 1e3, "wheel_sinkage": 1e3, "theta_f": 1.0}
    unit = {"td": "N", "qd": "N m", "s": "mm", "wheel_sinkage": "mm", "theta_f": "rad"}
    lines = [f"Muro's model (defaults) calibrated on every slip ({', '.join(data_set.fit)}: "
             + ", ".join(f"{n} = {v:.4g}" for n, v in fit.constants.items()) + f"; cost {fit.cost:.4g}"
             + ("; pins the branch end" if fit.pinned else "") + "):", "",
             "| slip | " + " | ".join(f"{o} measured [{unit[o]}] | {o} model" for o in outputs) + " |",
             "|---" * (2 * len(outputs) + 1) + "|"]
    for g, s in enumerate(means):
        cells = []
        for o in outputs:
            measured = float(c[o][group == g].mean()) * scale[o]
            model = float(getattr(sweep, o)[g]) * scale[o] if sweep.converged[g] else math.nan
            cells += [f"{measured:.3g}", f"{model:.3g}" if math.isfinite(model) else sweep.status_text[g]]
        lines.append(f"| {s:.3g} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def _held_rows(table, data_set):
    slip = table.columns["slip"]
    return np.flatnonzero(np.any([np.abs(slip - s) < 5e-3 for s in data_set.held_out], axis=0))


def _training(table, data_set):
    from .wheel import subset

    return subset(table, np.setdiff1d(np.arange(len(table)), _held_rows(table, data_set)))


def _summary(errors, calibration):
    out = {o: float(np.nansum(e**2)) for o, e in errors.items()}
    out["total"] = float(sum(out.values()))
    out["failures"] = int(sum(np.count_nonzero(~np.isfinite(e)) for e in errors.values()))
    out["notes"] = []
    if calibration is not None:
        ends = calibration.branch_ends
        out["notes"] = ([f"the fit pins the end of the branch ({ends[0].status} at slip {ends[0].end_slip:.6g}) at "
                         f"{len(ends)} data point(s): no intervals"] if ends else
                        [f"{n}: {f}" for n, f in calibration.flags.items()])
        out["fitted"] = {n: float(v) for n, v in calibration.constants.items()}
    return out


def run(directory, fast=False, threads=None):
    """Evaluate every data set of `directory` and return the Markdown tables of docs/validation-real.md.

    Parameters
    ----------
    directory : str
        Where the data sets are (docs/validation-real).
    fast : bool, default False
        The defaults reading only and no cross-validation (for the tests).

    Returns
    -------
    str
    """
    readings = {"defaults": READINGS["defaults"]} if fast else READINGS
    lines = []
    for data_set in data_sets(directory):
        result = evaluate(data_set, readings, cross=not fast, threads=threads)
        outputs = result["outputs"]
        held = ", ".join(f"{s:g}" for s in data_set.held_out)
        lines += [f"### {data_set.name}: calibrated on the other slips, held out {held}", "",
                  f"Fitted: {', '.join(data_set.fit)} (Muro), {', '.join(data_set.wong_reece_fit)} (Wong-Reece). "
                  f"Held-out sum of squared errors in sigma units:", "",
                  f"| model | {' | '.join(outputs)} | total | failures |", "|---" * (len(outputs) + 3) + "|"]
        for model, s in result["split"].items():
            cells = [f"{s[o]:.4g}" if o in s else "-" for o in outputs]
            lines.append(f"| {model} | {' | '.join(cells)} | {s.get('total', math.nan):.4g} | {s['failures']} |")
        for model, s in result["split"].items():
            if s.get("fitted"):
                lines.append(f"\n{model}: " + ", ".join(f"{n} = {v:.4g}" for n, v in s["fitted"].items())
                             + ("; " + "; ".join(s["notes"]) if s["notes"] else ""))
        if not fast:
            lines += ["", curves(data_set, readings, threads)]
        if result["cross"] is not None:
            lines += ["", f"Leave-one-slip-out ({len(result['cross'].folds)} folds):", "", result["cross"].table()]
            for name, score in rank_models(result["cross"]):
                lines += [f"- {name}: {note}" for note in score.notes]
        lines.append("")
    return "\n".join(lines)


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    directory = argv[0] if argv else os.path.join("docs", "validation-real")
    text = run(directory)
    with open(os.path.join(directory, "table.md"), "w", encoding="utf-8") as stream:
        stream.write("<!-- generated by python -m terrawheel.identify.validation_real -->\n\n" + text)
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
