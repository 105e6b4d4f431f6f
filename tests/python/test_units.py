# SPDX-License-Identifier: MIT
"""Conversions between SI and the paper's units, and the preset of the paper's case.

The expected values are written out from docs/model.md ("The paper's units") independently of the conversions.
"""

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import terrawheel as tw
from terrawheel import units

exponent = st.floats(min_value=0.05, max_value=2.0)
constant = st.floats(min_value=1e-6, max_value=1e6)

#: Table 1 of the paper in its units: kc [N/cm^(n+1)], kphi [N/cm^(n+2)], lambda [(cm/s)^-kappa], v0 [cm/s],
#: ca [kPa], a [1/cm], c0 [cm kPa^-c1 cm^-c2].
TABLE_1 = dict(kc1=14.46, kphi1=4.95, n1=0.809, kc2=48.10, kphi2=36.47, n2=0.757, lam=0.18, kappa=1.35, v0=0.035,
               ca=0.0, tan_phi=0.423, a=1.76, c0=9.738e-6, c1=2.065, c2=1.074)


def test_unit_constants():
    assert (units.cm, units.kN, units.kPa) == (0.01, 1000.0, 1000.0)


@pytest.mark.parametrize(
    "name,args,si",
    [
        ("kc", (14.46, 0.809), 14.46 * 100.0**1.809),
        ("kphi", (4.95, 0.809), 4.95 * 100.0**2.809),
        ("lam", (0.18, 1.35), 0.18 * 100.0**1.35),
        ("c0", (9.738e-6, 2.065, 1.074), 9.738e-6 * 0.01 * 1000.0**-2.065 * 100.0**1.074),
    ],
)
def test_each_constant_both_ways(name, args, si):
    from_paper = getattr(units, f"{name}_from_paper")
    to_paper = getattr(units, f"{name}_to_paper")
    assert from_paper(*args) == pytest.approx(si, rel=1e-14)
    assert to_paper(si, *args[1:]) == pytest.approx(args[0], rel=1e-14)


def test_constant_conversions_are_vectorised():
    kc = np.array([1.0, 2.0, 3.0])
    n = np.array([0.5, 0.8, 1.0])
    assert np.allclose(units.kc_from_paper(kc, n), kc * 100.0 ** (n + 1.0), rtol=1e-14)
    assert units.kc_from_paper(kc, 0.5).shape == (3,)
    assert isinstance(units.kc_from_paper(1.0, 0.5), float)


@given(kc=constant, n=exponent, kappa=exponent, c1=exponent, c2=exponent)
def test_constant_round_trips(kc, n, kappa, c1, c2):
    assert units.kc_to_paper(units.kc_from_paper(kc, n), n) == pytest.approx(kc, rel=1e-13)
    assert units.kphi_to_paper(units.kphi_from_paper(kc, n), n) == pytest.approx(kc, rel=1e-13)
    assert units.lam_to_paper(units.lam_from_paper(kc, kappa), kappa) == pytest.approx(kc, rel=1e-13)
    assert units.c0_to_paper(units.c0_from_paper(kc, c1, c2), c1, c2) == pytest.approx(kc, rel=1e-13)


def test_terrain_from_paper_converts_each_field():
    si = units.terrain_from_paper(tw.Terrain(**TABLE_1)).to_dict()
    expected = dict(
        TABLE_1,
        kc1=14.46 * 100.0**1.809,
        kphi1=4.95 * 100.0**2.809,
        kc2=48.10 * 100.0**1.757,
        kphi2=36.47 * 100.0**2.757,
        lam=0.18 * 100.0**1.35,
        v0=0.035 * 0.01,
        ca=0.0,
        a=176.0,
        c0=9.738e-6 * 0.01 * 1000.0**-2.065 * 100.0**1.074,
        rate_speed_min=math.nan,  # unknown stays unknown
        rate_speed_max=math.nan,
    )
    assert si == pytest.approx(expected, rel=1e-14, nan_ok=True)
    ranged = units.terrain_from_paper(tw.Terrain(**TABLE_1, rate_speed_min=0.5, rate_speed_max=20.0))
    assert (ranged.rate_speed_min, ranged.rate_speed_max) == pytest.approx((0.005, 0.2), rel=1e-14)  # cm/s -> m/s


