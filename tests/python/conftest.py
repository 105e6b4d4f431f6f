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
