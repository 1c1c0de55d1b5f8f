"""How well the dashboard's interpolation predicts zones between cube nodes.

A reduced cube of the demo ship (``benchmarks/data/interp_grid.toml``: full load, the demo
cube's speeds and headings, Hs 4/6/8 m, 22 realisations of a 1 h exposure, long-crested) holds
an extra GM node (1.375 m, between the demo cube's 1.25 and 1.5 m) and extra Tp nodes (10.5 and
11.5 s, between 10, 11 and 12 s). The cube without those nodes predicts them from their
neighbours; the prediction is compared with the simulated nodes:

* **flagged**: of the cells (and nodes) the simulation puts at caution or worse, the fraction
  the prediction also puts at caution or worse (goal >= 90 %);
* **raised**: of the cells (nodes) the simulation shows safe, the fraction the prediction
  raises to caution or worse.

Both for the dashboard's rule (``"tuning"``: worst of the neighbouring grid polars read at the
same speed and at the same tuning ratio TE/TR) and for plain linear interpolation, and for the
cube's probability zone rule (upper confidence bounds) and, for reference, the maximum-roll
rule on the most probable maximum.

Usage::

    python benchmarks/bench_interpolation.py [--cube CUBE.nc] [--build]

``--build`` (re)builds the reduced cube with ``polarguide cube build`` (about 15 CPU-minutes
on this 2-core machine when it is shared).
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import time
from pathlib import Path


HERE = Path(__file__).resolve().parent
GRID = HERE / "data" / "interp_grid.toml"
CUBE = HERE / "data" / "interp_cube.nc"
EXTRA_GM = (1.375,)
EXTRA_TP = (10.5, 11.5)


def build(cube: Path) -> float:
    t0 = time.perf_counter()
    subprocess.run(["polarguide", "cube", "build", "demo", "--grid", str(GRID), "--out",
                    str(cube)], check=True)
    return time.perf_counter() - t0


def rates(full, reduced, points, rule):
    """(flagged, raised) over cells and over nodes, with the counts."""
    from polarguide.cube import query as query_mod
    from polarguide.risk.zones import NO_DATA, SAFE

    reduced.interpolation = rule
    acc = {"cell": [0, 0, 0, 0], "node": [0, 0, 0, 0]}
    for ld in full.loadings:
        for gm, tp in points:
            for hs in full.hs_m:
                t_node = full.query(ld, gm, hs, tp, full._thr).node_zones
                p_node = reduced.query(ld, gm, hs, tp, full._thr).node_zones
                assert not (p_node == NO_DATA).any(), (gm, tp, hs)
                for key, t, p in (("node", t_node, p_node),
                                  ("cell", query_mod.cell_zones(t_node),
                                   query_mod.cell_zones(p_node))):
                    bad = t != SAFE
                    a = acc[key]
                    a[0] += int((bad & (p != SAFE)).sum())
                    a[1] += int(bad.sum())
                    a[2] += int((~bad & (p != SAFE)).sum())
                    a[3] += int((~bad).sum())
    return {k: (v[0] / max(v[1], 1), v[2] / max(v[3], 1), v[1], v[3]) for k, v in acc.items()}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--cube", type=Path, default=CUBE)
    ap.add_argument("--build", action="store_true", help="(re)build the reduced cube first")
    args = ap.parse_args(argv)
    if args.build or not args.cube.exists():
        print(f"building {args.cube} from {GRID} ...", flush=True)
        print(f"build_wall_time_s={build(args.cube):.0f}")

    from polarguide.cube import query as query_mod
    from polarguide.cube.io import open_cube
    from polarguide.risk.zones import Thresholds

    ds = open_cube(args.cube)
    gm_all = [float(v) for v in ds["gm_m"].values]
    tp_all = [float(v) for v in ds["tp_s"].values]
    keep_gm = [g for g in gm_all if not any(abs(g - e) < 1e-9 for e in EXTRA_GM)]
    keep_tp = [t for t in tp_all if not any(abs(t - e) < 1e-9 for e in EXTRA_TP)]
    full = query_mod.CubeGuide(ds)
    reduced = query_mod.CubeGuide(ds.sel(gm_m=keep_gm, tp_s=keep_tp))
    points = ([(g, t) for g in EXTRA_GM for t in keep_tp]            # extra GM, grid Tp
              + [(g, t) for g in keep_gm for t in EXTRA_TP]          # grid GM, extra Tp
              + [(g, t) for g in EXTRA_GM for t in EXTRA_TP])        # both between nodes
    print(f"cube {args.cube.name}: GM {gm_all}, Tp {tp_all}, Hs "
          f"{[float(v) for v in ds['hs_m'].values]}, realizations {ds.attrs.get('realizations')}, "
          f"layout {full.layout}; predicted points (GM, Tp): {points}")
    rule_sets = []
    if full.layout == "probability":
        rule_sets.append(("probability rule (upper bounds, the cube's)", full.thresholds()))
    rule_sets.append(("max-roll rule on " + str(full.statistic)[:40], None))
    for title, thr in rule_sets:
        if thr is None:          # the maximum-roll rule: drop the probabilities
            full_m = query_mod.CubeGuide(ds.drop_vars(["p_exceed_upper"], errors="ignore"))
            red_m = query_mod.CubeGuide(ds.sel(gm_m=keep_gm, tp_s=keep_tp).drop_vars(
                ["p_exceed_upper"], errors="ignore"))
            f, r, thr = full_m, red_m, Thresholds()
        else:
            f, r = full, reduced
        f._thr = thr
        print(f"\n{title}: caution {thr.caution_deg:g} deg, danger {thr.danger_deg:g} deg")
        for rule in ("tuning", "linear"):
            res = rates(f, r, points, rule)
            for key in ("cell", "node"):
                fl, ra, nb, ns = res[key]
                print(f"  {rule:7s} {key}s: flagged {fl:.1%} of {nb} caution-or-worse, "
                      f"raised {ra:.1%} of {ns} safe")
    return 0


if __name__ == "__main__":
    sys.exit(main())
