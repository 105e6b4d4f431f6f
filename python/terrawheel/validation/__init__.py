# SPDX-License-Identifier: MIT
"""Validation against the paper: the reported numbers of T. Muro (1993), section "Experimental verification".

- `paper`: the paper's numbers, the axis ranges of its figures, and what the numbers imply about each other;
- `cases`: the paper's case solved under one reading (`solve_case`) and every reported number extracted;
- `score`: the deviation of each number from the paper's in tolerance units, and the score of a reading;
- `readings`: the one-at-a-time alternative readings and the grid of the ranking;
- `ranking`: the grid solved, scored and ranked;
- `figures`: Figs. 10-17 (matplotlib, the ``plot`` extra);
- `report`: `run`, which writes all of it into a directory (``terrawheel validate``).

docs/validation.md describes the method and the results.
"""

from .cases import SLIPS, Case, Row, solve_case
from .paper import GROUPS, QUANTITIES, QUANTITY, Quantity, arithmetic_markdown, paper_arithmetic
from .ranking import Ranking, rank_grid
from .readings import alternative_readings, grid_stage1, grid_stage2, reading_name, short_name
from .report import ValidationReport, run
from .score import AGREE_RELATIVE, AGREE_SLIP, Score, deviation, score

__all__ = [
    "AGREE_RELATIVE",
    "AGREE_SLIP",
    "Case",
    "GROUPS",
    "QUANTITIES",
    "QUANTITY",
    "Quantity",
    "Ranking",
    "Row",
    "SLIPS",
    "Score",
    "ValidationReport",
    "alternative_readings",
    "arithmetic_markdown",
    "deviation",
    "grid_stage1",
    "grid_stage2",
    "paper_arithmetic",
    "rank_grid",
    "reading_name",
    "run",
    "score",
    "short_name",
    "solve_case",
]
