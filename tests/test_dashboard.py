"""The dashboard without a server: widgets -> guidance -> Bokeh data sources, status texts,
palettes, error pages and the serve command's parser."""

from __future__ import annotations

import argparse
import asyncio
import concurrent.futures
import html
import math
import sys
import types

import numpy as np
import pytest

pn = pytest.importorskip("panel")

from bokeh.document import Document  # noqa: E402

from polarguide.guidance import loading as loading_office
from polarguide.rules import circ1228
from polarguide.cli.serve import add_subparser, run_cli  # noqa: E402
from polarguide.dashboard import build_dashboard, create_app, websocket_origins  # noqa: E402
from polarguide.errors import InputError  # noqa: E402
from polarguide.risk.zones import PALETTES, ZONE_NAMES  # noqa: E402

from synthetic_cube import write_synthetic_cube  # noqa: E402

DANGER_POINT = {"loading": "full load", "gm_m": 1.2, "hs_m": 7.0, "tp_s": 11.0,
                "wave_from_deg": 0.0, "course_deg": 180.0, "speed_kn": 6.0}


@pytest.fixture(scope="module")
def cube_path(tmp_path_factory):
    return write_synthetic_cube(tmp_path_factory.mktemp("cube") / "syn.nc")


@pytest.fixture(scope="module")
def _dash(cube_path):
    d = build_dashboard(cube_path, initial=DANGER_POINT)
    d.view.get_root(Document())          # build the Bokeh models as a session would
    return d


@pytest.fixture
def dash(_dash):
    """The module's dashboard, inputs reset to the danger point (building one takes ~1 s)."""
    d = _dash
    d.ship = None
    for w, v in ((d.loading, "full load"), (d.gm, 1.2), (d.hs, 7.0), (d.tp, 11.0),
                 (d.wave_dir, 0.0), (d.course, 180.0), (d.speed, 6.0), (d.caution, 15.0),
                 (d.danger, 25.0), (d.tolerance, 10.0), (d.show_screening, True),
                 (d.palette, "day"), (d.gm_a, 1.2), (d.gm_b, 1.5), (d.period_kind, "tp")):
        w.value = v
    d.update()
    return d


def _text(pane):
    return html.unescape(str(pane.object))


@pytest.mark.regression
def test_gm_change_changes_the_data_source(dash):
    before = list(dash.polar.cells.data["roll"])
    colors = list(dash.polar.cells.data["color"])
    dash.gm.value = 2.0
    after = list(dash.polar.cells.data["roll"])
    assert after != before
    assert list(dash.polar.cells.data["color"]) != colors
    assert "GM 2.00 m" in dash.polar.fig.title.text
    # the interpolated values are those of the guidance query
    s = dash.guide.query("full load", 2.0, 7.0, 11.0)
    r, _ = s.cell_values()
    n = r.size
    shown = [float(x.split()[0]) for x in after[:n]]
    np.testing.assert_allclose(shown, r.ravel(), atol=0.051)


@pytest.mark.regression
def test_recommendation_and_drawn_options(dash):
    rec = _text(dash.recommendation)
    assert "DANGER" in rec and "Smallest changes to safe water" in rec
    assert "alter course" in rec
    assert len(dash.polar.options.data["x"]) == len(dash.advice.options) >= 2
    # own ship: course 180 with waves from 000 = following seas, drawn straight down
    assert dash.polar.own.data["x"][0] == pytest.approx(0.0, abs=1e-9)
    assert dash.polar.own.data["y"][0] == pytest.approx(-6.0)
    dash.course.value = 0.0
    dash.speed.value = 14.5
    dash.gm.value = 1.5
    dash.hs.value = 5.0
    assert "No change needed" in _text(dash.recommendation)
    assert dash.polar.options.data["x"] == []


@pytest.mark.regression
@pytest.mark.parametrize("field, value", [("gm", 3.0), ("gm", 0.8), ("hs", 9.0),
                                          ("tp", 20.0), ("gm", None)])
def test_outside_the_cube_warns_and_claims_nothing_safe(dash, field, value):
    getattr(dash, field).value = value
    status = _text(dash.status)
    assert "WARNING" in status
    assert ("outside the cube" in status) or ("missing" in status)
    assert "safe" not in status.lower()
    rec = _text(dash.recommendation)
    own = "\n".join(x for x in rec.split("</div>") if "Nearest assessed point" not in x)
    assert "safe" not in own.lower()          # a safe word only on the labelled nearest point
    assert "NOT ASSESSED" in rec
    if value is not None and field == "gm":   # the screening needs only TR and TE: still on
        assert "Circ.1228 screening (needs only TR and TE)" in rec
        assert "Nearest assessed point, for orientation only" in rec
    zones = set(dash.polar.cells.data["zone"])
    assert zones == {ZONE_NAMES[4]}                       # every cell: no data
    assert "OUTSIDE THE CUBE" in dash.polar.fig.title.text


