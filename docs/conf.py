# SPDX-License-Identifier: MIT
"""The documentation site (Sphinx): the Markdown chapters of docs/ (myst-parser), the tutorial notebook executed at
build (myst-nb), the Python API from the installed package's docstrings and signatures (autodoc, autosummary,
numpydoc sections through napoleon) and the C++ API from the headers' `///` comments (tools/docs_cpp.py).

    ./make.sh docs      # sphinx-build -W --keep-going -b html docs build/docs/html, then tests/docs/test_site.py

Warnings are errors. A Markdown link to a file of the repository outside the site (a script, a directory, a page
of bench/) is shown as the file's path; a link to a file that does not exist, or to an anchor that does not, is a
warning, so an error.
"""

import inspect
import pathlib
import re
import subprocess
import sys

from sphinx.util import logging

import terrawheel as tw

logger = logging.getLogger("terrawheel.docs")

DOCS = pathlib.Path(__file__).resolve().parent
ROOT = DOCS.parent

project = "terrawheel"
author = "The terrawheel developers"
copyright = "2026, The terrawheel developers"
version = release = tw.__version__

extensions = [
    "myst_nb",
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.napoleon",
]
source_suffix = {".rst": "restructuredtext", ".md": "myst-nb", ".ipynb": "myst-nb"}  # .rst first: autosummary's pages
exclude_patterns = ["_build", "**/.ipynb_checkpoints", "api/_templates"]
templates_path = ["api/_templates"]

html_theme = "furo"
html_title = f"terrawheel {release}"
html_static_path = []
html_show_sourcelink = False

myst_enable_extensions = ["dollarmath"]
myst_heading_anchors = 3
# tutorial.ipynb runs at every build, as the tests run it; a failing cell fails the build
nb_execution_mode = "force"
nb_execution_timeout = 300
nb_execution_raise_on_error = True
nb_execution_show_tb = True
nb_execution_in_temp = True  # the files it writes (my_soil.toml) go to a temporary folder, as in its test

autosummary_generate = True
autosummary_imported_members = True
autodoc_default_options = {"members": True, "undoc-members": True, "exclude-members": "__init__"}
autodoc_member_order = "bysource"
autodoc_typehints = "signature"
napoleon_google_docstring = False
napoleon_numpy_docstring = True
napoleon_use_rtype = False
napoleon_use_ivar = True  # a docstring's Attributes section as fields: autodoc documents the attributes themselves
# the headings of validation-real/table.md start at level 3: it is a generated table included by its chapter
suppress_warnings = ["myst.header"]
# a name in a docstring that several classes have (theta_f of Result and of WongReeceResult) links to the first
suppress_warnings += ["ref.python"]


# --- the API pages, generated at every build: the Python names from the package's __all__, the C++ page from
# the headers; neither is written by hand, so neither can miss a name

#: the public modules beside the top-level names, each with its own __all__
MODULES = ["units", "presets", "laws", "params", "soils", "plot", "identify", "cases", "uncertainty", "cluster",
           "validation"]


def _write_if_changed(path, text):
    if not path.exists() or path.read_text(encoding="utf-8") != text:  # untouched when unchanged: no rebuild
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text, encoding="utf-8")


def _python_api():
    import importlib

    def table(module, names):
        return ["", f".. currentmodule:: {module}", "", ".. autosummary::", "   :toctree: generated", ""] + [
            f"   {n}" for n in names] + [""]

    top = [n for n in tw.__all__ if not inspect.ismodule(getattr(tw, n)) and not n.startswith("_")]
    shown = {id(getattr(tw, n)) for n in top if inspect.isclass(getattr(tw, n))}  # a class has one page
    lines = ["Python API", "==========", "",
             "Every public name of the package ``terrawheel`` (``import terrawheel as tw``) and of its public "
             "modules, from their docstrings and signatures. SI units throughout (N, m, Pa, m/s, rad); "
             "``terrawheel.units`` converts the paper's units. ``tw.__version__`` is the version of the package "
             f"(here {tw.__version__}).", "", "terrawheel", "----------"] + table("terrawheel", top)
    for name in MODULES:
        module = importlib.import_module(f"terrawheel.{name}")
        title = f"terrawheel.{name}"
        lines += [title, "-" * len(title), "", f".. automodule:: terrawheel.{name}", "   :no-members:", ""]
        names = [n for n in module.__all__ if not inspect.ismodule(getattr(module, n))
                 and id(getattr(module, n)) not in shown]
        lines += table(title, names)
        shown |= {id(getattr(module, n)) for n in names if inspect.isclass(getattr(module, n))}
    return "\n".join(lines) + "\n"


