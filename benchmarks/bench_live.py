"""Benchmark: "assess this sea now" on the demo cube, cold and warm.

Cold: a fresh process, the live model prepared as the server does at start
(:func:`polarguide.guidance.live.prepare`, from the hp tables' disk cache), then the first press;
warm: a second press on the same inputs. Each press assesses the own ship and every recommended
option (22 realisations of the cube's exposure each) at a danger point of the demo cube with a
2.5 m / 16 s swell beside the wind sea. Goals on 2 cores: first press <= 30 s, warm <= 15 s,
every option assessed within the budget.

Run:  python benchmarks/bench_live.py [--runs N]
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "tests"))

GOAL_FIRST_S = 30.0
GOAL_WARM_S = 15.0


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--runs", type=int, default=2, help="presses after the first (warm)")
    args = ap.parse_args(argv)
    from polarguide.dashboard.app import build_dashboard
    from polarguide.guidance import live
    from polarguide.risk.zones import NO_DATA
    from cube_points import point_with_options
    from polarguide.cube.query import load_guide

    t0 = time.perf_counter()
    guide = load_guide("demo")
    ini = point_with_options(guide)
    dash = build_dashboard("demo", initial=ini)
    dash.swell_hs.value, dash.swell_tp.value, dash.swell_dir.value = 2.5, 16.0, 20.0
    t_page = time.perf_counter() - t0
    t1 = time.perf_counter()
    live.prepare(dash.ship_reference(), ini["loading"], str(guide.attrs.get("model", "1.5dof")))
    t_prep = time.perf_counter() - t1
    print(f"page built in {t_page:.1f} s; live model prepared in {t_prep:.1f} s "
          f"(model {guide.attrs.get('model')}, at GM {ini['gm_m']:g} m, {ini['speed_kn']:g} kn)")
    times = []
    for k in range(1 + args.runs):
        t = time.perf_counter()
        res = dash.live_assessment()
        dt = time.perf_counter() - t
        times.append(dt)
        done = sum(p.zone != NO_DATA for p in res.points)
        print(f"press {k + 1}: {dt:.1f} s, {done} of {len(res.points)} points assessed; "
              f"{res.message}")
        assert res.ok, res.message
    first, warm = times[0], min(times[1:]) if len(times) > 1 else float("nan")
    print(f"first press {first:.1f} s (goal <= {GOAL_FIRST_S:g} s): "
          f"{'OK' if first <= GOAL_FIRST_S else 'OVER'}; warm {warm:.1f} s (goal <= "
          f"{GOAL_WARM_S:g} s): {'OK' if warm <= GOAL_WARM_S else 'OVER'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
