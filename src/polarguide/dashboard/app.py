"""The bridge dashboard as a Panel app: inputs, the polar, recommendations, status, what-ifs.

No physics here: :mod:`polarguide.guidance` queries the cube, screens by Circ.1228 and finds the
recommendations; :mod:`polarguide.dashboard.polar` draws. Each browser session gets its own
:class:`BridgeDashboard`; the cube is read once per file and shared (read-only).
"""

from __future__ import annotations

import asyncio
import dataclasses
import html
import importlib
import io
import logging
import math
import os
import re
import time as _time
from functools import lru_cache, partial
from typing import TYPE_CHECKING

import numpy as np
import panel as pn
from bokeh.models import ColumnDataSource, Range1d
from bokeh.plotting import figure

from polarguide import units
from polarguide.cube import io as cube_io
from polarguide.cube import query as query_mod
from polarguide.cube.io import cube_ship_reference
from polarguide.dashboard.fields import NumberField
from polarguide.dashboard.polar import PolarPlot
from polarguide.dashboard.theme import COMPONENT_CSS, THEMES, page_css
from polarguide.dashboard.voyage_tab import VoyageTab, apply_to_bridge
from polarguide.errors import InputError
from polarguide.guidance import advice as advice_mod
from polarguide.guidance import checks, live
from polarguide.guidance import loading as loading_office
from polarguide.risk.exposure import WARMUP_S
from polarguide.risk.zones import (
    CAPSIZE,
    CAUTION,
    DANGER,
    LABEL,
    NO_DATA,
    PALETTES,
    SAFE,
    ZONE_NAMES,
)
from polarguide.rules import circ1228
from polarguide.sea import periods
from polarguide.sea.shortcrested import WaveSystem
from polarguide.sheets import view as print_view_mod
from polarguide.sheets.style import zone_rule_text

if TYPE_CHECKING:
    from collections.abc import Callable, Mapping
    from typing import Any

    from polarguide.guidance.live import LiveResult
    from polarguide.ship.model import Ship

log = logging.getLogger(__name__)

DEFAULT_CUBE = "demo"
"""The embedded cube, ``data/cubes/demo.nc``; used when no cube is given."""

HISTORY_DURATION_S = 600.0
HISTORY_SEED = 1
LIVE_BUDGET_S = 30.0
"""Time budget of "assess this sea now" (own ship first, then the options). [s]"""
LIVE_MAX_OPTIONS = 4
POLAR_PX = 500
"""Smallest size of the bridge polar: the page fits 1280 px without a horizontal scroll. [px]"""
POLAR_MAX_PX = 820
"""Largest size of the bridge polar, reached on wide screens (1920 px). [px]"""

_LEVEL_WORD = {"error": "ERROR", "warning": "WARNING", "info": "NOTE"}
_ZONE_CSS = {SAFE: "pg-zone-safe", CAUTION: "pg-zone-caution", DANGER: "pg-zone-danger",
             CAPSIZE: "pg-zone-capsize", NO_DATA: "pg-zone-nodata"}


def _num(v):
    """Widget value -> float, NaN when empty or not a number."""
    try:
        f = float(v)
    except (TypeError, ValueError):
        return float("nan")
    return f if math.isfinite(f) else float("nan")


def _esc(s):
    return html.escape(str(s))


def _plot(fig, css):
    """A Bokeh figure in a container carrying the CSS hook (Panel puts no class on the figure)."""
    return pn.Column(pn.pane.Bokeh(fig), css_classes=[css], margin=0)


@lru_cache(maxsize=16)
def _ship_notes_cached(source_path, mtime, ship_key):
    guide = query_mod.load_guide(source_path)
    return tuple(checks.check_ship(guide, ship_key))


def _ship_notes(guide, ship):
    if ship is not None and not isinstance(ship, (str, os.PathLike)):
        return list(checks.check_ship(guide, ship))
    try:
        mtime = os.stat(guide.source_path).st_mtime
    except OSError:
        mtime = 0.0
    return list(_ship_notes_cached(guide.source_path, mtime,
                                   None if ship is None else str(ship)))


def _page_css(name):
    """The palette as CSS custom properties on the page (they inherit into every widget)."""
    return page_css(THEMES[name])


WIDGET_CSS = COMPONENT_CSS
"""Component styling that follows the palette (:mod:`polarguide.dashboard.theme`)."""


def style_all(viewable: pn.viewable.Viewable) -> pn.viewable.Viewable:
    """Give every pane, widget and layout of ``viewable`` the palette-following styling."""
    for obj in viewable.select():
        if "stylesheets" in obj.param and COMPONENT_CSS not in (obj.stylesheets or []):
            obj.stylesheets = list(obj.stylesheets or []) + [COMPONENT_CSS]
    return viewable


