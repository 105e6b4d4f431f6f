# SPDX-License-Identifier: MIT
"""terrawheel.identify: the plate-test fits recover known constants within their intervals, the intervals have
their coverage, Table 1 comes back from its own curves, bad data get their error, and the terrain file and the
command line work end to end."""

import json
import math

import numpy as np
import pandas as pd
import pytest

import terrawheel as tw
from terrawheel import laws
from terrawheel.cli import main
from terrawheel.identify import (
    IdentificationError,
    assemble_terrain,
    fit_dynamic,
    fit_plate,
    fit_slip_sinkage,
    fit_traction,
    parse_quantity,
    synthetic,
)
from terrawheel.params import ParameterFileError, load_terrain, save_parameters

#: A soil other than Table 1 (a loam, in the paper's units), with adhesion, converted to SI.
LOAM = tw.units.terrain_from_paper(tw.Terrain(
    kc1=8.0, kphi1=7.5, n1=0.95, kc2=30.0, kphi2=55.0, n2=0.62, lam=0.35, kappa=0.9, v0=0.05,
    ca=1.5, tan_phi=0.62, a=1.1, c0=2e-4, c1=1.6, c2=0.9))
#: The laboratory's units of the CSV files.
LAB_UNITS = {"sinkage": "cm", "pressure": "kPa", "plate_width": "cm", "loading_speed": "cm/s",
             "displacement": "cm", "shear_stress": "kPa", "normal_stress": "kPa"}


def fit_all(terrain, rng, noise=None):
    """The four fits of synthetic tests of `terrain` (default noise of each test unless given)."""
    kw = {} if noise is None else {"noise": noise}
    plate = fit_plate(synthetic.plate_test(terrain, rng=rng, **kw))
    dynamic = fit_dynamic(synthetic.dynamic_test(terrain, rng=rng, **kw), quasi_static=plate)
    traction = fit_traction(synthetic.traction_test(terrain, rng=rng, **kw))
    slip = fit_slip_sinkage(synthetic.slip_sinkage_test(terrain, rng=rng, **kw))
    return plate, dynamic, traction, slip


# --- the laws, bound from the C++ core -------------------------------------------------------------------------

def test_laws_are_vectorised_keyword_functions_with_their_identities():
    t = tw.presets.muro1993_terrain()
    b = np.array([0.05, 0.1, 0.2])
    k = laws.size_effect(kc=t.kc1, kphi=t.kphi1, b=b)
    assert k.shape == (3,)
    np.testing.assert_allclose(k, t.kc1 / b + t.kphi1, rtol=1e-15)
    np.testing.assert_allclose(laws.loading_pressure(z=1.0, k=k, n=t.n1), k, rtol=1e-15)  # k: the pressure at 1 m
    assert laws.velocity_factor(v=t.v0, lam=t.lam, kappa=t.kappa, v0=t.v0) == pytest.approx(1.0, rel=1e-15)
    assert laws.velocity_factor(v=-1.0, lam=t.lam, kappa=t.kappa, v0=t.v0) == laws.velocity_factor(
        v=0.0, lam=t.lam, kappa=t.kappa, v0=t.v0)
    assert laws.unloading_pressure(z=0.03, z_max=0.03, p_max=5e4, k2=1e7, n2=0.7) == 5e4
    assert laws.unloading_pressure(z=0.0, z_max=0.03, p_max=5e4, k2=1e7, n2=0.7) == 0.0  # no tension
    assert laws.shear_stress(j=10.0, sigma=2e4, ca=1e3, tan_phi=0.5, a=100.0) == pytest.approx(1.1e4, rel=1e-15)
    assert laws.shear_fraction(j=0.01, a=100.0) == pytest.approx(1.0 - math.exp(-1.0), rel=1e-15)
    paper = tw.presets.muro1993_terrain_paper_units()  # eq. 23 in the paper's units: s [cm] from p [kPa], j [cm]
    s_cm = laws.slip_sinkage(j=5.0, p=30.0, c0=paper.c0, c1=paper.c1, c2=paper.c2)
    assert laws.slip_sinkage(j=0.05, p=30e3, c0=t.c0, c1=t.c1, c2=t.c2) == pytest.approx(s_cm * 0.01, rel=1e-12)


