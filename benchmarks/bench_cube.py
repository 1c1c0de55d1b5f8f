"""Benchmark: the standard cube of the demo ship (data/grids/standard.toml).

2 loadings x 5 GM x 6 Hs x 8 Tp x 13 speeds x 13 headings with the grid's own simulation
settings (short-crested seas, 4..22 realisations per cell by adaptive effort, each 1800 s
of warm-up plus a 1 h exposure, dt 0.5 s). Prints the wall time, cells per second and case-steps per second of the whole cube on
a 2-worker local cluster, and the efficiency from 1 to 2 workers measured in the same run on a
slice of the same grid (8 of its 48 sea states), each on a cluster that is already running and
warmed up, so that cluster start-up (a few seconds, once per build) is not counted as scaling loss.
Goals on this 2-core machine: whole standard cube in 10 minutes or less, scaling efficiency 0.9
or more, peak resident memory of each worker 1.5 GB or less.

Memory: the workers' resident memory is sampled during every build (RSS, split into anonymous
memory, the worker's own, and file-backed pages, chiefly the memory-mapped table cache, which
the workers of a machine share in its page cache; PSS, the worker's share of all its pages) and
each worker's own peak RSS (``ru_maxrss``) is read at the end. What each task
carried is printed from the build's task log: the pickled size of the task (the tables are not
in it) and, per worker, how many distinct table objects its tasks used and where they came from
(``cache``: memory-mapped from the machine's table cache; ``computed``: sent and their second
differences made by the worker).

The realisations actually simulated are read back from the cube's ``n_realizations``, so the
case-steps per second count only what ran. The workers' CPU seconds (the cube's
``build_cpu_time_s``) are printed too: on a machine shared with other jobs the wall time grows
but they do not, and half of them estimates the wall time on an idle 2-core machine.

Run:  python benchmarks/bench_cube.py [--quick] [--no-scaling] [--memory]
(--quick: a smaller slice only; --no-scaling: the standard cube only; --memory: only the two
highest sea states of the standard grid (Hs 7 m, Tp 9 and 13 s, every loading, GM, speed and
heading), which reach the most table pages, on 2 workers)

Other jobs on the machine slow every figure: the load average is printed before and after.
"""

from __future__ import annotations

import argparse
import os
import tempfile
import threading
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


def _smaps(pid) -> dict:
    """Rss, Pss, Anonymous and the file-backed part (Rss - Anonymous) of a process. [bytes]"""
    out = {}
    with open(f"/proc/{pid}/smaps_rollup") as fh:
        for line in fh:
            parts = line.split()
            if len(parts) >= 2 and parts[0].endswith(":") and parts[1].isdigit():
                out[parts[0][:-1]] = int(parts[1]) * 1024
    return {"rss": out.get("Rss", 0), "pss": out.get("Pss", 0),
            "anon": out.get("Anonymous", 0),
            "file": out.get("Rss", 0) - out.get("Anonymous", 0)}


class MemorySampler:
    """Peak RSS, PSS, anonymous and file-backed resident memory of the given processes,
    sampled every ``interval`` seconds (Linux ``/proc/PID/smaps_rollup``)."""

    KEYS = ("rss", "pss", "anon", "file")

    def __init__(self, pids, interval=1.0):
        self.pids = list(pids)
        self.peak = {pid: dict.fromkeys(self.KEYS, 0) for pid in self.pids}
        self.interval = interval
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, daemon=True)

    def _run(self):
        while not self._stop.is_set():
            for pid in self.pids:
                try:
                    m = _smaps(pid)
                except OSError:
                    continue
                for k in self.KEYS:
                    self.peak[pid][k] = max(self.peak[pid][k], m[k])
            self._stop.wait(self.interval)

    def __enter__(self):
        self._thread.start()
        return self

    def __exit__(self, *exc):
        self._stop.set()
        self._thread.join(timeout=30)
        return False


def _maxrss():
    import resource

    return os.getpid(), resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024


