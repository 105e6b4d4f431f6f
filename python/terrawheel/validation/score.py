# SPDX-License-Identifier: MIT
"""The score of a reading against the paper (docs/validation.md, "The score").

Each scored number's *deviation* is measured in units of its tolerance: |ln(model/paper)| / ln(1 + 5 %) for a
magnitude, |model - paper| / 2 percentage points for a slip, and for the slope b of eq. 5 the change of its line
over 0-50 % against 5 % of the paper's intercept a. A number is *reproduced* when its deviation is <= 1; a number
the model lacks (or a magnitude of the other sign) has deviation infinity. A group's score is the count reproduced
and the median deviation; a reading's score is the mean of the five group medians (lower is better).
"""

import math
from dataclasses import dataclass
from typing import Dict, Optional

import numpy as np

from .paper import GROUPS, QUANTITIES, QUANTITY

#: A magnitude agrees with the paper's within this fraction (symmetric in log: |ln ratio| <= ln(1 + 5 %)) ...
AGREE_RELATIVE = 0.05
#: ... and a slip within this many percentage points (the paper gives slips to the whole percent, some "about").
AGREE_SLIP = 2.0
#: The slip span (percentage points) over which the slope b of eq. 5 is compared through its line (the fit's 0-50 %).
EQ5_SPAN = 50.0


def deviation(key, model):
    """The deviation of a model value from the paper's, in units of the tolerance.

    Parameters
    ----------
    key : str
        A key of `QUANTITY` with a legible paper value.
    model : float or None
        The model's value in the paper's unit (None: the model has no such value).

    Returns
    -------
    float
        >= 0; <= 1 means reproduced; ``math.inf`` for a missing value or a magnitude of the other sign.
    """
    q = QUANTITY[key]
    if q.paper is None:
        raise ValueError(f"{key}: the paper gives no legible value to compare with")
    if model is None or not math.isfinite(model):
        return math.inf
    if q.slip:
        return abs(model - q.paper) / AGREE_SLIP
    if key == "eq5_b":
        return abs(model - q.paper) * EQ5_SPAN / (AGREE_RELATIVE * abs(QUANTITY["eq5_a"].paper))
    if model * q.paper <= 0.0:
        return math.inf
    return abs(math.log(model / q.paper)) / math.log1p(AGREE_RELATIVE)


@dataclass(frozen=True)
class GroupScore:
    """One group's score.

    Attributes
    ----------
    reproduced : int
        Scored numbers with deviation <= 1.
    count : int
        Scored numbers of the group.
    median : float
        Median deviation (tolerance units; inf when at least half the numbers are missing).
    """

    reproduced: int
    count: int
    median: float


@dataclass(frozen=True)
class Score:
    """A reading's score: its groups and their mean.

    Attributes
    ----------
    groups : dict
        group -> GroupScore, for every entry of `GROUPS`.
    deviations : dict
        quantity key -> deviation, for every scored number.
    """

    groups: Dict[str, GroupScore]
    deviations: Dict[str, float]

    @property
    def total(self):
        """float: the mean of the group medians (lower is better; inf if a group median is inf)."""
        return float(np.mean([g.median for g in self.groups.values()]))

    @property
    def reproduced(self):
        """int: scored numbers reproduced, over all groups."""
        return sum(g.reproduced for g in self.groups.values())

    @property
    def count(self):
        """int: scored numbers, over all groups."""
        return sum(g.count for g in self.groups.values())

    def sort_key(self):
        """Ranking order: the total, then more numbers reproduced."""
        return (self.total, -self.reproduced)


def scored_keys():
    """The keys of the scored numbers, in the order of `QUANTITIES`."""
    return [q.key for q in QUANTITIES if q.scored and q.paper is not None]


def score(values: Dict[str, Optional[float]]):
    """Score a reading from its model values.

    Parameters
    ----------
    values : dict
        quantity key -> model value in the paper's unit (None where missing), for at least every scored key.

    Returns
    -------
    Score
    """
    deviations = {key: deviation(key, values[key]) for key in scored_keys()}
    groups = {}
    for group in GROUPS:
        d = [deviations[k] for k in deviations if QUANTITY[k].group == group]
        groups[group] = GroupScore(int(sum(x <= 1.0 for x in d)), len(d), float(np.median(d)))
    return Score(groups, deviations)


__all__ = ["AGREE_RELATIVE", "AGREE_SLIP", "EQ5_SPAN", "GroupScore", "Score", "deviation", "score", "scored_keys"]