def test_laws_refuse_bad_arguments_by_name():
    with pytest.raises(ValueError, match=r"^b = 0 is invalid: must be finite and > 0"):
        laws.size_effect(kc=1.0, kphi=1.0, b=np.array([0.1, 0.0]))
    with pytest.raises(ValueError, match=r"^z = nan is invalid: must be finite"):
        laws.loading_pressure(z=float("nan"), k=1.0, n=1.0)
    with pytest.raises(ValueError, match=r"^v0 = -1 is invalid"):
        laws.velocity_factor(v=0.1, lam=1.0, kappa=1.0, v0=-1.0)


# --- synthetic round trips -------------------------------------------------------------------------------------

def test_round_trip_recovers_the_constants_within_their_intervals():
    fits = fit_all(LOAM, np.random.default_rng(2024))
    for fit in fits:
        intervals = fit.intervals(0.99)
        for name in fit.names:
            truth = getattr(LOAM, name)
            lo, hi = intervals[name]
            assert lo <= truth <= hi, (fit.test, name, truth, lo, hi)
            assert abs(fit[name] - truth) < 0.1 * abs(truth), (fit.test, name)  # and the intervals are useful
        assert fit.dof == fit.residuals.size - len(fit.names) - (len(fit.extras.get("turning_pressure", [])))
        # the residual standard deviation estimates the noise: 1 % (0.5 % slip sinkage) of the largest value
        measured = {"plate": "pressure", "dynamic": "pressure", "traction": "shear_stress",
                    "slip-sinkage": "sinkage"}[fit.test]
        noise = (0.005 if fit.test == "slip-sinkage" else 0.01) * np.abs(fit.table.columns[measured]).max()
        assert fit.residual_std == pytest.approx(noise, rel=0.25)


def test_intervals_cover_the_truth_in_95_percent_of_200_draws():
    """Over 200 seeded draws of all four tests, each constant's 95 % interval covers the truth in 91-99 %."""
    hits = {}
    for seed in range(200):
        for fit in fit_all(LOAM, np.random.default_rng(seed)):
            for name, (lo, hi) in fit.intervals(0.95).items():
                hits.setdefault(name, []).append(lo <= getattr(LOAM, name) <= hi)
    coverage = {name: float(np.mean(h)) for name, h in hits.items()}
    assert len(coverage) == 14  # every fitted constant (V0 is test metadata)
    for name, c in coverage.items():
        assert 0.91 <= c <= 0.99, (name, c)


def test_table1_regenerated_into_plate_tests_is_fitted_back():
    """Table 1's curves without noise give Table 1 back (ca = 0 held on its physical zero), and the wheel model
    on the fitted terrain gives the paper's case."""
    table1 = tw.presets.muro1993_terrain()
    fits = fit_all(table1, np.random.default_rng(0), noise=0.0)
    traction = fits[2]
    assert traction.at_bound == ("ca",) and traction["ca"] == 0.0
    terrain = assemble_terrain(*fits).terrain
    for name in tw.Terrain.fields:
        if name.startswith("rate_speed_"):  # Table 1 does not say; the synthetic dynamic test loads at these
            assert getattr(terrain, name) == getattr(fits[1], name), name
            continue
        assert getattr(terrain, name) == pytest.approx(getattr(table1, name), rel=1e-9, abs=1e-12), name
    wheel = tw.presets.muro1993_wheel()
    fitted, paper = tw.Solver(wheel, terrain).solve(0.1), tw.Solver(wheel, table1).solve(0.1)
    assert fitted.td == pytest.approx(paper.td, rel=1e-7)
    assert fitted.s == pytest.approx(paper.s, rel=1e-7)


