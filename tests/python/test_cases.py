# SPDX-License-Identifier: MIT
"""Batches of cases, each with its own wheel, terrain and operating point: the branch of each case's own problem,
identical for any thread count, any split at whole blocks and on a dask.distributed cluster."""

import numpy as np
import pytest

import terrawheel as tw
from terrawheel import cases, cluster


def ensemble(paper, draws=12, seed=3):
    """Draws of tan_phi and c0 (5 %), every third a wider wheel, at four slips and two loads each."""
    wheel, terrain = paper
    rng = np.random.default_rng(seed)
    slips = np.array([0.05, 0.2, 0.4, 0.55])
    tan_phi = terrain.tan_phi * (1.0 + 0.05 * rng.standard_normal(draws))
    c0 = terrain.c0 * (1.0 + 0.05 * rng.standard_normal(draws))
    width = np.where(np.arange(draws) % 3 == 0, 1.2 * wheel.width, wheel.width)
    rows = slips.size * 2
    return {
        "slip": np.tile(np.concatenate([slips, slips]), draws),
        "load": np.tile(np.repeat([wheel.load, 1.3 * wheel.load], slips.size), draws),
        "tan_phi": np.repeat(tan_phi, rows), "c0": np.repeat(c0, rows), "width": np.repeat(width, rows),
    }


def same(a, b):
    """Every array of two SweepResults equal, NaN equal to NaN."""
    for name, values in a.to_dict().items():
        np.testing.assert_array_equal(values, b.to_dict()[name], err_msg=name)


def test_each_case_is_its_own_problem_followed_from_rest(paper):
    wheel, terrain = paper
    table = ensemble(paper)
    result = cases.solve_cases(wheel, terrain, table, threads=2)
    assert len(result) == table["slip"].size
    assert result.converged.sum() >= 0.5 * len(result)
    assert not result.converged.all()  # some cases are past the end of their branch, and say so
    for k in range(0, len(result), 5):
        t = tw.Terrain(**{**terrain.to_dict(), "tan_phi": table["tan_phi"][k], "c0": table["c0"][k]})
        w = tw.Wheel(**{**wheel.to_dict(), "width": table["width"][k]})
        r = tw.Solver(w, t).try_solve(table["slip"][k], table["load"][k])
        assert int(r.status) == int(result.status[k]), k
        if r.converged:
            assert result.td[k] == pytest.approx(r.td, rel=1e-7, abs=1e-6)
            assert result.s[k] == pytest.approx(r.s, rel=1e-7)


def test_identical_for_any_thread_count_and_split_at_whole_blocks(paper):
    wheel, terrain = paper
    table = ensemble(paper)
    serial = cases.solve_cases(wheel, terrain, table, threads=1, sensitivities=tw.Sensitivities.ALL)
    same(serial, cases.solve_cases(wheel, terrain, table, threads=3, sensitivities=tw.Sensitivities.ALL))
    np.testing.assert_array_equal(serial.sensitivity, cases.solve_cases(
        wheel, terrain, table, threads=3, sensitivities=tw.Sensitivities.ALL).sensitivity)
    cut = 2 * cases.SWEEP_BLOCK
    first = cases.solve_cases(wheel, terrain, {k: v[:cut] for k, v in table.items()}, threads=2)
    second = cases.solve_cases(wheel, terrain, {k: v[cut:] for k, v in table.items()}, threads=2)
    np.testing.assert_array_equal(np.concatenate([first.td, second.td]), serial.td)
    np.testing.assert_array_equal(np.concatenate([first.iterations, second.iterations]), serial.iterations)


def test_a_case_out_of_range_is_invalid_input_and_the_others_are_solved(paper):
    wheel, terrain = paper
    table = {"slip": [0.1, 0.1, 1.5, 0.1], "n1": [terrain.n1, 2.5, terrain.n1, terrain.n1],
             "radius": [wheel.radius, wheel.radius, wheel.radius, -1.0]}
    result = cases.solve_cases(wheel, terrain, table)
    assert [tw.Status(int(s)) for s in result.status] == [tw.Status.CONVERGED] + [tw.Status.INVALID_INPUT] * 3
    assert result.td[0] == pytest.approx(tw.Solver(wheel, terrain).solve(0.1).td, rel=1e-9)


