# SPDX-License-Identifier: MIT
"""Bekker-Wong soils: TOML in and out (our names and Chrono SCM's), the library (every record loads and solves, with
Muro's model through the bridge and with Wong-Reece), and the bridge's round trips and limit cases."""

import math

import numpy as np
import pytest

import terrawheel as tw

WHEEL = tw.Wheel(load=80.0, radius=0.157, width=0.165, peripheral_speed=0.05)
SAND = tw.soils.get("dry_sand").soil


def test_toml_round_trip_with_our_names_and_chrono_names(tmp_path):
    for chrono in (False, True):
        path = tmp_path / f"soil_{chrono}.toml"
        tw.soils.save_soil(path, SAND, chrono_names=chrono)
        assert tw.soils.load_soil(path) == SAND
    assert "Bekker_Kphi" in (tmp_path / "soil_True.toml").read_text()
    reece = tw.ReeceSoil(n=0.47, k1=1.4e5, k2=6.8e5, cohesion=690.0, friction_angle=0.58,
                         shear_deformation_modulus=0.038)
    tw.soils.save_soil(tmp_path / "reece.toml", reece)
    assert tw.soils.load_soil(tmp_path / "reece.toml") == reece


def test_chrono_names_in_chrono_units():
    chrono = {"Bekker_Kphi": 1528.43e3, "Bekker_Kc": 0.99e3, "Bekker_n": 1.1, "Mohr_cohesion": 1.04e3,
              "Mohr_friction": 28.0, "Janosi_shear": 0.01}
    soil = tw.soils.soil_from_dict(chrono)
    assert soil.friction_angle == pytest.approx(math.radians(28.0), rel=1e-15)
    assert soil == tw.BekkerSoil(**{**SAND.to_dict(), "friction_angle": math.radians(28.0)})
    assert tw.soils.soil_to_dict(soil, chrono_names=True) == pytest.approx(chrono, rel=1e-15)


def test_textbook_units_are_wongs_table_units():
    soil = tw.soils.soil_from_dict({"n": 1.1, "kc": 0.99, "kphi": 1528.43, "cohesion": 1.04, "friction_angle": 28.0,
                                    "shear_deformation_modulus": 1.0}, units="textbook")
    assert (soil.kc, soil.kphi, soil.cohesion, soil.shear_deformation_modulus) == pytest.approx(
        (990.0, 1528430.0, 1040.0, 0.01), rel=1e-15)


@pytest.mark.parametrize("mapping, message", [
    ({"form": "plate"}, "form = 'plate' is invalid"),
    ({"n": 1.0, "kc": 1.0}, "missing kphi, cohesion"),
    ({"n": 1.0, "Bekker_n": 1.0}, "n is given twice"),
    ({"n": 1.0, "kcc": 1.0}, "unknown key 'kcc'"),
    ({"form": "reece", "Bekker_n": 1.0}, "unknown key 'Bekker_n' for a reece soil"),
])
def test_bad_soil_mappings_are_named(mapping, message):
    with pytest.raises(tw.soils.SoilFileError, match=message):
        tw.soils.soil_from_dict(mapping)


def test_field_ranges_are_named():
    for field, value, message in (("n", 3.0, "soil.n = 3"), ("kc", -1.0, "soil.kc = -1"),
                                  ("shear_deformation_modulus", 2.0, "in metres"),
                                  ("cohesion", float("nan"), "soil.cohesion = nan")):
        with pytest.raises(ValueError, match=message):
            tw.BekkerSoil(**{**SAND.to_dict(), field: value})


def test_the_library_has_its_sources():
    names = tw.soils.names()
    assert len(names) >= 10 and "muro1993" in names and "lunar_nominal" in names
    for name in names:
        record = tw.soils.get(name)
        assert record.source and record.title
        assert set(record.measured) | set(record.assumed) >= set(type(record.soil).fields)
    with pytest.raises(KeyError, match="no soil 'mud'"):
        tw.soils.get("mud")
    paper = tw.soils.get("muro1993")
    assert paper.terrain == tw.presets.muro1993_terrain() and paper.wheel is not None


#: A wheel the soil carries with a Muro branch at 10 % slip, where the 80 N rover wheel has none: the clays are too
#: stiff for it (no rest state: the contact is shorter than the model resolves), the U.S. snow too soft (it reaches
#: the traction limit before 10 %).
TEST_WHEELS = {
    "lean_clay_wes_22": tw.Wheel(load=2000.0, radius=0.3, width=0.2, peripheral_speed=0.05),
    "snow_us": tw.Wheel(load=300.0, radius=0.3, width=0.3, peripheral_speed=0.05),
}
#: Records where Muro's model has no branch on any wheel tried (80 N to 20 kN, R 0.16 to 0.6 m): the Swedish snow
#: has no slip-0 equilibrium connected to the rest state (its cohesion of 6 kPa drives Td past W), a model outcome.
NO_MURO_BRANCH = {"snow_sweden"}
HEAVY_CLAY = pytest.mark.xfail(strict=True, reason=(
    "known open defect of the Muro engine: on the heavy clay (n = 0.13) every wheel tried (80 N to 20 kN) ends in "
    "SOLVER_FAILURE or NO_REST_STATE (the continuation stalls); Wong-Reece solves it"))


@pytest.mark.parametrize("name", [pytest.param(n, marks=HEAVY_CLAY) if n == "heavy_clay_wes_25" else n
                                  for n in tw.soils.names()])
