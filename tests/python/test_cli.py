# SPDX-License-Identifier: MIT
"""The ``terrawheel`` command line."""

import csv
import enum
import io
import json
import math
import os
import pathlib
import re
import shutil
import struct
import subprocess
import sys

import numpy as np
import pytest

import terrawheel as tw
from terrawheel.cli import TABLE_COLUMNS, glossary_markdown, main

FIELDS = [field.name for field in tw.result_fields]


def run(capsys, *args):
    """main(args) -> (exit status, stdout, stderr)."""
    status = main(list(args))
    out, err = capsys.readouterr()
    return status, out, err


def data_lines(stream):
    """The lines of a CSV after its '# ' metadata."""
    return [line for line in stream if not line.startswith("#")]


def unit_of(document, name):
    """The unit of a column of a JSON output, from its Table Schema."""
    return {field["name"]: field for field in document["schema"]["fields"]}[name].get("unit")


def table_rows(out):
    """The data rows of a printed table: after the two header lines, up to the blank line before the summary."""
    lines = out.splitlines()
    return lines[2:lines.index("")]


def test_default_sweep_prints_61_rows(capsys):
    status, out, err = run(capsys, "sweep")
    assert status == 0 and err == ""
    header, units = out.splitlines()[:2]
    assert header.split() == list(TABLE_COLUMNS)
    assert units.split()[:3] == ["[-]", "[rad]", "[rad]"]
    rows = table_rows(out)
    assert len(rows) == 61
    assert rows[0].split()[0] == "0" and rows[-1].split()[0] == "0.6"
    assert len(rows[10].split()) == len(TABLE_COLUMNS)  # 10 %: converged, every column
    assert rows[-1].split()[1:] == ["traction", "limit"]  # 60 %: past the end of the branch, where Td = -W
    widths = {len(row) for row in rows if "limit" not in row}
    assert len(widths) == 1  # aligned
    assert re.search(r"^optimum slip \(max E4\): 0\.\d+   Td_opt = [\d.]+ N   E4max = [\d.]+ W$", out, re.M)
    assert re.search(r"^Td_max = [\d.]+ N at slip 0\.\d+$", out, re.M)
    converged = sum(len(row.split()) > 3 for row in rows)
    assert f"{converged} of 61 points converged; {61 - converged} traction limit" in out
    assert re.search(r"^the equilibrium branch ends at slip 0\.53572$", out, re.M)


def test_paper_units(capsys):
    status, out, _ = run(capsys, "sweep", "--paper-units", "--slip-max", "0.1")
    assert status == 0
    units = out.splitlines()[1].split()
    assert units[:4] == ["[%]", "[deg]", "[deg]", "[kN]"] and "[kN" in units and "[cm]" in units
    rows = table_rows(out)
    assert [row.split()[0] for row in rows] == [str(k) for k in range(11)]  # slip in %
    theta_f_deg = float(rows[10].split()[1])
    assert theta_f_deg == pytest.approx(math.degrees(tw.Solver(*tw.presets.muro1993()).solve(0.1).theta_f),
                                        rel=1e-4)
    assert re.search(r"^optimum slip \(max E4\): [\d.]+ %   Td_opt = [\d.]+ kN   E4max = [\d.]+ kN cm/s$", out, re.M)


def test_csv_output(capsys, tmp_path):
    path = tmp_path / "out.csv"
    status, out, _ = run(capsys, "sweep", "--csv", str(path))
    assert status == 0 and len(table_rows(out)) == 61  # the table is still printed
    with open(path, newline="", encoding="utf-8") as stream:
        rows = list(csv.DictReader(data_lines(stream)))
    assert len(rows) == 61
    assert list(rows[0]) == [f.name for f in tw.result_fields] + ["status", "warnings"]
    assert rows[10]["status"] == "converged" and float(rows[10]["slip"]) == 0.1 and rows[10]["warnings"] == ""
    expected = tw.Solver(*tw.presets.muro1993()).solve(0.1)
    assert float(rows[10]["td"]) == pytest.approx(expected.td, rel=1e-8)
    assert rows[-1]["status"] == "traction limit" and rows[-1]["td"] == "" and rows[-1]["slip"] == "0.6"


