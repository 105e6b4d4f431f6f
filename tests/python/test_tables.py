# SPDX-License-Identifier: MIT
"""One table per concept drives every view of it: the enums of options.hpp (bindings, stubs, validation) and
the result fields of results.hpp (docstrings, command line, glossary)."""

import ast
import enum
import pathlib

import pytest

import terrawheel as tw

STUBS = pathlib.Path(tw.__file__).with_name("_core.pyi")
OPTION_ENUMS = [type(getattr(tw.ModelOptions(), name)) for name in tw.ModelOptions.fields
                if isinstance(getattr(tw.ModelOptions(), name), enum.Enum)]


def stub_enums():
    """class name -> {member: value} of the enums in _core.pyi."""
    out = {}
    for node in ast.parse(STUBS.read_text(encoding="utf-8")).body:
        if isinstance(node, ast.ClassDef) and any(getattr(b, "attr", None) in ("Enum", "IntEnum") for b in node.bases):
            out[node.name] = {stmt.targets[0].id: stmt.value.value for stmt in node.body
                              if isinstance(stmt, ast.Assign)}
    return out


def test_every_option_is_an_enum_of_its_table_or_the_step_count():
    assert len(OPTION_ENUMS) == len(tw.ModelOptions.fields) - 1  # all but slip_sinkage_steps
    assert tw.CompactionFactor in OPTION_ENUMS


@pytest.mark.parametrize("cls", OPTION_ENUMS, ids=lambda c: c.__name__)
def test_enum_bindings_and_stubs_follow_the_table(cls):
    members = {m.name: m.value for m in cls}
    assert list(members.values()) == list(range(len(members)))  # values in table order, from 0
    assert stub_enums()[cls.__name__] == members
    doc = cls.__doc__
    for m in cls:
        assert m.__doc__ and m.__doc__ != doc  # each value has its own meaning
        assert f"{m.name}\n    {m.__doc__}" in doc  # and the class docstring lists it
    # the option's field is documented by the table's summary (validate() is tested in tests/cpp/test_options.cpp)
    field = next(name for name in tw.ModelOptions.fields if type(getattr(tw.ModelOptions(), name)) is cls)
    assert getattr(tw.ModelOptions, field).__doc__ == doc.split("\n")[0]


def test_stub_lists_exactly_the_bound_enums():
    others = ("Status", "Domain", "PaperSpeed", "Sensitivities", "SkidTransition")
    bound = {cls.__name__ for cls in OPTION_ENUMS} | set(others)
    assert set(stub_enums()) == bound
    for name in others:
        assert stub_enums()[name] == {m.name: m.value for m in getattr(tw, name)}


def test_result_fields_have_unit_symbol_and_description():
    assert tw.result_fields[0]._fields == ("name", "unit", "symbol", "description")
    for field in tw.result_fields:
        assert field.unit and field.symbol and field.description
        doc = getattr(tw.Result, field.name).__doc__
        assert doc == f"{field.symbol} [{field.unit}]: {field.description}."
        assert f"{field.name} : float\n    {doc}" in tw.Result.__doc__


def test_eccentricity_and_efficiency_cannot_be_confused():
    fields = {field.name: field for field in tw.result_fields}
    assert fields["ed"].symbol == "ed" and fields["ed"].unit == "m"
    assert fields["efficiency"].symbol == "Ed" and fields["efficiency"].unit == "-"
    assert "not the paper's efficiency Ed" in fields["ed"].description and "`efficiency`" in fields["ed"].description
    assert "not the eccentricity `ed`" in fields["efficiency"].description


def test_stub_result_lists_every_field():
    tree = ast.parse(STUBS.read_text(encoding="utf-8"))
    result = next(node for node in tree.body if isinstance(node, ast.ClassDef) and node.name == "Result")
    annotated = [stmt.target.id for stmt in result.body if isinstance(stmt, ast.AnnAssign)]
    assert [name for name in annotated if name in {f.name for f in tw.result_fields}] == \
        [f.name for f in tw.result_fields]


def test_fuzz_seeds_follow_the_tables(tmp_path):
    """fuzz/make_corpus.py reads the records' byte layout from the engine's field tables: the same fields in the
    same order as the bound records, and the committed seeds are what it writes now."""
    import importlib.util
    import subprocess
    import sys
    root = pathlib.Path(__file__).resolve().parents[2]
    spec = importlib.util.spec_from_file_location("make_corpus", root / "fuzz" / "make_corpus.py")
    corpus = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(corpus)
    records = dict(corpus.RECORDS)
    wheel, terrain = tw.presets.muro1993()
    for prefix, cls in [("options", tw.ModelOptions), ("numerics", tw.NumericalOptions), ("wheel", tw.Wheel),
                        ("terrain", tw.Terrain)]:
        assert [name for name, _ in records[prefix]] == list(cls.fields)
        example = {"wheel": wheel, "terrain": terrain}.get(prefix) or cls()
        for name, kind in records[prefix]:
            v = getattr(example, name)
            assert kind == ("enum" if isinstance(v, enum.Enum) else "int" if isinstance(v, int) else "double"), name
    subprocess.run([sys.executable, str(root / "fuzz" / "make_corpus.py"), str(tmp_path)], check=True,
                   capture_output=True)
    committed = {p.name: p.read_bytes() for p in (root / "fuzz" / "corpus").glob("*.bin")}
    written = {p.name: p.read_bytes() for p in tmp_path.glob("*.bin")}
    assert written == committed, "run python3 fuzz/make_corpus.py after a change of a record's fields"