def measured_build(n_workers, grid, out, warm_grid=None):
    """Build ``grid`` on a fresh local cluster of ``n_workers``; returns the wall time (from
    the cluster's start when ``warm_grid`` is None, else from after a warm-up build of it on the
    same cluster), the workers' memory and the build's task log."""
    from dask.distributed import Client

    t0 = time.perf_counter()
    with local_cluster(n_workers) as cluster:
        with Client(cluster) as client:
            pids = list(client.run(os.getpid).values())
        if warm_grid is not None:
            build_cube("demo", warm_grid, out.with_name(f"warm{n_workers}.nc"),
                       scheduler=cluster.scheduler_address, progress=False)
            t0 = time.perf_counter()
        log = []
        with MemorySampler(pids) as mem:
            build_cube("demo", grid, out, scheduler=cluster.scheduler_address, progress=False,
                       task_log=log)
        wall = time.perf_counter() - t0
        with Client(cluster) as client:
            maxrss = dict(client.run(_maxrss).values())
    return wall, {pid: dict(mem.peak[pid], maxrss=maxrss.get(pid, 0)) for pid in pids}, log


def report_memory(label, mem, log):
    gb = 1e9
    for k, (pid, m) in enumerate(sorted(mem.items())):
        print(f"{label} worker {k} (pid {pid}): peak_rss_gb={m['maxrss'] / gb:.2f} (goal <= 1.5); "
              f"sampled peaks: rss {m['rss'] / gb:.2f}, anonymous {m['anon'] / gb:.2f} (the "
              f"worker's own), file-backed {m['file'] / gb:.2f} (the memory-mapped table cache "
              f"and libraries: page cache that the machine's workers share), "
              f"pss {m['pss'] / gb:.2f}")
    if not log:
        return
    per_pid = {}
    for rec in log:
        t = rec["tables"]
        if t:
            d = per_pid.setdefault(t["pid"], {"tasks": 0, "ids": set(), "source": set()})
            d["tasks"] += 1
            d["ids"].add(tuple(t["ids"]))
            d["source"].update(t["source"])
    print(f"{label} tasks={len(log)} largest_task_bytes={max(r['task_bytes'] for r in log)} "
          f"(the tables are not in the tasks) tasks_cpu_s={sum(r['cpu_s'] for r in log):.1f}")
    for pid, d in sorted(per_pid.items()):
        print(f"{label} worker pid {pid}: {d['tasks']} tasks used {len(d['ids'])} set(s) of "
              f"table objects (one = sent once to this worker), tables from "
              f"{'/'.join(sorted(d['source']))}")


def timed_on_cluster(n_workers, grid, out):
    wall, _, _ = measured_build(n_workers, grid, out, warm_grid=TINY)
    return wall


def profile_sea_state(ship, hs, tp, tmp):
    """Where one sea state's time goes: the roll kernel, the synthesis of the seas with their
    heave-pitch response and slope, the statistics of the adaptive effort, and the rest."""
    import cProfile
    import pstats

    from polarguide.cube.build import _specs, run_sea_state

    std = (data_dir() / "grids" / "standard.toml").read_text()
    std = std.replace("hs_m = [2.0, 3.0, 4.0, 5.0, 6.0, 7.0]", f"hs_m = [{hs}]")
    std = std.replace("tp_s = [8.0, 9.0, 10.0, 11.0, 12.0, 13.0, 14.0, 15.0]", f"tp_s = [{tp}]")
    g = tmp / "one.toml"
    g.write_text(std)
    _, _, specs = _specs(ship, load_grid(g, ship), parallel=False)
    run_sea_state(dict(specs[0], schedule=[1], speed_kn=specs[0]["speed_kn"][:1]))  # compile
    prof = cProfile.Profile()
    c0 = time.process_time()
    prof.enable()
    res = run_sea_state(specs[0])
    prof.disable()
    cpu = time.process_time() - c0
    st = pstats.Stats(prof).stats
    wall = sum(v[2] for v in st.values())  # tottime over every function = the profiled time

    def cum(name, file_part):
        return sum(v[3] for (f, _, fn), v in st.items() if fn == name and file_part in f)

    kernel = cum("roll_hp_serial", "kernels_hproll")
    drive = cum("hp_drive", "simulate")
    stats = cum("exceedance_counts", "exposure") + cum("verdict_unclear", "exposure")
    n_real = int(np.isfinite(res["max_roll_rad"]).sum())
    print(f"profile Hs {hs:g} m Tp {tp:g} s: {n_real} runs, {wall:.1f} s profiled "
          f"({cpu:.1f} s CPU)")
    for label, t in (("roll kernel (hp, members in lockstep)", kernel),
                     ("sea synthesis, heave-pitch response, slope (hp_drive)", drive),
                     ("statistics of the adaptive effort", stats),
                     ("the rest (member arrays, bookkeeping)", wall - kernel - drive - stats)):
        print(f"profile {label}: {t:.1f} s = {100 * t / wall:.1f} %")


