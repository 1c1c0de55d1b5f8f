"""Measuring the onset detector on simulated records (used by the benchmark and the tests).

Definitions
-----------
* An **episode** is a record whose roll reaches the danger angle (default 25 deg). Its
  half-danger time ``t_half`` is the first roll peak of at least half the danger angle in the
  run-up to the first danger crossing: going back from that crossing over the successive roll
  peaks (extrema between zero crossings) for as long as they stay at or above half the danger
  angle.
* The episode is **detected** when the alarm is on at ``t_half``; the **lead time** is
  ``t_half - t_rise``, ``t_rise`` the time the alarm that is on rose (and ``t_danger - t_rise`` to
  the danger angle).
* **False alarms**: alarm rises in records of seas without parametric resonance and of
  synchronous beam-sea roll, per 24 h of simulated sailing.
"""

from __future__ import annotations

import numpy as np

from polarguide.monitor import detector as D


def roll_peaks(t_s, roll_deg):
    """Times [s] and absolute values [deg] of the roll extrema between zero crossings."""
    r = np.asarray(roll_deg, float)
    s = np.signbit(r)
    cuts = np.nonzero(s[1:] != s[:-1])[0] + 1
    edges = np.concatenate([[0], cuts, [r.size]])
    idx = [a + int(np.argmax(np.abs(r[a:b]))) for a, b in zip(edges[:-1], edges[1:]) if b > a]
    idx = np.asarray(idx, int)
    return np.asarray(t_s)[idx], np.abs(r[idx])


def episode_times(t_s, roll_deg, danger_deg: float):
    """(t_half, t_danger) of the first episode of a record [s], or None when roll stays below."""
    tp, ap = roll_peaks(t_s, roll_deg)
    over = np.nonzero(ap >= danger_deg)[0]
    if over.size == 0:
        return None
    j = int(over[0])
    t_danger = float(np.asarray(t_s)[np.argmax(np.abs(np.asarray(roll_deg)) >= danger_deg)])
    k = j
    while k > 0 and ap[k - 1] >= 0.5 * danger_deg:
        k -= 1
    # time the roll first reached half the danger angle within that peak's half-cycle
    r = np.abs(np.asarray(roll_deg, float))
    t = np.asarray(t_s, float)
    i_peak = int(np.searchsorted(t, tp[k]))
    i0 = i_peak
    while i0 > 0 and r[i0 - 1] >= 0.5 * danger_deg:
        i0 -= 1
    return float(t[i0]), t_danger


def run_detector(rec):
    """Detector features, evidence and alarm over a whole record (a MotionRecord)."""
    t_eval, feats = D.features_series(rec.t_s, rec.roll_rad, rec.pitch_rad, rec.heave_m)
    ev = feats.evidence()
    on = D.alarm_series(t_eval, ev)
    return t_eval, feats, on


def score_episode(rec, danger_deg: float):
    """Detection of a record's first episode: dict or None when the record has no episode."""
    ep = episode_times(rec.t_s, np.degrees(rec.roll_rad), danger_deg)
    if ep is None:
        return None
    t_half, t_danger = ep
    t_eval, _, on = run_detector(rec)
    rises = D.alarm_onsets(t_eval, on)
    before = rises[rises <= t_half]
    i = int(np.searchsorted(t_eval, t_half, side="right")) - 1
    on_at_half = bool(i >= 0 and on[i])
    detected = bool(before.size and on_at_half)
    t_rise = float(before[-1]) if detected else None
    return {"t_half_s": t_half, "t_danger_s": t_danger, "detected": detected,
            "lead_half_s": (t_half - t_rise) if detected else None,
            "lead_danger_s": (t_danger - t_rise) if detected else None,
            "window_full": t_half >= D.WINDOW_S, "meta": rec.meta}


def count_false_alarms(rec):
    """Number of alarm rises in a record and its length [s]."""
    t_eval, _, on = run_detector(rec)
    return int(D.alarm_onsets(t_eval, on).size), float(rec.t_s[-1] - rec.t_s[0])


