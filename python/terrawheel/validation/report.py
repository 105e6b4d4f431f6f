# SPDX-License-Identifier: MIT
"""The validation report: `run` solves the baseline, the one-at-a-time readings and the ranked grid, and writes the
tables (Markdown, CSV) and the figures into a directory."""

import csv
import math
import os
from dataclasses import dataclass, field
from typing import Dict, List, Optional

from .._core import ModelOptions, PaperSpeed
from ..units import cm
from .cases import EQ5_RANGE, EQ5_TRIM, RAPID_FACTOR, RAPID_REFERENCE, Case, solve_case
from .paper import GROUP_LABELS, GROUPS, QUANTITIES, QUANTITY, arithmetic_markdown
from .ranking import CHECK_NUMERICS, RANKING_NUMERICS, Ranking, rank_grid, ranking_markdown, write_ranking_csv
from .readings import STAGE2_TOP, alternative_readings, reading_name, short_name
from .score import AGREE_RELATIVE, AGREE_SLIP

#: A reported number moves noticeably beyond this fraction of its baseline value ...
NOTICEABLE_RELATIVE = 0.05
#: ... or, for a slip, beyond this many percentage points (the sweep's step).
NOTICEABLE_SLIP = 1.0


@dataclass
class ValidationReport:
    """What `run` computed and wrote.

    Attributes
    ----------
    baseline : Case
        The paper's case under the options and speed given to `run`.
    readings : list of Case
        One per one-at-a-time alternative reading (empty without readings).
    changes : dict
        reading name -> {quantity key: change against the baseline}; relative (a fraction) for a number, in
        percentage points for a slip, ``math.inf`` where the number exists under only one of the two.
    noticeable : dict
        reading name -> list of quantity keys that move noticeably.
    ranking : Ranking or None
        The ranked grid (None without the grid).
    alternative : Case or None
        The best-scoring reading other than the baseline, overlaid on Figs. 10, 14 and 15.
    other_speed : Case or None
        The baseline's options at the other of the paper's two speeds (the other resolution of its numbers,
        docs/validation.md), overlaid on Figs. 10, 14, 15 and 17 and tabulated in table.md.
    files : list of str
        Every file written.
    figures : list of str
        The PNG files among them (empty when matplotlib is not installed).
    """

    baseline: Case
    readings: List[Case]
    changes: Dict[str, Dict[str, float]]
    noticeable: Dict[str, List[str]]
    ranking: Optional[Ranking] = None
    alternative: Optional[Case] = None
    other_speed: Optional[Case] = None
    files: List[str] = field(default_factory=list)
    figures: List[str] = field(default_factory=list)

    @property
    def rows(self):
        """list of Row: the table of the baseline."""
        return self.baseline.rows

    def reading(self, name):
        """The Case of a one-at-a-time reading by name."""
        return next(c for c in self.readings if c.name == name)

    def table_markdown(self):
        """str: the baseline's table (paper vs model) as Markdown."""
        return table_markdown(self.baseline)


# --- formatting


def _format(key, value):
    """A value of quantity `key` in the paper's unit, with a sensible number of digits."""
    if value is None:
        return "—"
    unit = QUANTITY[key].unit
    if key == "eq5_b":
        return f"{value:.2e}"
    if unit in ("%", "kPa"):
        return f"{value:.1f}"
    if unit == "cm":
        return f"{value:.2f}"
    return f"{value:.3f}"


def _format_deviation(d):
    return "—" if d is None else ("∞" if math.isinf(d) else f"{d:.2f}")


def _format_difference(row):
    d = row.difference
    if d is None:
        return "—"
    if row.quantity.slip:
        return f"{d:+.1f} pp"
    return ("+" if d >= 0 else "") + _format(row.quantity.key, d)