@pytest.mark.regression
def test_speed_outside_the_cube(dash):
    dash.speed.value = 30.0
    assert "speed 30 kn is outside the cube" in _text(dash.status)
    assert "NOT ASSESSED" in _text(dash.recommendation)


@pytest.mark.regression
def test_cells_colour_hatch_label_and_geometry(dash):
    d = dash.polar.cells.data
    pal = PALETTES["day"]
    names = {v: k for k, v in ZONE_NAMES.items()}
    for zone, color, hatch in zip(d["zone"], d["color"], d["hatch"]):
        z = names[zone]
        assert color == pal.zone[z]                       # one palette, from zones.py
        if zone != "safe":
            assert hatch.strip()                          # colour always with a second cue
    labels = dash.polar.labels.data                       # ... and letters where they fit
    assert set(labels["text"]) <= {"C", "D", "X", "?"} and len(labels["text"]) > 0
    red = {pal.zone[2], pal.zone[3]}
    assert {c for c, z in zip(d["color"], d["zone"]) if c in red} <= red
    assert {z for c, z in zip(d["color"], d["zone"]) if c in red} <= {"danger", "capsize risk"}
    # a right-half cell in head seas (mu 165-180) is drawn at the top: screen 0..15 deg
    i = d["heading"].index("165-180 deg (180 = head seas)")
    assert d["end"][i] == pytest.approx(math.pi / 2)
    assert d["start"][i] == pytest.approx(math.radians(75))
    # ... and its port-half mirror at screen 345..360
    j = i + len(d["zone"]) // 2
    assert d["start"][j] == pytest.approx(math.radians(90 - 360))
    assert d["end"][j] == pytest.approx(math.radians(90 - 345))
    # hover values
    assert d["roll"][0].endswith("deg") and d["te"][0].endswith(" s")


@pytest.mark.regression
def test_palettes_switch_and_night_is_dim(dash):
    dash.palette.value = "night"
    pal = PALETTES["night"]
    assert dash.polar.fig.background_fill_color == pal.background
    assert set(dash.polar.cells.data["color"]) <= set(pal.zone.values())
    assert "#ffffff" not in {c.lower() for c in dash.polar.cells.data["color"]}
    assert "--pg-bg: #000000" in dash.view.stylesheets[0]
    dash.palette.value = "dusk"
    assert dash.polar.fig.background_fill_color == PALETTES["dusk"].background


@pytest.mark.regression
def test_thresholds_and_tolerance_on_screen(dash):
    assert "±10 %" in _text(dash.method)
    dash.tolerance.value = 15
    assert "±15 %" in _text(dash.method)
    n_safe = dash.polar.cells.data["zone"].count("safe")
    dash.caution.value = 10.0
    assert dash.polar.cells.data["zone"].count("safe") < n_safe
    assert "caution: max roll 10-25 deg" in _text(dash.legend)
    dash.caution.value = 30.0                              # caution above danger: refused
    assert "caution must be below danger" in _text(dash.status)
    assert dash.caution.value == 10.0 and dash.caution.box.value == "30"   # marked, not used
    assert "pg-invalid" in dash.caution.box.css_classes
    assert "using 10 deg" in _text(dash.status)
    dash.caution.value = 15.0


@pytest.mark.regression
def test_what_if_two_gms_and_smallest_safe_gm(dash):
    dash.build_office()
    dash.gm_a.value = 1.2
    dash.gm_b.value = 2.5
    a = dash.polar_a.cells.data["roll"]
    b = dash.polar_b.cells.data["roll"]
    assert a != b
    assert "GM 1.20 m" in _text(dash.whatif_text_a) and "GM 2.50 m" in _text(dash.whatif_text_b)
    res = loading_office.minimum_safe_gm(dash.guide, "full load", 7.0, 11.0, 6.0, 0.0)
    assert res.text in _text(dash.min_gm_text)
    dash.gm_b.value = 3.5
    assert "outside the cube" in _text(dash.whatif_text_b)


@pytest.mark.regression
def test_time_history_not_available(dash, monkeypatch):
    monkeypatch.setitem(sys.modules, "polarguide.roll.simulate", None)
    res = dash.time_history()
    assert not res["ok"] and "not available" in res["message"]
    dash.build_office()
    dash.show_time_history(res)
    assert "not available" in _text(dash.history_note)


