"""Fixtures of the browser tests (tests/test_e2e_*.py); tests/conftest.py loads this plugin.

One dashboard server on the shipped demo cube serves every browser test of the run: each page
is a Bokeh session of its own and the server holds nothing a page can change (the cube is read
only, the live model is the process's), so no test needs a fresh one.
"""

from __future__ import annotations

import pytest

from support.browser import launch_args, open_page, running_dashboard


@pytest.fixture(scope="session")
def browser_type_launch_args(browser_type_launch_args):
    return launch_args(browser_type_launch_args)


@pytest.fixture(scope="session")
def demo_cube():
    """Path of the shipped demo cube; skips, with the reason, when it is not installed."""
    from polarguide.cube.io import resolve_cube_path

    try:
        return resolve_cube_path("demo")
    except Exception as exc:  # pragma: no cover - installation without the demo cube
        pytest.skip(f"the shipped demo cube is not available: {exc}")


@pytest.fixture(scope="session")
def demo_guide(demo_cube):
    from polarguide.cube.query import load_guide

    return load_guide(demo_cube)


@pytest.fixture(scope="session")
def demo_url(demo_cube):
    """Address of the dashboard on the shipped demo cube."""
    with running_dashboard(demo_cube) as server:
        yield server.url


@pytest.fixture(scope="module")
def demo_page(browser, demo_url):
    """(page, page errors, non-local requests): one watched page at 1280 x 800 on the demo
    dashboard for the tests of a module, the polar drawn."""
    page, errors, external = open_page(browser, demo_url)
    yield page, errors, external
    page.close()