def test_table1_with_measurement_errors_is_fitted_back_within_the_intervals():
    for fit in fit_all(tw.presets.muro1993_terrain(), np.random.default_rng(1)):
        for name, (lo, hi) in fit.intervals(0.99).items():
            truth = getattr(tw.presets.muro1993_terrain(), name)
            assert lo <= truth <= hi or (name in fit.at_bound and truth == 0.0), (fit.test, name, truth, lo, hi)


def test_quasi_static_covariance_is_propagated_into_lam_and_kappa():
    rng = np.random.default_rng(7)
    plate = fit_plate(synthetic.plate_test(LOAM, rng=rng, noise=0.03))
    data = synthetic.dynamic_test(LOAM, rng=rng)
    with_cov = fit_dynamic(data, quasi_static=plate)
    without = fit_dynamic(data, quasi_static=plate.constants, v0=plate.extras["v0"])
    np.testing.assert_allclose(with_cov.values, without.values, rtol=1e-9)  # same estimate
    extra = with_cov.covariance - without.covariance
    assert np.all(np.linalg.eigvalsh(extra) > -1e-12 * np.abs(extra).max())  # positive semi-definite
    assert extra[0, 0] > 0 and extra[1, 1] > 0
    # given explicitly, the same covariance gives the same result
    index = [plate.names.index(n) for n in ("kc1", "kphi1", "n1")]
    explicit = fit_dynamic(data, quasi_static=plate.constants, v0=plate.extras["v0"],
                           covariance=plate.covariance[np.ix_(index, index)])
    np.testing.assert_allclose(explicit.covariance, with_cov.covariance, rtol=1e-6)
    assert with_cov.rate_speed_min == 0.01 and with_cov.rate_speed_max == 0.3


# --- input forms and units -------------------------------------------------------------------------------------

def test_csv_dataframe_and_si_arrays_give_the_same_fit(tmp_path):
    table = synthetic.traction_test(LOAM, rng=np.random.default_rng(3))
    path = tmp_path / "traction.csv"
    synthetic.write_csv(path, table, LAB_UNITS, notes=["synthetic"], digits=17)
    from_csv = fit_traction(path)
    frame = pd.read_csv(path, comment="#")
    assert list(frame.columns) == ["displacement [cm]", "shear stress [kPa]", "normal stress [kPa]"]
    from_frame = fit_traction(frame)
    from_arrays = fit_traction(displacement=table["displacement [m]"], shear_stress=table["shear stress [Pa]"],
                               normal_stress=table["normal stress [Pa]"])
    np.testing.assert_allclose(from_csv.values, from_arrays.values, rtol=1e-9)
    np.testing.assert_allclose(from_frame.values, from_arrays.values, rtol=1e-9)
    assert from_csv.table.sources == ["traction.csv"] and from_csv.table.notes == ["traction.csv: synthetic"]


def test_per_file_constants_and_several_files(tmp_path):
    """One file per plate width, the width as a file constant; the same fit as one table."""
    table = synthetic.plate_test(LOAM, rng=np.random.default_rng(5))
    one = fit_plate(table)
    paths = []
    for width in (0.05, 0.1, 0.2):
        rows = table["plate width [m]"] == width
        path = tmp_path / f"plate_{width * 100:g}cm.csv"
        synthetic.write_csv(path, {"sinkage [m]": table["sinkage [m]"][rows],
                                   "pressure [Pa]": table["pressure [Pa]"][rows], "plate width [m]": width,
                                   "curve": table["curve"][rows]}, LAB_UNITS, digits=17)
        paths.append(path)
    assert "# plate width [cm] = 5" in paths[0].read_text()
    several = fit_plate(paths, v0=LOAM.v0)
    np.testing.assert_allclose(several.values, one.values, rtol=1e-8)
    assert several.extras["v0"] == LOAM.v0


def test_parse_quantity():
    assert parse_quantity("0.035 cm/s", "loading_speed") == pytest.approx(3.5e-4, rel=1e-15)
    assert parse_quantity("12kPa", "pressure") == 12e3
    with pytest.raises(IdentificationError, match="unit of loading speed is missing"):
        parse_quantity("0.035", "loading_speed")
    with pytest.raises(IdentificationError, match="unknown unit 'in/s'"):
        parse_quantity("1 in/s", "loading_speed")