def memory_grid() -> str:
    std = (data_dir() / "grids" / "standard.toml").read_text()
    std = std.replace("hs_m = [2.0, 3.0, 4.0, 5.0, 6.0, 7.0]", "hs_m = [7.0]")
    return std.replace("tp_s = [8.0, 9.0, 10.0, 11.0, 12.0, 13.0, 14.0, 15.0]",
                       "tp_s = [9.0, 13.0]")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true", help="a smaller scaling slice only")
    ap.add_argument("--no-scaling", action="store_true", help="skip the 1- vs 2-worker slice")
    ap.add_argument("--profile", metavar="HS,TP", help="only where the time of one sea state of "
                    "the standard grid goes (one process, one thread, cProfile)")
    ap.add_argument("--memory", action="store_true", help="only the workers' memory on the two "
                    "highest sea states of the standard grid")
    ap.add_argument("--tp-subset", help="build the standard grid at these Tp only (e.g. 9,13) "
                    "and scale the CPU seconds to all its sea states: an estimate, said so")
    args = ap.parse_args()
    print(f"load average before: {os.getloadavg()}")
    ship = load_ship("demo")
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        if args.profile:
            hs, tp = (float(v) for v in args.profile.split(","))
            profile_sea_state(ship, hs, tp, tmp)
            print(f"load average after: {os.getloadavg()}")
            return
        if args.memory:
            mg = tmp / "memory.toml"
            mg.write_text(memory_grid())
            wall, mem, log = measured_build(2, mg, tmp / "memory.nc")
            print(f"memory slice (Hs 7 m, Tp 9 and 13 s, {load_grid(mg, ship).n_cells} cells): "
                  f"wall {wall:.1f} s on 2 workers, cluster start-up included")
            report_memory("memory", mem, log)
            print(f"load average after: {os.getloadavg()}")
            return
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
        t, mem, log = measured_build(2, std, tmp / "standard.nc")
        report_memory("standard", mem, log)
        with xr.open_dataset(tmp / "standard.nc") as ds:
            n_real = int(ds["n_realizations"].sum())
            hist = np.bincount(ds["n_realizations"].values.ravel())
            cpu = float(ds.attrs["build_cpu_time_s"])
        print(f"standard: cells={gs.n_cells} realisations={n_real} "
              f"(per cell: {dict((int(i), int(c)) for i, c in enumerate(hist) if c)}) "
              f"steps/realisation={gs.n_steps} (including cluster start-up)")
        print(f"standard_wall_s={t:.1f} (goal <= 600) cells_per_s={gs.n_cells / t:.1f} "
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
                  f"idle_2core_wall_s={cpu * f / 2:.0f} (goal <= 600)")


def _scaling(g, sl, tmp):
    """Slice wall time on 1 and on 2 warmed-up workers; returns the efficiency."""
    t1 = timed_on_cluster(1, sl, tmp / "w1.nc")
    t2 = timed_on_cluster(2, sl, tmp / "w2.nc")
    eff = t1 / (2 * t2)
    print(f"slice: cells={g.n_cells} most_realisations={g.n_cases} steps/realisation="
          f"{g.n_steps} sea_states={g.hs_m.size * g.tp_s.size}")
    print(f"slice_1_worker_s={t1:.1f} slice_2_workers_s={t2:.1f} "
          f"scaling_efficiency={eff:.2f} (goal >= 0.9)")
    return eff


if __name__ == "__main__":
    main()