def test_each_record_solves_with_both_models(name):
    record = tw.soils.get(name)
    wheel = record.wheel or TEST_WHEELS.get(name, WHEEL)
    terrain = record.terrain or tw.Terrain.from_bekker(record.soil, wheel)
    wong = tw.WongReece(wheel, record.soil).sweep([-0.2, 0.1, 0.3])
    assert wong.converged.all() and wong.td[0] < wong.td[1] and wong.qd[0] < wong.qd[1]
    muro = tw.Solver(wheel, terrain).try_solve(0.1)
    if name in NO_MURO_BRANCH:
        assert muro.status == tw.Status.NO_REST_STATE and muro.reason
    else:
        assert muro.converged and muro.s > 0, muro.reason


def test_bridge_records_every_assumption_and_round_trips():
    terrain = tw.Terrain.from_bekker(SAND, WHEEL)
    assert set(terrain.assumptions) == set(tw.Terrain.fields) - {"rate_speed_min", "rate_speed_max"}
    assert terrain.assumptions["lam"].startswith("assumed") and terrain.lam == 0.0
    assert terrain.to_bekker() == SAND                       # the loading and shear part, exactly
    assert (terrain.kc1, terrain.kphi1, terrain.n1) == (SAND.kc, SAND.kphi, SAND.n)
    assert terrain.a == 1.0 / SAND.shear_deformation_modulus and terrain.tan_phi == math.tan(SAND.friction_angle)
    assert (terrain.kc2, terrain.kphi2) == (tw.soils.UNLOADING_RATIO * SAND.kc, tw.soils.UNLOADING_RATIO * SAND.kphi)
    given = tw.Terrain.from_bekker(SAND, WHEEL, lam=0.1, kappa=0.5)
    assert given.lam == 0.1 and given.assumptions["lam"] == "given"
    with pytest.raises(TypeError, match="unknown override 'lamda'"):
        tw.Terrain.from_bekker(SAND, lamda=0.1)
    # the paper's sand: its Bekker part maps back onto its loading and shear constants
    paper = tw.presets.muro1993_terrain()
    back = tw.Terrain.from_bekker(paper.to_bekker())
    for key in ("kc1", "kphi1", "n1", "ca", "tan_phi", "a", "c0", "c1", "c2"):
        assert getattr(back, key) == pytest.approx(getattr(paper, key), rel=1e-14)


def test_slip_sinkage_scaled_to_the_wheel():
    # without a wheel: the paper's c0; with the paper's own wheel and sand: the paper's c0 again (the scaling's fixed
    # point); with the light wheel: the slip sinkage at 10 % is of the order of the paper wheel's, not 0.015 mm
    wheel, paper = tw.presets.muro1993()
    assert tw.Terrain.from_bekker(SAND).c0 == paper.c0
    assert tw.soils.slip_sinkage_c0(paper.to_bekker(), wheel) == pytest.approx(paper.c0, rel=1e-14)
    scaled = tw.Solver(WHEEL, tw.Terrain.from_bekker(SAND, WHEEL)).solve(0.1)
    unscaled = tw.Solver(WHEEL, tw.Terrain.from_bekker(SAND)).solve(0.1)
    assert unscaled.ss < 1e-4 < scaled.ss
    assert tw.Solver(wheel, paper).solve(0.1).ss / 10 < scaled.ss < 10 * tw.Solver(wheel, paper).solve(0.1).ss


def test_size_effect_choices_and_the_reece_form():
    width = tw.Terrain.from_bekker(SAND, WHEEL, size_effect="wheel_width")
    assert width.kc1 == 0.0 and width.kphi1 == pytest.approx(SAND.kc / WHEEL.width + SAND.kphi, rel=1e-15)
    with pytest.raises(ValueError, match="needs the wheel"):
        tw.Terrain.from_bekker(SAND, size_effect="wheel_width")
    # a Reece soil maps exactly only when n = 1: then k1 = kc, k2 = kphi
    reece1 = tw.ReeceSoil(n=1.0, k1=SAND.kc, k2=SAND.kphi, cohesion=SAND.cohesion,
                          friction_angle=SAND.friction_angle, shear_deformation_modulus=0.01)
    bekker1 = tw.BekkerSoil(**{**SAND.to_dict(), "n": 1.0})
    a, b = (tw.Terrain.from_bekker(soil, WHEEL).to_dict() for soil in (reece1, bekker1))
    known = [key for key in a if not math.isnan(a[key])]
    assert [a[key] for key in known] == pytest.approx([b[key] for key in known], rel=1e-14)
    reece = tw.ReeceSoil(**{**reece1.to_dict(), "n": 0.8})
    with pytest.raises(ValueError, match="exactly only when n = 1"):
        tw.Terrain.from_bekker(reece, WHEEL)
    frozen = tw.Terrain.from_bekker(reece, WHEEL, size_effect="wheel_width")
    b = WHEEL.width
    assert frozen.kphi1 == pytest.approx((reece.k1 + b * reece.k2) / b ** 0.8, rel=1e-15)
    # the frozen size effect gives Wong-Reece and Muro the same pressure at the wheel's width
    assert np.isfinite(tw.Solver(WHEEL, frozen).solve(0.1).td)


def test_a_soil_without_friction_is_refused_by_muros_model_with_its_name():
    with pytest.raises(ValueError, match="terrain.tan_phi = 0"):
        tw.Terrain.from_bekker(tw.BekkerSoil(**{**SAND.to_dict(), "friction_angle": 0.0}), WHEEL)
