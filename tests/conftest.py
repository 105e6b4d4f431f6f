# SPDX-License-Identifier: MIT
"""Shared fixtures: the paper's case (Muro 1993, Table 1) and its default sweep."""

import numpy as np
import pytest

import terrawheel as tw

#: The default slip grid of the command line: 0 to 60 % in 1 % steps.
PAPER_SLIPS = np.round(np.arange(61) * 0.01, 12)


@pytest.fixture
def paper():
    """The paper's wheel and terrain in SI (fresh objects for each test)."""
    return tw.presets.muro1993()


@pytest.fixture
def solver(paper):
    """A Solver of the paper's case with the default options."""
    return tw.Solver(*paper)


@pytest.fixture(scope="session")
def paper_sweep():
    """The paper's case swept from 0 to 60 % slip, serially."""
    return tw.Solver(*tw.presets.muro1993()).sweep(PAPER_SLIPS, threads=1)


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_makereport(item, call):
    """A skipped test fails: every test here must run (the test extras install all it needs)."""
    outcome = yield
    report = outcome.get_result()
    if report.skipped and not hasattr(report, "wasxfail"):
        reason = report.longrepr[2] if isinstance(report.longrepr, tuple) else report.longrepr
        report.outcome = "failed"
        report.longrepr = f"skipped ({reason}), and no test may be skipped"


#: Tests that show open defects of the branch-following solver (docs/robustness.md, "Census of the equilibrium
#: branch"): they are expected to fail until fixed, and a pass makes the run fail so the mark is removed.
KNOWN_OPEN = {
    "tests/test_adversarial.py::test_the_branch_reaches_its_located_end[traction_limit]":
        "an end located short of its condition (the branch leaves the domain by another constraint)",
    "tests/test_adversarial.py::test_the_branch_reaches_its_located_end[fold]":
        "a fold located short of the turning point",
    "tests/test_adversarial.py::test_the_answer_does_not_depend_on_the_order_of_calls":
        "the continuation stalls after some histories where a cold solve converges",
    "tests/test_concurrency.py::test_one_solver_shared_by_threads":
        "the continuation stalls after some histories where a cold solve converges",
    "tests/test_properties.py::test_random_case_is_an_equilibrium_or_a_documented_error":
        "ends located short of their condition on random cases",
    "tests/test_properties.py::test_sweep_stays_on_the_branch_of_cold_solves":
        "the continuation stalls after some histories where a cold solve converges",
}


def pytest_collection_modifyitems(items):
    for item in items:
        if item.nodeid in KNOWN_OPEN:
            # threads order the calls of the shared-solver test differently from run to run: it may pass
            strict = "shared_by_threads" not in item.nodeid
            item.add_marker(pytest.mark.xfail(reason=KNOWN_OPEN[item.nodeid], strict=strict))
