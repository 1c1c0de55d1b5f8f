"""The dashboard's "Voyage" tab: the planned route against the forecast, step by step.

The route is drawn on a plain latitude/longitude chart (no map tiles: the bridge is offline),
each time step a marker coloured, hatched and lettered by its zone; below it a timeline strip
(time on x, the zone of each step, Hs and the cube's Tp of each wave system, the advised change).
Choosing a step (clicking the strip or the map, or the step slider) calls ``on_select`` with the
sea, course and speed at that time and place, so that the bridge polar can show it
(:func:`apply_to_bridge` sets the bridge page's inputs from it).

CSS hooks: ``pg-voyage`` (the tab), ``pg-voyage-map``, ``pg-voyage-timeline``,
``pg-voyage-seas``, ``pg-voyage-step`` (the step slider), ``pg-voyage-selected`` (the chosen
step in words), ``pg-voyage-advice`` (the advised changes), ``pg-voyage-status`` (provenance,
warnings), ``pg-voyage-run`` (the screen button).
"""

from __future__ import annotations

import html
import logging
import math
from typing import TYPE_CHECKING

import numpy as np
import panel as pn
from bokeh.models import ColumnDataSource, HoverTool, LinearAxis, Range1d
from bokeh.plotting import figure

from polarguide.errors import InputError
from polarguide.risk.zones import HATCH, LABEL, NO_DATA, PALETTES, SAFE, ZONE_NAMES
from polarguide.voyage import assess
from polarguide.voyage import route as rt
from polarguide.voyage.demo import DEMO_FORECAST, DEMO_LOADING, DEMO_ROUTE
from polarguide.voyage.demo import demo_dir as _demo_dir
from polarguide.voyage.forecast import SYSTEM_NAMES, read_forecasts
from polarguide.voyage.route import format_time

if TYPE_CHECKING:
    from typing import Any

    from polarguide.cube.query import CubeGuide
    from polarguide.dashboard.app import BridgeDashboard
    from polarguide.voyage.assess import Voyage

log = logging.getLogger(__name__)

__all__ = ["VoyageTab", "apply_to_bridge", "build_voyage_tab", "step_info", "voyage_tab"]

_SYSTEM_COLORS = ["#1f3f7f", "#7f3f1f", "#3f7f3f", "#6f2f6f"]


def _esc(s):
    return html.escape(str(s))


def step_info(voy: Voyage, index: int) -> dict[str, Any]:
    """The sea, course and speed of one step, for the bridge polar.

    Returns
    -------
    dict
        ``index``, ``time_s`` [s since 1970 UTC], ``time`` (text), ``lat_deg``, ``lon_deg``,
        ``course_deg``, ``speed_kn``, ``zone``; the dominant system's ``hs_m``, ``tp_s`` (the
        cube's peak period) and ``wave_from_deg``; ``swell`` = ``(hs_m, tp_s, from_deg)`` of the
        second system that matters (or None); ``forecast`` (False: no forecast here);
        ``advice`` (text).
    """

    s = voy.steps[int(index)]
    mat = sorted([x for x in s.seas if x.matters and math.isfinite(x.hs_m)],
                 key=lambda x: -x.hs_m)
    dom = mat[0] if mat else None
    sec = mat[1] if len(mat) > 1 else None
    return {"index": int(index), "time_s": s.time_s, "time": format_time(s.time_s),
            "lat_deg": s.lat_deg, "lon_deg": s.lon_deg, "course_deg": s.course_deg,
            "speed_kn": s.speed_kn, "zone": s.zone, "forecast": s.forecast,
            "hs_m": dom.hs_m if dom else float("nan"), "tp_s": dom.tp_s if dom else float("nan"),
            "wave_from_deg": dom.from_deg if dom else float("nan"),
            "swell": (sec.hs_m, sec.tp_s, sec.from_deg) if sec else None,
            "advice": s.advice_text, "loading": voy.loading, "gm_m": voy.gm_m}