# ----------------------------------------------------------------------------------------------
# scenario sets (demo ship)

RECORD_S = 1800.0
"""Length of each simulated record (after a 300 s warm-up). [s]"""

PARAMETRIC_CONDITIONS = [
    # (loading, GM [m], Hs [m], Tp [s], speed [kn], heading [deg])
    (ld, gm, hs, tp, sp, hd)
    for ld, gm in (("full load", 1.0), ("full load", 1.25), ("full load", 1.5))
    for hs in (8.0, 10.0, 12.0) for tp in (12.0, 13.0)
    for hd, sp in ((180.0, 0.0), (180.0, 3.0), (0.0, 3.0))
]
"""Head and following seas near Te = T_phi/2 where the cube shows parametric roll."""

SYNCHRONOUS_CONDITIONS = [
    ("light load", None, 6.0, 16.0, 0.0, 90.0), ("light load", None, 6.0, 20.0, 0.0, 90.0),
    ("light load", None, 8.0, 18.0, 5.0, 90.0), ("full load", 2.5, 6.0, 18.0, 0.0, 90.0),
    ("full load", 2.5, 8.0, 16.0, 5.0, 120.0), ("full load", 2.5, 8.0, 20.0, 5.0, 60.0),
]
"""Beam and near-beam seas with the peak encounter period near the natural roll period
(T_phi 22 s light load, 21.7 s at GM 2.5 m): synchronous roll of 5-16 deg."""

NON_RESONANT_CONDITIONS = [
    ("full load", 1.5, 5.0, 10.0, 18.0, 180.0), ("full load", 1.5, 6.0, 11.0, 21.0, 180.0),
    ("full load", 1.5, 5.0, 11.0, 16.0, 0.0), ("full load", 1.5, 5.0, 10.0, 12.0, 135.0),
    ("light load", None, 5.0, 9.0, 18.0, 180.0), ("light load", None, 6.0, 10.0, 12.0, 45.0),
    ("full load", 1.5, 4.0, 8.0, 6.0, 90.0), ("light load", None, 4.0, 9.0, 15.0, 150.0),
]
"""Seas without parametric or synchronous resonance (T_phi / Te far from 2 and 1)."""


def noisy(records, rng):
    """Records with the benchmark's sensor noise: roll 0.1 deg, pitch 0.05 deg, heave 0.05 m
    white noise, roll offset uniform in +/- 0.5 deg."""
    return [r.with_noise(rng, roll_offset_deg=float(rng.uniform(-0.5, 0.5))) for r in records]