def table_markdown(case):
    """The table of one case as Markdown: quantity, group, paper, model, difference, deviation, note."""
    lines = [
        "| quantity | unit | group | paper | model | model − paper | relative | deviation | reproduced | note |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for row in case.rows:
        q = row.quantity
        agrees = {True: "yes", False: "no", None: "—"}[row.agrees]
        group = GROUP_LABELS[q.group] if q.scored else f"not scored ({q.same_as})"
        relative = "—" if row.relative is None else f"{100.0 * row.relative:+.0f} %"
        lines.append(
            f"| {q.label} | {q.unit} | {group} | {q.paper_text} | {_format(q.key, row.model)} "
            f"| {_format_difference(row)} | {relative} | {_format_deviation(row.deviation)} | {agrees} "
            f"| {row.note} |")
    return "\n".join(lines) + "\n"


def score_markdown(cases):
    """The group scores of some cases as Markdown: reproduced/count and median deviation per group."""
    head = ["reading"] + [GROUP_LABELS[g] for g in GROUPS] + ["score", "reproduced"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for case in cases:
        s = case.score()
        cells = [f"`{case.name}`"] + [f"{s.groups[g].reproduced}/{s.groups[g].count}, {s.groups[g].median:.2f}"
                                      for g in GROUPS]
        lines.append("| " + " | ".join(cells + [f"{s.total:.2f}", f"{s.reproduced}/{s.count}"]) + " |")
    return "\n".join(lines) + "\n"


def _change(q, base, other, base_a=None):
    """Change of a quantity between the baseline and a reading (see `ValidationReport.changes`).

    The slope b of eq. 5 is compared through its fitted line: the change of b times the 50 % of slip of the fit,
    relative to the baseline's intercept a.
    """
    if base is None and other is None:
        return 0.0
    if base is None or other is None:
        return math.inf
    if q.slip:
        return other - base
    if q.key == "eq5_b" and base_a:
        return (other - base) * 100.0 * EQ5_RANGE[1] / abs(base_a)
    if base == 0.0:
        return 0.0 if other == 0.0 else math.inf
    return (other - base) / abs(base)


def _is_noticeable(q, change):
    return abs(change) > (NOTICEABLE_SLIP if q.slip else NOTICEABLE_RELATIVE)


def matrix_markdown(report):
    """Reported numbers (rows) x one-at-a-time readings (columns) as Markdown; a noticeable change in bold, and the
    score of each reading in the last rows."""
    shown = report.readings
    head = ["quantity", "unit", "paper", short_name(report.baseline.name)]
    head += [f"({k + 1}) {short_name(c.name)}" for k, c in enumerate(shown)]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for q in QUANTITIES:
        cells = [q.label, q.unit, q.paper_text, _format(q.key, report.baseline.value(q.key))]
        for case in shown:
            text = _format(q.key, case.value(q.key))
            cells.append(f"**{text}**" if q.key in report.noticeable.get(case.name, ()) else text)
        lines.append("| " + " | ".join(cells) + " |")
    scores = [c.score() for c in [report.baseline] + shown]
    lines.append("| " + " | ".join(["score", "", ""] + [f"{s.total:.2f}" for s in scores]) + " |")
    lines.append("| " + " | ".join(["reproduced", "", ""] + [f"{s.reproduced}/{s.count}" for s in scores]) + " |")
    lines.append("")
    for k, case in enumerate(shown):
        count = len(report.noticeable.get(case.name, ()))
        lines.append(f"({k + 1}) `{case.name}` (Rω = {case.peripheral_speed / cm:.4g} cm/s): {count} "
                     f"number{'s' if count != 1 else ''} move{'' if count != 1 else 's'} noticeably.  ")
    return "\n".join(lines) + "\n"


# --- files


def _num(x):
    return "" if x is None else repr(float(x))


def _write_table_csv(path, cases):
    """Long CSV: one line per (reading, quantity)."""
    with open(path, "w", encoding="utf-8", newline="") as stream:
        writer = csv.writer(stream)
        writer.writerow(["reading", "peripheral_speed_cm_s", "quantity", "label", "unit", "group", "scored",
                         "paper", "model", "difference", "relative", "deviation", "note"])
        for case in cases:
            for row in case.rows:
                q = row.quantity
                writer.writerow([case.name, f"{case.peripheral_speed / cm:.6g}", q.key, q.label, q.unit, q.group,
                                 int(q.scored), _num(q.paper), _num(row.model), _num(row.difference),
                                 _num(row.relative), _num(row.deviation), row.note])
    return path


def _write_matrix_csv(path, report):
    """Wide CSV: one line per reading, one column per quantity."""
    with open(path, "w", encoding="utf-8", newline="") as stream:
        writer = csv.writer(stream)
        keys = [q.key for q in QUANTITIES]
        writer.writerow(["reading", "peripheral_speed_cm_s", "score", "noticeable"] + keys)
        writer.writerow(["paper", "", "", ""] + [_num(q.paper) for q in QUANTITIES])
        for case in [report.baseline] + report.readings:
            flagged = report.noticeable.get(case.name, [])
            writer.writerow([case.name, f"{case.peripheral_speed / cm:.6g}", f"{case.score().total:.4g}",
                             " ".join(flagged)] + [_num(case.value(k)) for k in keys])
    return path


def definitions_markdown():
    """The definitions behind the tables, in one paragraph."""
    return (
        f"Slips and Ed in %, angles in rad. Deviation: in units of the tolerance, |ln(model/paper)|/ln(1 + "
        f"{100 * AGREE_RELATIVE:g} %) for a magnitude, |model − paper|/{AGREE_SLIP:g} pp for a slip, the change of "
        f"the eq. 5 line over 0-50 % against {100 * AGREE_RELATIVE:g} % of the paper's a for b; reproduced: "
        f"deviation <= 1; ∞: the model has no such value. Score: the mean over the groups of each group's median "
        f"deviation. 'Rapid rise': the first slip where the slope over a 1 % step exceeds {RAPID_FACTOR:g} x the "
        f"mean slope over {100 * RAPID_REFERENCE[0]:.0f}-{100 * RAPID_REFERENCE[1]:.0f} %. eq. 5: least squares of "
        f"θN/θf = a + b i_d (i_d in %) over the converged slips {100 * EQ5_RANGE[0]:.0f}-{100 * EQ5_RANGE[1]:.0f} % "
        f"(and without the last {EQ5_TRIM:g} pp before the end of the branch). End of branch: the largest slip with "
        f"an equilibrium, as the solver locates it (to about 1e-10). A change is noticeable above "
        f"{100 * NOTICEABLE_RELATIVE:g} % of the baseline value (a slip: above {NOTICEABLE_SLIP:g} percentage "
        f"point), or where a number exists under only one reading.\n"
    )


def _ranking_header(ranking):
    return (
        f"{len(ranking.entries)} readings ({sum(e.stage == 1 for e in ranking.entries)} in stage 1; in stage 2 the "
        f"other readings of A6 and A8 on the best {STAGE2_TOP} of stage 1 and N = 1000 on the best {STAGE2_TOP} "
        f"with the literal sum of eq. 29), solved with "
        f"{RANKING_NUMERICS.quadrature_nodes} nodes per piece and tolerance {RANKING_NUMERICS.tolerance:g} in "
        f"{ranking.seconds:.0f} s on {ranking.threads} threads. Stage 2 changes a stage-1 score by at most "
        f"{ranking.stage2_largest_change:.3f}. The top {len(ranking.check)} re-solved with "
        f"{CHECK_NUMERICS.quadrature_nodes} nodes and tolerance {CHECK_NUMERICS.tolerance:g}: largest change of a "
        f"score {max(abs(b - a) for _, a, b in ranking.check):.1e}.\n\n"
        f"Each group: reproduced/count, median deviation (tolerance units).\n\n"
    )


def run(output_dir, options=None, peripheral_speed=PaperSpeed.PRINTED, readings=True, grid=True, figures=None,
        threads=None, progress=None):
    """Validate the model against the numbers of the paper's section "Experimental verification".

    Parameters
    ----------
    output_dir : str or os.PathLike
        Directory for the figures and tables (created if missing).
    options : ModelOptions, optional
        The baseline reading (default: ``ModelOptions()``).
    peripheral_speed : PaperSpeed, str or float, default PaperSpeed.PRINTED
        ``PaperSpeed.PRINTED`` (7.07 cm/s), ``PaperSpeed.ENERGY_CONSISTENT`` (27.02 cm/s), 'printed',
        'energy-consistent', or R omega in m/s.
    readings : bool, default True
        Also solve every one-at-a-time alternative reading and write the matrix.
    grid : bool, default True
        Also solve, score and rank the grid of readings (a few minutes) and write the ranking.
    figures : bool, optional
        Draw the figures; by default only if matplotlib is installed. True requires it.
    threads : int, optional
        Worker threads of the grid (default: all cores).
    progress : callable, optional
        Called as ``progress(done, total)`` while the grid's first stage is solved.

    Returns
    -------
    ValidationReport
    """
    from .cases import peripheral_speed_of

    options = ModelOptions() if options is None else options
    speed = peripheral_speed_of(peripheral_speed)
    output_dir = os.fspath(output_dir)
    os.makedirs(output_dir, exist_ok=True)
    baseline = solve_case(reading_name(options, speed), options, speed)
    single = [solve_case(n, o, v) for n, o, v in (alternative_readings(options, speed) if readings else [])]
    changes, noticeable = {}, {}
    for case in single:
        changes[case.name] = {q.key: _change(q, baseline.value(q.key), case.value(q.key), baseline.value("eq5_a"))
                              for q in QUANTITIES}
        noticeable[case.name] = [k for k, c in changes[case.name].items() if _is_noticeable(QUANTITY[k], c)]
    ranking = rank_grid(threads, progress) if grid else None
    alternative = None
    if ranking is not None:
        best = next((e for e in ranking.entries if e.name != baseline.name), None)
        alternative = best and solve_case(best.name, best.options, best.peripheral_speed)
    elif single:
        alternative = min(single, key=lambda c: c.score().sort_key())
    printed = peripheral_speed_of(PaperSpeed.PRINTED)
    other = peripheral_speed_of(PaperSpeed.ENERGY_CONSISTENT) if speed == printed else printed
    other_speed = solve_case(reading_name(options, other), options, other)
    report = ValidationReport(baseline, single, changes, noticeable, ranking, alternative, other_speed)

    if figures is None:
        try:
            import matplotlib  # noqa: F401

            figures = True
        except ImportError:
            figures = False
    if figures:
        from .figures import write_figures

        report.figures = write_figures(baseline, output_dir, alternative, other_speed)
    files = list(report.figures)
    header = (f"# Validation against Muro (1993): {baseline.name}, Rω = {speed / cm:.4g} cm/s\n\n"
              + definitions_markdown() + "\n")
    path = os.path.join(output_dir, "table.md")
    with open(path, "w", encoding="utf-8") as stream:
        stream.write(header + table_markdown(baseline) + "\n## Score\n\n" + score_markdown([baseline]))
        stream.write(f"\n## The same options at Rω = {other / cm:.4g} cm/s (the other resolution)\n\n"
                     + table_markdown(other_speed) + "\n" + score_markdown([other_speed]))
        stream.write("\n## What the paper's numbers imply about each other\n\n" + arithmetic_markdown())
    files.append(path)
    files.append(_write_table_csv(os.path.join(output_dir, "table.csv"), [baseline]))
    if readings:
        path = os.path.join(output_dir, "readings.md")
        with open(path, "w", encoding="utf-8") as stream:
            stream.write(header + "## Readings x reported numbers (one at a time)\n\n" + matrix_markdown(report))
            for case in single:
                stream.write(f"\n## {case.name} (Rω = {case.peripheral_speed / cm:.4g} cm/s)\n\n")
                stream.write(table_markdown(case))
        files.append(path)
        files.append(_write_matrix_csv(os.path.join(output_dir, "readings.csv"), report))
        files.append(_write_table_csv(os.path.join(output_dir, "readings_long.csv"), [baseline] + single))
    if ranking is not None:
        path = os.path.join(output_dir, "ranking.md")
        with open(path, "w", encoding="utf-8") as stream:
            stream.write(f"# Ranking of the readings against Muro (1993)\n\n{definitions_markdown()}\n"
                         + _ranking_header(ranking) + ranking_markdown(ranking, top=50))
            if alternative is not None:
                stream.write(f"\n## The best reading other than the baseline: {alternative.name}\n\n"
                             + table_markdown(alternative))
        files.append(path)
        files.append(write_ranking_csv(os.path.join(output_dir, "ranking.csv"), ranking))
    report.files = files
    return report


__all__ = ["NOTICEABLE_RELATIVE", "NOTICEABLE_SLIP", "ValidationReport", "definitions_markdown", "matrix_markdown",
           "run", "score_markdown", "table_markdown"]
