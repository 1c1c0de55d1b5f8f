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

import html
import logging
import threading
from pathlib import Path

import numpy as np

log = logging.getLogger(__name__)

STRIP_S = 300.0
"""Time shown in the strip. [s]"""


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
        from polarguide.monitor import MotionMonitor
        from polarguide.monitor import spectral as P
        from polarguide.monitor.sources import parse_source

        kind, where, _ = parse_source(source)  # bad SOURCE: InputError before serving
        if kind == "csv" and not Path(where).is_file():
            from polarguide.errors import InputError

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

    def stop(self):
        self._stop.set()

    def _run(self):
        from polarguide.errors import InputError
        from polarguide.monitor.engine import run_monitor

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
        import panel as pn
        from bokeh.models import ColumnDataSource, Range1d
        from bokeh.plotting import figure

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
        self.alarm_text = pn.pane.HTML("", sizing_mode="stretch_width")
        self.ack = pn.widgets.Button(label="Acknowledge", css_classes=["pg-alarm-ack"],
                                     width=140)
        self.ack.on_click(self._acknowledge)
        self.alarm = pn.Row(self.alarm_text, self.ack, css_classes=["pg-alarm"],
                            sizing_mode="stretch_width", visible=False,
                            styles={"background": "#c00000", "color": "white",
                                    "font-size": "1.3em", "font-weight": "bold"})
        self.view = pn.Column(
            self.alarm,
            pn.Column(pn.pane.HTML("<b>Ship motion (live)</b>"), pn.pane.Bokeh(fig),
                      self.readout, css_classes=["pg-monitor"], sizing_mode="stretch_width"),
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

    def refresh(self):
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
        if active:
            since = st.get("alarm_since_s")
            self.alarm_text.object = (
                "PARAMETRIC ROLL ONSET: roll at half the pitch period and growing. "
                "Change course or speed (see the polar)."
                + (f" Since t = {since:.0f} s." if since is not None else "")
                + (" (acknowledged)" if acked else ""))

    def _with_entered_gm(self, st: dict) -> dict:
        """The status with the GM check redone against the GM typed into the page, if any."""
        from polarguide.monitor import spectral as P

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
        import dataclasses

        chk = P.gm_check(pe, dataclasses.replace(sd, gm_m=gm))
        st.update(gm_warning=bool(chk.disagree), gm_message=chk.message)
        return st

    def _readout(self, st) -> str:
        def f(v, fmt):
            return "-" if v is None else format(v, fmt)

        q = st.get("roll_period_quality") or []
        parts = [f"roll {f(st.get('roll_deg'), '.1f')} deg, pitch "
                 f"{f(st.get('pitch_deg'), '.1f')} deg",
                 f"roll period {f(st.get('roll_period_s'), '.1f')} &plusmn; "
                 f"{f(st.get('roll_period_sd_s'), '.1f')} s"]
        if st.get("gm_entered_m") is not None:
            parts.append(f"GM from period {f(st.get('gm_from_period_m'), '.2f')} &plusmn; "
                         f"{f(st.get('gm_from_period_sd_m'), '.2f')} m (IMO relation "
                         f"{f(st.get('gm_imo_m'), '.2f')} m), entered "
                         f"{f(st.get('gm_entered_m'), '.2f')} m")
        text = " &middot; ".join(parts)
        if q:
            text += f"<br><i>period not judged for GM: {html.escape('; '.join(q))}</i>"
        if st.get("gm_warning"):
            text += f"<br><b style='color:#c00000'>{html.escape(st.get('gm_message') or '')}</b>"
        dq = st.get("data_quality") or {}
        bad = {k: v for k, v in dq.items() if k not in ("sentences", "samples") and v}
        if self.hub.error:
            text += f"<br><b>{html.escape(self.hub.error)}</b>"
        elif self.hub.finished:
            text += "<br><i>motion source ended</i>"
        if bad:
            text += "<br><small>data quality: " + ", ".join(
                f"{k.replace('_', ' ')} {v}" for k, v in bad.items()) + "</small>"
        return text


def attach(view, hub: MonitorHub | None):
    """The bridge page with the motion strip and alarm above it (unchanged without a hub)."""
    if hub is None:
        return view
    import panel as pn

    gm_widget = None
    try:   # the page's GM entry, found by its CSS hook (the dashboard itself is not changed)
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
    return pn.Column(pane.view, view, sizing_mode="stretch_width")