# --- data that cannot determine the constants ------------------------------------------------------------------

def _write(tmp_path, text, name="data.csv"):
    path = tmp_path / name
    path.write_text(text)
    return path


def test_one_plate_width_cannot_separate_kc_and_kphi():
    table = synthetic.plate_test(LOAM, widths=(0.1,), rng=np.random.default_rng(1))
    with pytest.raises(IdentificationError, match=r"one plate width \(10 cm\).*kc1 and kphi1 cannot be separated"):
        fit_plate(table)


def test_unloading_on_one_plate_width_cannot_separate_kc2_and_kphi2():
    table = synthetic.plate_test(LOAM, rng=np.random.default_rng(1))
    keep = (table["plate width [m]"] == 0.1) | (np.arange(table["curve"].size) % 50 < 25)  # loading of all widths
    with pytest.raises(IdentificationError, match=r"one plate width \(10 cm\) in the unloading.*kc2 and kphi2"):
        fit_plate({k: (v[keep] if np.ndim(v) else v) for k, v in table.items()})


def test_no_unloading_branch():
    table = synthetic.plate_test(LOAM, rng=np.random.default_rng(1))
    keep = np.arange(table["curve"].size) % 50 < 25
    with pytest.raises(IdentificationError, match="no unloading branch"):
        fit_plate({k: (v[keep] if np.ndim(v) else v) for k, v in table.items()})


def test_non_monotone_loading_and_reloading(tmp_path):
    rows = "0.1,10,10\n0.3,25,10\n0.2,28,10\n0.5,40,10\n0.4,20,10\n"
    with pytest.raises(IdentificationError, match=r"non-monotone loading branch.*data.csv data row 3"):
        fit_plate(_write(tmp_path, "sinkage [cm],pressure [kPa],plate width [cm]\n" + rows), v0=1e-4)
    rows = "0.1,10,10\n0.3,25,10\n0.5,40,10\n0.4,20,10\n0.45,30,10\n"
    with pytest.raises(IdentificationError, match=r"rises again at data.csv data row 5.*reloading"):
        fit_plate(_write(tmp_path, "sinkage [cm],pressure [kPa],plate width [cm]\n" + rows), v0=1e-4)
    with pytest.raises(IdentificationError, match=r"dynamic: non-monotone loading branch"):
        fit_dynamic(_write(tmp_path, "sinkage [cm],pressure [kPa],loading speed [cm/s]\n0.1,1,1\n0.3,2,1\n"
                                     "0.2,3,1\n0.1,1,2\n0.2,2,2\n"), quasi_static=LOAM, plate_width=0.1)


def test_single_normal_stress_speed_and_pressure():
    rng = np.random.default_rng(1)
    with pytest.raises(IdentificationError, match=r"single normal stress \(20 kPa\): ca and tan_phi cannot"):
        fit_traction(synthetic.traction_test(LOAM, normal_stresses=(20e3,), rng=rng))
    with pytest.raises(IdentificationError, match=r"single loading speed .*lam and kappa cannot be separated"):
        fit_dynamic(synthetic.dynamic_test(LOAM, speeds=(0.1, LOAM.v0), rng=rng), quasi_static=LOAM)
    with pytest.raises(IdentificationError, match=r"single pressure \(30 kPa\): c0 and c1 cannot"):
        fit_slip_sinkage(synthetic.slip_sinkage_test(LOAM, pressures=(30e3,), rng=rng))


def test_too_few_points():
    with pytest.raises(IdentificationError, match=r"traction: too few points: 3 for 3 unknowns"):
        fit_traction(displacement=[0.01, 0.02, 0.01], shear_stress=[1e3, 2e3, 3e3], normal_stress=[1e4, 1e4, 2e4])
    with pytest.raises(IdentificationError, match=r"plate: too few points: the unloading branch .* has 1 point"):
        fit_plate(sinkage=[0.01, 0.02, 0.03, 0.02, 0.01, 0.02, 0.03], pressure=[1, 2, 3, 1, 1, 2, 3],
                  plate_width=[0.1, 0.1, 0.1, 0.1, 0.2, 0.2, 0.2], v0=1e-4)