def test_columns_are_checked(paper):
    wheel, terrain = paper
    with pytest.raises(ValueError, match="unknown column 'tanphi'"):
        cases.solve_cases(wheel, terrain, {"slip": [0.1], "tanphi": [0.5]})
    with pytest.raises(ValueError, match="'slip' is required"):
        cases.solve_cases(wheel, terrain, {"tan_phi": [0.5]})
    with pytest.raises(ValueError, match="has 2 rows"):
        cases.solve_cases(wheel, terrain, {"slip": [0.1], "tan_phi": [0.5, 0.6]})
    with pytest.raises(ValueError, match="multiple of 16"):
        cluster.partitions(100, 20)
    assert cases.CASE_COLUMNS[:5] == ("slip", "load", "peripheral_speed", "radius", "width")
    assert cases.CASE_COLUMNS[5:] == tw.sensitivity_parameters[3:]


@pytest.fixture(scope="module")
def client():
    """A dask.distributed cluster of 2 worker processes on this machine."""
    from dask.distributed import Client, LocalCluster

    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0") as local, \
            Client(local) as c:
        yield c


def test_a_cluster_gives_the_local_result_bit_for_bit(paper, client):
    wheel, terrain = paper
    table = ensemble(paper, draws=20)
    local = cluster.solve_cases(wheel, terrain, table, threads=2, sensitivities=tw.Sensitivities.ALL)
    remote = cluster.solve_cases(wheel, terrain, table, client=client, partition=cases.SWEEP_BLOCK * 2,
                                 sensitivities=tw.Sensitivities.ALL)
    same(local, remote)
    np.testing.assert_array_equal(local.sensitivity, remote.sensitivity)
    same(local, cluster.solve_cases(wheel, terrain, table, client=client))  # the default partitions


def test_monte_carlo_on_a_cluster_is_the_local_one(paper, client):
    from terrawheel import uncertainty

    solver = tw.Solver(*paper)
    cov = uncertainty.relative_covariance(solver.terrain, 0.05, ["tan_phi", "kphi1"])
    slips = [0.05, 0.2]
    local = uncertainty.monte_carlo(solver, cov, slips, draws=40, seed=5, threads=2)
    remote = uncertainty.monte_carlo(solver, cov, slips, draws=40, seed=5, solve=cluster.Runner(client))
    for out in local.outputs:
        np.testing.assert_array_equal(local.mean[out], remote.mean[out])
        np.testing.assert_array_equal(local.quantiles[out], remote.quantiles[out])


def test_grouping_is_the_documented_one_bit_for_bit(paper):
    """Consecutive rows with the same wheel and terrain share one Solver within a block of SWEEP_BLOCK cases, and
    every block starts from new Solvers: the same solves one by one give the batch's results bit for bit."""
    wheel, terrain = paper
    table = ensemble(paper, draws=6)
    table["tan_phi"][5] = np.nextafter(table["tan_phi"][5], 1.0)  # a problem of one row, by one bit
    batch = cases.solve_cases(wheel, terrain, table, threads=2).to_dict()
    keys = ("tan_phi", "c0", "width")
    solver, previous = None, None
    for k in range(table["slip"].size):
        row = tuple(table[key][k] for key in keys)
        if k % cases.SWEEP_BLOCK == 0 or row != previous:
            t = tw.Terrain(**{**terrain.to_dict(), "tan_phi": row[0], "c0": row[1]})
            solver, previous = tw.Solver(tw.Wheel(**{**wheel.to_dict(), "width": row[2]}), t), row
        r = solver.try_solve(table["slip"][k], table["load"][k])
        assert int(r.status) == int(batch["status"][k]), k
        for name in ("td", "s", "theta_f", "theta_r", "efficiency"):
            assert np.array_equal(getattr(r, name), batch[name][k], equal_nan=True), (k, name)
