# SPDX-License-Identifier: MIT
"""The examples examples/python/soil_from_plate_tests.py and calibrate_from_wheel_tests.py run from their shipped
synthetic CSV files, and their data scripts make exactly those files."""

import os
import subprocess
import sys

import numpy as np
import pytest

import terrawheel as tw

EXAMPLES = os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir, os.pardir, "examples", "python")
DATA = os.path.join(EXAMPLES, "data")
FILES = ("plate_loading.csv", "plate_dynamic.csv", "plate_traction.csv", "slip_sinkage.csv")


def run(*args, cwd):
    return subprocess.run([sys.executable, *args], cwd=cwd, capture_output=True, text=True, timeout=300)


def test_shipped_data_are_the_synthetic_ones_of_the_script(tmp_path):
    done = run(os.path.join(DATA, "make_synthetic_plate_tests.py"), "--output", str(tmp_path), cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    for name in FILES:
        with open(os.path.join(DATA, name), encoding="utf-8") as stream:
            shipped = stream.read()
        assert shipped.startswith("# SYNTHETIC DATA, not measurements")
        assert (tmp_path / name).read_text(encoding="utf-8") == shipped, name


def test_example_goes_from_csv_files_to_a_terrain_file_to_a_sweep(tmp_path):
    done = run(os.path.join(EXAMPLES, "soil_from_plate_tests.py"), "--output", str(tmp_path / "out"), cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    assert "## plate test" in done.stdout and "optimum slip (max E4)" in done.stdout
    assert "90 % bands: Monte Carlo (300 draws) | linearised" in done.stdout
    terrain = tw.load_terrain(tmp_path / "out" / "terrain.toml")
    made_up = tw.units.terrain_from_paper(tw.Terrain(  # the soil of make_synthetic_plate_tests.py
        kc1=8.0, kphi1=7.5, n1=0.95, kc2=30.0, kphi2=55.0, n2=0.62, lam=0.35, kappa=0.9, v0=0.05,
        ca=1.5, tan_phi=0.62, a=1.1, c0=2e-4, c1=1.6, c2=0.9))
    for name in tw.Terrain.fields:
        if not name.startswith("rate_speed_"):
            assert getattr(terrain, name) == pytest.approx(getattr(made_up, name), rel=0.15), name
    speeds = np.loadtxt(os.path.join(DATA, "plate_dynamic.csv"), delimiter=",", comments="#", skiprows=4, usecols=2)
    assert (terrain.rate_speed_min, terrain.rate_speed_max) == pytest.approx(  # the dynamic test's, in cm/s
        (speeds.min() * tw.units.cm, speeds.max() * tw.units.cm), rel=1e-12)
    report = tmp_path / "out" / "report"
    assert {p.name for p in report.iterdir()} >= {"report.md", "fit.json", "plate.png", "dynamic.png"}
    assert (tmp_path / "out" / "bands.png").stat().st_size > 0


def test_shipped_wheel_tests_are_the_synthetic_ones_of_the_script(tmp_path):
    done = run(os.path.join(DATA, "make_synthetic_wheel_tests.py"), "--output", str(tmp_path), cwd=DATA)
    assert done.returncode == 0, done.stderr
    with open(os.path.join(DATA, "wheel_tests.csv"), encoding="utf-8") as stream:
        shipped = stream.read()
    assert shipped.startswith("# SYNTHETIC DATA, not measurements")
    assert (tmp_path / "wheel_tests.csv").read_text(encoding="utf-8") == shipped


def test_calibration_example_recovers_the_soil_within_its_intervals(tmp_path):
    done = run(os.path.join(EXAMPLES, "calibrate_from_wheel_tests.py"), "--output", str(tmp_path / "out"),
               cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    assert "(truth outside)" not in done.stdout and "NOT identifiable" not in done.stdout
    calibrated = tw.load_terrain(tmp_path / "out" / "calibrated.toml")
    assert calibrated.tan_phi == pytest.approx(0.62, rel=0.02)  # the made-up soil's, from a start 25 % high