@pytest.mark.parametrize("value, message", [
    ("nan", r"data.csv data row 2: pressure = nan \(values must be finite numbers\)"),
    ("inf", r"data.csv data row 2: pressure = inf \(values must be finite numbers\)"),
    ("", r"data.csv data row 2: pressure \[kPa\] = '' is not a number"),
])
def test_non_finite_values(tmp_path, value, message):
    path = _write(tmp_path, f"displacement [cm],pressure [kPa],sinkage [mm]\n0.1,10,1\n0.2,{value},1\n")
    with pytest.raises(IdentificationError, match=message):
        fit_slip_sinkage(path)


def test_negative_sinkage(tmp_path):
    path = _write(tmp_path, "# plate width [cm] = 10\nsinkage [cm],pressure [kPa]\n0.1,5\n-0.2,6\n")
    with pytest.raises(IdentificationError, match=r"data row 2: negative sinkage: sinkage = -0.002 m"):
        fit_plate(path, v0=1e-4)


def test_units_missing_or_unknown(tmp_path):
    with pytest.raises(IdentificationError, match=r"column 'sinkage': the unit of sinkage is missing: write it as "
                                                  r"'sinkage \[unit\]'.*\(m, cm, mm\)"):
        fit_plate(_write(tmp_path, "sinkage,pressure [kPa],plate width [cm]\n0.1,5,10\n"), v0=1e-4)
    with pytest.raises(IdentificationError, match=r"unknown unit 'psi' for pressure \(a stress: Pa, kPa, MPa"):
        fit_plate(_write(tmp_path, "sinkage [cm],pressure [psi],plate width [cm]\n0.1,5,10\n"), v0=1e-4)
    with pytest.raises(IdentificationError, match=r"the unit of pressure is missing"):
        fit_plate(pd.DataFrame({"sinkage [cm]": [0.1], "pressure": [5.0], "plate width [cm]": [10.0]}), v0=1e-4)
    with pytest.raises(IdentificationError, match=r"unknown column 'temperature \[C\]'"):
        fit_plate(_write(tmp_path, "sinkage [cm],pressure [kPa],temperature [C]\n0.1,5,20\n"), v0=1e-4)
    with pytest.raises(IdentificationError, match=r"no column 'plate width'"):
        fit_plate(_write(tmp_path, "sinkage [cm],pressure [kPa]\n0.1,5\n"), v0=1e-4)
    with pytest.raises(IdentificationError, match=r"with a table, give a single SI value per keyword"):
        fit_traction({"displacement [cm]": [1.0]}, shear_stress=np.array([1.0]))


def test_missing_or_inconsistent_v0():
    table = synthetic.plate_test(LOAM, rng=np.random.default_rng(1))
    del table["loading speed [m/s]"]
    with pytest.raises(IdentificationError, match=r"quasi-static loading speed V0 is missing"):
        fit_plate(table)
    table["loading speed [m/s]"] = np.where(table["plate width [m]"] > 0.1, 1e-4, 2e-4)
    with pytest.raises(IdentificationError, match=r"has one loading speed V0"):
        fit_plate(table)


# --- the terrain file -------------------------------------------------------------------------------------------

