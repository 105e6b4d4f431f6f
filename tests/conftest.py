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
    "tests/test_adversarial.py::test_the_branch_reaches_its_located_end[fold]":
        "a fold located short of the turning point",
    "tests/test_properties.py::test_random_case_is_an_equilibrium_or_a_documented_error":
        "ends located short of their condition on random cases",
}


def pytest_collection_modifyitems(items):
    for item in items:
        if item.nodeid in KNOWN_OPEN:
            item.add_marker(pytest.mark.xfail(reason=KNOWN_OPEN[item.nodeid], strict=True))