def test_csv_to_stdout_replaces_the_table(capsys):
    status, out, _ = run(capsys, "sweep", "--csv", "-", "--slip-max", "0.05", "--paper-units")
    assert status == 0
    rows = list(csv.DictReader(data_lines(io.StringIO(out))))
    assert len(rows) == 6 and float(rows[5]["slip"]) == pytest.approx(5.0)
    assert "td" in rows[0] and "# td [kN]: Td, " in out


def test_json_output(capsys, tmp_path):
    path = tmp_path / "out.json"
    assert run(capsys, "sweep", "--json", str(path))[0] == 0
    document = json.loads(path.read_text(encoding="utf-8"))
    assert document["units"] == "si" and unit_of(document, "td") == "N"
    points = document["data"]
    assert len(points) == 61 and set(points[0]) == {"status", "warnings", *FIELDS} and points[0]["warnings"] == []
    assert points[10]["status"] == "converged" and points[10]["slip"] == 0.1
    assert points[-1]["status"] == "traction limit" and points[-1]["td"] is None and points[-1]["slip"] == 0.6
    assert 0.05 < document["optimum"]["slip"] < 0.15 and document["optimum"]["td"] > 0
    assert document["td_max"]["td"] >= max(p["td"] for p in points if p["td"] is not None)


def test_csv_json_and_the_dataframe_name_the_columns_alike_with_their_units_in_the_metadata(capsys, tmp_path):
    import pandas as pd

    slips = ["--slip-min", "0.3", "--slip-max", "0.6", "--slip-step", "0.05"]  # the last points fail
    assert run(capsys, "sweep", *slips, "--csv", str(tmp_path / "out.csv"), "--json", str(tmp_path / "out.json"))[0] == 0
    frame = tw.Solver(*tw.presets.muro1993()).sweep(np.round(0.3 + 0.05 * np.arange(7), 12)).to_dataframe()
    from_csv = pd.read_csv(tmp_path / "out.csv", comment="#")
    from_json = pd.read_json(tmp_path / "out.json", orient="table", precise_float=True)  # as the README shows
    assert list(from_csv.columns) == list(from_json.columns) == [*FIELDS, "status", "warnings"]
    assert set(from_csv.columns) <= set(frame.columns)
    for name in FIELDS:
        np.testing.assert_array_equal(from_csv[name], frame[name], err_msg=name)
        np.testing.assert_array_equal(from_json[name], frame[name], err_msg=name)
    assert from_json["td"].isna().any() and (from_json["status"] == frame["status"].astype(str)).all()
    assert from_json["warnings"].map(len).sum() == 0
    # the units: the CSV's '# name [unit]: ...' lines and the JSON's schema say what df.attrs["units"] says
    meta = dict(re.match(r"# (\w+) \[([^]]*)\]:", line).groups()
                for line in (tmp_path / "out.csv").read_text(encoding="utf-8").splitlines()
                if re.match(r"# \w+ \[", line))
    document = json.loads((tmp_path / "out.json").read_text(encoding="utf-8"))
    assert {name: meta[name] for name in FIELDS} == {name: unit_of(document, name) for name in FIELDS} \
        == {name: frame.attrs["units"][name] for name in FIELDS}


def test_json_to_stdout_in_paper_units(capsys):
    status, out, _ = run(capsys, "sweep", "--json", "-", "--paper-units", "--slip-max", "0.02")
    assert status == 0
    document = json.loads(out)
    assert document["units"] == "paper" and unit_of(document, "td") == "kN"
    assert [p["slip"] for p in document["data"]] == pytest.approx([0.0, 1.0, 2.0])


def test_solve_prints_one_state(capsys):
    status, out, _ = run(capsys, "solve", "--slip", "0.1")
    assert status == 0
    lines = dict(line.split(None, 1) for line in out.splitlines())
    assert lines["status"] == "converged"
    assert set(FIELDS) <= set(lines)
    expected = tw.Solver(*tw.presets.muro1993()).solve(0.1)
    assert float(lines["td"].split()[0]) == pytest.approx(expected.td, rel=1e-4)
    assert lines["td"].split()[1] == "N"


