"""The live motion strip of the bridge page (``polarguide serve --monitor SOURCE``).

One :class:`MonitorHub` per server reads the SOURCE in a background thread into a
:class:`polarguide.monitor.MotionMonitor`; every browser session gets a :class:`MonitorPane`
that polls it once a second and draws only what the monitor returns: the last five minutes of
roll and pitch, the measured roll period and the GM it implies beside the GM entered, and the
parametric-roll alarm (top priority: a red banner above everything, with an acknowledge
button; it clears itself when the condition is gone). The GM check is made against the GM typed
into the page's GM entry (``pg-gm-input``) when there is one, else the loading's. CSS hooks: ``pg-monitor`` (the strip),
``pg-alarm`` (the alarm banner), ``pg-alarm-ack`` (its button).
"""

from __future__ import annotations

import dataclasses
import html
import logging
import threading
import time
from datetime import datetime, timezone
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from polarguide.dashboard.app import style_all
from polarguide.errors import InputError
from polarguide.monitor import MotionMonitor
from polarguide.monitor import spectral as P
from polarguide.monitor.engine import run_monitor
from polarguide.monitor.sources import parse_source

if TYPE_CHECKING:
    from panel.viewable import Viewable

log = logging.getLogger(__name__)

STRIP_S = 300.0
"""Time shown in the strip. [s]"""

EXPECTED_PERIOD_S = 30.0
"""Roll period assumed for the record a period needs when the ship data give none. [s]"""

_NOT_YET = {"no data", "no peak", "short record", "small roll", "weak peak",
            "no clear natural roll peak"}
"""Period qualities for which no period is shown: the record does not support one yet."""


def clock_text(epoch_s: float) -> str:
    """``"03:12:45 UTC (ship's time 04:12:45, UTC+01:00)"``: UTC and this computer's clock,
    which the bridge keeps on ship's time."""
    u = datetime.fromtimestamp(epoch_s, tz=timezone.utc)
    loc = datetime.fromtimestamp(epoch_s).astimezone()
    off = loc.strftime("%z")
    off = f"UTC{off[:3]}:{off[3:]}" if off else "UTC"
    return f"{u:%H:%M:%S} UTC (ship's time {loc:%H:%M:%S}, {off})"


class MonitorHub:
    """A monitor shared by all sessions, fed by a background reader of SOURCE.

    Parameters
    ----------
    source : str
        CSV log (replayed at real time), ``udp://HOST:PORT`` or ``serial:///dev/ttyX``.
    ship : Ship, optional
        For the GM check, with ``loading``.
    loading : str, optional
    replay : {"realtime", "fast"}
    """

    def __init__(self, source: str, *, ship=None, loading=None, replay: str = "realtime"):

        kind, where, _ = parse_source(source)  # bad SOURCE: InputError before serving
        if kind == "csv" and not Path(where).is_file():

            raise InputError("motion log not found", source=str(where), field="--monitor")
        sd = None
        if ship is not None:
            loading = loading or ship.loadings[0].name
            sd = P.ShipRollData.from_ship(ship, loading)
        self.source = source
        self.replay = replay
        self.monitor = MotionMonitor(sd)
        self.error = None
        self.finished = False
        self._stop = threading.Event()
        self._thread = None

    def start(self) -> "MonitorHub":
        self._thread = threading.Thread(target=self._run, name="polarguide-monitor",
                                        daemon=True)
        self._thread.start()
        return self

    def stop(self) -> None:
        self._stop.set()

    def _run(self):

        try:
            run_monitor(self.source, replay=self.replay, out=None, stop=self._stop.is_set,
                        monitor=self.monitor)
        except InputError as exc:
            self.error = str(exc)
        except Exception as exc:  # never a traceback on the bridge
            log.exception("motion monitor stopped")
            self.error = f"motion monitor stopped: {exc}"
        finally:
            self.finished = True


