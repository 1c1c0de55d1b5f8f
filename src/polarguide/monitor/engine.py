"""The motion monitor: a stream of samples in, status rows out (roll period, GM check, alarm).

``polarguide monitor SOURCE [--ship SHIP --loading NAME] [--json]`` and
``polarguide serve --monitor SOURCE`` both run a :class:`MotionMonitor`.
"""

from __future__ import annotations

import collections
import json
import math
import sys
import threading
from collections.abc import Callable
from typing import TYPE_CHECKING, TextIO

import numpy as np

from polarguide.monitor import detector as D
from polarguide.monitor import spectral as P
from polarguide.monitor.sources import Sample, SourceStats, open_source

if TYPE_CHECKING:
    from polarguide.ship.model import Ship

BUFFER_S = 1200.0
"""Motion history kept. [s]"""
PERIOD_EVERY_S = 10.0
"""The roll period and GM are re-estimated this often. [s]"""


class MotionMonitor:
    """Roll period, GM check and parametric-roll alarm on a stream of motion samples.

    Parameters
    ----------
    ship_data : polarguide.monitor.spectral.ShipRollData, optional
        The loading (GM entered, inertia, particulars) for the GM check; without it only the
        period is estimated.
    period_window_s : float
        Roll record of the period estimate. [s]
    """

    def __init__(self, ship_data: P.ShipRollData | None = None, *,
                 period_window_s: float = P.DEFAULT_WINDOW_S):
        self.ship_data = ship_data
        self.period_window_s = period_window_s
        self.t = collections.deque()
        self.roll = collections.deque()
        self.pitch = collections.deque()
        self.heave = collections.deque()
        self.logic = D.AlarmLogic()
        self.stats = SourceStats()
        self.features = None
        self.period = None
        self.gm = None
        self._next_eval = None
        self._next_period = None
        self._lock = threading.Lock()
        self.status = self._status(None)

    # ------------------------------------------------------------------------------------------
    def push(self, s: Sample) -> dict | None:
        """Add a sample; returns a new status row when an evaluation step was due, else None."""
        with self._lock:
            self.t.append(s.t_s)
            self.roll.append(s.roll_rad)
            self.pitch.append(s.pitch_rad)
            self.heave.append(math.nan if s.heave_m is None else s.heave_m)
            while self.t and self.t[0] < s.t_s - BUFFER_S:
                for q in (self.t, self.roll, self.pitch, self.heave):
                    q.popleft()
            if self._next_eval is None:
                self._next_eval = s.t_s + D.STEP_S
                self._next_period = s.t_s + PERIOD_EVERY_S
            if s.t_s < self._next_eval:
                return None
            self._next_eval = s.t_s + D.STEP_S
            self._evaluate(s.t_s)
            self.status = self._status(s)
            return self.status

    def acknowledge(self) -> str:
        """Acknowledge the alarm (it stays shown until it clears)."""
        with self._lock:
            st = self.logic.acknowledge()
            self.status = dict(self.status, alarm_state=st)
            return st

    def snapshot(self) -> dict:
        """The latest status row and the recent motion for display (thread-safe copy)."""
        with self._lock:
            n = len(self.t)
            k = max(0, n - int(300 * 20))
            idx = range(k, n)
            t = np.array([self.t[i] for i in idx])
            return {"status": dict(self.status), "t_s": t,
                    "roll_deg": np.degrees([self.roll[i] for i in idx]),
                    "pitch_deg": np.degrees([self.pitch[i] for i in idx])}

    # ------------------------------------------------------------------------------------------
    def _arrays(self, span_s):
        t = np.fromiter(self.t, float)
        k = int(np.searchsorted(t, t[-1] - span_s))
        sl = slice(k, None)
        heave = np.fromiter(self.heave, float)[sl]
        return (t[sl], np.fromiter(self.roll, float)[sl], np.fromiter(self.pitch, float)[sl],
                None if np.isnan(heave).any() else heave)

    def _evaluate(self, now):
        t, r, p, h = self._arrays(D.WINDOW_S + 2.0)
        evidence = 0.0
        if t.size and t[-1] - t[0] >= D.WINDOW_S - 1.0:
            n = int(round(D.WINDOW_S * D.FS_HZ))
            tu = t[-1] - (np.arange(n)[::-1]) / D.FS_HZ
            rr, pp = np.interp(tu, t, r), np.interp(tu, t, p)
            if h is not None:
                hh = np.interp(tu, t, h)
                if D._prominence(hh[None])[0] > D._prominence(pp[None])[0]:
                    pp = hh
            self.features = D.window_features(rr, pp)
            evidence = float(self.features.evidence()[0])
        self.logic.update(now, evidence)
        if now >= self._next_period:
            self._next_period = now + PERIOD_EVERY_S
            t, r, p, h = self._arrays(self.period_window_s)
            self.period = P.roll_period(t, r, window_s=self.period_window_s, pitch_rad=p,
                                        heave_m=h)
            if self.logic.active and np.isfinite(self.period.period_s):
                # roll in parametric resonance is not at the calm-water natural period
                self.period.quality.append("parametric-roll alarm")
            self.gm = P.gm_check(self.period, self.ship_data) if self.ship_data else None

    def _status(self, s: Sample | None) -> dict:
        f = self.features
        pe, gm = self.period, self.gm
        row = {
            "t_s": None if s is None else round(s.t_s, 3),
            "roll_deg": None if s is None else round(math.degrees(s.roll_rad), 3),
            "pitch_deg": None if s is None else round(math.degrees(s.pitch_rad), 3),
            "heave_m": None if s is None or s.heave_m is None else round(s.heave_m, 3),
            "roll_period_s": _r(pe.period_s if pe else None, 2),
            "roll_period_sd_s": _r(pe.period_sd_s if pe else None, 2),
            "roll_period_quality": list(pe.quality) if pe else ["no data"],
            # GM from the period only when the period is judged to be the natural one
            "gm_from_period_m": _r(gm.gm_model_m if gm and not gm.quality else None, 3),
            "gm_from_period_sd_m": _r(gm.gm_model_sd_m if gm and not gm.quality else None, 3),
            "gm_imo_m": _r(gm.gm_imo_m if gm and not gm.quality else None, 3),
            "gm_imo_status": P.IMO_GM_STATUS or "verified",
            "gm_from_period_unjudged_m": _r(gm.gm_model_m if gm else None, 3),
            "gm_entered_m": _r(self.ship_data.gm_m if self.ship_data else None, 3),
            "gm_warning": bool(gm.disagree) if gm else False,
            "gm_message": gm.message if gm else None,
            "alarm": self.logic.active,
            "alarm_state": self.logic.state,
            "alarm_since_s": self.logic.raised_at_s,
            "detector": None if f is None else {
                "encounter_period_s": _r(1.0 / f.f_pitch_hz[0] if f.f_pitch_hz[0] > 0 else None,
                                         2),
                "roll_period_s": _r(2.0 / f.f_e_hz[0] if f.f_e_hz[0] > 0 else None, 2),
                "coupling": _r(f.coupling[0], 3), "coherence": _r(f.coherence[0], 3),
                "half_share": _r(f.half_share[0], 3), "amp_deg": _r(f.amp_deg[0], 2),
                "forced_share": _r(f.forced_share[0], 3), "cusum": _r(self.logic.cusum, 3)},
            "data_quality": self.stats.as_dict(),
        }
        return row