@given(
    st.fixed_dictionaries(
        {
            "kc1": constant, "kphi1": constant, "n1": exponent, "kc2": constant, "kphi2": constant, "n2": exponent,
            "lam": constant, "kappa": exponent, "v0": constant, "ca": constant, "tan_phi": st.floats(0.01, 5.0),
            "a": constant, "c0": constant, "c1": exponent, "c2": exponent,
        }
    ),
    st.one_of(st.none(), st.tuples(st.floats(0.0, 1e3), st.floats(1e-6, 1e3))),
)
def test_terrain_round_trips(values, rate_range):
    if rate_range is None:  # unknown: NaN both ways
        values = dict(values, rate_speed_min=math.nan, rate_speed_max=math.nan)
    else:
        values = dict(values, rate_speed_min=rate_range[0], rate_speed_max=rate_range[0] + rate_range[1])
    terrain = tw.Terrain(**values)
    back = units.terrain_to_paper(units.terrain_from_paper(terrain)).to_dict()
    assert back == pytest.approx(values, rel=1e-13, nan_ok=True)
    assert units.terrain_from_paper(units.terrain_to_paper(terrain)).to_dict() == pytest.approx(
        values, rel=1e-13, nan_ok=True
    )


def test_wheel_both_ways():
    paper = tw.Wheel(load=1.52, radius=16.0, width=9.5, peripheral_speed=7.07)
    si = units.wheel_from_paper(paper)
    assert si.to_dict() == pytest.approx(dict(load=1520.0, radius=0.16, width=0.095, peripheral_speed=0.0707),
                                         rel=1e-15)
    assert units.wheel_to_paper(si).to_dict() == pytest.approx(paper.to_dict(), rel=1e-15)


def test_paper_preset():
    wheel, terrain = tw.presets.muro1993()
    assert wheel.to_dict() == pytest.approx(dict(load=1520.0, radius=0.16, width=0.095, peripheral_speed=0.0707),
                                            rel=1e-15)
    assert terrain == units.terrain_from_paper(tw.Terrain(**TABLE_1))
    assert tw.presets.muro1993_terrain_paper_units() == tw.Terrain(**TABLE_1)
    assert tw.presets.muro1993_wheel_paper_units() == tw.Wheel(load=1.52, radius=16.0, width=9.5,
                                                               peripheral_speed=7.07)
    assert tw.presets.muro1993(tw.PaperSpeed.PRINTED) == (wheel, terrain)


def test_energy_consistent_speed():
    wheel, terrain = tw.presets.muro1993(peripheral_speed=tw.PaperSpeed.ENERGY_CONSISTENT)
    speed_cm_s = 2.359 / (0.097 * (1.0 - 0.10))  # E4max / (Td_opt (1 - i_d,opt)) from the paper's text
    assert tw.presets.energy_consistent_speed_cm_s == pytest.approx(speed_cm_s, rel=1e-15)
    assert wheel.peripheral_speed == pytest.approx(speed_cm_s * 0.01, rel=1e-15)
    assert wheel.load == 1520.0 and terrain == tw.presets.muro1993_terrain()


@pytest.mark.parametrize(
    "unit,paper_unit,si_value,paper_value",
    [
        ("N", "kN", 1520.0, 1.52),
        ("N m", "kN cm", 80.0, 8.0),  # 80 N m = 0.08 kN m = 8 kN cm
        ("W", "kN cm/s", 7.5, 0.75),  # 7.5 N m/s = 0.75 kN cm/s
        ("m", "cm", 0.16, 16.0),
        ("m/s", "cm/s", 0.0707, 7.07),
        ("Pa", "kPa", 160e3, 160.0),
        ("rad", "deg", math.pi / 6, 30.0),
        ("-", "%", 0.1, 10.0),
    ],
)
def test_paper_display(unit, paper_unit, si_value, paper_value):
    shown, factor = units.paper_display(unit)
    assert shown == paper_unit
    assert si_value * factor == pytest.approx(paper_value, rel=1e-14)


def test_every_result_unit_has_a_paper_display():
    for field in tw.result_fields:
        units.paper_display(field.unit)
