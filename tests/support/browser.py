"""Browser tests: Debian chromium driven by Playwright against the served dashboard.

What every tests/test_e2e_*.py shares: the module-level skips with their reasons, the launch of
/usr/bin/chromium, a dashboard server on an ephemeral port of 127.0.0.1 that stops when its
block ends, pages that record every JavaScript page error and every request beyond this
computer (a test asserts both lists empty), and the page actions the scenarios have in common.
The fixtures built on these are in tests/e2e_fixtures.py. Nothing here imports Playwright, so a
module can skip before it needs it.
"""

from __future__ import annotations

import shutil
import time
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any
from urllib.parse import urlparse

import pytest

if TYPE_CHECKING:
    from collections.abc import Iterator
    from types import ModuleType

CHROMIUM = Path("/usr/bin/chromium")
LAUNCH_ARGS = ("--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage")
E2E_MARKS = [pytest.mark.e2e,
             # pytest-playwright 0.10 on pytest 9 (ecosystem notes §4)
             pytest.mark.filterwarnings("ignore::pytest.PytestRemovedIn10Warning")]
"""Marks of every browser-test module (the module adds its one test-kind marker)."""
LOCAL_HOSTS = {"127.0.0.1", "localhost", "::1"}

DOC = "Bokeh.documents[0]"
JS_META = f"{DOC}.get_model_by_name('polar-meta')"
JS_READY = (f"() => window.Bokeh && Bokeh.documents.length > 0 && "
            f"{DOC}.get_model_by_name('polar-cells') && {JS_META} && {JS_META}.data.rev[0] > 0")
"""The page holds its polar and has drawn a first revision of it."""

INPUT_FIELDS = (("pg-gm-input", "gm_m"), ("pg-hs-input", "hs_m"), ("pg-tp-input", "tp_s"),
                ("pg-course-input", "course_deg"), ("pg-speed-input", "speed_kn"))
"""The bridge's input boxes and the keys of a point from ``cube_points.point_with_options``."""


def require_browser(programs: dict[str, str] | None = None) -> ModuleType:
    """Skip the calling module, with the reason, unless chromium, ``programs`` (name on PATH:
    the Debian package that has it), pytest-playwright and Panel are all present; returns
    ``panel``."""
    if not CHROMIUM.exists():
        pytest.skip(f"{CHROMIUM} not present: the browser tests need Debian's chromium "
                    "(apt-get install chromium)", allow_module_level=True)
    for name, package in (programs or {}).items():
        if shutil.which(name) is None:
            pytest.skip(f"{name} ({package}) not present", allow_module_level=True)
    pytest.importorskip("pytest_playwright", reason="pytest-playwright is not installed")
    return pytest.importorskip("panel")


def launch_args(base: dict[str, Any]) -> dict[str, Any]:
    """pytest-playwright's launch arguments for Debian's chromium (never a downloaded one)."""
    return {**base, "executable_path": str(CHROMIUM), "args": list(LAUNCH_ARGS)}


@contextmanager
def running_dashboard(cube: str | Path, **kwargs: Any) -> Iterator[Any]:
    """A dashboard server on a free port of 127.0.0.1 for the block; stopped and joined after.

    ``serve`` returns once the server accepts connections; ``kwargs`` go to it (``monitor=``).
    """
    from polarguide.dashboard import serve

    server = serve(cube, port=0, address="127.0.0.1", threaded=True, **kwargs)
    try:
        yield server
    finally:
        server.stop()
        server.join(timeout=30)


@dataclass
class Watch:
    """What a page did: every request, those beyond this computer, and JavaScript errors."""

    seen: list[str] = field(default_factory=list)
    external: list[str] = field(default_factory=list)
    errors: list[str] = field(default_factory=list)

    def on_request(self, req: Any) -> None:
        self.seen.append(req.url)
        if not req.url.startswith(("data:", "blob:")) and \
                urlparse(req.url).hostname not in LOCAL_HOSTS:
            self.external.append(req.url)


def watch(page: Any) -> Watch:
    """Record the page's requests and page errors from now on."""
    w = Watch()
    page.on("pageerror", lambda exc: w.errors.append(str(exc)))
    page.on("request", w.on_request)
    return w


def new_page(browser: Any, width: int = 1280, height: int = 800,
             **kwargs: Any) -> tuple[Any, list[str], list[str]]:
    """A watched page at ``width`` x ``height``: (page, page errors, non-local requests)."""
    page = browser.new_page(viewport={"width": width, "height": height}, **kwargs)
    w = watch(page)
    return page, w.errors, w.external


def open_page(browser: Any, url: str, width: int = 1280, height: int = 800,
              **kwargs: Any) -> tuple[Any, list[str], list[str]]:
    """:func:`new_page` at ``url``, returned once the polar is drawn."""
    page, errors, external = new_page(browser, width, height, **kwargs)
    page.goto(url)
    page.wait_for_function(JS_READY)
    return page, errors, external


def enter(page: Any, css: str, value: Any) -> None:
    """Type ``value`` into the input box of ``.css`` and press Enter."""
    box = page.locator(f".{css} input")
    box.fill(str(value))
    box.press("Enter")


def set_palette(page: Any, name: str) -> None:
    """Press the palette button ``name``; returns once the polar has the palette's background."""
    from polarguide.dashboard.theme import THEMES

    page.locator(f".pg-palette button:has-text('{name}')").click()
    page.wait_for_function(
        "(bg) => { const f = Bokeh.documents[0].get_model_by_name('polar-figure'); "
        "return f && f.background_fill_color === bg; }", arg=THEMES[name].background)
    time.sleep(0.5)                           # the page stylesheet follows in the same patch