class BridgeDashboard:
    """One session's dashboard.

    Parameters
    ----------
    guide : polarguide.cube.query.CubeGuide
        The cube.
    ship : polarguide.ship.model.Ship, str or path, optional
        The ship the bridge expects; a cube built for another ship (or another version of the
        ship file) raises a warning in ``pg-status``. By default the cube's ``ship_path``.
    thresholds : polarguide.risk.zones.Thresholds, optional
        Initial zone thresholds (caution, danger [deg]); editable on screen. By default the
        cube's rule (exposure, confidence, probability limit) with the loading's roll limit
        (``max_roll_deg`` of the ship file) as danger angle; a loading change resets the
        danger angle to the new loading's limit.
    tolerance : float
        Initial Circ.1228 tolerance on TE/(k TR). [-]
    palette : {"day", "dusk", "night"}
    initial : dict, optional
        Initial inputs: ``loading, gm_m, hs_m, tp_s, wave_from_deg, course_deg, speed_kn``.

    Attributes
    ----------
    view : panel.viewable.Viewable
        The page.
    polar : PolarPlot
        The main polar (its sources: ``polar.cells``, ``polar.own``, ...).
    advice : polarguide.guidance.advice.Advice
        The latest recommendation.
    """

    def __init__(self, guide, *, ship=None, thresholds=None, tolerance=None,
                 palette="day", initial=None):
        self.guide = guide
        self.ship = ship
        self.ship_notes = _ship_notes(guide, ship)
        tol = circ1228.DEFAULT_TOLERANCE if tolerance is None else tolerance
        ini = self._defaults()
        ini.update(initial or {})
        if not guide.roll_limits and ship is not None:
            guide.roll_limits = query_mod.loading_roll_limits({}, ship) or guide.roll_limits
        if thresholds is None:
            thresholds = guide.thresholds(ini["loading"])
        self.thresholds = thresholds
        self._muted = False
        W = 150
        self.loading = pn.widgets.Select(label="Loading condition", options=guide.loadings,
                                         value=ini["loading"], width=2 * W + 10,
                                         css_classes=["pg-loading-select"])
        F = partial(NumberField, width=W)
        self.gm = F(label="GM, corrected [m]", value=ini["gm_m"], lo=0.01, hi=10.0,
                    decimals=2, unit="m", css="pg-gm-input")
        self.hs = F(label="Hs [m]", value=ini["hs_m"], lo=0.01, hi=25.0, decimals=2, unit="m",
                    css="pg-hs-input")
        self.tp = F(label="Wave period [s] (kind below)", value=ini.get("period_s", ini["tp_s"]),
                    lo=2.0, hi=30.0, decimals=2, unit="s", css="pg-tp-input")
        self.period_kind = pn.widgets.Select(
            label="The wave period is", options={v: k for k, v in periods.PERIOD_KINDS.items()},
            value=ini.get("period_kind", "tp"), width=2 * W + 10,
            css_classes=["pg-period-kind"])
        self.wave_dir = F(label="Waves from, true [deg]", value=ini["wave_from_deg"], lo=0.0,
                          hi=360.0, decimals=1, unit="deg", css="pg-wave-dir-input")
        self.course = F(label="Own course, true [deg]", value=ini["course_deg"], lo=0.0,
                        hi=360.0, decimals=1, unit="deg", css="pg-course-input")
        self.speed = F(label="Own speed [kn]", value=ini["speed_kn"], lo=0.0, hi=40.0,
                       decimals=1, unit="kn", css="pg-speed-input")
        self.palette = pn.widgets.RadioButtonGroup(options=["day", "dusk", "night"],
                                                   value=palette, width=2 * W + 10,
                                                   css_classes=["pg-palette"])
        self.caution = F(label="Caution from [deg roll]", value=thresholds.caution_deg,
                         lo=0.5, hi=90.0, decimals=1, unit="deg", css="pg-caution-input")
        self.danger = F(label="Danger from [deg roll]", value=thresholds.danger_deg, lo=0.5,
                        hi=90.0, decimals=1, unit="deg", css="pg-danger-input")
        self.tolerance = F(label="Circ.1228 tolerance [%]", value=round(100 * tol, 3), lo=0.0,
                           hi=50.0, decimals=1, unit="%", css="pg-tolerance-input")
        self.show_screening = pn.widgets.Checkbox(label="Show Circ.1228 zones", value=True,
                                                  width=W, css_classes=["pg-screening-toggle"])
        self.gm_a = F(label="What-if GM A [m]", value=ini["gm_m"], lo=0.01, hi=10.0,
                      decimals=2, unit="m", css="pg-gm-a-input")
        gb = min(float(guide.gm_m[-1]), round(ini["gm_m"] + 0.3, 2))
        self.gm_b = F(label="What-if GM B [m]", value=gb, lo=0.01, hi=10.0, decimals=2,
                      unit="m", css="pg-gm-b-input")
        self.swell_hs = F(label="Swell Hs [m] (optional)", value=None, lo=0.01, hi=25.0,
                          decimals=2, unit="m", css="pg-swell-hs-input", allow_empty=True)
        self.swell_tp = F(label="Swell Tp [s]", value=None, lo=2.0, hi=30.0, decimals=2,
                          unit="s", css="pg-swell-tp-input", allow_empty=True)
        self.swell_dir = F(label="Swell from, true [deg]", value=None, lo=0.0, hi=360.0,
                           decimals=1, unit="deg", css="pg-swell-dir-input", allow_empty=True)
        self.assess_button = pn.widgets.Button(
            label=f"Assess this sea now (about {LIVE_BUDGET_S:g} s)",
            width=2 * W + 10, css_classes=["pg-assess-now"])
        self.live_result = pn.pane.HTML("", css_classes=["pg-live-result"],
                                        sizing_mode="stretch_width")
        self.live = None
        self.history_button = pn.widgets.Button(label="Roll time history (one realisation)",
                                                width=2 * W + 10,
                                                css_classes=["pg-history-button"])

        self.print_view = pn.widgets.FileDownload(
            callback=self._print_view_pdf, filename="polarguide_view.pdf",
            label="Print this view (PDF)", width=2 * W + 10,
            css_classes=["pg-print-view"])
        self.polar = PolarPlot(guide, "polar", size=POLAR_PX, legend=False,
                               max_size=POLAR_MAX_PX)
        # the loading-office tab (two more polars, the time history) is built when first opened
        self.polar_a = self.polar_b = self.history_fig = None
        self.history_src = ColumnDataSource({"t": [], "roll": []}, name="history-src")
        self.legend = pn.pane.HTML("", css_classes=["pg-legend"], sizing_mode="stretch_width")

        self.recommendation = pn.pane.HTML("", css_classes=["pg-recommendation"],
                                           sizing_mode="stretch_width", min_height=80)
        self.status = pn.pane.HTML("", css_classes=["pg-status"], sizing_mode="stretch_width")
        self.method = pn.pane.HTML("", css_classes=["pg-method"], sizing_mode="stretch_width")
        self.whatif_text_a = pn.pane.HTML("", css_classes=["pg-whatif-a"], width=380)
        self.whatif_text_b = pn.pane.HTML("", css_classes=["pg-whatif-b"], width=380)
        self.min_gm_text = pn.pane.HTML("", css_classes=["pg-min-gm"],
                                        sizing_mode="stretch_width")
        self.history_note = pn.pane.HTML(
            "Press the button to compute one realisation of the roll at the current point and "
            "exact GM over the cube's own warm-up and exposure (not a statistic).",
            css_classes=["pg-history-note"],
            sizing_mode="stretch_width")
        self.header = pn.pane.HTML(self._header_html(), sizing_mode="stretch_width",
                                   css_classes=["pg-header"])
        self.advice = None
        self.pslice = None
        self.notes = []
        self.rev = 0
        self.monitor_attached = False
        self.monitor_alarm = None       # (since text, acknowledged) while the alarm is active
        self.extra_roots = []           # layouts around the page that follow the palette
        self.extra_figures = []         # figures around the page that follow the palette

        self.widgets = [self.loading, self.gm, self.hs, self.tp, self.period_kind,
                        self.wave_dir, self.course,
                        self.speed, self.palette, self.caution, self.danger, self.tolerance,
                        self.show_screening, self.gm_a, self.gm_b, self.history_button]
        inputs = pn.Column(
            self.loading, pn.Row(self.gm, self.hs), pn.Row(self.tp, self.wave_dir),
            self.period_kind, pn.Row(self.course, self.speed), self.palette,
            pn.Row(self.caution, self.danger), pn.Row(self.tolerance, self.show_screening),
            self.print_view, pn.Row(self.swell_hs, self.swell_tp), self.swell_dir,
            self.assess_button, width=2 * W + 30)
        bridge = pn.Row(
            inputs,
            pn.Column(pn.Column(pn.pane.Bokeh(self.polar.fig, sizing_mode="stretch_width"),
                                css_classes=["pg-polar"], margin=0,
                                sizing_mode="stretch_width"), self.legend,
                      sizing_mode="stretch_width", min_width=POLAR_PX + 20,
                      max_width=POLAR_MAX_PX + 20),
            pn.Column(self.recommendation, self.status, self.live_result, self.method,
                      min_width=300,
                      sizing_mode="stretch_width"),
            sizing_mode="stretch_width")
        self.office = pn.Column(pn.Row(self.gm_a, self.gm_b), self.min_gm_text,
                                sizing_mode="stretch_width", css_classes=["pg-office"])
        # the voyage screening is built the first time its tab is opened (it screens the
        # shipped demo voyage on this cube, a few seconds)
        self.voyage = pn.Column(pn.pane.Markdown("Opening the voyage screening ..."),
                                sizing_mode="stretch_width", css_classes=["pg-voyage"])
        self.voyage_tab = None
        self.tabs = pn.Tabs(("Bridge", bridge), ("Loading office what-if", self.office),
                            ("Voyage", self.voyage), dynamic=False,
                            sizing_mode="stretch_width")
        self.tabs.param.watch(self._on_tab, "active")
        self.view = pn.Column(self.header, self.tabs, sizing_mode="stretch_width",
                              css_classes=["pg-app"], stylesheets=[_page_css("day")])
        self.view._pg_dashboard = self          # for the motion strip (monitor_pane.attach)

        style_all(self.view)
        for w in (self.loading, self.gm, self.hs, self.tp, self.period_kind, self.wave_dir,
                  self.course, self.speed, self.caution, self.danger, self.tolerance,
                  self.show_screening):
            w.param.watch(self._on_change, "value")
        for w in (self.gm_a, self.gm_b):
            w.param.watch(self._on_whatif_change, "value")
        self.palette.param.watch(self._on_palette, "value")
        self.history_button.on_click(self._on_history)
        self.assess_button.on_click(self._on_assess)
        for w in (self.swell_hs, self.swell_tp, self.swell_dir):
            w.param.watch(self._on_change, "value")
        self.fields = [self.gm, self.hs, self.tp, self.wave_dir, self.course, self.speed,
                       self.caution, self.danger, self.tolerance, self.swell_hs,
                       self.swell_tp, self.swell_dir, self.gm_a, self.gm_b]
        for w in self.fields:
            w.param.watch(self._on_problem, "problem")
        self.apply_palette(palette)
        self.update()
        self._live_idle()
        self._ready_cb = None
        try:
            doc = pn.state.curdoc
            if doc is not None and doc.session_context is not None:
                self._ready_cb = pn.state.add_periodic_callback(self._live_idle, period=2000)
        except Exception:  # no server session: the text is set once
            self._ready_cb = None

    def set_monitor_alarm(self, active: bool, since_text: str | None = None,
                          acknowledged: bool = False) -> None:
        """The motion monitor's alarm: while it is active the advice says so first."""
        new = (since_text, bool(acknowledged)) if active else None
        if new != self.monitor_alarm:
            self.monitor_alarm = new
            self.update()

    def _live_idle(self):
        """The live pane before a press: what it does, and whether its model is ready."""
        if self.live is not None or self.assess_button.disabled:
            return
        obj = str(self.live_result.object or "")
        if obj and "data-live='idle'" not in obj:
            return                     # a result, a stale note or a running line: keep it
        ready = self.live_readiness_text()
        self.live_result.object = (
            "<div data-live='idle'>Live assessment: enter a second wave system (swell) if "
            "there is one, then press 'Assess this sea now'. The polar is read from the cube, "
            f"which holds one system.<div class='pg-live-ready'>{_esc(ready)}</div></div>")
        if ready.endswith(": ready") and getattr(self, "_ready_cb", None) is not None:
            self._ready_cb.stop()
            self._ready_cb = None

    # ------------------------------------------------------------------------------------
    def print_view_content(self) -> dict[str, Any]:
        """What "Print this view" prints: the screen's texts (advice, status, method, header)
        and its drawn elements (own ship, options, Circ.1228 bands, true courses round the
        rim), read from the panes and the polar's sources as they are on screen."""
        def words(obj):
            t = re.sub(r"<br\s*/?>|</div>|</tr>", "\n", str(obj or ""))
            t = html.unescape(re.sub(r"<[^>]+>", " ", t))
            return [re.sub(r"[ \t]+", " ", x).strip() for x in t.split("\n") if x.strip()]

        lines = []
        for pane in (self.recommendation, self.status, self.live_result, self.method,
                     self.legend):
            lines += words(pane.object)
        p = self.polar
        od = p.own.data
        own = None
        if len(od["x"]):
            x, y = float(od["x"][0]), float(od["y"][0])
            own = (math.hypot(x, y), math.degrees(math.atan2(x, y)), str(od["text"][0]))
        opts = [(math.hypot(x, y), math.degrees(math.atan2(x, y)), str(t))
                for x, y, t in zip(p.options.data["x"], p.options.data["y"],
                                   p.options.data["text"])]
        sd = p.screen.data
        bands = [{"xs": list(xs), "ys": list(ys), "text": str(t), "dash": str(d)}
                 for xs, ys, t, d, al in zip(sd["xs"], sd["ys"], sd["text"], sd["dash"],
                                             sd["alpha"]) if al > 0]
        cd = p.compass.data
        compass = [(math.degrees(math.atan2(lx, ly)), str(t), math.hypot(lx, ly) / p.radius)
                   for lx, ly, t in zip(cd["lx"], cd["ly"], cd["text"]) if str(t).strip()]
        header = words(self.header.object)
        return {"lines": lines, "own": own, "options": opts, "bands": bands,
                "compass": compass, "header": header, "title": p.fig.title.text}

    def _print_view_pdf(self):
        """The current view as a vector PDF (the sheets' renderer): everything on screen."""

        c = self.print_view_content()
        pdf = print_view_mod.view_pdf(
            self.pslice, ship_name=self.guide.ship_name, lines=c["lines"], monochrome=False,
            header=c["header"], own=c["own"], options=c["options"], bands=c["bands"],
            compass=c["compass"], thresholds=self.thresholds)
        return io.BytesIO(pdf)

    def _defaults(self):
        g = self.guide

        def mid(a):
            return float(a[(a.size - 1) // 2]) if a.size else float("nan")
        lo, hi = g.speed_limits()
        return {"loading": g.loadings[0], "gm_m": mid(g.gm_m), "hs_m": mid(g.hs_m),
                "tp_s": mid(g.tp_s), "wave_from_deg": 0.0, "course_deg": 0.0,
                "speed_kn": float(round(max(lo, min(hi, 0.6 * hi)) * 2) / 2)}

    def _cube_line(self):
        """One line on the cube (file, model, effort): the cube's own description when the
        cube module offers one (``describe_cube(ds)``), else the provenance attributes."""
        g, a = self.guide, self.guide.attrs
        describe = None
        try:
            describe = getattr(cube_io, "describe_cube", None)
        except ImportError:
            describe = None
        ds = getattr(g, "ds", None)
        if describe is not None and ds is not None:
            try:
                return _esc(describe(ds))
            except Exception:  # the header never fails the page
                log.exception("describe_cube failed")
        prov = ", ".join(f"{k} {_esc(a[k])}" for k in ("model", "realizations", "duration_s",
                                                      "created") if k in a)
        return f"cube {_esc(g.source_path)}; {prov}"

    def _header_html(self):
        g = self.guide
        return (f"<div style='font-size:1.15em'><b>polarguide bridge dashboard</b> - "
                f"{_esc(g.ship_name)} (Lpp {g.lpp_m:g} m, service speed "
                f"{g.service_speed_kn:g} kn, minimum speed {g.minimum_speed_kn:g} kn)</div>"
                f"<div class='pg-cube-description' style='font-size:0.85em'>"
                f"{self._cube_line()}</div>"
                f"<div style='font-size:0.85em'>A supporting tool for the master's decision "
                f"(MSC.1/Circ.1228 §1.3), not a substitute for seamanship.</div>")

    def _history_figure(self):
        p = figure(name="history-figure", height=240, sizing_mode="stretch_width",
                   x_axis_label="time [s]", y_axis_label="roll [deg]",
                   x_range=Range1d(0, sum(self.history_span())), y_range=Range1d(-30, 30),
                   tools="pan,wheel_zoom,reset,save", title="roll time history: one realisation")
        p.toolbar.logo = None
        p.line("t", "roll", source=self.history_src, line_width=1.2, name="history-line")
        from bokeh.models import (
            BoxAnnotation,  # imported on use: keeps start-up short outside the dashboard
        )
        self.history_warmup = BoxAnnotation(left=0, right=0, fill_alpha=0.15,
                                            fill_color="#888888", name="history-warmup")
        p.add_layout(self.history_warmup)
        return p

    def _on_tab(self, event):
        if event.new == 1:
            self.build_office()
        elif event.new == 2:
            self.build_voyage()

    def build_voyage(self) -> None:
        """Build the voyage tab on first use: the route coloured by zone, the timeline strip;
        choosing a step sets the bridge tab's inputs to that time and place and shows its polar."""
        if self.voyage_tab is not None:
            return

        def show_on_bridge(info):
            if apply_to_bridge(self, info):
                self.tabs.active = 0

        try:
            self.voyage_tab = VoyageTab(self.guide, on_select=show_on_bridge,
                                        palette=str(self.palette.value or "day"))
        except InputError as exc:          # a cube the demo voyage cannot use: say so
            self.voyage[:] = [pn.pane.Markdown(f"Voyage screening not available: {exc}")]
            return
        self.voyage[:] = [self.voyage_tab.view]

    def build_office(self) -> None:
        """Build the loading-office tab (two-GM polars, time history) on first use."""
        if self.polar_a is not None:
            return
        gm = _num(self.gm.value)
        if np.isfinite(gm):       # start the comparison from the GM on the bridge tab
            self.gm_a.value = round(gm, 2)
            self.gm_b.value = round(min(float(self.guide.gm_m[-1]), gm + 0.3), 2)
        self.polar_a = PolarPlot(self.guide, "whatif-a", size=360, legend=False)
        self.polar_b = PolarPlot(self.guide, "whatif-b", size=360, legend=False)
        self.history_fig = self._history_figure()
        self.office.objects = [
            pn.Row(self.gm_a, self.gm_b),
            pn.Row(pn.Column(_plot(self.polar_a.fig, "pg-polar-a"),
                             self.whatif_text_a),
                   pn.Column(_plot(self.polar_b.fig, "pg-polar-b"),
                             self.whatif_text_b)),
            self.min_gm_text, self.history_button, self.history_note,
            _plot(self.history_fig, "pg-history")]
        style_all(self.office)
        self.apply_palette(self.palette.value)

    # ------------------------------------------------------------------------------------
    def wave_period(self) -> periods.WavePeriod:
        """The entered period converted explicitly (:func:`polarguide.sea.periods.wave_period`)."""
        a = self.guide.attrs
        try:
            gamma = float(a.get("gamma", 3.3))
        except (TypeError, ValueError):
            gamma = 3.3
        return periods.wave_period(_num(self.tp.value), self.period_kind.value or "tp",
                                    str(a.get("spectrum", "jonswap")), gamma)

    def inputs(self) -> dict[str, Any]:
        """Current inputs as floats (NaN when empty); ``tp_s`` is the peak period the entered
        period converts to, ``tw_s`` the Circ.1228 wave period."""
        wp = self.wave_period()
        return {"loading": self.loading.value, "gm_m": _num(self.gm.value),
                "hs_m": _num(self.hs.value), "tp_s": wp.tp_s, "tw_s": wp.tw_s,
                "period_s": wp.entered_s, "period_kind": wp.kind, "period_text": wp.text,
                "wave_from_deg": _num(self.wave_dir.value), "course_deg": _num(self.course.value),
                "speed_kn": _num(self.speed.value)}

    def _current_thresholds(self, notes):
        c, d = _num(self.caution.value), _num(self.danger.value)
        try:
            self.thresholds = dataclasses.replace(self.thresholds, caution_deg=c, danger_deg=d)
        except (ValueError, TypeError):
            # refused, never half-used: the fields go back to the angles in use, marked
            t = self.thresholds
            why = (f"caution must be below danger (caution {c:g}, danger {d:g} deg)")
            self._muted = True
            try:
                for f, keep in ((self.caution, t.caution_deg), (self.danger, t.danger_deg)):
                    typed = f.box.value
                    f.value = keep
                    if _num(typed) != keep:
                        f.refuse(typed, why)
            finally:
                self._muted = False
        return self.thresholds

    def _on_problem(self, event=None):
        if self._muted:
            return
        if event is not None and event.obj in (self.gm_a, self.gm_b):
            self.update_whatif()
        self.update()

    def field_notes(self) -> list[query_mod.Note]:
        """Warnings for entries the page refused (each names the value still in use)."""
        return [query_mod.Note("warning", "input_refused", f.problem)
                for f in self.fields if f.problem]

    def _current_tolerance(self, notes):
        t = _num(self.tolerance.value)
        if not (0 <= t <= 50):
            notes.append(query_mod.Note("warning", "bad_tolerance",
                                       "Circ.1228 tolerance must lie in 0-50 %: using "
                                       f"{100 * circ1228.DEFAULT_TOLERANCE:g} %"))
            return circ1228.DEFAULT_TOLERANCE
        return t / 100.0

    def _on_change(self, event=None):
        if self._muted:
            return
        if event is not None and getattr(event, "obj", None) is self.loading:
            self._loading_defaults(event.new)
        self.update()

    def _loading_defaults(self, loading):
        """A new loading brings its own danger angle (its roll limit, or the default)."""
        t = self.guide.thresholds(loading)
        c = _num(self.caution.value)
        self._muted = True
        try:
            self.danger.value = t.danger_deg
            if not (np.isfinite(c) and c < t.danger_deg):
                self.caution.value = t.caution_deg
        finally:
            self._muted = False

    def _on_whatif_change(self, event=None):
        self.update_whatif()

    def _on_palette(self, event):
        self.apply_palette(event.new)

    def apply_palette(self, name: str) -> None:
        """Day, dusk or night colours for the polars, the page and the inputs."""
        pal = PALETTES[name]
        for p in (self.polar, self.polar_a, self.polar_b):
            if p is not None:
                p.set_palette(name)
        f = self.history_fig
        if f is not None:
            f.background_fill_color = pal.background
            f.border_fill_color = pal.background
            for ax in f.axis:
                ax.axis_label_text_color = pal.foreground
                ax.major_label_text_color = pal.foreground
                ax.axis_line_color = pal.grid
            f.title.text_color = pal.foreground
            f.renderers[0].glyph.line_color = pal.foreground
        self.legend.object = self._legend_html(pal)
        self.view.stylesheets = [_page_css(name)]
        for root in self.extra_roots:
            root.stylesheets = [_page_css(name)]
        th = THEMES[name]
        for fig in self.extra_figures:
            fig.background_fill_color = pal.background
            fig.border_fill_color = pal.background
            for ax in fig.axis:
                ax.axis_label_text_color = th.text
                ax.major_label_text_color = th.text
                ax.axis_line_color = pal.grid
            if fig.legend:
                for lg in fig.legend:
                    lg.background_fill_color = pal.background
                    lg.label_text_color = th.text
        if self.pslice is not None:
            self.update()

    # ------------------------------------------------------------------------------------
    def update(self) -> None:
        """Recompute the polar, the recommendation and the status from the inputs.

        Everything is computed first; then the text panes go to the browser in one message and
        the polar in a second one, so that the advice and the status never depend on the plot's
        update succeeding (a text pane is never left showing the previous inputs). Both carry
        the same revision number (``data-rev`` on the panes, ``rev`` in ``polar-meta``).
        """
        self.rev = getattr(self, "rev", 0) + 1
        try:
            view = self._compute()
        except Exception as exc:  # never stale text, never a traceback on the bridge
            log.exception("dashboard update failed")
            view = None
            err = f"the assessment failed ({type(exc).__name__}: {exc}): NOT ASSESSED"
        with pn.io.hold():                    # message 1: the words
            if view is None:
                self.advice = advice_mod.Advice("no_data", NO_DATA, float("nan"),
                                              text="NOT ASSESSED: " + err)
                self.notes = [query_mod.Note("error", "update_failed", err)]
                self.recommendation.object = self._advice_html(self.advice)
                self.status.object = self._status_html(self.notes, None)
            else:
                self.recommendation.object = view["recommendation"]
                self.status.object = view["status"]
                self.method.object = view["method"]
                self.legend.object = self._legend_html(PALETTES[self.palette.value])
        with pn.io.hold():                    # message 2: the pictures
            try:
                if view is not None:
                    self.polar.set_thresholds(view["thresholds"])
                    self.polar.update(*view["polar_args"], rev=self.rev)
                self._update_whatif()
            except Exception:  # the words above stay right; say the picture is not current
                log.exception("polar update failed")
                self.status.object = self._status_html(
                    list(self.notes) + [query_mod.Note(
                        "error", "polar_failed", "the polar could not be redrawn: it may show "
                        "earlier inputs; rely on the text")], self.pslice)

    def _update(self):
        """Compatibility name of :meth:`update`."""
        self.update()

    def _compute(self):
        """Everything :meth:`update` shows, computed from the inputs without touching the page."""
        i = self.inputs()
        notes = list(self.ship_notes)
        thr = self._current_thresholds(notes)
        notes += self.field_notes()
        tol = self._current_tolerance(notes)
        g = self.guide
        s = g.query(i["loading"], i["gm_m"], i["hs_m"], i["tp_s"], thr)
        self.pslice = s
        notes += checks.check_inputs(g, i["loading"], i["gm_m"], i["hs_m"], i["tp_s"],
                                       i["speed_kn"] if np.isfinite(i["speed_kn"]) else None)
        notes += [n for n in s.notes if n.code == "threshold_below_cube"]
        own_ok = all(np.isfinite(i[k]) for k in ("wave_from_deg", "course_deg", "speed_kn"))
        if not own_ok:
            notes.append(query_mod.Note("warning", "own_ship_missing",
                                       "enter the waves' direction, own course and speed: own "
                                       "ship is not assessed"))
        if i["period_kind"] != "tp" and np.isfinite(i["tp_s"]):
            notes.append(query_mod.Note("info", "period_converted",
                                       "wave period: " + i["period_text"]))
        tw = i["tw_s"]
        tr_s, tr_text = checks.roll_period_beyond_cube(g, i["loading"], i["gm_m"])
        if tr_text:
            notes.append(query_mod.Note("info", "roll_period_scaled",
                                        "Circ.1228 screening stays on outside the cube: "
                                        + tr_text))
        self.screen_tr_s = tr_s
        screen_ok = (np.isfinite(tw) and tw > 0 and np.isfinite(i["hs_m"])
                     and np.isfinite(g.lpp_m))
        screening = (partial(circ1228.circ1228_zones, tw, roll_period_s=tr_s,
                             lpp_m=g.lpp_m, hs_m=i["hs_m"], tolerance=tol)
                     if screen_ok else None)
        if own_ok:
            lo, hi = g.speed_limits()
            advice = advice_mod.recommend(
                s, i["course_deg"], i["speed_kn"], i["wave_from_deg"], min_speed_kn=lo,
                max_speed_kn=hi, screening=(None if screening is None else
                                            lambda v, mu: screening(v, mu)))
        else:
            advice = advice_mod.Advice("no_data", NO_DATA, float("nan"),
                                     text="NOT ASSESSED: enter the waves' direction, own "
                                          "course and speed.")
        self.advice = advice
        bands = None
        if screen_ok and self.show_screening.value:
            bands = circ1228.circ1228_bands(tw, tr_s, g.lpp_m, i["hs_m"], tol)
        title = (f"{i['loading']}: GM {i['gm_m']:.2f} m, Hs {i['hs_m']:g} m, Tp {i['tp_s']:.3g} s"
                 + ("" if s.in_range else "  -  OUTSIDE THE CUBE: NOT ASSESSED"))
        own_flags = []
        if own_ok and screening is not None:
            mu = float(units.wave_heading_from_true(i["course_deg"], i["wave_from_deg"]))
            flags = screening(np.asarray([i["speed_kn"]]), np.asarray([mu]))
            own_flags = [k for k, a in flags.items() if bool(a[0])]
        for k in own_flags:
            notes.append(query_mod.Note("warning", f"circ1228_{k}",
                                       f"own ship inside the Circ.1228 zone: "
                                       f"{circ1228.CIRC1228_LABELS[k]}"))
        if own_ok and not s.in_range:
            extra = []
            if screening is not None and np.isfinite(tr_s):
                extra.append("Circ.1228 screening (needs only TR and TE): own ship " + (
                    "inside " + "; ".join(circ1228.CIRC1228_LABELS[k] for k in own_flags)
                    if own_flags else "outside its zones") + ".")
            near = self._nearest_assessed(i, thr)
            if near:
                extra.append(near)
            if extra:
                advice = dataclasses.replace(advice, text=advice.text + "\n" + "\n".join(extra))
                self.advice = advice
        swell = self.swell_inputs()
        if swell is not None:
            notes.append(query_mod.Note(
                "warning", "second_system",
                f"a second wave system is entered ({swell[0]:g} m, {swell[1]:g} s from "
                f"{advice_mod._deg(swell[2])} true): the polar and the advice are for the first "
                f"system alone (the cube holds one); press 'Assess this sea now' for the "
                f"combined sea"))
        elif any(np.isfinite(_num(w.value)) for w in (self.swell_hs, self.swell_tp,
                                                       self.swell_dir)):
            bad = [f"{name} {_num(w.value):g}" for name, w in (("swell Hs", self.swell_hs),
                                                               ("swell Tp", self.swell_tp))
                   if np.isfinite(_num(w.value)) and _num(w.value) <= 0]
            notes.append(query_mod.Note(
                "warning", "second_system_incomplete",
                ("second wave system not used: " + ", ".join(bad) + " must be > 0") if bad else
                "second wave system incomplete: give its Hs, Tp and direction (all three), or "
                "clear them"))
        self.notes = notes
        if self.live is not None and self.live.signature != self.live_signature():
            self.live_result.object = (
                "<div data-live='stale'><b>LIVE ASSESSMENT OUT OF DATE:</b> the inputs changed "
                "since it was made; press 'Assess this sea now' again.</div>")
            self.live = None
        return {"recommendation": self._advice_html(advice),
                "status": self._status_html(notes, s),
                "method": self._method_html(s, tol, screen_ok), "thresholds": thr,
                "polar_args": (s, i["course_deg"], i["speed_kn"], i["wave_from_deg"], advice,
                               bands, title)}

    def _nearest_assessed(self, i, thr):
        """The verdict at the nearest point the cube covers, labelled as such ('' if none)."""
        g = self.guide
        r = g.ranges()
        moved, vals = [], {}
        for key, name, unit in (("gm_m", "GM", "m"), ("hs_m", "Hs", "m"), ("tp_s", "Tp", "s")):
            x = i[key]
            if not np.isfinite(x):
                return ""
            lo, hi = r[key]
            y = float(min(max(x, lo), hi))
            vals[key] = y
            if abs(y - x) > 1e-9:
                moved.append(f"{name} {y:g} {unit} instead of {x:g} {unit}")
        if not moved:
            return ""
        s2 = g.query(i["loading"], vals["gm_m"], vals["hs_m"], vals["tp_s"], thr)
        if not s2.in_range:
            return ""
        mu = float(units.wave_heading_from_true(i["course_deg"], i["wave_from_deg"]))
        z = int(s2.zone_at(i["speed_kn"], mu))
        if z == NO_DATA:
            return ""
        return (f"Nearest assessed point, for orientation only (not an assessment of the "
                f"entered values): at {', '.join(moved)} the cube gives the own course and "
                f"speed {ZONE_NAMES[z].upper()} "
                f"({advice_mod.zone_statement(s2, i['speed_kn'], mu, z)}).")

    def update_whatif(self) -> None:
        """The two-GM comparison and the smallest safe GM at the current course and speed."""
        with pn.io.hold():
            self._update_whatif()

    def _update_whatif(self):
        i = self.inputs()
        g, thr = self.guide, self.thresholds
        if self.polar_a is None:
            self._update_min_gm(i, g, thr)
            return
        own_ok = all(np.isfinite(i[k]) for k in ("wave_from_deg", "course_deg", "speed_kn"))
        for plot, w, pane in ((self.polar_a, self.gm_a, self.whatif_text_a),
                              (self.polar_b, self.gm_b, self.whatif_text_b)):
            gm = _num(w.value)
            s = g.query(i["loading"], gm, i["hs_m"], i["tp_s"], thr)
            txt = []
            if own_ok:
                mu = float(units.wave_heading_from_true(i["course_deg"], i["wave_from_deg"]))
                z = int(s.zone_at(i["speed_kn"], mu))
                rtxt = _esc(advice_mod.zone_statement(s, i["speed_kn"], mu, z))
                txt.append(f"<b>GM {gm:.2f} m</b>: own ship {ZONE_NAMES[z].upper()} ({rtxt})"
                           + (f", roll period {s.roll_period_s:.1f} s"
                              if np.isfinite(s.roll_period_s) else ""))
            txt += [f"WARNING: {_esc(n.text)}" for n in s.notes]
            plot.set_thresholds(thr)
            plot.update(s, i["course_deg"], i["speed_kn"], i["wave_from_deg"], None, None,
                        f"GM {gm:.2f} m" + ("" if s.in_range else ": NOT ASSESSED"))
            pane.object = "<div data-whatif='1'>" + "<br>".join(txt) + "</div>"
        self._update_min_gm(i, g, thr)

    def _update_min_gm(self, i, g, thr):
        own_ok = all(np.isfinite(i[k]) for k in ("wave_from_deg", "course_deg", "speed_kn"))
        if own_ok:
            mu = float(units.wave_heading_from_true(i["course_deg"], i["wave_from_deg"]))
            res = loading_office.minimum_safe_gm(g, i["loading"], i["hs_m"], i["tp_s"], i["speed_kn"],
                                           mu, thr)
            self.min_gm = res
            self.min_gm_text.object = f"<div data-min-gm='1'>{_esc(res.text)}</div>"
        else:
            self.min_gm = None
            self.min_gm_text.object = "Smallest safe GM: enter course, speed and waves first."

    # ------------------------------------------------------------------------------------
    def _advice_html(self, a):
        css = _ZONE_CSS.get(a.zone, "")
        lines = a.text.split("\n")
        alarm = ""
        if self.monitor_alarm is not None:
            since, acked = self.monitor_alarm
            alarm = ("<div class='pg-alarm-first pg-zone-danger' data-alarm='active' "
                     "style='font-size:1.35em'><b>PARAMETRIC ROLL ALARM from the motion "
                     "monitor" + (f" since {_esc(since)}" if since else "")
                     + (" (acknowledged)" if acked else "") + ": the ship is rolling "
                     "parametrically now. Change course or speed first; the polar below is "
                     "read from the cube at the typed inputs and does not see the measured "
                     "roll.</b></div>")
        if alarm and a.status == "no_change":
            lines[0] = ("The polar at the typed inputs reads safe, but the measured roll says "
                        "otherwise: check the typed GM, sea, course and speed. "
                        + lines[0].replace("No change needed: ", "Polar: "))
        head = (f"<div class='pg-headline {css}' style='font-size:1.35em;line-height:1.3'>"
                f"<b>{_esc(lines[0])}</b></div>")
        rest = "".join(f"<div>{_esc(x)}</div>" for x in lines[1:])
        if self.monitor_attached:
            rest += ("<div class='pg-input-source'>Polar inputs: GM, sea, course and speed "
                     "as typed on this page; the motion monitor measures roll and pitch only "
                     "and sets none of them.</div>")
        head = alarm + head
        return (f"<div role='status' data-status='{a.status}' data-rev='{self.rev}' "
                f"data-zone='{_esc(ZONE_NAMES[a.zone])}'>{head}{rest}</div>")

    def _legend_html(self, pal):
        """The zone key: a colour chip (with the cell's letter beside it, never on the fill,
        so that the letter keeps its contrast in every palette) and the zone in words."""
        rows = []
        for z, text in query_mod.legend_entries(self.thresholds,
                                               self.guide.layout == "probability"):
            rows.append(
                f"<span style='display:inline-block;margin:1px 10px 1px 0'>"
                f"<span style='display:inline-block;width:1.4em;height:0.9em;"
                f"vertical-align:middle;background:{pal.zone[z]};border:1px solid "
                f"{THEMES[pal.name].border}'></span> <b>{LABEL[z] or '&nbsp;'}</b> "
                f"{_esc(text)}</span>")
        rows.append("<span style='display:inline-block'>outlined bands: Circ.1228 screening "
                    "(dashed TE≈TR/2, dash-dot TE≈TR, dotted successive high waves, solid "
                    "surf-riding); numbered points: recommended changes</span>")
        return f"<div class='pg-legend-body' style='font-size:0.9em'>{''.join(rows)}</div>"

    def _status_html(self, notes, s):
        g = self.guide
        r = g.ranges()
        parts = [f"<div><b>{_LEVEL_WORD.get(n.level, 'NOTE')}:</b> {_esc(n.text)}</div>"
                 for n in notes]
        if not parts:
            parts = ["<div>Inputs within the cube.</div>"]
        parts.append(
            f"<div style='font-size:0.85em'>cube covers GM {r['gm_m'][0]:g}-{r['gm_m'][1]:g} m, "
            f"Hs {r['hs_m'][0]:g}-{r['hs_m'][1]:g} m, Tp {r['tp_s'][0]:g}-{r['tp_s'][1]:g} s, "
            f"speed {r['speed_kn'][0]:g}-{r['speed_kn'][1]:g} kn; loadings "
            f"{_esc(', '.join(g.loadings))}</div>")
        level = "error" if any(n.level == "error" for n in notes) else (
            "warning" if any(n.level == "warning" for n in notes) else "ok")
        in_range = s is not None and bool(s.in_range)
        return (f"<div role='alert' data-level='{level}' data-rev='{getattr(self, 'rev', 0)}' "
                f"data-in-range='{int(in_range)}'>{''.join(parts)}</div>")

    def _zone_rule(self, t):
        """The zone rule in words, as the sheets print it."""

        lim = self.guide.roll_limits.get(self.loading.value)
        extra = (f" Roll limit of this loading (ship file): {lim:g} deg, the default danger "
                 f"angle." if lim is not None else "")
        if self.guide.layout == "probability":
            return zone_rule_text(t, True) + extra
        return (f"Zones: caution from {t.caution_deg:g}° and danger from {t.danger_deg:g}° of "
                f"{self.guide.statistic}; capsize risk where a realisation capsized." + extra)

    def _method_html(self, s, tol, screen_ok):
        g = self.guide
        trv = getattr(self, "screen_tr_s", s.roll_period_s)
        tr = (f"{trv:.1f} s" if np.isfinite(trv) else "not available")
        if np.isfinite(trv) and not np.isfinite(s.roll_period_s):
            tr += " (scaled from the nearest cube GM)"
        t = self.thresholds
        scr = (f"Circ.1228 screening (outlined, never coloured as danger): TE near TR/2 and "
               f"near TR within ±{100 * tol:g} % (tolerance: a product choice, IMO gives none), "
               f"successive high waves 1.8 <= TE/TW <= 3.0 (only when wave length > 0.8 L and "
               f"Hs > 0.04 L), surf-riding; TW is the mean period an observer times, Tz "
               f"({self.inputs()['period_text']}); the cube is read at Tp; exact deep-water "
               f"TE; TR = {tr}. {circ1228.STATUS_NOTE}."
               if screen_ok else "Circ.1228 screening: not drawn (sea state missing).")
        return ("<div style='font-size:0.85em'>"
                f"<div class='pg-zone-rule'>{_esc(self._zone_rule(t))}</div>"
                f"<div>Interpolation: {_esc(query_mod.INTERPOLATION_TEXT)}.</div>"
                f"<div>{_esc(scr)}</div>"
                "<div>Polar: speed on the radius, heading relative to the waves around, head "
                "seas at the top; ring labels are true courses. Cell letters: C caution, "
                "D danger, X capsize risk, ? no data. Numbered green points: recommended "
                "changes.</div></div>")

    # ------------------------------------------------------------------------------------
    def swell_inputs(self) -> tuple[float, float, float] | None:
        """The second system ``(hs_m, tp_s, from_deg)`` when all three are given, else None."""
        v = tuple(_num(w.value) for w in (self.swell_hs, self.swell_tp, self.swell_dir))
        if all(np.isfinite(x) for x in v) and v[0] > 0 and v[1] > 0:
            return v
        return None

    def live_signature(self) -> tuple[Any, ...]:
        """The inputs a live assessment depends on."""
        i = self.inputs()
        t = self.thresholds
        return (i["loading"], i["gm_m"], i["hs_m"], i["tp_s"], i["wave_from_deg"],
                i["course_deg"], i["speed_kn"], self.swell_inputs(), t.caution_deg,
                t.danger_deg)

    def live_model(self) -> tuple[Ship | str | os.PathLike[str] | None, str, str]:
        """(ship reference, loading, roll model) of the live assessment."""
        return (self.ship_reference(), self.loading.value,
                str(self.guide.attrs.get("model", "1.5dof")))

    def live_readiness_text(self) -> str:
        """The live model's state in words (ready when the server prepared it at start)."""
        ship, ld, model = self.live_model()
        if ship is None:
            return "live model: not available (the cube names no ship file)"
        state, sec = live.readiness(ship, ld, model)
        if state == "ready":
            return f"live model ({model}): ready"
        if state == "preparing":
            return (f"live model ({model}): being prepared, {sec:.0f} s so far (a first press "
                    f"waits for it)")
        return f"live model ({model}): prepared on the first press"

    def live_assessment(self, budget_s: float = LIVE_BUDGET_S,
                        simulate: Callable[..., Mapping[str, Any]] | None = None,
                        realizations: int | None = None,
                        progress: Callable[[int, int, float], object] | None = None
                        ) -> LiveResult:
        """"Assess this sea now": a live simulation at the own course and speed and at the
        recommended alternatives (:func:`polarguide.guidance.live.assess_now`); never raises."""
        i = self.inputs()
        sig = self.live_signature()
        ship = self.ship_reference()
        need = ("gm_m", "hs_m", "tp_s", "wave_from_deg", "course_deg", "speed_kn")
        if ship is None:
            return live.LiveResult(ok=False, signature=sig, message=(
                "Live assessment not available: the cube names no ship file."))
        if not all(np.isfinite(i[k]) for k in need) or i["hs_m"] <= 0:
            return live.LiveResult(ok=False, signature=sig, message=(
                "Live assessment: enter GM, Hs, wave period, waves' direction, course and "
                "speed first."))
        points = [("own ship", i["course_deg"], i["speed_kn"])]
        for n, o in enumerate((self.advice.options if self.advice else [])[:LIVE_MAX_OPTIONS],
                              1):
            points.append((f"option {n}", o.course_deg, o.speed_kn))
        systems = [(i["hs_m"], i["tp_s"], i["wave_from_deg"])]
        if self.swell_inputs() is not None:
            systems.append(self.swell_inputs())
        try:
            model = str(self.guide.attrs.get("model", "1.5dof"))
            if simulate is None:
                live.prepare(ship, i["loading"], model)     # waits for the start-up build
            return live.assess_now(
                ship, i["loading"], i["gm_m"], systems, points, self.thresholds,
                realizations=realizations or live.DEFAULT_REALIZATIONS,
                spreading_s=live.cube_spreading_s(self.guide.attrs), budget_s=budget_s,
                signature=sig, simulate=simulate, model=model, progress=progress)
        except Exception as exc:  # the bridge must never see a traceback
            log.exception("live assessment failed")
            return live.LiveResult(ok=False, signature=sig, message=(
                f"Live assessment failed ({type(exc).__name__}: {exc})"))

    def show_live(self, res: LiveResult) -> None:
        """Put a live assessment on screen (a table in words; colour never alone)."""
        if res.signature != self.live_signature():
            self.live = None
            self.live_result.object = ("<div data-live='stale'><b>LIVE ASSESSMENT DISCARDED:"
                                       "</b> the inputs changed while it ran; press again.</div>")
            return
        self.live = res
        if not res.ok:
            self.live_result.object = f"<div data-live='error'>{_esc(res.message)}</div>"
            return
        rows = "".join(
            f"<tr><td>{_esc(lb)}</td><td>{advice_mod._deg(c)}</td><td>{v:.1f} kn</td>"
            f"<td class='{_ZONE_CSS.get(live.ZONE_CODES.get(z, NO_DATA), '')}'><b>{_esc(z)}"
            f"</b></td><td>{_esc(t)}</td></tr>" for lb, c, v, z, t in live.result_rows(res))
        gm = self.inputs()["gm_m"]
        why = (f"Why it may differ from the polar: the polar reads the worse of the "
               f"neighbouring grid GMs and wave periods of the cube; the live run is at the "
               f"exact GM {gm:.2f} m and the sea as entered, with its own realisations.")
        self.live_result.object = (
            f"<div data-live='done' data-zone='{_esc(ZONE_NAMES[live.worst(res)])}'>"
            f"<div><b>{_esc(res.message)}</b></div><div>sea: {_esc(res.systems_text)}</div>"
            f"<div class='pg-live-why'>{_esc(why)}</div>"
            f"<table style='font-size:0.9em'><tr><th>point</th><th>course</th><th>speed</th>"
            f"<th>zone (live)</th><th>statistics</th></tr>{rows}</table></div>")

    def _live_progress_html(self, done, total, elapsed_s):
        return (f"<div data-live='running' data-done='{done}' data-total='{total}'>LIVE "
                f"ASSESSMENT running: {done} of {total} points done, {elapsed_s:.0f} s elapsed "
                f"(budget {LIVE_BUDGET_S:g} s)</div>")

    async def _on_assess(self, event=None):
        self.assess_button.disabled = True
        ship, ld, model = self.live_model()
        self.live_result.object = self._live_progress_html(0, 1 + len(
            (self.advice.options if self.advice else [])[:LIVE_MAX_OPTIONS]), 0.0)
        doc = pn.state.curdoc
        in_session = doc is not None and doc.session_context is not None
        t0 = _time.perf_counter()
        state = {"done": 0, "total": 0}

        def progress(done, total, elapsed_s):
            state.update(done=done, total=total)
            html_ = self._live_progress_html(done, total, elapsed_s)
            if in_session:
                doc.add_next_tick_callback(partial(setattr, self.live_result, "object", html_))

        def tick():           # the elapsed time moves on between points too
            if self.assess_button.disabled and state["total"]:
                self.live_result.object = self._live_progress_html(
                    state["done"], state["total"], _time.perf_counter() - t0)
        cb = None
        if in_session:
            try:
                cb = pn.state.add_periodic_callback(tick, period=1000)
            except Exception:  # no periodic callbacks: the per-point lines still come
                cb = None
        try:
            loop = asyncio.get_running_loop()
            res = await loop.run_in_executor(None, partial(self.live_assessment,
                                                           progress=progress))
            if cb is not None:
                cb.stop()
                cb = None
            if in_session:
                doc.add_next_tick_callback(partial(self.show_live, res))
            else:
                self.show_live(res)
        finally:
            if cb is not None:
                cb.stop()
            self.assess_button.disabled = False

    def ship_reference(self) -> Ship | str | os.PathLike[str] | None:
        """The ship file for the time history: the cube's ``ship_path``, else ``ship_key``."""
        a = self.guide.attrs
        if self.ship is not None:
            return self.ship

        return cube_ship_reference(a)

    def history_span(self) -> tuple[float, float]:
        """(warm-up, exposure) of the cube's own runs: what one realisation covers. [s]"""
        a = self.guide.attrs
        try:
            exposure = float(a.get("exposure_s", self.thresholds.exposure_h * 3600.0))
        except (TypeError, ValueError):
            exposure = 3600.0
        try:
            warm = float(a.get("warmup_s"))
        except (TypeError, ValueError):
            warm = float(WARMUP_S)
        return warm, exposure

    def time_history(self, duration_s: float | None = None,
                     seed: int = HISTORY_SEED) -> dict[str, Any]:
        """One realisation of roll at the current point and exact GM, computed live with the
        cube's own model over the cube's own warm-up plus exposure.

        Parameters
        ----------
        duration_s : float, optional
            Simulated time; by default the cube's warm-up plus exposure. A shorter one is
            said plainly to be a short sample. [s]

        Returns
        -------
        dict
            ``{"ok": bool, "message": str, "time_s": array, "roll_deg": array,
            "warmup_s": float}``; never raises.
        """
        i = self.inputs()
        try:  # lazy: the solver is heavy, and may be absent from an installation
            simulate = importlib.import_module("polarguide.roll.simulate")
        except ImportError:
            return {"ok": False, "message": "Roll time history not available: the simulation "
                    "module (polarguide.roll.simulate) is not part of this installation."}
        ship = self.ship_reference()
        if ship is None:
            return {"ok": False, "message": "Roll time history not available: the cube names "
                    "no ship file (attributes ship_path / ship_key)."}
        if not all(np.isfinite(i[k]) for k in ("gm_m", "hs_m", "tp_s", "wave_from_deg",
                                               "course_deg", "speed_kn")):
            return {"ok": False, "message": "Roll time history: enter all inputs first."}
        warm, exposure = self.history_span()
        full = duration_s is None or duration_s >= warm + exposure - 1e-6
        if not full:
            warm = min(warm, 0.25 * float(duration_s))
            exposure = float(duration_s) - warm
        model = str(self.guide.attrs.get("model", "1.5dof"))
        mu = float(units.wave_heading_from_true(i["course_deg"], i["wave_from_deg"]))
        try:
            systems = [WaveSystem(i["hs_m"], i["tp_s"], live.signed_wave_heading_deg(
                i["course_deg"], i["wave_from_deg"]),
                spreading_s=live.cube_spreading_s(self.guide.attrs))]
            extra = {} if model == "1.5dof" else {"model": model}
            res = simulate.simulate_statistics(
                ship, i["loading"], i["gm_m"], systems, i["speed_kn"], realizations=1,
                exposure_h=exposure / 3600.0, warmup_s=warm, seed=seed, record=1,
                thresholds_deg=(self.thresholds.caution_deg, self.thresholds.danger_deg),
                **extra)
            t = np.asarray(res["time_s"], float).ravel()
            r = np.asarray(res["roll_deg"], float)
            r = r[0] if r.ndim > 1 else r
            rz = res["realizations"][0]
        except InputError as exc:
            return {"ok": False, "message": f"Roll time history failed: {exc}"}
        except Exception as exc:  # the bridge must never see a traceback
            log.exception("time history failed")
            return {"ok": False, "message": f"Roll time history failed ({type(exc).__name__}: "
                                            f"{exc})"}
        n = min(t.size, r.size)
        t, r = t[:n], r[:n]
        after = r[t >= warm] if n else r
        mx = float(np.nanmax(np.abs(after))) if after.size else float("nan")
        span = (f"the cube's own run: {warm:g} s warm-up (shaded; the cube discards it) + "
                f"{exposure / 3600:g} h exposure" if full else
                f"A SHORT SAMPLE of {float(duration_s):g} s, not the cube's "
                f"{sum(self.history_span()) / 3600:.2f} h run: it may end before the roll builds "
                f"up")
        cap = (f"; CAPSIZED at {rz['time_to_capsize_s']:.0f} s" if rz.get("capsized") else "")
        return {"ok": True, "time_s": t, "roll_deg": r, "warmup_s": warm, "message": (
            f"ONE REALISATION (seed {seed}, model {model}) at GM {i['gm_m']:.2f} m, Hs "
            f"{i['hs_m']:g} m, Tp {i['tp_s']:g} s, {i['speed_kn']:.1f} kn, wave heading "
            f"{mu:.0f}° (180° = head seas), {span}: largest |roll| in the exposure {mx:.1f}°"
            f"{cap}. Another realisation of the same sea differs; the polar's zones are "
            f"statistics over several.")}

    def show_time_history(self, res: Mapping[str, Any]) -> None:
        """Put a :meth:`time_history` result on screen."""
        if res.get("ok"):
            t, r = np.asarray(res["time_s"], float), np.asarray(res["roll_deg"], float)
            self.history_src.data = {"t": t, "roll": r}
            if self.history_fig is not None:
                self.history_fig.title.text = ("roll time history: ONE REALISATION "
                                               "(not a statistic)")
                big = float(np.nanmax(np.abs(r))) if r.size and np.isfinite(r).any() else 0.0
                self.history_fig.y_range.start = -max(5.0, 1.1 * big)
                self.history_fig.y_range.end = max(5.0, 1.1 * big)
                if t.size:
                    self.history_fig.x_range.start = float(t[0])
                    self.history_fig.x_range.end = float(t[-1])
                self.history_warmup.right = float(res.get("warmup_s", 0.0))
        else:
            self.history_src.data = {"t": [], "roll": []}
        self.history_note.object = f"<div data-history='1'>{_esc(res['message'])}</div>"

    async def _on_history(self, event=None):
        self.history_button.disabled = True
        warm, exposure = self.history_span()
        self.history_note.object = (f"Computing one realisation of the cube's own run "
                                    f"({warm:g} s warm-up + {exposure / 3600:g} h)...")
        try:
            loop = asyncio.get_running_loop()
            res = await loop.run_in_executor(None, self.time_history)
            doc = pn.state.curdoc
            if doc is not None and doc.session_context is not None:
                # raw Bokeh models change under the document lock: on the next tick
                doc.add_next_tick_callback(partial(self.show_time_history, res))
            else:
                self.show_time_history(res)
        finally:
            self.history_button.disabled = False


# ----------------------------------------------------------------------------------------------
def error_page(message: str, hint: str = "") -> pn.Column:
    """A clear page for a cube that cannot be used (never a traceback)."""
    body = (f"<h2>polarguide bridge dashboard: no cube</h2>"
            f"<div role='alert' data-level='error'><b>ERROR:</b> {_esc(message)}</div>"
            f"<p>{_esc(hint)}</p>")
    return pn.Column(pn.pane.HTML(body, css_classes=["pg-status"], sizing_mode="stretch_width"),
                     sizing_mode="stretch_width", css_classes=["pg-app", "pg-error-page"])


def build_dashboard(cube_path: str | os.PathLike[str] | None = None,
                    **kw: Any) -> BridgeDashboard:
    """A :class:`BridgeDashboard` for a cube file or shipped cube name (default ``demo``).

    Raises
    ------
    polarguide.errors.CubeFileError
        Missing, corrupt or not a cube.
    """
    guide = query_mod.load_guide(DEFAULT_CUBE if cube_path is None else cube_path)
    return BridgeDashboard(guide, **kw)


def create_app(cube_path: str | os.PathLike[str] | None = None,
               **kw: Any) -> pn.viewable.Viewable:
    """The dashboard page for one browser session.

    Parameters
    ----------
    cube_path : str or path, optional
        Cube file or shipped cube name; default ``$POLARGUIDE_CUBE`` or ``demo``
        (``data/cubes/demo.nc``).
    **kw
        Passed to :class:`BridgeDashboard` (``ship``, ``thresholds``, ``tolerance``,
        ``palette``, ``initial``).

    Returns
    -------
    panel.viewable.Viewable
        The dashboard, or a page explaining why the cube cannot be used (missing, corrupt, not a
        cube). For programmatic access to the widgets and sources use :func:`build_dashboard`.
    """
    if cube_path is None:
        cube_path = os.environ.get("POLARGUIDE_CUBE") or DEFAULT_CUBE
    hint = ("Start the dashboard with a cube file: polarguide serve --cube CUBE.nc (build one "
            "with polarguide cube build SHIP.toml --grid GRID.toml --out CUBE.nc).")
    if str(cube_path) == DEFAULT_CUBE:
        hint = ("The embedded demo cube (data/cubes/demo.nc) is not available in this "
                "installation. " + hint)
    try:
        return build_dashboard(cube_path, **kw).view
    except InputError as exc:
        return error_page(str(exc), hint)
    except Exception as exc:  # never a traceback on the bridge
        log.exception("dashboard failed to start")
        return error_page(f"the dashboard could not start ({type(exc).__name__}: {exc})", hint)
