"""Points of a cube that tests need (found in the cube itself, so that they hold for any cube)."""

from __future__ import annotations

from polarguide.guidance import advice
from polarguide.risk.zones import CAUTION, DANGER


def point_with_options(guide, n_options=2):
    """Initial dashboard inputs where the own ship is in caution or danger and the guidance
    finds at least ``n_options`` changes to safe water (waves from 000 true), or None."""
    lo, hi = guide.speed_limits()
    ld = guide.loadings[0]
    thr = guide.thresholds(ld)
    for gm in guide.gm_m:
        for hs in guide.hs_m:
            for tp in guide.tp_s:
                s = guide.query(ld, gm, hs, tp, thr)
                for course in range(0, 360, 45):
                    for v in (lo, 0.5 * (lo + hi), hi):
                        a = advice.recommend(s, course, v, 0.0, min_speed_kn=lo,
                                               max_speed_kn=hi)
                        if a.zone in (CAUTION, DANGER) and len(a.options) >= n_options:
                            return {"loading": ld, "gm_m": float(gm), "hs_m": float(hs),
                                    "tp_s": float(tp), "course_deg": float(course),
                                    "wave_from_deg": 0.0, "speed_kn": float(v)}
    return None
