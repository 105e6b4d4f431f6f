# SPDX-License-Identifier: MIT
"""The ranking: every reading of the grid (`readings.grid_stage1`, then `readings.grid_stage2` on the best),
solved, scored (`score`) and sorted, with a check that the solver's tolerances do not move the top of it."""

import os
import time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from typing import List

from .._core import NumericalOptions, SlipSinkage
from .cases import solve_case
from .paper import GROUPS, QUANTITIES
from .readings import STAGE2_TOP, grid_stage1, grid_stage2
from .score import Score

#: The solver's settings of the ranking (fixed before it): the defaults of ``NumericalOptions``.
RANKING_NUMERICS = NumericalOptions()
#: The tighter settings the top of the ranking is re-solved with to show that the ranking does not depend on them.
CHECK_NUMERICS = NumericalOptions(quadrature_nodes=40, tolerance=1e-13)
#: How many of the top readings the check re-solves.
CHECK_TOP = 5


@dataclass
class Entry:
    """One reading of the grid.

    Attributes
    ----------
    name : str
    options : ModelOptions
    peripheral_speed : float
        R omega [m/s].
    values : dict
        quantity key -> model value (paper units) or None.
    score : Score
    stage : int
        1 or 2 (`readings.grid_stage2`).
    """

    name: str
    options: object
    peripheral_speed: float
    values: dict
    score: Score
    stage: int


@dataclass
class Ranking:
    """The grid, ranked.

    Attributes
    ----------
    entries : list of Entry
        Best first (`Score.sort_key`).
    seconds : float
        Wall time of the grid.
    threads : int
        Worker threads.
    check : list of (str, float, float)
        Name, total score with `RANKING_NUMERICS` and with `CHECK_NUMERICS`, for the top `CHECK_TOP`.
    stage2_largest_change : float
        The largest change of a total score between a stage-1 reading and its A6 x A8 variants.
    """

    entries: List[Entry]
    seconds: float
    threads: int
    check: list
    stage2_largest_change: float

    def entry(self, name):
        """The Entry of a reading by name."""
        return next(e for e in self.entries if e.name == name)

    def rank(self, name):
        """The 1-based rank of a reading."""
        return next(k + 1 for k, e in enumerate(self.entries) if e.name == name)


def _solve(item, stage, numerics=RANKING_NUMERICS):
    name, options, speed = item
    case = solve_case(name, options, speed, numerics)
    values = {r.quantity.key: r.model for r in case.rows}
    return Entry(name, options, speed, values, case.score(), stage)


def _sorted(entries):
    return sorted(entries, key=lambda e: e.score.sort_key())


def rank_grid(threads=None, progress=None):
    """Solve, score and rank the grid of readings.

    Parameters
    ----------
    threads : int, optional
        Worker threads (default: all cores); the sweeps release the GIL.
    progress : callable, optional
        Called as ``progress(done, total)`` after each reading of stage 1.

    Returns
    -------
    Ranking
    """
    threads = threads or os.cpu_count() or 1
    start = time.perf_counter()
    stage1 = grid_stage1()
    with ThreadPoolExecutor(threads) as pool:
        entries = []
        for k, entry in enumerate(pool.map(lambda item: _solve(item, 1), stage1)):
            entries.append(entry)
            if progress is not None:
                progress(k + 1, len(stage1))
        entries = _sorted(entries)

        def item(e):
            return e.name, e.options, e.peripheral_speed

        literal = [e for e in entries if e.options.slip_sinkage == SlipSinkage.LITERAL_SUM]
        stage2 = grid_stage2([item(e) for e in entries[:STAGE2_TOP]], [item(e) for e in literal[:STAGE2_TOP]])
        variants = list(pool.map(lambda v: _solve(v[1:], 2), stage2))
        parents = {e.name: e for e in entries}
        largest = max((abs(variant.score.total - parents[parent].score.total)
                       for (parent, *_), variant in zip(stage2, variants)
                       if variant.options.slip_sinkage_steps == parents[parent].options.slip_sinkage_steps),
                      default=0.0)
        entries = _sorted(entries + variants)
        top = entries[:CHECK_TOP]
        checked = list(pool.map(lambda e: _solve(item(e), e.stage, CHECK_NUMERICS), top))
    check = [(e.name, e.score.total, c.score.total) for e, c in zip(top, checked)]
    return Ranking(entries, time.perf_counter() - start, threads, check, largest)


def _cell(group_score):
    return f"{group_score.reproduced}/{group_score.count}, {group_score.median:.2f}"


def ranking_markdown(ranking, top=30):
    """The top of the ranking as Markdown: rank, reading, each group's (reproduced/count, median deviation), the
    total score and the count reproduced."""
    head = ["rank", "reading"] + [f"{g}" for g in GROUPS] + ["score", "reproduced"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for k, e in enumerate(ranking.entries[:top]):
        cells = [str(k + 1), f"`{e.name}`"] + [_cell(e.score.groups[g]) for g in GROUPS]
        cells += [f"{e.score.total:.2f}", f"{e.score.reproduced}/{e.score.count}"]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def write_ranking_csv(path, ranking):
    """Every reading of the grid: rank, name, stage, group scores, total, and every model value."""
    import csv

    keys = [q.key for q in QUANTITIES]
    with open(path, "w", encoding="utf-8", newline="") as stream:
        writer = csv.writer(stream)
        writer.writerow(["rank", "reading", "stage", "peripheral_speed_cm_s"]
                        + [f"{g}_{part}" for g in GROUPS for part in ("reproduced", "count", "median")]
                        + ["score", "reproduced"] + keys)
        for k, e in enumerate(ranking.entries):
            groups = [x for g in GROUPS for x in (e.score.groups[g].reproduced, e.score.groups[g].count,
                                                 f"{e.score.groups[g].median:.4g}")]
            values = ["" if e.values[key] is None else f"{e.values[key]:.6g}" for key in keys]
            writer.writerow([k + 1, e.name, e.stage, f"{100 * e.peripheral_speed:.4g}"] + groups
                            + [f"{e.score.total:.4g}", e.score.reproduced] + values)
    return path


__all__ = ["CHECK_NUMERICS", "CHECK_TOP", "Entry", "RANKING_NUMERICS", "Ranking", "rank_grid", "ranking_markdown",
           "write_ranking_csv"]
