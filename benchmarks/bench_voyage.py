"""Voyage screening speed: a 10-day route at 3-hourly steps (80 points).

* **cube**: the whole screening from the cube (forecast at the ship, period conversion, the
  cube's zone for every system, and for every step in caution or danger the changes that clear
  it, later departures included). Goal: <= 10 s after start-up (imports, the cube and the
  forecast read).
* **baseline**, in the same run: what the bridge page computes for one input, repeated for
  the 80 steps with the same seas, course and speed: :meth:`CubeGuide.query` and
  :func:`polarguide.guidance.advice.recommend` of the dominant system (no later departure, no second
  system).
* **live**: the live two-system assessment (:func:`polarguide.guidance.live.assess_now`, the cube's roll
  model) on up to 10 steps where wind sea and swell both matter. Goal: <= 120 s on 2 cores.
  The first call compiles the roll model (numba); it is timed apart as start-up.

Usage::

    python benchmarks/bench_voyage.py [--live-points 10] [--no-live]
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--live-points", type=int, default=10)
    ap.add_argument("--no-live", action="store_true")
    args = ap.parse_args(argv)

    t0 = time.perf_counter()
    from polarguide.cube import query as query_mod
    from polarguide.guidance import advice
    from polarguide.guidance import live
    from polarguide.voyage import assess
    from polarguide.voyage import forecast as fc
    from polarguide.voyage import route as rt
    from polarguide.voyage import synthetic as sy
    from polarguide.voyage.demo import DEMO_LOADING, DEMO_ROUTE, demo_dir as _demo_dir
    t_import = time.perf_counter() - t0

    route = rt.read_route(_demo_dir() / DEMO_ROUTE)
    n_legs = len(route.waypoints) - 1
    dist_m = float(route.leg_lengths_m().sum())
    hours = 240.0 - 1e-6                        # 10 days: 80 steps of 3 h (81 with arrival)
    v = dist_m / (hours * 3600.0) / rt.KNOT
    plan = rt.plan_voyage(route, leg_speeds_kn=np.full(n_legs, v))
    run = rt.parse_time("2027-01-10T00:00Z")
    lat, lon = sy.grid_axes((36.0, 56.0), (-76.0, -2.0), 1.0)
    sea = sy.storm_fields(run, np.arange(0, 253, 3), lat, lon)
    with tempfile.TemporaryDirectory() as d:
        t1 = time.perf_counter()
        path = sy.write_netcdf(sea, Path(d) / "bench.nc")
        t_write = time.perf_counter() - t1
        t1 = time.perf_counter()
        f = fc.read_forecast(path)
        t_read = time.perf_counter() - t1
    t1 = time.perf_counter()
    g = query_mod.load_guide("demo")
    gm = route.vessel_gm_m
    thr = assess.voyage_thresholds(g, DEMO_LOADING, route.vessel_max_roll_deg)
    t_cube = time.perf_counter() - t1
    print(f"start-up: imports {t_import:.2f} s, cube {t_cube:.2f} s, forecast written "
          f"{t_write:.2f} s and read {t_read:.2f} s ({sea.time_s.size} times, "
          f"{lat.size}x{lon.size} grid)")

    # cube screening (twice: the first call warms numpy/scipy paths)
    times = []
    for _ in range(2):
        t1 = time.perf_counter()
        voy = assess.assess_voyage(plan, f, g, DEMO_LOADING, gm, step_h=3.0, thresholds=thr)
        times.append(time.perf_counter() - t1)
    n = len(voy.steps)
    flagged = sum(1 for s in voy.steps if s.zone in assess.NOT_SAFE)
    print(f"cube screening: {n} steps over {hours / 24:.0f} days at {v:.1f} kn, {flagged} in "
          f"caution or danger; {times[0]:.2f} s first, {times[1]:.2f} s second "
          f"({1e3 * times[1] / n:.1f} ms/step); goal <= 10 s: "
          f"{'met' if max(times) <= 10 else 'NOT met'}")

    t1 = time.perf_counter()
    assess.assess_voyage(plan, f, g, DEMO_LOADING, gm, step_h=3.0, thresholds=thr, advise=False)
    t_zones = time.perf_counter() - t1
    print(f"zones only (no changes searched): {t_zones:.2f} s ({1e3 * t_zones / n:.1f} ms/step)")

    # baseline: the bridge page's query + recommend at each step
    lo, hi = g.speed_limits()
    t1 = time.perf_counter()
    agree = 0
    for s in voy.steps:
        if not s.forecast:
            continue
        x = max((y for y in s.seas if y.matters), key=lambda y: y.hs_m)
        ps = g.query(DEMO_LOADING, gm, x.hs_m, x.tp_s, thr)
        adv = advice.recommend(ps, s.course_deg, s.speed_kn, x.from_deg, min_speed_kn=lo,
                                 max_speed_kn=hi)
        agree += int(adv.zone == x.zone)
    t_base = time.perf_counter() - t1
    print(f"baseline (bridge query + recommend, dominant system, per step): {t_base:.2f} s "
          f"({1e3 * t_base / n:.1f} ms/step); screening / baseline = {times[1] / t_base:.1f}; "
          f"dominant-system zones equal to the bridge's at {agree} of "
          f"{sum(s.forecast for s in voy.steps)} steps")

    if args.no_live:
        return
    def both_matter(s):
        hs = sorted((x.hs_m for x in s.seas if x.matters), reverse=True)
        return len(hs) >= 2 and hs[1] >= assess.BOTH_MATTER_RATIO * hs[0]

    both = [s for s in voy.steps if s.forecast and s.sailing and both_matter(s)]
    print(f"live: {len(both)} steps where two systems both matter (the second at least half as high); assessing up to "
          f"{args.live_points}")
    t1 = time.perf_counter()
    live.assess_now(g.attrs.get("ship_path") if Path(str(g.attrs.get("ship_path", ""))).exists()
                    else g.attrs.get("ship_key"), DEMO_LOADING, gm, [(3.0, 9.0, 0.0)],
                    [("warm-up", 0.0, 12.0)], thr, realizations=1,
                    model=str(g.attrs.get("model", "1.5dof")))
    t_jit = time.perf_counter() - t1
    print(f"live start-up (roll model compile or cache load): {t_jit:.1f} s")
    t1 = time.perf_counter()
    voy2 = assess.assess_voyage(plan, f, g, DEMO_LOADING, gm, step_h=3.0, thresholds=thr,
                                live=True, live_points=args.live_points, live_budget_s=120.0)
    t_live = time.perf_counter() - t1
    pts = [s for s in voy2.steps if s.zone_source == "live"]
    print(f"live two-system: {len(pts)} points in {voy2.live_elapsed_s:.1f} s "
          f"({voy2.live_elapsed_s / max(1, len(pts)):.1f} s/point), whole run {t_live:.1f} s; "
          f"goal <= 120 s: {'met' if voy2.live_elapsed_s <= 120 else 'NOT met'}")
    changed = sum(1 for s in pts if s.zone != s.zone_cube)
    print(f"live zone differs from the cube's worst single-system zone at {changed} of "
          f"{len(pts)} points")


if __name__ == "__main__":
    main()