def test_complete_terrain_file_with_provenance_and_joint_covariance(tmp_path):
    plate, dynamic, traction, slip = fit_all(LOAM, np.random.default_rng(11))
    result = assemble_terrain(plate, dynamic, traction, slip)
    path = tmp_path / "soil.toml"
    result.write(path)
    text = path.read_text()
    assert "# fitted by terrawheel.identify on" in text and "# plate test: table: 300 points" in text
    assert "#   kc1 = " in text and "95% interval" in text
    assert load_terrain(path) == result.terrain
    assert (result.terrain.rate_speed_min, result.terrain.rate_speed_max) == (0.01, 0.3)  # the dynamic test's
    names = list(tw.Terrain.fields)
    cov = result.covariance
    np.testing.assert_array_equal(cov, cov.T)
    assert np.all(np.linalg.eigvalsh(cov) > -1e-9 * np.abs(np.diag(cov)).max())
    i, j = names.index("lam"), names.index("kc1")
    assert cov[i, j] == dynamic.extras["cross_covariance"][0][0] != 0.0  # lam with kc1, through the dynamic fit
    assert cov[names.index("ca"), names.index("kc1")] == 0.0  # independent tests
    assert cov[names.index("v0"), names.index("v0")] == 0.0  # metadata, not fitted
    json.dumps(result.to_dict(), allow_nan=False)


def test_merge_into_a_base_terrain_file(tmp_path):
    base = tw.presets.muro1993_file()
    traction = fit_traction(synthetic.traction_test(LOAM, rng=np.random.default_rng(4)))
    merged = assemble_terrain(traction=traction, base=base)
    paper = tw.presets.muro1993_terrain()
    for name in tw.Terrain.fields:
        expected = traction[name] if name in traction.names else getattr(paper, name)
        assert getattr(merged.terrain, name) == pytest.approx(expected, rel=1e-12, nan_ok=True), name
    assert merged.base == "muro1993.toml" and math.isnan(merged.terrain.rate_speed_min)  # the base's: unknown
    with pytest.raises(IdentificationError, match=r"complete terrain needs all four tests; missing: plate, dynamic"):
        assemble_terrain(traction=traction)
    # the dynamic fit must use the terrain's quasi-static constants
    dynamic = fit_dynamic(synthetic.dynamic_test(LOAM, rng=np.random.default_rng(4)), quasi_static=LOAM)
    with pytest.raises(IdentificationError, match=r"fitted with V0 = 0.0005 m/s"):
        assemble_terrain(dynamic=dynamic, base=base)


def test_notes_and_the_rate_speed_range_in_parameter_files(tmp_path):
    path = tmp_path / "t.toml"
    terrain = tw.Terrain.from_dict({**tw.presets.muro1993_terrain().to_dict(), "rate_speed_min": 0.01,
                                    "rate_speed_max": 0.2})
    save_parameters(path, terrain=terrain, units="paper", notes=["a note"])
    text = path.read_text()
    assert "# a note" in text and "rate_speed_max = 20.0" in text
    back = load_terrain(path)
    assert back.kc1 == pytest.approx(terrain.kc1, rel=1e-12)
    assert (back.rate_speed_min, back.rate_speed_max) == pytest.approx((0.01, 0.2), rel=1e-12)
    path.write_text(text.replace("rate_speed_max = 20.0", "rate_speed_max = -1.0"))
    with pytest.raises(ParameterFileError, match=r"terrain\.rate_speed_max = -1 is invalid: .* \(paper units\)"):
        load_terrain(path)


# --- figures and the command line -------------------------------------------------------------------------------

def test_figures_have_data_fit_and_residuals():
    for fit in fit_all(LOAM, np.random.default_rng(9)):
        figure = fit.figure()
        data, residuals = figure.axes
        assert len(data.lines) >= 2 * len(fit.table.curves)  # points and fitted curve per curve
        assert residuals.get_ylabel().startswith("residual")
        assert "|" in fit.summary() and "Correlation" in fit.summary()


def _lab_files(directory, terrain, seed=1):
    """The four tests of `terrain` as CSV files in the laboratory's units."""
    rng = np.random.default_rng(seed)
    files = {}
    for test, table in (("plate", synthetic.plate_test(terrain, rng=rng)),
                        ("dynamic", synthetic.dynamic_test(terrain, rng=rng)),
                        ("traction", synthetic.traction_test(terrain, rng=rng)),
                        ("slip-sinkage", synthetic.slip_sinkage_test(terrain, rng=rng))):
        files[test] = str(directory / f"{test}.csv")
        synthetic.write_csv(files[test], table, {**LAB_UNITS, "sinkage": "mm" if test == "slip-sinkage" else "cm"},
                            notes=["synthetic data"])
    return files


