# SPDX-License-Identifier: MIT
"""Large batches of cases (parameter studies, Monte Carlo ensembles) on local threads or, unchanged, on a
dask.distributed cluster (the ``cluster`` extra: ``pip install terrawheel[cluster]``).

The table of cases (`terrawheel.cases`) is cut into partitions of whole blocks of `SWEEP_BLOCK` rows; each
partition goes to a worker as one task, solved there by the GIL-free batch over cases on `threads` threads.
Since every block starts from new solvers, the gathered results are those of one local call, bit for bit.

    from dask.distributed import Client
    client = Client("tcp://scheduler:8786")     # or Client(LocalCluster(n_workers=2))
    result = cluster.solve_cases(wheel, terrain, cases, client=client)
    bands = uncertainty.monte_carlo(solver, cov, slips, draws=10**5, solve=cluster.Runner(client))
"""

import math

import numpy as np

from . import _core
from ._core import Sensitivities
from .cases import SWEEP_BLOCK, columns_of
from .cases import solve_cases as _solve_local
from .sweep import SweepResult, describe_inputs


def partitions(rows, size):
    """The (begin, end) row ranges of partitions of `size` rows (the last may be shorter).

    Parameters
    ----------
    rows : int
    size : int
        A positive multiple of `SWEEP_BLOCK`: any other cut would change the blocks, and so the results.

    Returns
    -------
    list of tuple of (int, int)
    """
    if not (isinstance(size, (int, np.integer)) and size > 0 and size % SWEEP_BLOCK == 0):
        raise ValueError(f"partition size = {size!r} is invalid: must be a positive multiple of {SWEEP_BLOCK} "
                         f"(SWEEP_BLOCK)")
    return [(begin, min(rows, begin + size)) for begin in range(0, rows, size)]


def _solve_partition(problem, columns, threads, sensitivities):
    """One task: the arrays of `_core.solve_cases` for one partition (runs on a worker)."""
    return _core.solve_cases(*problem, columns, threads, sensitivities)


def _concatenate(parts):
    """The arrays of consecutive partitions joined."""
    return {key: np.concatenate([part[key] for part in parts]) for key in parts[0]}


def solve_cases(wheel, terrain, cases, options=None, numerics=None, client=None, partition=None, threads=None,
                sensitivities=Sensitivities.NONE):
    """Solve a table of cases locally or on a dask.distributed cluster, with the same result.

    Parameters
    ----------
    wheel, terrain, cases, options, numerics, sensitivities
        As for `terrawheel.cases.solve_cases`.
    client : dask.distributed.Client, optional
        The cluster; without it the cases are solved here on `threads` threads.
    partition : int, optional
        Rows per task, a multiple of `SWEEP_BLOCK`; by default about four tasks per worker thread.
    threads : int, optional
        Threads per task on a worker (default 1: the worker's own threads run tasks side by side); locally, the
        threads of the batch (all hardware threads if omitted).

    Returns
    -------
    SweepResult
        One point per case, in the order of the rows.
    """
    options = _core.ModelOptions() if options is None else options
    numerics = _core.NumericalOptions() if numerics is None else numerics
    if client is None:
        return _solve_local(wheel, terrain, cases, options, numerics, threads=threads, sensitivities=sensitivities)
    for record in (wheel, terrain, options, numerics):
        record.validate()
    columns = columns_of(cases)
    rows = {values.shape for values in columns.values()}
    if len(rows) != 1 or len(next(iter(rows))) != 1:
        raise ValueError(f"cases: the columns must be 1-D arrays of one length, got shapes {sorted(rows)}")
    n = next(iter(rows))[0]
    if partition is None:
        slots = max(1, sum(client.nthreads().values()))
        partition = SWEEP_BLOCK * max(1, math.ceil(n / (4 * slots * SWEEP_BLOCK)))
    ranges = partitions(n, partition)
    if not ranges:
        return _solve_local(wheel, terrain, columns, options, numerics, threads=1, sensitivities=sensitivities)
    problem = (wheel, terrain, options, numerics)
    futures = [client.submit(_solve_partition, problem, {k: v[b:e] for k, v in columns.items()}, threads or 1,
                             sensitivities, pure=False) for b, e in ranges]
    return SweepResult(_concatenate(client.gather(futures)), describe_inputs(*problem))


class Runner:
    """A ``solve(wheel, terrain, cases, options, numerics)`` on a cluster, for `terrawheel.uncertainty`.

    Parameters
    ----------
    client : dask.distributed.Client
    partition : int, optional
        Rows per task (see `solve_cases`).
    threads : int, optional
        Threads per task.
    """

    def __init__(self, client, partition=None, threads=None):
        self.client, self.partition, self.threads = client, partition, threads

    def __call__(self, wheel, terrain, cases, options=None, numerics=None, sensitivities=Sensitivities.NONE):
        return solve_cases(wheel, terrain, cases, options, numerics, client=self.client, partition=self.partition,
                           threads=self.threads, sensitivities=sensitivities)


__all__ = ["Runner", "partitions", "solve_cases"]
