# SPDX-License-Identifier: MIT
"""The site's C++ API page (tools/docs_cpp.py) from the public headers: every `///` comment of every public header
is on it, each documented declaration with it, and nothing of detail/ or of the compiled engine."""

import pathlib
import re
import sys

ROOT = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "tools"))
import docs_cpp  # noqa: E402


def _words(text):
    return re.sub(r"\\(.)", r"\1", " ".join(text.split()))


def test_every_comment_of_every_public_header_is_on_the_page():
    page = _words(docs_cpp.page())
    headers = docs_cpp.headers()
    assert {h.name for h in headers} == {h.name for h in (ROOT / "cpp" / "include" / "terrawheel").glob("*.hpp")}
    for header in headers:
        assert f"## {header.name}" in docs_cpp.page()
        file_doc, entries = docs_cpp.parse(header)
        for scope, block, declaration in entries:
            if {"detail", "engine"} & set(scope.split("::")):
                continue
            for paragraph in docs_cpp._text(block):
                assert _words(paragraph) in page, (header.name, paragraph[:80])
        # and the parser read every comment block: the page's and detail's together are all the header's lines
        count = sum(1 for line in header.read_text(encoding="utf-8").splitlines() if line.strip().startswith("///"))
        assert count == (1 + len(file_doc) if file_doc or "\\file" in header.read_text() else 0) + sum(
            len(block) for _, block, _ in entries), header.name


def test_declarations_are_those_of_the_headers():
    page = docs_cpp.page()
    for declaration in ("class Solver", "Result try_solve_motion(", "explicit Solver(const Problem& problem);",
                        "struct Wheel", "class TabulatedWheel"):
        assert declaration in page, declaration
    assert "namespace detail" not in page and "engine::Solver" not in page
