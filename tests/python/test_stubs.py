# SPDX-License-Identifier: MIT
"""The stubs of the table-driven classes are generated (tools/gen_stubs.py), the hand-written ones have the arguments
of their bindings, and every public callable has a signature with named arguments and a help() free of pybind11's
internals."""

import ast
import enum
import importlib
import importlib.util
import inspect
import pathlib
import pydoc

import pytest

import terrawheel as tw
from terrawheel import _core

ROOT = pathlib.Path(__file__).resolve().parents[2]
SUBPACKAGES = ["terrawheel.laws", "terrawheel.units", "terrawheel.presets", "terrawheel.soils", "terrawheel.identify",
               "terrawheel.validation", "terrawheel.plot"]


def gen_stubs():
    spec = importlib.util.spec_from_file_location("gen_stubs", ROOT / "tools" / "gen_stubs.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_committed_stubs_are_the_generated_ones():
    gen = gen_stubs()
    text = gen.STUBS.read_text(encoding="utf-8")
    classes = gen.generated(_core)
    assert {"Wheel", "Terrain", "ModelOptions", "NumericalOptions", "TableBox", "Status", "Warning"} <= set(classes)
    assert gen.rewrite(text, classes) == text, "run: python tools/gen_stubs.py"
    init = gen.INIT.read_text(encoding="utf-8")
    assert gen.rewrite_init(init, gen.reading_enums(_core)) == init, "run: python tools/gen_stubs.py"


def test_a_new_reading_needs_no_edit_of_the_stubs_or_the_exports():
    """A class of the tables missing from the stubs is written after the generated ones, and the enum of a new
    reading is exported by the package (here: SwitchPoint taken out of both and written back)."""
    gen = gen_stubs()
    text = gen.STUBS.read_text(encoding="utf-8")
    start = text.index("class SwitchPoint(")
    end = text.index("\nclass ", start + 1)
    without = text[:start] + text[end + 1:]
    classes = gen.generated(_core)
    written = gen.rewrite(without, classes)
    assert "class SwitchPoint(" in written and gen.rewrite(written, classes) == written
    assert gen.rewrite(text, classes) == text
    init = gen.INIT.read_text(encoding="utf-8")
    names = gen.reading_enums(_core)
    assert "SwitchPoint" in names and len(names) == len(tw.ModelOptions.fields) - 1  # all but slip_sinkage_steps
    assert set(names) <= set(tw.__all__) and all(getattr(tw, n) is getattr(_core, n) for n in names)
    stale = gen.rewrite_init(init, names[1:])
    assert '"SwitchPoint"' not in stale.split(gen.READINGS_BEGIN)[1]
    assert gen.rewrite_init(stale, names) == init


RETURNED_ONLY = (tw.Result, tw.WongReeceResult)  # made by solves; their classes have no constructor to call


def public_callables():
    """(qualified name, object) of every public function, class and method of terrawheel and its subpackages."""
    seen = set()
    for module_name in ["terrawheel"] + SUBPACKAGES:
        module = importlib.import_module(module_name)
        for name in getattr(module, "__all__", None) or [n for n in dir(module) if not n.startswith("_")]:
            obj = getattr(module, name)
            if inspect.ismodule(obj) or not callable(obj) or id(obj) in seen:
                continue
            seen.add(id(obj))
            if isinstance(obj, type) and issubclass(obj, (BaseException, enum.Enum)):
                continue  # built by the library or by value: Python gives them no signature of their own
            if obj not in RETURNED_ONLY:
                yield f"{module_name}.{name}", obj
            if isinstance(obj, type):
                for attr, member in vars(obj).items():
                    if not attr.startswith("_") and callable(getattr(obj, attr)):
                        yield f"{module_name}.{name}.{attr}", getattr(obj, attr)


CALLABLES = list(public_callables())


@pytest.mark.parametrize("name, obj", CALLABLES, ids=[name for name, _ in CALLABLES])
def test_every_public_callable_has_a_clean_signature(name, obj):
    signature = str(inspect.signature(obj))
    assert "Supports" not in signature and "pybind11" not in signature, signature
    doc = pydoc.render_doc(obj, renderer=pydoc.plaintext)
    assert "pybind11_detail" not in doc and "typing.Supports" not in doc


def test_core_functions_and_record_classes_have_named_arguments():
    assert str(inspect.signature(tw.slip_ratio)) == "(travel_speed, peripheral_speed)"
    assert list(inspect.signature(tw.TableBox).parameters) == list(tw.TableBox.fields)
    assert str(inspect.signature(tw.Result.derivative)) == "(self, output, wrt)"
    help_text = pydoc.render_doc(tw.slip_ratio, renderer=pydoc.plaintext)
    assert "slip_ratio(travel_speed, peripheral_speed)" in help_text and "\n--\n" not in help_text


def stub_parameters(function):
    """The parameter names of a function of the stubs, as inspect.signature names them (self and cls left out)."""
    a = function.args
    names = [x.arg for x in a.posonlyargs + a.args] + (["*" + a.vararg.arg] if a.vararg else [])
    names += [x.arg for x in a.kwonlyargs] + (["**" + a.kwarg.arg] if a.kwarg else [])
    return [n for n in names if n not in ("self", "cls")]


def runtime_parameters(obj):
    prefix = {inspect.Parameter.VAR_POSITIONAL: "*", inspect.Parameter.VAR_KEYWORD: "**"}
    names = [prefix.get(p.kind, "") + p.name for p in inspect.signature(obj).parameters.values()]
    return [n for n in names if n not in ("self", "cls")]


def stubbed_callables():
    """(name, stub function, compiled object) of every function and method the stubs of the core write out by
    name: the hand-written ones included, so that a binding whose arguments change cannot leave its stub behind."""
    tree = ast.parse((ROOT / "python" / "terrawheel" / "_core.pyi").read_text(encoding="utf-8"))
    for node in tree.body:
        if node.name.startswith("_") if hasattr(node, "name") else True:
            continue  # typing helpers of the stubs alone
        if isinstance(node, ast.FunctionDef):
            yield node.name, node, getattr(_core, node.name)
        elif isinstance(node, ast.ClassDef):
            cls = getattr(_core, node.name)
            for f in node.body:
                decorators = [ast.unparse(d) for d in getattr(f, "decorator_list", [])]
                if not isinstance(f, ast.FunctionDef) or "overload" in decorators or "property" in decorators \
                        or any(d.endswith(".setter") for d in decorators):
                    continue
                # a record's constructor is read from the class's own signature (its __init__ takes the fields)
                yield f"{node.name}.{f.name}", f, cls if f.name == "__init__" else getattr(cls, f.name)


STUBBED = list(stubbed_callables())


def test_the_stubs_name_the_core_s_public_names():
    tree = ast.parse((ROOT / "python" / "terrawheel" / "_core.pyi").read_text(encoding="utf-8"))
    named = [n.name for n in tree.body if isinstance(n, (ast.FunctionDef, ast.ClassDef)) and not n.name.startswith("_")]
    assert named and [n for n in named if not hasattr(_core, n)] == []
    assert len(STUBBED) > 60


@pytest.mark.parametrize("name, stub, obj", STUBBED, ids=[name for name, _, _ in STUBBED])
def test_every_stub_has_the_arguments_of_its_binding(name, stub, obj):
    assert stub_parameters(stub) == runtime_parameters(obj), f"{name}: fix python/terrawheel/_core.pyi"