@pytest.mark.regression
def test_time_history_one_realisation(dash, monkeypatch):
    calls = {}

    def simulate_statistics(ship, loading, gm_m, systems, speed_kn, *, realizations,
                            exposure_h, warmup_s, seed, record, thresholds_deg, **kw):
        calls.update(ship=ship, gm_m=gm_m, heading_deg=systems[0].heading_deg, seed=seed,
                     exposure_h=exposure_h, warmup_s=warmup_s, realizations=realizations)
        t = np.linspace(0, warmup_s + exposure_h * 3600, 11)
        return {"time_s": t, "roll_deg": np.array([3 * np.sin(t / 10)]),
                "realizations": [{"max_roll_deg": 3.0, "capsized": False,
                                  "time_to_capsize_s": None}]}

    fake = types.ModuleType("polarguide.roll.simulate")
    fake.simulate_statistics = simulate_statistics
    monkeypatch.setitem(sys.modules, "polarguide.roll.simulate", fake)
    dash.ship = "demo"
    dash.build_office()
    # in a thread of its own: pytest-playwright's sync API keeps an event loop running in
    # this thread once a browser test has run, and asyncio.run refuses to nest
    with concurrent.futures.ThreadPoolExecutor(1) as pool:
        pool.submit(asyncio.run, dash._on_history()).result()
    assert calls["gm_m"] == 1.2 and calls["ship"] == "demo" and calls["realizations"] == 1
    assert abs(calls["heading_deg"]) == 0.0                     # course 180, waves from 000
    warm, exposure = dash.history_span()                        # the cube's own run
    assert calls["warmup_s"] == warm and calls["exposure_h"] * 3600 == pytest.approx(exposure)
    assert len(dash.history_src.data["t"]) == 11
    note = _text(dash.history_note)
    assert "ONE REALISATION" in note and "warm-up" in note and "exposure" in note
    assert "one realisation" in dash.history_fig.title.text.lower()
    assert dash.history_warmup.right == warm
    short = dash.time_history(duration_s=600.0)                 # a short sample says so
    assert "A SHORT SAMPLE of 600 s" in short["message"]


@pytest.mark.regression
def test_time_history_failure_is_a_message(dash, monkeypatch):
    fake = types.ModuleType("polarguide.roll.simulate")

    def boom(*a, **k):
        raise RuntimeError("solver blew up")
    fake.simulate_statistics = boom
    monkeypatch.setitem(sys.modules, "polarguide.roll.simulate", fake)
    dash.ship = "demo"
    res = dash.time_history()
    assert not res["ok"] and "solver blew up" in res["message"]


@pytest.mark.regression
def test_cube_for_another_ship_warns(tmp_path):
    p = write_synthetic_cube(tmp_path / "other.nc", ship_name="Other ship", lpp_m=200.0)
    d = build_dashboard(p, ship="demo")
    assert "built for 'Other ship'" in _text(d.status)


@pytest.mark.regression
@pytest.mark.parametrize("content", [None, b"garbage, not netCDF"])
def test_missing_or_corrupt_cube_gives_a_clear_page(tmp_path, content):
    p = tmp_path / "cube.nc"
    if content is not None:
        p.write_bytes(content)
    page = create_app(p)
    text = _text(page.objects[0])
    assert "ERROR" in text and str(p) in text
    assert ("not found" in text) or ("not a readable netCDF" in text)
    assert "Traceback" not in text
    assert "pg-status" in page.objects[0].css_classes
    page.get_root(Document())


@pytest.mark.regression
def test_serve_subparser_and_origins():
    parser = argparse.ArgumentParser(prog="polarguide")
    sub = parser.add_subparsers(dest="command")
    add_subparser(sub)
    args = parser.parse_args(["serve"])
    assert (args.cube, args.port, args.address) == (None, 5006, "127.0.0.1")
    assert args.func is run_cli
    args = parser.parse_args(["serve", "--cube", "x.nc", "--port", "5010", "--address",
                              "0.0.0.0", "--allow-websocket-origin", "bridge-pc"])
    assert (args.cube, args.port, args.address) == ("x.nc", 5010, "0.0.0.0")
    assert websocket_origins("127.0.0.1", 5006) == ["127.0.0.1:5006", "localhost:5006"]
    lan = websocket_origins("192.168.1.20", 5006, ["bridge-pc"])
    assert "192.168.1.20:5006" in lan and "bridge-pc:5006" in lan
    args.port = 70000
    with pytest.raises(InputError, match="--port"):
        run_cli(args)


