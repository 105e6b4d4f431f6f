# SPDX-License-Identifier: MIT
"""Errors a newcomer meets first: a wrong keyword names itself, a wrong type says what was expected, numbers read
as typed."""

import pytest

import terrawheel as tw

WHEEL = dict(load=1520.0, radius=0.16, width=0.095, peripheral_speed=0.0707)


@pytest.mark.parametrize(
    "make,message",
    [
        (lambda: tw.ModelOptions(switch_pont=tw.SwitchPoint.MAX_STRESS),
         "ModelOptions(): unknown keyword 'switch_pont'; did you mean 'switch_point'?"),
        (lambda: tw.NumericalOptions(tol=1e-9), "NumericalOptions(): unknown keyword 'tol'"),
        (lambda: tw.Wheel(**WHEEL, diameter=0.32),
         "Wheel(): unknown keyword 'diameter' (expected load, radius, width, peripheral_speed)"),
        (lambda: tw.Wheel(**{**WHEEL, "raduis": 0.16}), "unknown keyword 'raduis'; did you mean 'radius'?"),
        (lambda: tw.Wheel(load=1520.0, radius=0.16, width=0.095),
         "Wheel(): missing keyword 'peripheral_speed' [m/s]"),
        (lambda: tw.Terrain(**tw.presets.muro1993_terrain().to_dict(), kc=1.0), "Terrain(): unknown keyword 'kc'"),
        (lambda: tw.Wheel(1520.0, 0.16, 0.095, 0.0707),
         "Wheel() takes keyword arguments only: Wheel(*, load: float, radius: float, width: float, "
         "peripheral_speed: float)"),
        (lambda: tw.Wheel(**{**WHEEL, "radius": "16 cm"}), "Wheel(): radius = '16 cm' is not a float"),
        (lambda: tw.ModelOptions(switch_point=2), "ModelOptions(): switch_point = 2 is not a SwitchPoint"),
    ],
)
def test_wrong_keywords_name_themselves(make, message):
    with pytest.raises(TypeError) as info:
        make()
    assert message in str(info.value)
    assert "incompatible constructor arguments" not in str(info.value)  # not pybind11's signature dump


def test_optional_keywords_may_be_omitted_and_are_checked():
    constants = {name: value for name, value in tw.presets.muro1993_terrain().to_dict().items()
                 if name not in ("rate_speed_min", "rate_speed_max")}
    unknown = tw.Terrain(**constants)  # the rate-law range unknown: NaN, as in the Terrain of a parameter file
    assert unknown == tw.presets.muro1993_terrain() and unknown.rate_speed_max != unknown.rate_speed_max
    measured = tw.Terrain(**constants, rate_speed_min=0.001, rate_speed_max=0.2)
    assert (measured.rate_speed_min, measured.rate_speed_max) == (0.001, 0.2)
    assert "rate_speed_min: float = nan, rate_speed_max: float = nan)" in tw.Terrain.__init__.__doc__
    with pytest.raises(TypeError, match=r"Terrain\(\): missing keyword 'kc1' \[N/m\^\(n1\+1\)\]"):
        tw.Terrain(**{name: value for name, value in constants.items() if name != "kc1"})
    with pytest.raises(TypeError, match="unknown keyword 'rate_speed'; did you mean 'rate_speed_min'"):
        tw.Terrain(**constants, rate_speed=0.2)
    with pytest.raises(ValueError, match="terrain.rate_speed_max = 0.001 is invalid"):
        tw.Terrain(**constants, rate_speed_min=0.2, rate_speed_max=0.001)


def test_from_dict_keeps_value_errors_for_its_mapping():
    with pytest.raises(ValueError, match=r"Wheel.from_dict: unknown field 'raduis'; did you mean 'radius'\?"):
        tw.Wheel.from_dict({**WHEEL, "raduis": 0.16})


def test_constructor_signature_is_documented():
    assert "ModelOptions(*, switch_point: SwitchPoint = SwitchPoint.MAX_DEFORMATION" in tw.ModelOptions.__init__.__doc__


def test_sweep_of_none_is_a_type_error(solver):
    with pytest.raises(TypeError, match="slips must be an array of numbers, not None"):
        solver.sweep(None)
    with pytest.raises(TypeError, match="slips must be an array of numbers, not None"):
        solver.solve_batch(None, [1.0])


def test_numbers_in_messages_read_as_typed(solver):
    with pytest.raises(ValueError) as info:
        solver.solve(8.09)
    assert str(info.value) == "slip = 8.09 is invalid: must be in [-1, 1)"
    with pytest.raises(ValueError, match=r"wheel\.radius = -0\.16 is invalid"):
        tw.Wheel(**{**WHEEL, "radius": -0.16})
