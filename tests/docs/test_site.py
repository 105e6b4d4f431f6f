# SPDX-License-Identifier: MIT
"""The built documentation site (build/docs/html, `./make.sh docs` builds it and then runs this file): every
internal link resolves, and three pages render in headless Chromium (Debian's `chromium`): a screenshot that is not
blank, and in the DOM the content the page is for (the Solver's API table, the model's equations, the C++ Solver).
"""

import html.parser
import os
import pathlib
import shutil
import subprocess
import urllib.parse

import matplotlib.image
import numpy as np
import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
SITE = pathlib.Path(os.environ.get("TERRAWHEEL_SITE", ROOT / "build" / "docs" / "html"))
CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")

#: (page, what its DOM must hold)
PAGES = [
    ("api/generated/terrawheel.Solver.html",
     ['<table class="autosummary', 'href="#terrawheel.Solver.try_solve"', 'id="terrawheel.Solver.try_solve_motion"']),
    ("model.html", ["The terrawheel model", "eq. 21"]),
    ("api/cpp.html", ["C++ API", "try_solve_motion", "solver.hpp"]),
]


class _Links(html.parser.HTMLParser):
    def __init__(self):
        super().__init__()
        self.links, self.ids = [], set()

    def handle_starttag(self, tag, attrs):
        attrs = dict(attrs)
        if "id" in attrs:
            self.ids.add(attrs["id"])
        for key in ("href", "src"):
            if tag in ("a", "img", "link", "script") and attrs.get(key):
                self.links.append(attrs[key])


def _parse(path, cache={}):
    if path not in cache:
        parser = _Links()
        parser.feed(path.read_text(encoding="utf-8"))
        cache[path] = parser
    return cache[path]


def test_the_site_is_built():
    assert (SITE / "index.html").is_file(), f"no site in {SITE}: ./make.sh docs builds it"
    pages = {p.relative_to(SITE).as_posix() for p in SITE.rglob("*.html")}
    chapters = {"model", "validation", "validation-real", "identification", "soils", "wong_reece", "embedding",
                "robustness", "glossary", "tutorial", "changelog", "citing", "api/python", "api/cpp"}
    assert {f"{c}.html" for c in chapters} <= pages


def test_every_internal_link_resolves():
    broken = []
    for page in SITE.rglob("*.html"):
        for link in _parse(page).links:
            url = urllib.parse.urlsplit(link)
            if url.scheme or url.netloc or link.startswith(("mailto:", "javascript:")):
                continue  # external: not checked offline
            target = page if not url.path else (page.parent / urllib.parse.unquote(url.path)).resolve()
            if target.is_dir():
                target = target / "index.html"
            if not target.exists():
                broken.append(f"{page.relative_to(SITE)}: {link}")
            elif url.fragment and target.suffix == ".html" and url.fragment not in _parse(target).ids:
                broken.append(f"{page.relative_to(SITE)}: {link} (no such anchor)")
    assert not broken, "\n".join(broken[:20])


def _chromium(*args):
    assert CHROMIUM, "headless Chromium is needed: apt install chromium (./make.sh docs installs it)"
    command = [CHROMIUM, "--headless", "--no-sandbox", "--disable-gpu", "--hide-scrollbars",
               "--window-size=1280,900", *args]
    return subprocess.run(command, capture_output=True, text=True, timeout=120, check=True)


@pytest.mark.parametrize("page,expected", PAGES, ids=[p for p, _ in PAGES])
def test_page_renders_in_chromium(page, expected, tmp_path):
    url = (SITE / page).as_uri()
    dom = _chromium("--dump-dom", url).stdout
    missing = [text for text in expected if text not in dom]
    assert not missing, f"{page}: the rendered DOM lacks {missing}"
    shot = tmp_path / "page.png"
    _chromium(f"--screenshot={shot}", url)
    pixels = matplotlib.image.imread(shot)[..., :3]
    assert pixels.shape[:2] == (900, 1280)
    assert pixels.std() > 0.05, f"{page}: a uniform screenshot"
    # not blank where the content is (right of the navigation): text covers part of it, not a uniform background
    content = pixels[:, 400:]
    drawn = 1.0 - np.all(np.abs(content - content[-1, -1]) < 0.02, axis=-1).mean()
    assert 0.02 < drawn < 0.9, f"{page}: {drawn:.1%} of the content area drawn"