@pytest.mark.regression
def test_print_this_view_is_a_one_page_vector_pdf(dash, tmp_path):
    import re
    import shutil
    import subprocess

    data = dash._print_view_pdf().getvalue()
    assert data.startswith(b"%PDF")
    if shutil.which("pdftotext") is None:
        pytest.skip("pdftotext (poppler-utils) not installed: only the PDF header is checked")
    p = tmp_path / "view.pdf"
    p.write_bytes(data)
    text = subprocess.run(["pdftotext", str(p), "-"], capture_output=True, text=True).stdout
    assert "GM" in text and "Hs" in text and "Tp" in text
    assert "supporting tool" in text.lower()
    info = subprocess.run(["pdfinfo", str(p)], capture_output=True, text=True).stdout
    # the whole view, continued on a second page rather than cut
    assert re.search(r"^Pages:\s+[12]$", info, re.M)
    assert "Smallest changes to safe water" in text
    images = subprocess.run(["pdfimages", "-list", str(p)], capture_output=True, text=True).stdout
    assert len(images.strip().splitlines()) <= 2          # header lines only: no raster images


# ----------------------------------------------------------------------------------------------
# which wave period; stale text; Hs below the cube
@pytest.mark.regression
def test_period_kind_is_converted_explicitly(dash):
    from polarguide.sea import spectra
    rz, r1 = (float(v) for v in spectra.spectral_period_ratios("jonswap", 3.3))
    dash.tp.value = 9.0
    assert dash.pslice.tp_s == pytest.approx(9.0)                 # a forecast Tp: as entered
    assert dash.inputs()["tw_s"] == pytest.approx(9.0 * rz)       # Circ.1228 uses Tz
    dash.period_kind.value = "tz"                                 # observed from the bridge
    assert dash.pslice.tp_s == pytest.approx(9.0 / rz)
    assert dash.inputs()["tw_s"] == pytest.approx(9.0)
    status = _text(dash.status)
    assert "observed mean period Tz 9.0 s" in status and f"{9.0 / rz:.1f} s" in status
    assert "TW is the mean period an observer times" in _text(dash.method)
    # the screening bands are those of TW = 9 s, not of the peak period
    tr = dash.pslice.roll_period_s
    want = circ1228.circ1228_bands(9.0, tr, dash.guide.lpp_m, 7.0, 0.10)
    assert dash.polar.screen.data["ys"] == dash.polar._screen_data(want)["ys"]
    other = circ1228.circ1228_bands(9.0 / rz, tr, dash.guide.lpp_m, 7.0, 0.10)
    assert dash.polar.screen.data["ys"] != dash.polar._screen_data(other)["ys"]
    dash.period_kind.value = "t1"
    assert dash.pslice.tp_s == pytest.approx(9.0 / r1)
    dash.period_kind.value = "tp"


@pytest.mark.regression
def test_text_and_polar_carry_one_revision(dash):
    for gm in (0.5, 1.2, 9.0):
        dash.gm.value = gm
        rev = dash.rev
        assert f"data-rev='{rev}'" in str(dash.recommendation.object)
        assert f"data-rev='{rev}'" in str(dash.status.object)
        assert dash.polar.meta.data["rev"] == [rev]
    assert "NOT ASSESSED" in _text(dash.recommendation)
    assert dash.polar.meta.data["in_range"] == [0]


@pytest.mark.regression
def test_text_is_right_when_the_polar_fails(dash, monkeypatch):
    dash.gm.value = 1.2
    def boom(*a, **k):
        raise RuntimeError("drawing failed")
    monkeypatch.setattr(dash.polar, "update", boom)
    dash.gm.value = 0.5                                           # outside the cube
    assert "NOT ASSESSED" in _text(dash.recommendation)
    assert "polar could not be redrawn" in _text(dash.status)


@pytest.mark.regression
def test_screening_source_never_changes_length(dash):
    from polarguide.dashboard.polar import SCREEN_SLOTS

    for gm, show in ((1.2, True), (0.5, True), (1.2, False), (2.0, True)):
        dash.show_screening.value = show
        dash.gm.value = gm
        assert {len(v) for v in dash.polar.screen.data.values()} == {SCREEN_SLOTS}


@pytest.mark.regression
def test_hs_below_cube_is_assessed_and_said(dash):
    dash.hs.value = 2.0                                           # cube starts at 3 m
    assert dash.pslice.in_range
    assert "below the cube's lowest height" in _text(dash.status)
    assert "NOT ASSESSED" not in _text(dash.recommendation)


@pytest.mark.regression
def test_probability_cube_hover_shows_the_bound(tmp_path):
    from polarguide.dashboard.polar import ZONE_CODE
    from polarguide.risk.zones import SAFE

    d = build_dashboard(write_synthetic_cube(tmp_path / "p.nc", layout="probability"))
    pexc, zone = d.polar.cells.data["pexc"], d.polar.cells.data["zone"]
    assert len(pexc) == len(zone)
    for p, z in zip(pexc, zone):
        v = float(p.rstrip(" %")) / 100
        assert (v < 0.1) == (ZONE_CODE[z] == SAFE), (p, z)
