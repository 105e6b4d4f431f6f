# SPDX-License-Identifier: MIT
"""TOML parameter files: the shipped paper case, round trips, and every kind of bad file."""

import math
import textwrap

import pytest

import terrawheel as tw

GOOD_WHEEL = """\
units = "si"

[wheel]
load = 1520.0
radius = 0.16
width = 0.095
peripheral_speed = 0.0707
"""


def write(tmp_path, text, name="params.toml"):
    path = tmp_path / name
    path.write_text(textwrap.dedent(text), encoding="utf-8")
    return path


def load_error(path):
    with pytest.raises(tw.ParameterFileError) as info:
        tw.load_parameters(path)
    error = info.value
    assert isinstance(error, ValueError)
    assert str(error).startswith(f"{path}: ") and error.path == str(path)
    return error


def test_shipped_file_is_exactly_the_preset():
    with tw.presets.muro1993_file().open("rb"):
        pass
    wheel, terrain = tw.load_parameters(tw.presets.muro1993_file())
    assert (wheel, terrain) == tw.presets.muro1993()
    assert tw.load_wheel(tw.presets.muro1993_file()) == wheel
    assert tw.load_terrain(tw.presets.muro1993_file()) == terrain


def test_shipped_file_states_its_units():
    text = tw.presets.muro1993_file().read_text(encoding="utf-8")
    assert 'units = "paper"' in text
    for unit in ("[kN]", "[cm]", "[cm/s]", "[N/cm^(n1+1)]", "[kPa]", "[1/cm]"):
        assert unit in text


@pytest.mark.parametrize("unit_system", ["si", "paper"])
def test_round_trip(tmp_path, unit_system):
    wheel, terrain = tw.presets.muro1993(tw.PaperSpeed.ENERGY_CONSISTENT)
    path = tmp_path / "both.toml"
    tw.save_parameters(path, wheel, terrain, units=unit_system)
    assert f'units = "{unit_system}"' in path.read_text(encoding="utf-8")
    wheel2, terrain2 = tw.load_parameters(path)
    if unit_system == "si":
        assert (wheel2, terrain2) == (wheel, terrain)  # exact: shortest round-trip floats
    else:
        assert wheel2.to_dict() == pytest.approx(wheel.to_dict(), rel=1e-14)
        assert terrain2.to_dict() == pytest.approx(terrain.to_dict(), rel=1e-14, nan_ok=True)


@pytest.mark.parametrize("unit_system", ["si", "paper"])
def test_optional_rate_speed_range(tmp_path, unit_system):
    """The unknown (NaN) rate-law speed range is left out of a file; a known one is written and read back."""
    terrain = tw.presets.muro1993_terrain()
    path = tmp_path / "unknown.toml"
    tw.save_parameters(path, terrain=terrain, units=unit_system)
    assert "rate_speed" not in path.read_text(encoding="utf-8")
    back = tw.load_terrain(path).to_dict()
    assert back == pytest.approx(terrain.to_dict(), rel=1e-14, nan_ok=True)
    assert math.isnan(back["rate_speed_min"]) and math.isnan(back["rate_speed_max"])  # unknown read back as NaN
    known = tw.Terrain.from_dict(dict(terrain.to_dict(), rate_speed_min=0.001, rate_speed_max=0.2))
    tw.save_parameters(path, terrain=known, units=unit_system)
    text = path.read_text(encoding="utf-8")
    if unit_system == "paper":
        assert "rate_speed_min = 0.1 " in text and "rate_speed_max = 20.0 " in text and "[cm/s]" in text
    back = tw.load_terrain(path)
    assert (back.rate_speed_min, back.rate_speed_max) == pytest.approx((0.001, 0.2), rel=1e-14)


def test_rate_speed_range_needs_both_ends(tmp_path):
    text = tw.presets.muro1993_file().read_text(encoding="utf-8") + "rate_speed_min = 0.1\n"
    error = load_error(write(tmp_path, text, "terrain.toml"))
    assert "terrain.rate_speed_max = nan is invalid" in str(error) and "(paper units)" in str(error)
    assert error.key == "rate_speed_max" and error.value is None


def test_round_trip_of_one_table(tmp_path):
    wheel, terrain = tw.presets.muro1993()
    tw.save_parameters(tmp_path / "w.toml", wheel=wheel)
    tw.save_parameters(tmp_path / "t.toml", terrain=terrain)
    assert tw.load_parameters(tmp_path / "w.toml") == (wheel, None)
    assert tw.load_parameters(tmp_path / "t.toml") == (None, terrain)
    assert tw.load_terrain(str(tmp_path / "t.toml")) == terrain
    with pytest.raises(tw.ParameterFileError, match=r"no \[wheel\] table"):
        tw.load_wheel(tmp_path / "t.toml")
    with pytest.raises(tw.ParameterFileError, match=r"no \[terrain\] table"):
        tw.load_terrain(tmp_path / "w.toml")


def test_save_needs_something_to_save(tmp_path):
    with pytest.raises(ValueError, match="needs a wheel or a terrain"):
        tw.save_parameters(tmp_path / "x.toml")
    with pytest.raises(ValueError, match="expected \"si\" or \"paper\""):
        tw.save_parameters(tmp_path / "x.toml", wheel=tw.presets.muro1993()[0], units="imperial")