def test_solve_json(capsys):
    status, out, _ = run(capsys, "solve", "--slip", "0.1", "--json", "-", "--load", "2000")
    assert status == 0
    point = json.loads(out)["data"][0]
    assert point["status"] == "converged" and point["load"] == 2000.0


def test_solve_without_equilibrium_exits_1(capsys):
    status, out, err = run(capsys, "solve", "--slip", "0.6")
    assert status == 1 and out == ""
    assert "no equilibrium at slip 0.6" in err and "Td reaches the bound" in err and "Traceback" not in err


def test_wheel_options_and_files(capsys, tmp_path):
    wheel, terrain = tw.presets.muro1993()
    tw.save_parameters(tmp_path / "wheel.toml", wheel=wheel)
    tw.save_parameters(tmp_path / "terrain.toml", terrain=terrain, units="paper")
    status, out, _ = run(capsys, "solve", "--slip", "0.1", "--wheel", str(tmp_path / "wheel.toml"),
                         "--terrain", str(tmp_path / "terrain.toml"), "--radius", "0.2", "--json", "-")
    assert status == 0
    point = json.loads(out)["data"][0]
    wheel.radius = 0.2
    assert point["td"] == pytest.approx(tw.Solver(wheel, terrain).solve(0.1).td, rel=1e-9)
    status, out, _ = run(capsys, "sweep", "--load", "1000", "--width", "0.1", "--speed", "0.1", "--slip-max",
                         "0.02", "--json", "-", "--threads", "1")
    assert status == 0 and json.loads(out)["data"][0]["load"] == 1000.0


def test_warnings_are_shown(capsys, tmp_path):
    """A terrain whose rate law was measured up to 1 cm/s only: the entry loads the soil faster (3.9 cm/s)."""
    terrain = tw.Terrain.from_dict({**tw.presets.muro1993_terrain().to_dict(), "rate_speed_min": 0.001,
                                    "rate_speed_max": 0.01})
    path = tmp_path / "terrain.toml"
    tw.save_parameters(path, terrain=terrain)
    status, out, _ = run(capsys, "sweep", "--terrain", str(path), "--slip-max", "0.6", "--threads", "1")
    converged = int(re.search(r"^(\d+) of 61 points converged", out, re.M).group(1))
    assert status == 0 and re.search(rf"^warnings: {converged} rate law extrapolated$", out, re.M)
    status, out, _ = run(capsys, "solve", "--terrain", str(path), "--slip", "0.1")
    assert status == 0 and "\nwarnings" in out and out.splitlines()[1].split(None, 1) == ["warnings",
                                                                                          "rate law extrapolated"]
    status, out, _ = run(capsys, "solve", "--terrain", str(path), "--slip", "0.1", "--json", "-")
    assert json.loads(out)["data"][0]["warnings"] == ["rate law extrapolated"]
    status, out, _ = run(capsys, "solve", "--slip", "0.1")  # the paper's terrain: the range is unknown
    assert "warnings" not in out


def test_failed_points_show_their_status(capsys):
    status, out, err = run(capsys, "sweep", "--slip-min", "0.9", "--slip-max", "1.1", "--slip-step", "0.1")
    assert status == 1 and "no point of the 3 converged" in err  # nothing to use: a nonzero exit
    rows = table_rows(out)
    assert [row.split()[0] for row in rows] == ["0.9", "1", "1.1"]
    assert rows[0].split()[1:] == ["traction", "limit"]
    assert rows[1].split()[1:] == ["invalid", "input"] == rows[2].split()[1:]
    assert "0 of 3 points converged; 1 traction limit; 2 invalid input" in out