class MonitorPane:
    """One session's view of a :class:`MonitorHub`."""

    def __init__(self, hub: MonitorHub, *, poll_ms: int = 1000, gm_widget=None):
        import panel as pn  # imported on use: keeps start-up short outside the dashboard
        from bokeh.models import (  # imported on use: keeps start-up short outside the dashboard
            ColumnDataSource,
            Range1d,
        )
        from bokeh.plotting import (
            figure,  # imported on use: keeps start-up short outside the dashboard
        )

        self.hub = hub
        self.gm_widget = gm_widget      # the page's GM entry (pg-gm-input), if any
        self.src = ColumnDataSource({"t": [], "roll": [], "pitch": []})
        fig = figure(height=170, sizing_mode="stretch_width", toolbar_location=None,
                     x_axis_label="time [s]", y_axis_label="angle [deg]")
        fig.line("t", "roll", source=self.src, line_width=2, color="#1f4e79",
                 legend_label="roll (starboard down +)")
        fig.line("t", "pitch", source=self.src, line_width=1.5, color="#7f7f7f",
                 line_dash="dashed", legend_label="pitch (bow up +)")
        fig.legend.location = "top_left"
        fig.y_range = Range1d(-10, 10)
        self.fig = fig
        self.readout = pn.pane.HTML("", css_classes=["pg-monitor-readout"],
                                    sizing_mode="stretch_width")
        self.alarm_text = pn.pane.HTML("", sizing_mode="stretch_width",
                                       css_classes=["pg-alarm-text", "pg-alarm-box"])
        self.ack = pn.widgets.Button(label="Acknowledge", css_classes=["pg-alarm-ack"],
                                     width=170, height=48)
        self.ack.on_click(self._acknowledge)
        self.alarm = pn.Row(self.alarm_text, self.ack, css_classes=["pg-alarm", "pg-alarm-box"],
                            sizing_mode="stretch_width", visible=False,
                            styles={"font-size": "1.6em", "font-weight": "bold",
                                    "padding": "8px", "border": "4px solid currentColor"})
        self.dashboard = None           # the bridge page's BridgeDashboard, set by attach()
        self._alarm_wall = None         # wall-clock time the active alarm began [s since epoch]
        self.view = pn.Column(
            self.alarm,
            pn.Column(pn.pane.HTML("<b>Ship motion (live, from the motion sensors)</b>"),
                      pn.pane.Bokeh(fig), self.readout, css_classes=["pg-monitor"],
                      sizing_mode="stretch_width"),
            sizing_mode="stretch_width")
        self.refresh()
        try:
            if pn.state.curdoc is not None:
                self._cb = pn.state.add_periodic_callback(self.refresh, period=poll_ms)
        except Exception:  # no server session (tests): refresh by hand
            self._cb = None

    def _acknowledge(self, _event=None):
        self.hub.monitor.acknowledge()
        self.refresh()

    def refresh(self) -> None:
        """Pull the monitor's latest state into the widgets."""
        snap = self.hub.monitor.snapshot()
        st = snap["status"]
        t = snap["t_s"]
        if t.size:
            keep = t >= t[-1] - STRIP_S
            tt, rr, pp = t[keep], snap["roll_deg"][keep], snap["pitch_deg"][keep]
            step = max(1, tt.size // 1500)
            self.src.data = {"t": tt[::step] - tt[-1], "roll": rr[::step], "pitch": pp[::step]}
            lim = max(10.0, 1.15 * float(np.nanmax(np.abs(rr))) if rr.size else 10.0)
            self.fig.y_range.start, self.fig.y_range.end = -lim, lim
        st = self._with_entered_gm(st)
        self.readout.object = self._readout(st)
        active = bool(st.get("alarm"))
        self.alarm.visible = active
        acked = st.get("alarm_state") == "acknowledged"
        self.ack.disabled = acked
        since_txt = None
        if active:
            since = st.get("alarm_since_s")
            if self._alarm_wall is None:
                # the log's clock is not the ship's: the alarm's start on this computer's clock
                lag = (float(t[-1]) - float(since)) if (t.size and since is not None) else 0.0
                self._alarm_wall = time.time() - max(lag, 0.0)
            since_txt = clock_text(self._alarm_wall)
            self.alarm_text.object = (
                "<div class='pg-alarm-box' data-alarm='active' style='font-size:24px;font-weight:bold;"
                "line-height:1.25'>PARAMETRIC ROLL ALARM: roll at half the pitch "
                "period and growing. Change course or speed now (see the advice and the "
                f"polar).<div style='font-size:20px'>since {since_txt}"
                + (f"; log time {since:.0f} s" if since is not None else "")
                + (" - acknowledged" if acked else "") + "</div></div>")
        else:
            self._alarm_wall = None
        if self.dashboard is not None:
            try:
                self.dashboard.set_monitor_alarm(active, since_txt, acked)
            except Exception:  # the strip keeps working without the page's advice
                log.exception("alarm note on the advice failed")

    def _with_entered_gm(self, st: dict) -> dict:
        """The status with the GM check redone against the GM typed into the page, if any."""

        w, sd = self.gm_widget, self.hub.monitor.ship_data
        pe = self.hub.monitor.period
        try:
            gm = float(w.value) if w is not None and w.value is not None else None
        except (TypeError, ValueError):
            gm = None
        if gm is None or not gm > 0 or sd is None:
            return st
        st = dict(st, gm_entered_m=round(gm, 3))
        if pe is None:
            return st

        chk = P.gm_check(pe, dataclasses.replace(sd, gm_m=gm))
        st.update(gm_warning=bool(chk.disagree), gm_message=chk.message)
        return st

    def _record_s(self):
        snap_t = self.hub.monitor.snapshot()["t_s"]
        return float(snap_t[-1] - snap_t[0]) if snap_t.size > 1 else 0.0

    def _readout(self, st) -> str:
        """What the record supports, in words: no figure before it does (what is missing and
        how long to wait)."""

        def f(v, fmt):
            return "-" if v is None else format(v, fmt)

        parts = [f"roll {f(st.get('roll_deg'), '.1f')} deg, pitch "
                 f"{f(st.get('pitch_deg'), '.1f')} deg"]
        q = list(st.get("roll_period_quality") or [])
        per = st.get("roll_period_s")
        record = self._record_s()
        sd = self.hub.monitor.ship_data
        expect = None
        for name in ("natural_period_s", "roll_period_s", "tr_s"):
            expect = expect or getattr(sd, name, None)
        expect = float(per or expect or EXPECTED_PERIOD_S)
        need = P.MIN_RECORD_PERIODS * expect
        if per is None or _NOT_YET & set(q):
            why = "; ".join(x for x in q if x in _NOT_YET) or "no estimate yet"
            wait = max(0.0, need - record)
            parts.append(f"roll period: not yet ({html.escape(why)}): the record holds "
                         f"{record:.0f} s, a period needs about {need:.0f} s "
                         f"({P.MIN_RECORD_PERIODS:g} periods of about {expect:.0f} s)"
                         + (f", wait about {wait:.0f} s more" if wait > 0 else
                            ", and a clear roll peak"))
        else:
            parts.append(f"roll period {per:.1f} &plusmn; {f(st.get('roll_period_sd_s'), '.1f')}"
                         f" s")
            gm = st.get("gm_from_period_m")
            gmu = st.get("gm_from_period_unjudged_m")
            if sd is None:
                parts.append("GM from the period: needs the ship file (serve --ship SHIP) for "
                             "its roll inertia")
            elif gm is not None:
                parts.append(f"GM implied by the period {gm:.2f} &plusmn; "
                             f"{f(st.get('gm_from_period_sd_m'), '.2f')} m")
            elif gmu is not None:
                others = [x for x in q if x not in _NOT_YET]
                parts.append(f"GM implied by the period {gmu:.2f} m, not judged ("
                             f"{html.escape('; '.join(others) or 'quality')}: the roll is not "
                             f"at its calm-water natural period)")
        if st.get("gm_imo_m") is not None:
            status = st.get("gm_imo_status") or ""
            parts.append(f"IMO rolling-period relation {st['gm_imo_m']:.2f} m"
                         + (f" ({html.escape(status)})" if status and status != "verified"
                            else ""))
        if st.get("gm_entered_m") is not None:
            parts.append(f"GM typed on this page {st['gm_entered_m']:.2f} m")
        text = " &middot; ".join(parts)
        if st.get("gm_warning"):
            text += (f"<br><b class='pg-zone-danger'>{html.escape(st.get('gm_message') or '')}"
                     f"</b>")
        dq = st.get("data_quality") or {}
        bad = {k: v for k, v in dq.items() if k not in ("sentences", "samples") and v}
        if self.hub.error:
            text += f"<br><b>{html.escape(self.hub.error)}</b>"
        elif self.hub.finished:
            text += "<br><i>motion source ended</i>"
        if bad:
            text += "<br><small>data quality: " + ", ".join(
                f"{k.replace('_', ' ')} {v}" for k, v in bad.items()) + "</small>"
        return f"<div data-monitor='1'>{text}</div>"


def attach(view: Viewable, hub: MonitorHub | None) -> Viewable:
    """The bridge page with the motion strip and alarm above it (unchanged without a hub)."""
    if hub is None:
        return view
    import panel as pn  # imported on use: keeps start-up short outside the dashboard

    dash = getattr(view, "_pg_dashboard", None)
    gm_widget = None
    if dash is not None:
        gm_widget = dash.gm
    else:
        try:   # another page: its GM entry, found by its CSS hook
            for w in view.select(pn.widgets.Widget):
                if "pg-gm-input" in (w.css_classes or []):
                    gm_widget = w
                    break
        except Exception:
            gm_widget = None
    try:
        pane = MonitorPane(hub, gm_widget=gm_widget)
    except Exception:  # the polar keeps working without the strip
        log.exception("motion strip failed")
        return view
    outer = pn.Column(pane.view, view, sizing_mode="stretch_width",
                      stylesheets=list(view.stylesheets or []))
    if dash is not None:
        pane.dashboard = dash
        dash.monitor_attached = True
        dash.extra_roots.append(outer)
        dash.extra_figures.append(pane.fig)
        style_all(pane.view)
        dash.apply_palette(dash.palette.value)
        pane.refresh()
        dash.update()
    return outer
