"""Benchmark: the standard cube of the demo ship (data/grids/standard.toml).

2 loadings x 5 GM x 6 Hs x 8 Tp x 13 speeds x 13 headings with the grid's own simulation
settings (issue 10: short-crested seas, 4..22 realisations per cell by adaptive effort, each 1800 s
of warm-up plus a 1 h exposure, dt 0.5 s). Prints the wall time, cells per second and case-steps per second of the whole cube on
a 2-worker local cluster, and the efficiency from 1 to 2 workers measured in the same run on a
slice of the same grid (8 of its 48 sea states), each on a cluster that is already running and
warmed up, so that cluster start-up (a few seconds, once per build) is not counted as scaling loss.
Goals on this 2-core machine: whole standard cube in 15 minutes or less, scaling efficiency 0.8
or more.

The realisations actually simulated are read back from the cube's ``n_realizations``, so the
case-steps per second count only what ran. The workers' CPU seconds (the cube's
``build_cpu_time_s``) are printed too: on a machine shared with other jobs the wall time grows
but they do not, and half of them estimates the wall time on an idle 2-core machine.

Run:  python benchmarks/bench_cube.py [--quick] [--no-scaling]
(--quick: a smaller slice only; --no-scaling: the standard cube only)
"""

from __future__ import annotations

import argparse
import os
import tempfile
import time
from pathlib import Path

import numpy as np
import xarray as xr

from polarguide.cube.build import build_cube, load_grid, local_cluster
from polarguide.ship.model import data_dir, load_ship

REPO = Path(__file__).resolve().parents[1]
TINY = REPO / "tests" / "data" / "grid_tiny.toml"


def slice_grid(quick: bool) -> str:
    std = (data_dir() / "grids" / "standard.toml").read_text()
    std = std.replace("hs_m = [2.0, 3.0, 4.0, 5.0, 6.0, 7.0]", "hs_m = [4.0, 6.0]")
    std = std.replace("tp_s = [8.0, 9.0, 10.0, 11.0, 12.0, 13.0, 14.0, 15.0]",
                      "tp_s = [10.0, 12.0, 13.0, 14.0]")
    if quick:
        std = std.replace("loadings = []", 'loadings = ["full load"]')
        std = std.replace("gm_m = [1.0, 1.5, 2.0, 2.5, 3.0]", "gm_m = [1.5, 2.5]")
    return std


def timed_on_cluster(n_workers, grid, out):
    with local_cluster(n_workers) as cluster:
        build_cube("demo", TINY, out.with_name(f"warm{n_workers}.nc"),
                   scheduler=cluster.scheduler_address, progress=False)
        t0 = time.perf_counter()
        build_cube("demo", grid, out, scheduler=cluster.scheduler_address, progress=False)
        return time.perf_counter() - t0


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true", help="a smaller scaling slice only")
    ap.add_argument("--no-scaling", action="store_true", help="skip the 1- vs 2-worker slice")
    ap.add_argument("--tp-subset", help="build the standard grid at these Tp only (e.g. 9,13) "
                    "and scale the CPU seconds to all its sea states: an estimate, said so")
    args = ap.parse_args()
    print(f"load average before: {os.getloadavg()}")
    ship = load_ship("demo")
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        sl = tmp / "slice.toml"
        sl.write_text(slice_grid(args.quick))
        g = load_grid(sl, ship)
        eff = float("nan")
        if not args.no_scaling:
            eff = _scaling(g, sl, tmp)
        if args.quick:
            return
        std = data_dir() / "grids" / "standard.toml"
        n_full = load_grid(std, ship).hs_m.size * load_grid(std, ship).tp_s.size
        if args.tp_subset:
            text = std.read_text()
            start = text.index("tp_s = [")
            stop = text.index("]", start) + 1
            std = tmp / "standard_subset.toml"
            std.write_text(text[:start] + f"tp_s = [{args.tp_subset}]" + text[stop:])
        gs = load_grid(std, ship)
        t0 = time.perf_counter()
        build_cube("demo", std, tmp / "standard.nc", workers=2, progress=False)
        t = time.perf_counter() - t0
        with xr.open_dataset(tmp / "standard.nc") as ds:
            n_real = int(ds["n_realizations"].sum())
            hist = np.bincount(ds["n_realizations"].values.ravel())
            cpu = float(ds.attrs["build_cpu_time_s"])
        print(f"standard: cells={gs.n_cells} realisations={n_real} "
              f"(per cell: {dict((int(i), int(c)) for i, c in enumerate(hist) if c)}) "
              f"steps/realisation={gs.n_steps} (including cluster start-up)")
        print(f"standard_wall_s={t:.1f} (goal <= 900) cells_per_s={gs.n_cells / t:.1f} "
              f"case_steps_per_s={n_real * gs.n_steps / t:.3g} scaling_efficiency={eff:.2f}")
        # the workers' own CPU seconds do not grow when other jobs share the machine: on an
        # otherwise idle 2-core machine the build takes about cpu / 2 (plus start-up)
        print(f"standard_worker_cpu_s={cpu:.1f} idle_2core_estimate_s={cpu / 2:.1f} "
              f"(load average after: {os.getloadavg()})")
        n_sea = gs.hs_m.size * gs.tp_s.size
        if n_sea != n_full:
            f = n_full / n_sea
            print(f"ESTIMATE from {n_sea} of the {n_full} sea states (Tp {args.tp_subset} s, "
                  f"every Hs): whole standard grid worker_cpu_s={cpu * f:.0f} "
                  f"idle_2core_wall_s={cpu * f / 2:.0f} (goal <= 900)")


def _scaling(g, sl, tmp):
    """Slice wall time on 1 and on 2 warmed-up workers; returns the efficiency."""
    t1 = timed_on_cluster(1, sl, tmp / "w1.nc")
    t2 = timed_on_cluster(2, sl, tmp / "w2.nc")
    eff = t1 / (2 * t2)
    print(f"slice: cells={g.n_cells} most_realisations={g.n_cases} steps/realisation="
          f"{g.n_steps} sea_states={g.hs_m.size * g.tp_s.size}")
    print(f"slice_1_worker_s={t1:.1f} slice_2_workers_s={t2:.1f} "
          f"scaling_efficiency={eff:.2f} (goal >= 0.8)")
    return eff


if __name__ == "__main__":
    main()
