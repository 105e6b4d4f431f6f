# SPDX-License-Identifier: MIT
"""The release material: the licence, the citation (CITATION.cff and the README's section generated from it), the
changelog's entry for this version, and the one version in pyproject.toml shown by every view of it."""

import json
import pathlib
import re
import subprocess
import sys

import yaml

import terrawheel as tw
from terrawheel import cli

ROOT = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "tools"))
import citation  # noqa: E402

try:
    import tomllib
except ImportError:  # Python < 3.11
    import tomli as tomllib

PYPROJECT = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))
VERSION = PYPROJECT["project"]["version"]
CFF = yaml.safe_load((ROOT / "CITATION.cff").read_text(encoding="utf-8"))
CHANGELOG = (ROOT / "CHANGELOG.md").read_text(encoding="utf-8")


def test_licence_is_the_mit_text_the_package_declares():
    text = (ROOT / "LICENSE").read_text(encoding="utf-8")
    assert text.startswith("MIT License\n\nCopyright (c) 2026 The terrawheel developers\n")
    assert "THE SOFTWARE IS PROVIDED \"AS IS\", WITHOUT WARRANTY OF ANY KIND" in text
    assert PYPROJECT["project"]["license"] == {"text": "MIT"} and CFF["license"] == "MIT"
    assert "License :: OSI Approved :: MIT License" in PYPROJECT["project"]["classifiers"]


def test_citation_is_this_version_and_asks_for_the_paper():
    assert CFF["cff-version"] == "1.2.0" and CFF["type"] == "software"
    assert CFF["version"] == VERSION == tw.__version__
    paper = CFF["preferred-citation"]
    assert (paper["authors"][0]["family-names"], paper["year"], paper["journal"]) == \
        ("Muro", 1993, "Journal of Terramechanics")
    assert (paper["volume"], paper["issue"], paper["start"], paper["end"]) == (30, 5, 351, 369)
    # released on the date of this version's changelog entry
    assert re.search(rf"^## \[{re.escape(VERSION)}\] - {CFF['date-released']}$", CHANGELOG, re.M)


def test_citation_names_the_data_sets_the_validation_uses():
    """Each source the validation documents and the peer tests read is a reference, and each reference is
    used: named on the validation pages, the soil library's page or the peers' tests."""
    used = "".join((ROOT / "docs" / name).read_text(encoding="utf-8") for name in
                   ("validation.md", "validation-real.md", "soils.md", "wong_reece.md"))
    used += (ROOT / "tests" / "python" / "test_peers_braked_towed.py").read_text(encoding="utf-8")
    keys = {"Part I": "Part I", "Part II": "Part II", "Theory of Ground Vehicles": "Theory of Ground Vehicles",
            "Azimi": "Azimi", "pyTerramechanics": "pyTerramechanics", "3d-terramechanics": "3d-terramechanics",
            "Project Chrono": "Chrono"}
    references = CFF["references"]
    for reference in references:
        key = next(k for k in keys if k in reference["title"] or k in str(reference.get("authors")))
        assert keys[key] in used, f"{reference['title']} is cited but not used"
    for source, key in (("commit 11ef69df", "pyTerramechanics"), ("55a6e92b35cb7a94530e47311fd7c4767fafb835",
                                                                  "3d-terramechanics")):
        assert source in used
        assert any(key in r["title"] and source.split()[-1] == r["commit"] for r in references)


def test_readme_how_to_cite_is_generated_from_the_citation():
    assert citation.main(["--check", str(ROOT / "README.md")]) == 0
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    assert f"version {VERSION}" in readme and "*Journal of Terramechanics* 30(5), 351-369" in readme


def test_changelog_keeps_a_changelog_with_an_entry_for_this_version():
    assert CHANGELOG.startswith("# Changelog\n")
    assert "## [Unreleased]" in CHANGELOG
    entries = re.findall(r"^## \[(\d+\.\d+\.\d+)\] - (\d{4}-\d{2}-\d{2})$", CHANGELOG, re.M)
    assert entries and entries[0][0] == VERSION, f"no changelog entry for {VERSION} at the top"
    versions = [tuple(int(x) for x in v.split(".")) for v, _ in entries]
    assert versions == sorted(versions, reverse=True) and [d for _, d in entries] == sorted(
        [d for _, d in entries], reverse=True)
    # each entry: sections of Keep a Changelog's kinds, each with at least one item
    for body in re.split(r"^## \[\d+\.\d+\.\d+\].*$", CHANGELOG, flags=re.M)[1:]:
        sections = re.findall(r"^### (\w+)\n\n((?:- .*\n(?:  .*\n)*)+)", body, re.M)
        assert sections, "a version without changes"
        assert {s for s, _ in sections} <= {"Added", "Changed", "Deprecated", "Removed", "Fixed", "Security"}


def test_the_version_on_the_command_line(capsys):
    assert cli.main(["--version"]) == 0
    assert capsys.readouterr().out.strip() == f"terrawheel {VERSION}"
    console = pathlib.Path(sys.executable).parent / "terrawheel"
    shown = subprocess.run([str(console), "--version"], capture_output=True, text=True, check=True).stdout
    assert shown.strip() == f"terrawheel {VERSION}"


def test_the_version_in_every_csv_and_json_output(tmp_path, capsys):
    csv_path, json_path = tmp_path / "out.csv", tmp_path / "out.json"
    assert cli.main(["sweep", "--slip-max", "0.05", "--csv", str(csv_path), "--json", str(json_path)]) == 0
    assert csv_path.read_text(encoding="utf-8").startswith(f"# terrawheel {VERSION},")
    assert json.loads(json_path.read_text(encoding="utf-8"))["terrawheel"] == VERSION
    solve = tmp_path / "solve.json"
    assert cli.main(["solve", "--slip", "0.1", "--json", str(solve)]) == 0
    assert json.loads(solve.read_text(encoding="utf-8"))["terrawheel"] == VERSION
    capsys.readouterr()


def test_the_version_in_the_fmu_model_description():
    from fmpy import read_model_description

    fmu = ROOT / "dist" / "terrawheel_wheel.fmu"
    assert fmu.is_file(), f"{fmu} is missing: build it with `make fmu`"
    assert read_model_description(str(fmu)).version == VERSION


def test_the_cpp_version_header_is_generated_from_the_project_version():
    template = (ROOT / "cmake" / "version.hpp.in").read_text(encoding="utf-8")
    for macro, value in (("MAJOR", "@PROJECT_VERSION_MAJOR@"), ("MINOR", "@PROJECT_VERSION_MINOR@"),
                         ("PATCH", "@PROJECT_VERSION_PATCH@")):
        assert f"#define TERRAWHEEL_VERSION_{macro} {value}" in template
    assert '#define TERRAWHEEL_VERSION "@PROJECT_VERSION@"' in template
    cmake = (ROOT / "CMakeLists.txt").read_text(encoding="utf-8")
    assert "project(terrawheel VERSION ${terrawheel_version}" in cmake and "SKBUILD_PROJECT_VERSION" in cmake