def apply_to_bridge(dash: BridgeDashboard, info: dict[str, Any]) -> bool:
    """Set a :class:`polarguide.dashboard.app.BridgeDashboard`'s inputs to a chosen step: the
    dominant system as the polar's sea (its period as the cube's Tp), the second as the swell
    inputs, the planned course and speed, the voyage's loading and GM. Nothing is set where the
    step has no forecast."""
    if not info.get("forecast", True) or not math.isfinite(info.get("hs_m", float("nan"))):
        return False
    dash._muted = True
    try:
        if info.get("loading") in getattr(dash.loading, "options", []):
            dash.loading.value = info["loading"]
        dash.gm.value = round(float(info["gm_m"]), 3)
        dash.period_kind.value = "tp"
        dash.hs.value = round(float(info["hs_m"]), 2)
        dash.tp.value = round(float(info["tp_s"]), 2)
        dash.wave_dir.value = round(float(info["wave_from_deg"]), 1)
        dash.course.value = round(float(info["course_deg"]), 1)
        dash.speed.value = round(float(info["speed_kn"]), 2)
        sw = info.get("swell")
        for w, v in zip((dash.swell_hs, dash.swell_tp, dash.swell_dir),
                        sw if sw else (None, None, None)):
            w.value = None if v is None else round(float(v), 2)
    finally:
        dash._muted = False
    dash.update()
    return True


