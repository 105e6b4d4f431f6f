#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""The README's "How to cite" section, generated from CITATION.cff (one source for the citation).

    python tools/citation.py                   # print the section
    python tools/citation.py --write README.md # replace the section between its markers in README.md
    python tools/citation.py --check README.md # exit 1 if README.md's section differs from CITATION.cff
"""
import argparse
import pathlib
import sys

import yaml

ROOT = pathlib.Path(__file__).resolve().parent.parent
BEGIN = "<!-- citation: generated from CITATION.cff by tools/citation.py; do not edit by hand -->"
END = "<!-- end of citation -->"


def _authors(entry):
    names = []
    for a in entry.get("authors", []):
        if "name" in a:
            names.append(a["name"])
        else:
            names.append(f"{a['given-names']} {a['family-names']}")
    if len(names) > 2:
        return ", ".join(names[:-1]) + " and " + names[-1]
    return " and ".join(names)


def _fold(text):
    return " ".join(str(text).split())


def reference(entry):
    """One reference as a Markdown line, from a CFF reference (article, book, software or data)."""
    year = entry.get("year", str(entry.get("date-released", ""))[:4])
    head = f"{_authors(entry)} ({year}). " if year else f"{_authors(entry)}. "
    title = _fold(entry["title"])
    kind = entry.get("type")
    if kind == "article":
        where = f"*{entry['journal']}* {entry['volume']}({entry['issue']}), {entry['start']}-{entry['end']}."
        return f"{head}{title}. {where}"
    if kind == "book":
        return f"{head}*{title}*, {entry['edition']} ed. {entry['publisher']['name']}."
    link = entry.get("repository-code") or entry.get("url")
    commit = f", commit {entry['commit']}" if "commit" in entry else ""
    version = f", version {entry['version']}" if "version" in entry else ""
    tail = f" {link}" if link else (f" {entry['license']} licence." if "license" in entry else "")
    return f"{head}*{title}*{version}{commit}.{tail}"


def section(cff):
    software = dict(cff, type="software")
    lines = [
        BEGIN,
        "## How to cite",
        "",
        _fold(cff["message"]) + " The machine-readable form is [CITATION.cff](CITATION.cff).",
        "",
        "The software:",
        "",
        f"> {reference(software)}",
        "",
        "The paper it implements:",
        "",
        f"> {reference(cff['preferred-citation'])}",
        "",
        "The models and data sets of its validation, soil library and peer:",
        "",
    ]
    lines += [f"- {reference(r)}" for r in cff.get("references", [])]
    lines += [END]
    return "\n".join(lines) + "\n"


def replace(text, new):
    start, end = text.find(BEGIN), text.find(END)
    if start < 0 or end < 0:
        raise SystemExit("README.md has no citation markers")
    return text[:start] + new + text[end + len(END) + 1:]


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    group = parser.add_mutually_exclusive_group()
    group.add_argument("--write", type=pathlib.Path)
    group.add_argument("--check", type=pathlib.Path)
    args = parser.parse_args(argv)
    new = section(yaml.safe_load((ROOT / "CITATION.cff").read_text(encoding="utf-8")))
    if args.write:
        args.write.write_text(replace(args.write.read_text(encoding="utf-8"), new), encoding="utf-8")
    elif args.check:
        text = args.check.read_text(encoding="utf-8")
        if replace(text, new) != text:
            print(f"{args.check}: the How to cite section differs from CITATION.cff; "
                  f"run python tools/citation.py --write {args.check}", file=sys.stderr)
            return 1
    else:
        sys.stdout.write(new)
    return 0


if __name__ == "__main__":
    sys.exit(main())
