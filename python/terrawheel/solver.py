# SPDX-License-Identifier: MIT
"""The Solver, whose sweeps and batches return a `SweepResult`."""

from . import _core
from .sweep import SweepResult


class Solver(_core.Solver):
    __doc__ = _core.Solver.__doc__

    def sweep(self, slips, threads=None, progress=None):
        """Solve every slip at the wheel's load, on several threads with the serial result.

        Parameters
        ----------
        slips : array_like
            1-D array of finite slip ratios; a point outside [0, 1) is marked ``Status.INVALID_INPUT``.
        threads : int, optional
            Worker threads (1 = serial); all hardware threads if omitted.
        progress : callable, optional
            Called as ``progress(done, total)`` after each chunk of points.

        Returns
        -------
        SweepResult
            With the optimum slip (argmax E4) and the largest Td.

        Raises
        ------
        TypeError, ValueError
            If `slips` is not a 1-D array of finite numbers.
        """
        return SweepResult(super().sweep(slips, threads, progress))

    def solve_batch(self, slips, loads, threads=None, progress=None):
        """Solve independent (slip, load) pairs, e.g. all wheels of a fleet.

        Parameters
        ----------
        slips, loads : array_like
            1-D arrays of equal length of finite slip ratios and axle loads [N]; a slip outside [0, 1) or a
            load <= 0 is marked ``Status.INVALID_INPUT``.
        threads : int, optional
            Worker threads (1 = serial); all hardware threads if omitted.
        progress : callable, optional
            Called as ``progress(done, total)`` after each chunk of points.

        Returns
        -------
        SweepResult
            With ``optimum`` and ``td_max`` None.

        Raises
        ------
        TypeError, ValueError
            If an input is not a 1-D array of finite numbers or the lengths differ.
        """
        return SweepResult(super().solve_batch(slips, loads, threads, progress))


__all__ = ["Solver"]
