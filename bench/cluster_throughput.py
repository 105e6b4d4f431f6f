# SPDX-License-Identifier: MIT
"""Throughput of a batch of cases: local threads against a dask.distributed LocalCluster (docs/identification.md,
"Large studies on a cluster").

A Monte Carlo ensemble of the paper's case: `--draws` terrains (tan_phi, kphi1, n1 and c0 drawn with a 5 % spread)
at 10 slips each, solved with 1 and 2 local threads and on a LocalCluster of 2 worker processes of 1 thread; the
cluster's results are checked to be those of the local run.

Usage: python bench/cluster_throughput.py [--draws N]   (needs terrawheel[cluster])
"""

import argparse
import time

import numpy as np

import terrawheel as tw
from terrawheel import cluster, uncertainty


def main(draws):
    from dask.distributed import Client, LocalCluster

    wheel, terrain = tw.presets.muro1993()
    slips = np.linspace(0.02, 0.4, 10)
    cov = uncertainty.relative_covariance(terrain, 0.05, ["tan_phi", "kphi1", "n1", "c0"])
    values = uncertainty.draw_terrains(terrain, cov, draws, seed=1)
    cases = {"slip": np.tile(slips, draws), **{k: np.repeat(v, slips.size) for k, v in values.items()}}
    n = cases["slip"].size
    local = None
    for threads in (1, 2):
        start = time.perf_counter()
        local = cluster.solve_cases(wheel, terrain, cases, threads=threads)
        print(f"local, {threads} thread(s): {n / (time.perf_counter() - start):.0f} solves/s")
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0") as lc, \
            Client(lc) as client:
        cluster.solve_cases(wheel, terrain, {k: v[:320] for k, v in cases.items()}, client=client)  # warm up
        start = time.perf_counter()
        remote = cluster.solve_cases(wheel, terrain, cases, client=client)
        elapsed = time.perf_counter() - start
    same = all(np.array_equal(a, remote.to_dict()[k], equal_nan=True) for k, a in local.to_dict().items())
    print(f"LocalCluster, 2 workers x 1 thread: {n / elapsed:.0f} solves/s; identical to local: {same}")


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--draws", type=int, default=2000, metavar="N", help="terrains drawn (default 2000)")
    main(parser.parse_args().draws)