@pytest.mark.parametrize(
    "args,message",
    [
        (["sweep", "--slip-step", "0"], "--slip-step must be > 0"),
        (["sweep", "--slip-min", "0.5", "--slip-max", "0.1"], "is below --slip-min"),
        (["sweep", "--slip-max", "nan"], "must be finite"),
        (["sweep", "--load", "-1"], "wheel.load = -1 is invalid"),
        (["sweep", "--radius", "0"], "wheel.radius = 0 is invalid"),
        (["sweep", "--threads", "0"], "expected an integer >= 1"),
        (["sweep", "--threads", "two"], "expected an integer >= 1"),
        (["sweep", "--slip-step", "abc"], "invalid float value"),
        (["sweep", "--frobnicate"], "unrecognized arguments"),
        (["sweep", "--terrain", "absent.toml"], "absent.toml: cannot read the file"),
        (["solve"], "the following arguments are required: --slip"),
        (["solve", "--slip", "1.5"], "slip = 1.5 is invalid"),
        (["explode"], "invalid choice"),
        ([], "the following arguments are required"),
    ],
)
def test_bad_arguments_exit_2(capsys, args, message):
    status, out, err = run(capsys, *args)
    assert status == 2
    assert message in err and "Traceback" not in err


def test_bad_parameter_file_exits_2(capsys, tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text('units = "si"\n[terrain]\nkc1 = 1.0\n', encoding="utf-8")
    status, _, err = run(capsys, "sweep", "--terrain", str(path))
    assert status == 2 and "[terrain] missing key 'kphi1'" in err
    status, _, err = run(capsys, "sweep", "--wheel", str(path))
    assert status == 2 and "missing key" in err


def test_unwritable_output_exits_2(capsys, tmp_path):
    status, _, err = run(capsys, "sweep", "--slip-max", "0", "--csv", str(tmp_path / "absent" / "out.csv"))
    assert status == 2 and "cannot write" in err


class Terminal(io.StringIO):
    """A captured stream that claims to be a terminal."""

    def isatty(self):
        return True


def test_progress_bar_on_a_terminal(capsys, monkeypatch):
    terminal = Terminal()
    monkeypatch.setattr(sys, "stderr", terminal)
    status, out, _ = run(capsys, "sweep", "--slip-max", "0.3", "--slip-step", "0.001", "--threads", "1")
    assert status == 0 and len(table_rows(out)) == 301
    bar = terminal.getvalue()
    assert "301/301" in bar  # drawn (the sweep reports when it is done)
    assert bar.rstrip(" ").endswith("\r")  # then erased


def test_help_and_version(capsys):
    status, out, _ = run(capsys, "--help")
    assert status == 0 and "sweep" in out and "solve" in out
    status, out, _ = run(capsys, "--version")
    assert status == 0 and out.strip() == f"terrawheel {tw.__version__}"


def test_python_dash_m():
    done = subprocess.run([sys.executable, "-m", "terrawheel", "sweep", "--slip-max", "0.02"], capture_output=True,
                          text=True, timeout=120, check=False)
    assert done.returncode == 0, done.stderr
    assert len(table_rows(done.stdout)) == 3 and done.stderr == ""  # no progress bar when stderr is not a terminal
    done = subprocess.run([sys.executable, "-m", "terrawheel", "sweep", "--load", "-1"], capture_output=True,
                          text=True, timeout=120, check=False)
    assert done.returncode == 2 and "wheel.load = -1 is invalid" in done.stderr and "Traceback" not in done.stderr


def test_console_script():
    # installed next to the interpreter (the environment's bin directory need not be on PATH)
    script = shutil.which("terrawheel", path=os.pathsep.join([os.path.dirname(sys.executable),
                                                              os.environ.get("PATH", "")]))
    assert script is not None, "the terrawheel console script is not installed"
    done = subprocess.run([script, "solve", "--slip", "0.1"], capture_output=True, text=True, timeout=120,
                          check=False)
    assert done.returncode == 0 and "converged" in done.stdout


# --- what the outputs mean, where they came from


def test_fields_lists_every_output_with_symbol_unit_and_meaning(capsys):
    status, out, _ = run(capsys, "fields")
    assert status == 0
    outputs, diagnostics = out.split("\ndiagnostics:\n")
    lines = outputs.splitlines()
    assert [line.split()[0] for line in lines] == FIELDS
    assert [line.split()[0] for line in diagnostics.splitlines()] == [f.name for f in tw.diagnostic_fields]
    ed = next(line for line in lines if line.startswith("ed "))
    assert ed.split()[1:3] == ["ed", "[m]"] and "not the paper's efficiency Ed" in ed
    status, out, _ = run(capsys, "fields", "--paper-units")
    assert next(line for line in out.splitlines() if line.startswith("td ")).split()[1:3] == ["Td", "[kN]"]


def test_glossary_in_the_docs_is_generated_from_the_table(capsys):
    status, out, _ = run(capsys, "fields", "--markdown")
    assert status == 0 and out == glossary_markdown()
    page = pathlib.Path(__file__).parents[2] / "docs" / "glossary.md"
    assert page.read_text(encoding="utf-8") == out, "regenerate: terrawheel fields --markdown > docs/glossary.md"
    assert "`ed` is the **eccentricity**" in out and "`efficiency` here" in out
    for name in ("status", "warnings", "iterations", "residual_vertical", "residual_exit", "residual_td"):
        assert f"| `{name}` |" in out


def test_sweep_help_explains_the_columns(capsys):
    status, out, _ = run(capsys, "sweep", "--help")
    assert status == 0
    for name in TABLE_COLUMNS:
        field = next(f for f in tw.result_fields if f.name == name)
        assert re.search(rf"^  {name} +{re.escape(field.symbol)} +\[{re.escape(field.unit)}\] +", out, re.M), name
    assert "terrawheel fields" in out


def test_outputs_record_inputs_options_and_version(capsys, tmp_path):
    status, out, _ = run(capsys, "solve", "--slip", "0.1", "--json", "-", "--load", "2000",
                         "--rut-plate", "contact-length")
    assert status == 0
    document = json.loads(out)
    assert document["terrawheel"] == tw.__version__
    assert document["wheel"]["load"] == 2000.0 and document["input_units"]["wheel"]["load"] == "N"
    known = {key: value for key, value in tw.presets.muro1993_terrain().to_dict().items() if not math.isnan(value)}
    assert document["terrain"] == known and "rate_speed_max" not in known  # an unknown range is left out
    assert document["options"]["rut_plate"] == "CONTACT_LENGTH"
    assert document["options"]["switch_point"] == "MAX_DEFORMATION"
    assert document["options"]["slip_sinkage_steps"] == 100
    assert {f["name"]: f for f in document["schema"]["fields"]}["efficiency"]["symbol"] == "Ed"
    path = tmp_path / "out.csv"
    assert run(capsys, "sweep", "--slip-max", "0.02", "--csv", str(path), "--paper-units")[0] == 0
    meta = [line for line in path.read_text(encoding="utf-8").splitlines() if line.startswith("# ")]
    assert meta[0] == f"# terrawheel {tw.__version__}, paper units"
    assert meta[1].startswith("# wheel (SI): load = 1520.0 N, radius = 0.16 m")
    assert "rut_plate = WHEEL_ADVANCE" in meta[3]
    assert any(m.startswith("# ed [cm]: ed, eccentricity") for m in meta)
    assert any(m.startswith("# efficiency [%]: Ed, tractive power efficiency") for m in meta)
    import pandas as pd

    df = pd.read_csv(path, comment="#")
    assert len(df) == 3 and list(df.columns)[0] == "slip"


# --- model options as flags


def test_every_model_option_is_a_flag(capsys):
    _, out, _ = run(capsys, "solve", "--help")
    defaults = tw.ModelOptions()
    for name in tw.ModelOptions.fields:
        assert "--" + name.replace("_", "-") in out, name
        value = getattr(defaults, name)
        if isinstance(value, enum.Enum):
            for member in type(value):
                assert member.name.lower().replace("_", "-") in out


@pytest.mark.parametrize("name", [n for n in tw.ModelOptions.fields if n != "slip_sinkage_steps"])
def test_option_flags_give_the_solver_those_options(capsys, name):
    default = getattr(tw.ModelOptions(), name)
    other = next(m for m in type(default) if m != default)
    status, out, _ = run(capsys, "solve", "--slip", "0.05", "--json", "-",
                         "--" + name.replace("_", "-"), other.name.lower().replace("_", "-"))
    expected = tw.Solver(*tw.presets.muro1993(), tw.ModelOptions(**{name: other})).try_solve(0.05)
    if expected.converged:
        assert status == 0
        document = json.loads(out)
        assert document["options"][name] == other.name
        assert document["data"][0]["td"] == pytest.approx(expected.td, rel=1e-9)
    else:
        assert status == 1


def test_literal_sum_steps_flag(capsys):
    status, out, _ = run(capsys, "solve", "--slip", "0.1", "--json", "-", "--slip-sinkage", "literal-sum",
                         "--slip-sinkage-steps", "10")
    assert status == 0
    options = tw.ModelOptions(slip_sinkage=tw.SlipSinkage.LITERAL_SUM, slip_sinkage_steps=10)
    expected = tw.Solver(*tw.presets.muro1993(), options).solve(0.1)
    assert json.loads(out)["data"][0]["ss"] == pytest.approx(expected.ss, rel=1e-9)
    status, _, err = run(capsys, "solve", "--slip", "0.1", "--slip-sinkage-steps", "0")
    assert status == 2 and "options.slip_sinkage_steps = 0 is invalid" in err
    status, _, err = run(capsys, "solve", "--slip", "0.1", "--switch-point", "middle")
    assert status == 2 and "invalid choice: 'middle'" in err


# --- parameter files: one flag for both tables, no table silently ignored


def test_params_reads_both_tables(capsys, tmp_path):
    wheel, terrain = tw.presets.muro1993()
    wheel.radius, terrain.kc1 = 0.2, 2 * terrain.kc1
    tw.save_parameters(tmp_path / "case.toml", wheel, terrain, units="paper")
    status, out, err = run(capsys, "solve", "--slip", "0.1", "--params", str(tmp_path / "case.toml"), "--json", "-")
    assert status == 0 and err == ""
    document = json.loads(out)
    assert document["wheel"]["radius"] == pytest.approx(0.2)
    assert document["terrain"]["kc1"] == pytest.approx(terrain.kc1)
    assert document["data"][0]["td"] == pytest.approx(tw.Solver(wheel, terrain).solve(0.1).td, rel=1e-9)


def test_an_ignored_table_is_warned_about(capsys, tmp_path):
    wheel, terrain = tw.presets.muro1993()
    wheel.radius = 0.2
    path = tmp_path / "case.toml"
    tw.save_parameters(path, wheel, terrain)
    status, out, err = run(capsys, "solve", "--slip", "0.1", "--terrain", str(path), "--json", "-")
    assert status == 0
    assert f"warning: the [wheel] table of {path} is ignored (--params {path} reads both)" in err
    assert json.loads(out)["wheel"]["radius"] == 0.16  # the paper's wheel, as the warning says
    tw.save_parameters(tmp_path / "soil.toml", terrain=terrain)
    status, _, err = run(capsys, "solve", "--slip", "0.1", "--params", str(tmp_path / "soil.toml"))
    assert status == 0 and "has no [wheel] table: the paper's wheel is used" in err
    status, _, err = run(capsys, "solve", "--slip", "0.1", "--params", str(path), "--wheel", str(path))
    assert status == 2 and "--params reads both tables" in err


def test_file_without_units_is_refused(capsys, tmp_path):
    path = tmp_path / "cm.toml"
    path.write_text("[wheel]\nload = 1.52\nradius = 16.0\nwidth = 9.5\nperipheral_speed = 7.07\n", encoding="utf-8")
    status, out, err = run(capsys, "sweep", "--wheel", str(path))
    assert status == 2 and out == "" and "no units: add units = " in err


# --- outputs


def test_csv_and_json_cannot_both_take_stdout(capsys):
    status, out, err = run(capsys, "sweep", "--csv", "-", "--json", "-")
    assert status == 2 and out == "" and "--csv - and --json - would both write to stdout" in err


def test_plot_writes_a_figure(capsys, tmp_path):
    path = tmp_path / "sweep.png"
    status, out, _ = run(capsys, "sweep", "--slip-max", "0.3", "--plot", str(path))
    assert status == 0 and len(table_rows(out)) == 31
    data = path.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    width, height = struct.unpack(">II", data[16:24])
    assert width > 600 and height > 400
    status, _, err = run(capsys, "sweep", "--slip-max", "0", "--plot", str(tmp_path / "absent" / "x.png"))
    assert status == 2 and "cannot write" in err