class VoyageTab:
    """The Voyage tab.

    Parameters
    ----------
    guide : polarguide.cube.query.CubeGuide
        The bridge page's cube.
    voyage : polarguide.voyage.assess.Voyage, optional
        A screened voyage to show; default: the shipped demo voyage, screened on ``guide``.
    on_select : callable, optional
        ``on_select(info)`` with :func:`step_info` when a step is chosen.
    palette : str
        Zone palette (``day``, ``dusk``, ``night``).

    Attributes
    ----------
    points : bokeh.models.ColumnDataSource
        One row per step: ``lon``, ``lat``, ``t`` [ms], ``zone``, ``zone_name``, ``color``,
        ``hatch``, ``label``, ``advice``.
    seas : dict of str -> ColumnDataSource
        Per system ``t``, ``hs``, ``tp``.
    view : panel.viewable.Viewable
    """

    def __init__(self, guide, voyage=None, *, on_select=None, palette="day"):
        self.guide = guide
        self.on_select = on_select
        self.palette = palette
        self.voyage = None
        self.selected = None
        W = 200

        d = _demo_dir()
        self.route_input = pn.widgets.TextInput(label="Route (RTZ or CSV)",
                                                value=str(d / DEMO_ROUTE), width=2 * W,
                                                css_classes=["pg-voyage-route"])
        self.forecast_input = pn.widgets.TextInput(
            name="Forecast files (GRIB or netCDF, separated by ;)", value=str(d / DEMO_FORECAST),
            width=2 * W, css_classes=["pg-voyage-forecast"])
        loads = list(guide.loadings)
        self.loading = pn.widgets.Select(label="Loading", options=loads,
                                         value=DEMO_LOADING if DEMO_LOADING in loads else loads[0],
                                         width=W, css_classes=["pg-voyage-loading"])
        self.gm = pn.widgets.FloatInput(label="GM [m] (empty: the route's vesselGM)", value=None,
                                        step=0.05, width=W, css_classes=["pg-voyage-gm"])
        self.step_h = pn.widgets.Select(label="Time step [h]", options=[1, 3, 6], value=3,
                                        width=W // 2)
        self.run_button = pn.widgets.Button(label="Screen this voyage",
                                            width=W, css_classes=["pg-voyage-run"])
        self.run_button.on_click(lambda e: self.run())
        self.step = pn.widgets.IntSlider(label="Step", start=0, end=1, value=0, width=4 * W,
                                         css_classes=["pg-voyage-step"])
        self.step.param.watch(lambda e: self.select(e.new), "value")
        self.status = pn.pane.HTML("", css_classes=["pg-voyage-status"],
                                   sizing_mode="stretch_width")
        self.selected_text = pn.pane.HTML("", css_classes=["pg-voyage-selected"],
                                          sizing_mode="stretch_width")
        self.advice = pn.pane.HTML("", css_classes=["pg-voyage-advice"],
                                   sizing_mode="stretch_width")
        self.points = ColumnDataSource(self._empty_points())
        self.route_line = ColumnDataSource({"lon": [], "lat": [], "name": []})
        self.seas = {}
        self._build_figures()
        self.view = pn.Column(
            pn.Row(self.route_input, self.forecast_input),
            pn.Row(self.loading, self.gm, self.step_h, self.run_button),
            self.status,
            pn.Row(pn.Column(pn.pane.Bokeh(self.map_fig), css_classes=["pg-voyage-map"]),
                   pn.Column(self.selected_text, self.advice, sizing_mode="stretch_width")),
            self.step,
            pn.Column(pn.pane.Bokeh(self.strip_fig), css_classes=["pg-voyage-timeline"]),
            pn.Column(pn.pane.Bokeh(self.seas_fig), css_classes=["pg-voyage-seas"]),
            css_classes=["pg-voyage"], sizing_mode="stretch_width")
        if voyage is None:
            self.run()
        else:
            self.show(voyage)

    # ------------------------------------------------------------------------------------
    @staticmethod
    def _empty_points():
        return {k: [] for k in ("lon", "lat", "t", "w", "zone", "zone_name", "color", "hatch",
                                "label", "advice", "time", "index")}

    def _build_figures(self):
        self.map_fig = figure(width=560, height=360, title="Route by zone (latitude/longitude)",
                              x_axis_label="longitude [deg]", y_axis_label="latitude [deg]",
                              tools="pan,wheel_zoom,reset,tap", match_aspect=True)
        self.map_fig.line("lon", "lat", source=self.route_line, color="#555555", line_width=1)
        self.map_fig.scatter("lon", "lat", source=self.route_line, marker="square", size=6,
                             color="#111111")
        self.map_fig.text("lon", "lat", text="name", source=self.route_line,
                          text_font_size="8pt", x_offset=4, y_offset=-4)
        r = self.map_fig.scatter("lon", "lat", source=self.points, size=11, fill_color="color",
                                 line_color="#333333", hatch_pattern="hatch",
                                 hatch_color="#333333", hatch_alpha=0.6)
        self.map_fig.add_tools(HoverTool(renderers=[r], tooltips=[
            ("time", "@time"), ("zone", "@zone_name"), ("advice", "@advice")]))
        self.strip_fig = figure(width=1100, height=130, x_axis_type="datetime",
                                title="Zone along the voyage (C caution, D danger, X capsize "
                                      "risk, ? no forecast / not assessed)",
                                tools="xpan,xwheel_zoom,reset,tap", y_range=Range1d(0, 1))
        self.strip_fig.yaxis.visible = False
        rr = self.strip_fig.vbar(x="t", width="w", top=1, bottom=0, source=self.points,
                                 fill_color="color", line_color="#333333", line_width=0.3,
                                 hatch_pattern="hatch", hatch_color="#333333", hatch_alpha=0.6)
        self.strip_fig.text(x="t", y=0.5, text="label", source=self.points,
                            text_align="center", text_baseline="middle", text_font_size="8pt")
        self.strip_fig.add_tools(HoverTool(renderers=[rr], tooltips=[
            ("time", "@time"), ("zone", "@zone_name"), ("advice", "@advice")]))
        self.seas_fig = figure(width=1100, height=220, x_axis_type="datetime",
                               x_range=self.strip_fig.x_range, y_axis_label="Hs [m]",
                               title="Wave systems at the ship: Hs (solid), the cube's Tp "
                                     "(dashed, right axis)", tools="xpan,xwheel_zoom,reset")
        self.seas_fig.extra_y_ranges = {"tp": Range1d(0, 20)}
        self.seas_fig.add_layout(LinearAxis(y_range_name="tp", axis_label="Tp [s]"), "right")
        self.cursor = ColumnDataSource({"t": [], "lon": [], "lat": []})
        self.strip_fig.vbar(x="t", width=1.0, top=1, bottom=0, source=self.cursor,
                            line_color="#000000", line_width=3, fill_alpha=0)
        self.map_fig.scatter("lon", "lat", source=self.cursor, size=20, fill_alpha=0,
                             line_color="#000000", line_width=3)
        self.points.selected.on_change("indices", self._on_tap)

    def _on_tap(self, attr, old, new):
        if new:
            self.step.value = int(new[0])

    # ------------------------------------------------------------------------------------
    def run(self) -> Voyage | None:
        """Screen the voyage of the inputs (never raises: errors go to the status line)."""

        try:
            r = rt.read_route(self.route_input.value.strip())
            plan = rt.plan_voyage(r)
            files = [p.strip() for p in self.forecast_input.value.split(";") if p.strip()]
            fc = read_forecasts(files, area=rt.route_area(r))
            gm = self.gm.value if self.gm.value is not None else r.vessel_gm_m
            thr = assess.voyage_thresholds(self.guide, self.loading.value, r.vessel_max_roll_deg,
                                           source=r.source)
            voy = assess.assess_voyage(plan, fc, self.guide, self.loading.value, gm,
                                       step_h=float(self.step_h.value), thresholds=thr)
        except InputError as exc:
            self.status.object = (f"<div role='alert' data-level='error'><b>ERROR:</b> "
                                  f"{_esc(exc)}</div>")
            return None
        except Exception as exc:   # the bridge never sees a traceback
            log.exception("voyage screening failed")
            self.status.object = (f"<div role='alert' data-level='error'><b>ERROR:</b> the "
                                  f"voyage could not be screened ({_esc(type(exc).__name__)}: "
                                  f"{_esc(exc)})</div>")
            return None
        self.show(voy)
        return voy

    def show(self, voy: Voyage) -> None:
        """Draw a screened voyage."""

        self.voyage = voy
        pal = PALETTES[self.palette].zone
        st = voy.steps
        t_ms = np.array([s.time_s * 1000.0 for s in st])
        dt = np.diff(t_ms)
        w = np.append(dt, dt[-1] if dt.size else 3 * 3600e3) * 0.98
        z = [int(s.zone) for s in st]
        self.points.data = {
            "lon": [s.lon_deg for s in st], "lat": [s.lat_deg for s in st],
            "t": (t_ms + w / 2).tolist(), "w": w.tolist(), "zone": z,
            "zone_name": [ZONE_NAMES[k] + (" (live)" if s.zone_source == "live" else "")
                          for k, s in zip(z, st)],
            "color": [pal[k] for k in z], "hatch": [HATCH[k] or " " for k in z],
            "label": [LABEL[k] for k in z],
            "advice": [s.advice_text or ("no forecast" if not s.forecast else "") for s in st],
            "time": [format_time(s.time_s) for s in st], "index": list(range(len(st)))}
        wps = voy.plan.route.waypoints
        self.route_line.data = {"lon": [x.lon_deg for x in wps], "lat": [x.lat_deg for x in wps],
                                "name": [x.name for x in wps]}
        names = []
        for s in st:
            for x in s.seas:
                if x.system not in names:
                    names.append(x.system)
        self.seas_fig.renderers = [r for r in self.seas_fig.renderers
                                   if getattr(r, "name", "") != "sea"]
        self.seas = {}
        tp_max = 0.0
        for k, n in enumerate(names):
            hs = [next((x.hs_m for x in s.seas if x.system == n), np.nan) for s in st]
            tp = [next((x.tp_s for x in s.seas if x.system == n), np.nan) for s in st]
            src = ColumnDataSource({"t": t_ms.tolist(), "hs": hs, "tp": tp})
            self.seas[n] = src
            c = _SYSTEM_COLORS[k % len(_SYSTEM_COLORS)]
            self.seas_fig.line("t", "hs", source=src, color=c, line_width=2, name="sea",
                               legend_label=f"{SYSTEM_NAMES[n]} Hs")
            self.seas_fig.line("t", "tp", source=src, color=c, line_dash="dashed", name="sea",
                               y_range_name="tp", legend_label=f"{SYSTEM_NAMES[n]} Tp")
            if np.isfinite(tp).any():
                tp_max = max(tp_max, float(np.nanmax(tp)))
        self.seas_fig.extra_y_ranges["tp"].end = max(20.0, math.ceil(tp_max + 1))
        if self.seas_fig.legend:
            self.seas_fig.legend.location = "top_left"
            self.seas_fig.legend.label_text_font_size = "8pt"
        p = voy.provenance()
        notes = "".join(f"<li>{_esc(n)}</li>" for n in voy.notes)
        worst = ZONE_NAMES[voy.worst()]
        self.status.object = (
            f"<div data-worst='{_esc(worst)}'><b>{_esc(p['route'])}</b> "
            f"({_esc(p['route_format'])}), {_esc(p['schedule'])}. Forecast: "
            f"{_esc(p['forecast'])}. Cube: {_esc(p['cube'])}; loading {_esc(voy.loading)}, "
            f"GM {voy.gm_m:g} m; danger from {voy.thresholds.danger_deg:g} deg. "
            f"Worst along the voyage: <b>{_esc(worst.upper())}</b>.<ul>{notes}</ul></div>")
        rows = []
        for i, s in enumerate(st):
            if s.zone == SAFE:
                continue
            txt = s.advice_text or ("no forecast: not assessed" if not s.forecast
                                    else "not assessed" if s.zone == NO_DATA
                                    else "no change found")
            rows.append(f"<tr data-step='{i}'><td>{_esc(format_time(s.time_s))}</td>"
                        f"<td>leg {s.leg + 1}</td><td>{_esc(ZONE_NAMES[s.zone].upper())}</td>"
                        f"<td>{_esc(txt)}</td></tr>")
        legs = "".join(f"<li data-leg='{c.leg + 1}'>{_esc(c.text)}</li>"
                       for c in voy.leg_changes)
        self.advice.object = (("<b>Speed for a whole leg</b><ul>" + legs + "</ul>"
                               if legs else "")
                              + ("<b>Advised changes</b> (smallest first, as the bridge page "
                                 "ranks them)<table>" + "".join(rows[:60]) + "</table>"
                                 if rows else "<b>Every step is safe by the cube.</b>"))
        self.step.end = max(1, len(st) - 1)
        first = next((i for i, s in enumerate(st) if s.zone != SAFE), 0)
        if self.step.value == first:
            self.select(first)
        else:
            self.step.value = first

    def select(self, index: int) -> dict[str, Any] | None:
        """Choose a step: mark it, describe it and call ``on_select``."""

        if self.voyage is None or not self.voyage.steps:
            return None
        index = int(min(max(index, 0), len(self.voyage.steps) - 1))
        s = self.voyage.steps[index]
        info = step_info(self.voyage, index)
        self.selected = info
        self.cursor.data = {"t": [self.points.data["t"][index]], "lon": [s.lon_deg],
                            "lat": [s.lat_deg]}
        seas = "; ".join(
            f"{SYSTEM_NAMES[x.system]} Hs {x.hs_m:.1f} m, Tp {x.tp_s:.1f} s from "
            f"{x.from_deg:03.0f}° ({x.period_kind} {x.period_s:.1f} s as forecast), heading "
            f"{x.heading_deg:.0f}°: {ZONE_NAMES[x.zone] if x.matters else 'not assessed alone'}"
            for x in s.seas if math.isfinite(x.hs_m)) or "no forecast"
        changes = "".join(f"<li>{_esc(c.text)}</li>" for c in s.changes)
        self.selected_text.object = (
            f"<div data-zone='{_esc(ZONE_NAMES[s.zone])}'><b>{_esc(info['time'])}</b>, leg "
            f"{s.leg + 1}, {s.lat_deg:.2f}° {s.lon_deg:.2f}°, course {s.course_deg:03.0f}°, "
            f"{s.speed_kn:.1f} kn: <b>{_esc(ZONE_NAMES[s.zone].upper())}</b><br>{_esc(seas)}"
            + (f"<br>{_esc(s.live_text)}" if s.live_text else "")
            + (f"<ol>{changes}</ol>" if changes else "") + "</div>")
        if self.on_select is not None:
            try:
                self.on_select(info)
            except Exception:      # a broken link must not break the tab
                log.exception("voyage on_select callback failed")
        return info


def build_voyage_tab(guide: CubeGuide, voyage: Voyage | None = None, **kw: Any) -> VoyageTab:
    """A :class:`VoyageTab` on the bridge page's cube."""
    return VoyageTab(guide, voyage, **kw)


def voyage_tab(guide: CubeGuide, voyage: Voyage | None = None,
               **kw: Any) -> tuple[str, pn.Column]:
    """``("Voyage", view)`` for ``pn.Tabs``; the :class:`VoyageTab` is ``view.voyage_tab``."""
    tab = VoyageTab(guide, voyage, **kw)
    tab.view.voyage_tab = tab
    return ("Voyage", tab.view)