_write_if_changed(DOCS / "api" / "python.rst", _python_api())


def _citing():
    """The README's "How to cite" section (tools/citation.py, from CITATION.cff), then the file itself."""
    sys.path.insert(0, str(ROOT / "tools"))
    import citation
    import yaml

    body = citation.section(yaml.safe_load((ROOT / "CITATION.cff").read_text(encoding="utf-8")))
    body = "\n".join(line for line in body.splitlines() if not line.startswith("<!--"))
    body = body.replace("## How to cite", "# How to cite").replace("](CITATION.cff)", "](#citation-cff)")
    return (body + "\n\n(citation-cff)=\n## CITATION.cff\n\n```{literalinclude} ../CITATION.cff\n"
            ":language: yaml\n```\n")


_write_if_changed(DOCS / "citing.md", _citing())

subprocess.run([sys.executable, str(ROOT / "tools" / "docs_cpp.py"), str(DOCS / "api" / "cpp.md")], check=True)


# --- links to repository files outside the site

_LINK = re.compile(r"(?<!!)\[([^\]]+)\]\(([^)\s]+)\)")


def _repository_links(app, docname, source):
    """Rewrites a Markdown link to an existing file or folder of the repository that is not part of the site into
    the path itself; a link to a path that does not exist is an error (the internal link check)."""
    here = (DOCS / docname).parent

    def replace(match):
        text, target = match.group(1), match.group(2)
        if re.match(r"^[a-z][a-z0-9+.-]*:", target) or target.startswith("#"):
            return match.group(0)  # an external address or an anchor of this page: checked by Sphinx itself
        path = (here / target.split("#")[0]).resolve()
        if not path.exists():
            logger.warning(f"the link [{text}]({target}) names no file of the repository", location=docname)
            return match.group(0)
        inside = DOCS in path.parents or path == DOCS
        if inside and path.is_file() and path.suffix in (".md", ".ipynb", ".png", ".csv", ".py"):
            return match.group(0)  # a page, a figure or a download of the site
        where = path.relative_to(ROOT).as_posix() + ("/" if path.is_dir() else "")
        return text if text.strip("`") == where.rstrip("/") else f"{text} (`{where}`)"

    source[0] = _LINK.sub(replace, source[0])


# --- docstrings

_LITERAL = re.compile(r"(``.*?``)")


def _plain_text(line):
    """A docstring line's formula characters taken literally: |V| is a magnitude, not a substitution, and x**2 a
    power, not bold (inline ``literals`` are left as they are; a line of a table, starting with | or +, too)."""
    if line.lstrip().startswith(("|", "+-", "+=")):
        return line
    parts = _LITERAL.split(line)
    for k in range(0, len(parts), 2):
        parts[k] = re.sub(r"(?<!\\)\|", r"\\|", parts[k])
        parts[k] = re.sub(r"(?<=[\w)\]])\*\*(?=[\w(-])", r"\\*\\*", parts[k])
    return "".join(parts)


def _docstring(app, what, name, obj, options, lines):
    """Every docstring read as the numpydoc text it is written as: formula characters literal (above), and
    pybind11's 'Overloaded function.' preamble and numbered signatures as plain paragraphs. A constant (a dict, a
    tuple, an array) is shown by its value, without the docstring of its type."""
    if what == "data" and lines and lines[0].startswith(type(obj).__name__ + "("):  # numpy's or Python's own
        lines[:] = []
        return
    out = []
    for line in lines:
        if line.strip() == "Overloaded function.":
            continue
        match = re.match(r"^(\d+)\. (\S.*\))( -> .*)?$", line)
        if match:
            out += ["", f"**Overload {match.group(1)}:** ``{match.group(2)}{match.group(3) or ''}``", ""]
        else:
            out.append(_plain_text(line))
    lines[:] = out


def setup(app):
    app.connect("source-read", _repository_links)
    app.connect("autodoc-process-docstring", _docstring, priority=400)  # before napoleon