def test_cli_fit_all_four_tests_writes_a_complete_terrain_and_a_report(tmp_path, capsys):
    files = _lab_files(tmp_path, LOAM)
    out, report = tmp_path / "soil.toml", tmp_path / "report"
    argv = ["fit"] + [x for test, path in files.items() for x in (test, path)] + ["-o", str(out), "--report",
                                                                                str(report)]
    assert main(argv) == 0
    stdout = capsys.readouterr().out
    assert "## plate test" in stdout and "## slip-sinkage test" in stdout and f"wrote {out}" in stdout
    terrain = load_terrain(out)
    for name in ("kc1", "n1", "lam", "kappa", "tan_phi", "a", "c1", "c2"):
        assert getattr(terrain, name) == pytest.approx(getattr(LOAM, name), rel=0.1), name
    assert sorted(p.name for p in report.iterdir()) == ["dynamic.png", "fit.json", "plate.png", "report.md",
                                                        "slip-sinkage.png", "traction.png"]
    assert "![plate test](plate.png)" in (report / "report.md").read_text()
    assert json.loads((report / "fit.json").read_text())["names"] == list(tw.Terrain.fields)


def test_cli_fit_merges_into_a_base(tmp_path, capsys):
    files = _lab_files(tmp_path, LOAM)
    out = tmp_path / "soil.toml"
    base = str(tw.presets.muro1993_file())
    assert main(["fit", "traction", files["traction"], "slip-sinkage", files["slip-sinkage"], "--base", base,
                 "-o", str(out)]) == 0
    assert "(merged into muro1993.toml)" in capsys.readouterr().out
    terrain, paper = load_terrain(out), tw.presets.muro1993_terrain()
    assert terrain.kc1 == pytest.approx(paper.kc1, rel=1e-12) and terrain.tan_phi != paper.tan_phi
    # the dynamic test alone takes the quasi-static constants from the base
    plate = tmp_path / "plate.csv"
    assert main(["fit", "plate", str(plate), "--v0", "0.05 cm/s", "--base", base, "-o", str(out)]) == 0


@pytest.mark.parametrize("argv, message", [
    (["fit", "traction", "X.csv", "-o", "out.toml"], "complete terrain needs all four tests"),
    (["fit", "dynamic", "X.csv", "-o", "out.toml"], "dynamic: needs the quasi-static constants"),
    (["fit", "shear", "X.csv", "-o", "out.toml"], "expected a test (plate, dynamic, traction, slip-sinkage)"),
    (["fit", "traction", "-o", "out.toml"], "traction: no data files"),
    (["fit", "plate", "X.csv", "--v0", "0.05", "-o", "out.toml"], "the unit of loading speed is missing"),
    (["fit", "traction", "missing.csv", "--base", "B", "-o", "out.toml"], "missing.csv: cannot read the file"),
])
def test_cli_fit_errors(tmp_path, capsys, monkeypatch, argv, message):
    monkeypatch.chdir(tmp_path)
    files = _lab_files(tmp_path, LOAM)
    argv = [files["traction"] if a == "X.csv" else str(tw.presets.muro1993_file()) if a == "B" else a for a in argv]
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.startswith("terrawheel fit: error: ") and message in err
    assert not (tmp_path / "out.toml").exists()


def test_a_fit_prints_on_one_line_with_the_summary_one_call_away():
    plate, dynamic, traction, slip = fit_all(LOAM, np.random.default_rng(5))
    for fit in (plate, dynamic, traction, slip):
        text = repr(fit)
        assert "\n" not in text and len(text) < 400 and text.startswith(type(fit).__name__ + "(test=")
        assert all(f"{name}=" in text for name in fit.names) and f"dof={fit.dof}" in text
        assert len(fit.residuals) > 20 and "|" in fit.summary()  # the table is one call away
