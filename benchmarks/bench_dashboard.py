"""Benchmark: the bridge dashboard's responsiveness.

1. Server side: time from an input change (a new GM) to new plot data in the Bokeh sources,
   with the Bokeh document attached as in a session (cube query, recommendations, smallest safe
   GM, Circ.1228 bands, all data pushes). Goal: 200 ms or less.
2. Browser: page-ready time in Debian chromium (from navigation to the polar's data present in
   the browser's Bokeh document), and the browser round trip of a GM change. Goal: 5 s or less.

The cube is ``--cube CUBE.nc`` if given, else two synthetic cubes with the real schema: the small
test cube (7 speeds x 13 headings) and the same data interpolated to a bridge-size grid
(25 speeds x 37 headings, 1 kn x 5 deg).

3. With ``--live``: "assess this sea now" on the demo cube (a caution point with recommended
   changes, a 2.5 m / 16 s swell beside the wind sea): the live 1.5-DOF simulation of own ship
   and options, 22 realisations of the exposure each. Goal: within the 90 s budget.

Run:  python benchmarks/bench_dashboard.py [--cube CUBE.nc] [--no-browser] [--live]
"""

from __future__ import annotations

import argparse
import statistics
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "tests"))

CHROMIUM = Path("/usr/bin/chromium")
GOAL_UPDATE_MS = 200.0
GOAL_READY_S = 5.0


def make_cubes(tmp):
    from synthetic_cube import synthetic_cube

    from polarguide.cube.io import write_atomic_netcdf

    small = synthetic_cube()
    big = small.interp(speed_kn=np.arange(0.0, 24.0 + 1e-9, 1.0),
                       heading_deg=np.arange(0.0, 180.0 + 1e-9, 5.0))
    big["natural_roll_period_s"] = small["natural_roll_period_s"]
    big.attrs = dict(small.attrs)
    out = {}
    for name, ds in (("small 7x13", small), ("bridge 25x37", big)):
        p = Path(tmp) / f"{name.split()[0]}.nc"
        write_atomic_netcdf(ds, p)
        out[name] = p
    return out


def bench_server(cube, label, n=15):
    from bokeh.document import Document

    from polarguide.dashboard import build_dashboard

    t0 = time.perf_counter()
    d = build_dashboard(cube)
    d.view.get_root(Document())
    t_build = time.perf_counter() - t0
    g = d.guide
    gms = np.linspace(float(g.gm_m[0]) + 0.01, float(g.gm_m[-1]), n)
    d.course.value, d.speed.value = 180.0, 6.0          # a point needing a recommendation
    results = {}
    for tab in ("bridge tab", "both tabs built"):
        if tab == "both tabs built":
            d.build_office()
        times = []
        for gm in gms:
            before = list(d.polar.cells.data["roll"])
            t = time.perf_counter()
            d.gm.value = float(gm)
            dt = time.perf_counter() - t
            assert list(d.polar.cells.data["roll"]) != before
            times.append(dt * 1e3)
        results[tab] = times
    n_cells = len(d.polar.cells.data["zone"])
    print(f"[server] {label}: {n_cells} wedges; session build {t_build * 1e3:.0f} ms")
    for tab, times in results.items():
        print(f"  GM change -> new plot data ({tab}): median {statistics.median(times):.1f} ms, "
              f"max {max(times):.1f} ms (goal <= {GOAL_UPDATE_MS:.0f} ms)")
    return max(statistics.median(t) for t in results.values())


def bench_browser(cube, label, loads=3):
    if not CHROMIUM.exists():
        print(f"[browser] skipped: {CHROMIUM} not present")
        return None
    import panel as pn
    from playwright.sync_api import sync_playwright

    from polarguide.dashboard import serve

    cells = "Bokeh.documents[0].get_model_by_name('polar-cells')"
    ready = (f"() => window.Bokeh && Bokeh.documents.length > 0 && {cells} && "
             f"{cells}.data.zone.length > 0")
    sig = f"() => Array.from({cells}.data.roll).join('|')"
    server = serve(cube, port=0, threaded=True)  # returns once it accepts connections
    try:
        with sync_playwright() as p:
            browser = p.chromium.launch(executable_path=str(CHROMIUM),
                                        args=["--no-sandbox", "--disable-gpu",
                                              "--disable-dev-shm-usage"])
            ready_s, trip_ms = [], []
            for k in range(loads):
                page = browser.new_page(viewport={"width": 1600, "height": 1000})
                t = time.perf_counter()
                page.goto(server.url)
                page.wait_for_function(ready, polling=20)
                ready_s.append(time.perf_counter() - t)
                for gm in (1.2, 2.2):
                    before = page.evaluate(sig)
                    box = page.locator(".pg-gm-input input")
                    box.fill(str(gm))
                    t = time.perf_counter()
                    box.press("Enter")
                    page.wait_for_function(f"(b) => ({sig})() !== b", arg=before, polling=10)
                    trip_ms.append((time.perf_counter() - t) * 1e3)
                page.close()
            browser.close()
    finally:
        pn.state.kill_all_servers()
    print(f"[browser] {label}: page ready {', '.join(f'{s:.2f}' for s in ready_s)} s "
          f"(first, then warm; goal <= {GOAL_READY_S:.0f} s)")
    print(f"  GM typed -> polar data changed in the browser: median "
          f"{statistics.median(trip_ms):.0f} ms, max {max(trip_ms):.0f} ms")
    return max(ready_s)


def bench_live(runs=2):
    """Wall time of 'assess this sea now' on the demo cube (the first run includes JIT)."""
    from polarguide.dashboard.app import LIVE_BUDGET_S, build_dashboard
    from polarguide.risk.zones import ZONE_NAMES

    from cube_points import point_with_options

    from polarguide.cube import query as query_mod
    ini = point_with_options(query_mod.load_guide("demo")) or {}
    dash = build_dashboard("demo", initial=ini)
    dash.swell_hs.value, dash.swell_tp.value, dash.swell_dir.value = 2.5, 16.0, 20.0
    took = []
    for _ in range(runs):
        t = time.perf_counter()
        res = dash.live_assessment()
        took.append(time.perf_counter() - t)
    print(f"[live] {len(res.points)} points x {res.realizations} realisations of "
          f"{res.exposure_h:g} h: {', '.join(f'{x:.1f}' for x in took)} s (first, then warm; "
          f"budget {LIVE_BUDGET_S:g} s); own ship {ZONE_NAMES[res.points[0].zone]} (live)")
    return max(took) <= LIVE_BUDGET_S


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cube", help="a cube file (default: synthetic cubes)")
    ap.add_argument("--no-browser", action="store_true")
    ap.add_argument("--live", action="store_true", help="also time 'assess this sea now'")
    args = ap.parse_args(argv)
    with tempfile.TemporaryDirectory() as tmp:
        cubes = {Path(args.cube).name: Path(args.cube)} if args.cube else make_cubes(tmp)
        ok = True
        for label, path in cubes.items():
            ok &= bench_server(path, label) <= GOAL_UPDATE_MS
        if not args.no_browser:
            label, path = list(cubes.items())[-1]
            r = bench_browser(path, label)
            ok &= r is None or r <= GOAL_READY_S
        if args.live:
            ok &= bench_live()
    print("all goals met" if ok else "GOAL MISSED")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
