#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""The C++ API page of the documentation site, generated from the `///` comments of the public headers.

    python tools/docs_cpp.py OUT.md      # cpp/include/terrawheel/*.hpp (not detail/) -> one Markdown page

Each header becomes a section: its `/// \\file` comment, then every documented declaration (the `///` block and
the declaration that follows it, up to its body or its semicolon) inside its namespace and class. Nothing is
written by hand, so the page cannot drift from the headers; tests/python/test_docs_cpp.py checks that every `///`
line of every public header is read and every public one is on the page.
"""
import pathlib
import re
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent
HEADERS = ROOT / "cpp" / "include" / "terrawheel"
_SCOPE = re.compile(r"^\s*(?:template\s*<[^>]*>\s*)?(namespace|class|struct)\s+([A-Za-z_]\w*)[^;]*\{\s*$")


def headers():
    """The public headers, terrawheel.hpp (the one that includes them all) first."""
    names = sorted(p for p in HEADERS.glob("*.hpp") if p.name != "terrawheel.hpp")
    return [HEADERS / "terrawheel.hpp"] + names


def _declaration(lines, start):
    """The declaration from line `start`: up to its opening brace or semicolon, without the body or default
    member initialisers' braces; (text, next line index)."""
    parts, i = [], start
    while i < len(lines):
        line = lines[i].rstrip()
        stripped = line.strip()
        if stripped.startswith("///"):
            break
        parts.append(line)
        i += 1
        code = stripped.split("//")[0].rstrip()
        if code.endswith(";") or code.endswith("{") or code.endswith("}") or stripped == "":
            break
    text = "\n".join(parts).rstrip()
    text = re.sub(r"\s*\{\s*$", "", text)  # the body starts here: not part of the declaration
    text = re.sub(r"\s*\{[^{}]*\}\s*;?\s*$", ";", text) if "(" in text else text  # a one-line inline body
    indent = min((len(p) - len(p.lstrip()) for p in parts if p.strip()), default=0)
    return "\n".join(p[indent:] for p in text.splitlines()), i


def parse(path):
    """(file comment lines, [(scope, comment lines, declaration)]) of one header."""
    lines = path.read_text(encoding="utf-8").splitlines()
    file_doc, entries, scopes, depth_of_scope, depth = [], [], [], [], 0
    i = 0
    while i < len(lines):
        stripped = lines[i].strip()
        if stripped.startswith("///"):
            block = []
            while i < len(lines) and lines[i].strip().startswith("///"):
                block.append(lines[i].strip()[3:].removeprefix(" "))
                i += 1
            if block and block[0].startswith("\\file"):
                file_doc = block[1:]
                continue
            declaration, i_next = _declaration(lines, i)
            for line in lines[i:i_next]:  # the scope the declaration opens, if any
                depth = _track(line, depth, scopes, depth_of_scope)
            entries.append(("::".join(s for s in scopes[:-1] if s) if declaration.endswith(("{", "")) and
                            _opens_scope(declaration) else "::".join(s for s in scopes if s), block, declaration))
            i = i_next
            continue
        depth = _track(lines[i], depth, scopes, depth_of_scope)
        i += 1
    return file_doc, entries


def _opens_scope(declaration):
    last = declaration.splitlines()[-1] if declaration else ""
    return bool(_SCOPE.match(last + " {")) and not last.rstrip().endswith(";")


def _track(line, depth, scopes, depth_of_scope):
    """Follows namespaces and classes by their braces (comments and string literals of a header hold none that
    matter here)."""
    code = line.split("//")[0]
    match = _SCOPE.match(code)
    opened = code.count("{")
    closed = code.count("}")
    if match and opened:
        name = match.group(2) if match.group(2) != "detail" else "detail"
        scopes.append(name)
        depth_of_scope.append(depth + 1)
    depth += opened - closed
    while depth_of_scope and depth < depth_of_scope[-1]:
        depth_of_scope.pop()
        scopes.pop()
    return depth


def _text(block):
    """A `///` block as Markdown paragraphs (an empty `///` line separates two), its characters literal."""
    paragraphs, current = [], []
    for line in block + [""]:
        if line.strip():
            current.append(line.strip())
        elif current:
            paragraphs.append(re.sub(r"([\\`*_<>\[\]|$#])", r"\\\1", " ".join(current)))
            current = []
    return paragraphs


def page():
    out = ["# C++ API", "",
           "The public headers of `cpp/include/terrawheel/` (the CMake package `terrawheel::terrawheel`; "
           "`#include <terrawheel/terrawheel.hpp>` includes them all), with their `///` comments. This page is "
           "generated from the headers by `tools/docs_cpp.py` at every build of the site. SI throughout.", ""]
    for path in headers():
        file_doc, entries = parse(path)
        out += [f"## {path.name}", ""]
        for paragraph in _text(file_doc):
            out += [paragraph, ""]
        for scope, block, declaration in entries:
            if "detail" in scope.split("::") or "engine" in scope.split("::"):
                continue
            if declaration:
                out += ["```cpp", declaration, "```", ""]
            where = f"*in `{scope}`*: " if scope and scope != "terrawheel" else ""
            paragraphs = _text(block) or [""]
            out += [where + paragraphs[0], ""]
            for paragraph in paragraphs[1:]:
                out += [paragraph, ""]
    return "\n".join(out).rstrip() + "\n"


def main(argv):
    if len(argv) != 2:
        raise SystemExit(__doc__)
    target = pathlib.Path(argv[1])
    text = page()
    if not target.exists() or target.read_text(encoding="utf-8") != text:  # untouched when unchanged: no rebuild
        target.parent.mkdir(parents=True, exist_ok=True)
        target.write_text(text, encoding="utf-8")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