def _r(v, nd):
    if v is None:
        return None
    v = float(v)
    return round(v, nd) if math.isfinite(v) else None


def run_monitor(source: str, *, ship: Ship | None = None, loading: str | None = None,
                gm_m: float | None = None, replay: str = "fast", json_out: bool = False,
                out: TextIO = sys.stdout, stop: Callable[[], bool] | None = None,
                monitor: MotionMonitor | None = None,
                every_s: float = D.STEP_S) -> MotionMonitor:
    """Run a monitor over a SOURCE until it ends (CSV) or ``stop()`` is true (live).

    Returns
    -------
    MotionMonitor
        With its final status and data-quality counts.
    """
    if monitor is None:
        sd = P.ShipRollData.from_ship(ship, loading, gm_m) if ship is not None else None
        monitor = MotionMonitor(sd)
    samples, stats, kind = open_source(source, replay=replay, stats=monitor.stats, stop=stop)
    last_print = -math.inf
    for s in samples:
        if stop is not None and stop():
            break
        if s is None:
            continue
        row = monitor.push(s)
        if row is None or out is None:
            continue
        if row["t_s"] - last_print + 1e-9 < every_s:
            continue
        last_print = row["t_s"]
        if json_out:
            out.write(json.dumps(row) + "\n")
        else:
            pt = row["roll_period_s"]
            gm = row["gm_from_period_m"]
            q = row["roll_period_quality"]
            out.write(f"t {row['t_s']:9.1f} s  roll {row['roll_deg']:6.1f}  pitch "
                      f"{row['pitch_deg']:5.1f} deg  T_roll "
                      f"{'-' if pt is None else f'{pt:.1f}'} s  GM(T) "
                      f"{'-' if gm is None else f'{gm:.2f}'} m"
                      f"{' (' + q[0] + ')' if q else ''}  "
                      f"{'PARAMETRIC ROLL ALARM' if row['alarm'] else 'no alarm'}\n")
        out.flush()
    return monitor