def test_integers_are_numbers(tmp_path):
    path = write(tmp_path, GOOD_WHEEL.replace("1520.0", "1520"))
    assert tw.load_wheel(path).load == 1520.0


def test_syntax_error_gives_the_line(tmp_path):
    path = write(tmp_path, "[wheel]\nload = 1520.0\nradius = = 0.16\n")
    error = load_error(path)
    assert "invalid TOML" in str(error) and "line 3" in str(error)


def test_duplicate_table(tmp_path):
    path = write(tmp_path, GOOD_WHEEL + "\n" + GOOD_WHEEL.split("\n", 2)[2])
    error = load_error(path)
    assert "invalid TOML" in str(error) and "line 9" in str(error)


def test_missing_key(tmp_path):
    path = write(tmp_path, GOOD_WHEEL.replace("width = 0.095\n", ""))
    error = load_error(path)
    assert "[wheel] missing key 'width' [m]" in str(error)
    assert "load, radius, width, peripheral_speed" in str(error)
    assert error.key == "width" and error.value is None
    text = tw.presets.muro1993_file().read_text(encoding="utf-8").replace("kappa = 1.35", "")
    error = load_error(write(tmp_path, text, "terrain.toml"))
    assert "[terrain] missing key 'kappa' [-]" in str(error)
    assert "needs kc1, kphi1, n1, kc2, kphi2, n2, lam, kappa, v0, ca, tan_phi, a, c0, c1, c2; " in str(error)
    assert "it may also have rate_speed_min, rate_speed_max)" in str(error)


def test_unknown_key_suggests_the_closest(tmp_path):
    path = write(tmp_path, GOOD_WHEEL.replace("radius", "raduis"))
    error = load_error(path)
    assert "[wheel] unknown key 'raduis' = 0.16; did you mean 'radius'?" in str(error)
    assert (error.key, error.value) == ("raduis", 0.16)
    text = tw.presets.muro1993_file().read_text(encoding="utf-8").replace("kphi1 =", "kph1 =")
    error = load_error(write(tmp_path, text, "terrain.toml"))
    assert "[terrain] unknown key 'kph1' = 4.95; did you mean 'kphi1'?" in str(error)


def test_unknown_top_level_key(tmp_path):
    error = load_error(write(tmp_path, GOOD_WHEEL.replace("[wheel]", "[wheels]")))
    assert "unknown top-level key 'wheels'; did you mean 'wheel'?" in str(error)


def test_non_number(tmp_path):
    error = load_error(write(tmp_path, GOOD_WHEEL.replace("0.16", '"16 cm"')))
    assert "[wheel] radius = '16 cm': expected a number [m]" in str(error)
    assert (error.key, error.value) == ("radius", "16 cm")
    error = load_error(write(tmp_path, GOOD_WHEEL.replace("0.16", "true")))
    assert "radius = True: expected a number" in str(error)


def test_value_out_of_range(tmp_path):
    error = load_error(write(tmp_path, GOOD_WHEEL.replace("0.16", "-0.16")))
    assert "wheel.radius = -0.16 is invalid: must be finite and > 0" in str(error)
    assert (error.key, error.value) == ("radius", -0.16)
    text = tw.presets.muro1993_file().read_text(encoding="utf-8").replace("n1 = 0.809", "n1 = 2.5")
    error = load_error(write(tmp_path, text, "terrain.toml"))
    assert "terrain.n1 = 2.5 is invalid: must be in (0, 2]" in str(error) and "(paper units)" in str(error)
    assert error.key == "n1"


def test_nan_is_out_of_range(tmp_path):
    error = load_error(write(tmp_path, GOOD_WHEEL.replace("0.16", "nan")))
    assert "wheel.radius = nan is invalid" in str(error)


def test_bad_unit_system(tmp_path):
    error = load_error(write(tmp_path, GOOD_WHEEL.replace('"si"', '"imperial"')))
    assert "units = 'imperial': expected \"si\" or \"paper\"" in str(error)


def test_table_that_is_not_a_table(tmp_path):
    error = load_error(write(tmp_path, 'units = "si"\nwheel = 3\n'))
    assert "wheel = 3: expected a table [wheel]" in str(error)


def test_file_without_tables(tmp_path):
    error = load_error(write(tmp_path, 'units = "si"\n'))
    assert "no [wheel] or [terrain] table" in str(error)


def test_missing_file(tmp_path):
    error = load_error(tmp_path / "absent.toml")
    assert "cannot read the file" in str(error)


def test_paper_units_are_converted(tmp_path):
    path = write(tmp_path, GOOD_WHEEL.replace('"si"', '"paper"').replace("1520.0", "1.52").replace("0.16", "16.0"))
    wheel = tw.load_wheel(path)
    assert wheel.load == pytest.approx(1520.0) and wheel.radius == pytest.approx(0.16)
    assert wheel.width == pytest.approx(0.095e-2)  # the file said 0.095 cm


def test_units_are_required(tmp_path):
    # without it, a file in the paper's units (16 cm) would be read as SI (16 m) and give a plausible-looking answer
    text = GOOD_WHEEL.replace('units = "si"\n', "").replace("0.16", "16.0")
    error = load_error(write(tmp_path, text))
    assert 'no units: add units = "si" (N, m, Pa, m/s) or units = "paper" (kN, cm, kPa, cm/s)' in str(error)
    assert error.key == "units" and error.value is None
