# SPDX-License-Identifier: MIT
"""Rewrites the classes of python/terrawheel/_core.pyi that the engine's tables define: every record bound from a
FieldTable (Wheel, Terrain, the options, TableBox, the soils; `bind_record`) and every enum bound from an EnumTable
(`bind_enum`), a new one appended after them; and the block of python/terrawheel/__init__.py that exports the enum
of each reading of ModelOptions. The rest of the stubs (Result, Solver, TabulatedWheel, functions) is written by hand
around them.

    python tools/gen_stubs.py           rewrite the stubs
    python tools/gen_stubs.py --check   exit 1 if they differ from what the installed module generates

tests/python/test_stubs.py runs the check.
"""

import argparse
import enum
import inspect
import math
import pathlib
import re
import sys

PACKAGE = pathlib.Path(__file__).resolve().parents[1] / "python" / "terrawheel"
STUBS = PACKAGE / "_core.pyi"
INIT = PACKAGE / "__init__.py"
READINGS_BEGIN = "# the enum of each reading of ModelOptions, from its field table (written by tools/gen_stubs.py)"
READINGS_END = "# end of the readings"
ENUM_BASES = {enum.IntFlag: "enum.IntFlag", enum.IntEnum: "enum.IntEnum", enum.Enum: "enum.Enum"}


def is_record(cls):
    return isinstance(cls, type) and isinstance(getattr(cls, "fields", None), tuple) and "__signature__" in vars(cls)


def annotation(t):
    return t.__name__


def default(value):
    if isinstance(value, enum.Enum) or (isinstance(value, float) and math.isnan(value)):
        return "..."
    return repr(value)


def record_stub(cls):
    parameters = inspect.signature(cls).parameters.values()
    types = {annotation(p.annotation) for p in parameters}
    value = types.pop() if len(types) == 1 and types <= {"float", "int"} else "Any"
    lines = [f"class {cls.__name__}:", "    fields: ClassVar[Tuple[str, ...]]"]
    if hasattr(cls, "units"):
        lines += ["    units: ClassVar[Dict[str, str]]", "    paper_units: ClassVar[Dict[str, str]]"]
    lines += [f"    {p.name}: {annotation(p.annotation)}" for p in parameters]
    lines += ["    def __init__(", "        self,", "        *,"]
    for p in parameters:
        tail = "" if p.default is inspect.Parameter.empty else f" = {default(p.default)}"
        lines.append(f"        {p.name}: {annotation(p.annotation)}{tail},")
    lines += ["    ) -> None: ...",
              f"    def to_dict(self) -> Dict[str, {value}]: ...",
              "    @classmethod",
              f"    def from_dict(cls, mapping: Mapping[str, {value}]) -> {cls.__name__}: ...",
              "    def validate(self) -> None: ..."]
    return "\n".join(lines)


def enum_stub(cls):
    base = next(name for base, name in ENUM_BASES.items() if issubclass(cls, base))
    return "\n".join([f"class {cls.__name__}({base}):"] + [f"    {m.name} = {m.value}" for m in cls])


def generated(core):
    """Class name -> stub text of every table-driven class of the module."""
    out = {}
    for name, obj in vars(core).items():
        if is_record(obj):
            out[name] = record_stub(obj)
        elif isinstance(obj, type) and issubclass(obj, enum.Enum) and obj.__module__ == core.__name__:
            out[name] = enum_stub(obj)
    return out


def rewrite(text, classes):
    """The stubs with each top-level class of `classes` replaced in place (its header and indented body), and the
    classes not yet in them after the last one replaced."""
    lines = text.split("\n")
    out, missing, k, last = [], dict(classes), 0, None
    while k < len(lines):
        match = re.match(r"class (\w+)\b", lines[k])
        if not match or match.group(1) not in classes:
            out.append(lines[k])
            k += 1
            continue
        del missing[match.group(1)]
        out.extend(classes[match.group(1)].split("\n"))
        last = len(out)
        k += 1
        while k < len(lines) and lines[k].startswith((" ", "\t")):
            k += 1
    if missing and last is None:
        raise SystemExit(f"gen_stubs: no table-driven class in {STUBS.name} to place {sorted(missing)} after")
    added = [line for name in sorted(missing) for line in ["", ""] + classes[name].split("\n")]
    return "\n".join(out[:last] + added + out[last:])


def reading_enums(core):
    """The class names of the enum of each enumerated field of ModelOptions, in the table's order."""
    options = core.ModelOptions()
    return [type(getattr(options, name)).__name__ for name in core.ModelOptions.fields
            if isinstance(getattr(options, name), enum.Enum)]


def rewrite_init(text, names):
    """__init__.py with its block of reading enums (an import and the additions to __all__) written for `names`."""
    begin, end = text.index(READINGS_BEGIN), text.index(READINGS_END)
    block = [READINGS_BEGIN, "from ._core import ("] + [f"    {n}," for n in names] + [")", "", "__all__ += ["]
    block += [f'    "{n}",' for n in names] + ["]", ""]
    return text[:begin] + "\n".join(block) + text[end:]


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--check", action="store_true", help="fail if the stubs are not current")
    args = parser.parse_args()
    from terrawheel import _core

    files = {STUBS: lambda text: rewrite(text, generated(_core)),
             INIT: lambda text: rewrite_init(text, reading_enums(_core))}
    stale = []
    for path, write in files.items():
        text = path.read_text(encoding="utf-8")
        new = write(text)
        if new != text:
            stale.append(path)
            if not args.check:
                path.write_text(new, encoding="utf-8")
    if args.check and stale:
        print(f"{', '.join(p.name for p in stale)} not current: run python tools/gen_stubs.py", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