def measure(ship, *, seeds_parametric, seeds_false, danger_deg: float = 25.0, seed: int = 0,
            parametric=None, synchronous=None, non_resonant=None):
    """The detector's figures on the scenario sets.

    Parameters
    ----------
    ship : polarguide.ship.model.Ship
    seeds_parametric, seeds_false : sequence of int
        Sea realisations per condition for the parametric set and for the false-alarm sets.
    danger_deg : float
        Danger angle. [deg]
    seed : int
        Seed of the sensor noise.
    parametric, synchronous, non_resonant : list, optional
        Condition lists (default the module's).

    Returns
    -------
    dict
        ``episodes``, ``detected``, ``detection_fraction``, ``excluded_short_history``,
        ``lead_half_s`` and ``lead_danger_s`` (median, 10th percentile), per false-alarm set
        ``hours``, ``false_alarms``, ``per_24h``, and the list of missed episodes.
    """
    from support import monitor_synthetic as Y

    rng = np.random.default_rng(seed)
    out = {}
    eps, short = [], 0
    for c in (parametric or PARAMETRIC_CONDITIONS) if len(seeds_parametric) else ():
        for r in noisy(Y.irregular_records(ship, *c, seeds_parametric, RECORD_S), rng):
            s = score_episode(r, danger_deg)
            if s is None:
                continue
            if not s["window_full"] or s["t_half_s"] < D.WINDOW_S + 60.0:
                short += 1
                continue
            eps.append(s)
    det = [e for e in eps if e["detected"]]
    lh = np.array([e["lead_half_s"] for e in det]) if det else np.array([np.nan])
    ld = np.array([e["lead_danger_s"] for e in det]) if det else np.array([np.nan])
    out["parametric"] = {
        "episodes": len(eps), "detected": len(det),
        "detection_fraction": len(det) / len(eps) if eps else float("nan"),
        "excluded_short_history": short,
        "lead_half_median_s": float(np.median(lh)), "lead_half_p10_s": float(np.percentile(lh, 10)),
        "lead_danger_median_s": float(np.median(ld)),
        "lead_danger_p10_s": float(np.percentile(ld, 10)),
        "missed": [dict(e["meta"], t_half_s=e["t_half_s"]) for e in eps if not e["detected"]],
    }
    for name, conds in (("synchronous", synchronous or SYNCHRONOUS_CONDITIONS),
                        ("non_resonant", non_resonant or NON_RESONANT_CONDITIONS)):
        n_fa, secs, mx = 0, 0.0, 0.0
        for c in conds:
            for r in noisy(Y.irregular_records(ship, *c, seeds_false, RECORD_S), rng):
                k, s = count_false_alarms(r)
                n_fa += k
                secs += s
                mx = max(mx, float(np.degrees(np.abs(r.roll_rad)).max()))
        out[name] = {"hours": secs / 3600.0, "false_alarms": n_fa,
                     "per_24h": n_fa / (secs / 86400.0) if secs else float("nan"),
                     "max_roll_deg": mx}
    return out


THREEDOF_PARAMETRIC = [
    ("full load", gm, hs, tp, sp, 180.0)
    for gm in (1.0, 1.25) for hs in (8.0, 10.0, 12.0) for tp in (12.0, 13.0)
    for sp in (0.0, 4.0)
]
"""Head seas for the cross-check with the 3-DOF model's own (dynamic) pitch and heave."""

THREEDOF_NON_RESONANT = [
    ("full load", 1.5, 5.0, 10.0, 18.0, 180.0), ("full load", 1.5, 6.0, 11.0, 21.0, 180.0),
    ("light load", None, 5.0, 9.0, 18.0, 180.0), ("full load", 1.5, 5.0, 9.0, 10.0, 0.0),
]
"""Head and following seas without resonance, 3-DOF."""


def measure_threedof(ship, *, seeds, danger_deg: float = 25.0, seed: int = 0,
                     parametric=None, non_resonant=None):
    """The detector on 3-DOF records (dynamic heave and pitch; head and following seas only)."""
    from support import monitor_synthetic as Y

    rng = np.random.default_rng(seed)

    def records(conds):
        for ld, gm, hs, tp, sp, hd in conds:
            for sd in seeds:
                r = Y.threedof_record(ship, ld, gm, speed_kn=sp, heading_deg=hd, hs_m=hs,
                                      tp_s=tp, seed=sd, duration_s=RECORD_S, warmup_s=60.0)
                yield noisy([r], rng)[0]

    eps, short = [], 0
    for r in records(parametric or THREEDOF_PARAMETRIC):
        s = score_episode(r, danger_deg)
        if s is None:
            continue
        if s["t_half_s"] < D.WINDOW_S + 60.0:
            short += 1
            continue
        eps.append(s)
    det = [e for e in eps if e["detected"]]
    n_fa, secs = 0, 0.0
    for r in records(non_resonant or THREEDOF_NON_RESONANT):
        k, s = count_false_alarms(r)
        n_fa += k
        secs += s
    lh = [e["lead_half_s"] for e in det]
    return {"episodes": len(eps), "detected": len(det), "excluded_short_history": short,
            "detection_fraction": len(det) / len(eps) if eps else float("nan"),
            "lead_half_median_s": float(np.median(lh)) if lh else float("nan"),
            "non_resonant_hours": secs / 3600.0, "non_resonant_false_alarms": n_fa}
