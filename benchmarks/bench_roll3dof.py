"""Benchmark: the batched 3-DOF irregular-sea runs (the cube's call pattern) against the scipy
reference, same cases, same run.

Cases: ``--cases`` (default 64) long-crested JONSWAP seas (Hs 7..11 m, Tp 12..15 s, gamma 3.3)
in head seas at 0..10 kn on the demo ship, full load, GM 1.5 m, with its BEM coefficients
(``data/ships/demo/hydro_full-load.nc``) and simplified Ikeda damping from
:func:`polarguide.roll.simulate.roll_parameters`, 1800 s at dt 0.25 s (the cube's step), through
:func:`polarguide.roll.threedof.run_irregular`. The elevation at the stations comes from
:func:`polarguide.sea.realisation.irregular_sea_batch` (not timed).

Timing: a warm-up call compiles the kernels; then the batched call is timed (best of 3, all cores).
The scipy reference (:func:`support.roll_reference3dof.run_3dof_reference`, RK45,
independent numpy interpolation of the sectional table) runs ``--scipy-cases`` of the same cases
(default 4; those with the largest roll) one by one in this process, and its time is
extrapolated per case.

The last line is ``speedup_vs_scipy=X case_steps_per_s=Y max_roll_diff_deg=Z`` (Z over the scipy
cases). Run: ``python benchmarks/bench_roll3dof.py [--cases 64] [--scipy-cases 4]``.
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import os
import time

import numpy as np

from polarguide.roll import simulate as S
from polarguide.sea import realisation
from polarguide.constants import KNOT
from polarguide.roll import threedof as T
import sys as _sys
from pathlib import Path as _Path

# test-only references (scipy kernels, synthetic monitor records) live in tests/support
_sys.path.insert(0, str(_Path(__file__).resolve().parents[1] / "tests"))
from support.roll_reference3dof import run_3dof_reference
from polarguide.ship.model import load_ship

DT = 0.25
DURATION = 1800.0
GM = 1.5


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--cases", type=int, default=64)
    ap.add_argument("--scipy-cases", type=int, default=4)
    ap.add_argument("--duration", type=float, default=DURATION)
    a = ap.parse_args(argv)
    print(f"load average {os.getloadavg()[0]:.2f} on {os.cpu_count()} cores")
    ship = load_ship("demo")
    model = T.build_model(ship, "full load", GM)
    lm = S.loading_model(ship, "full load")
    rng = np.random.default_rng(7)
    n = a.cases
    hs = rng.uniform(7.0, 11.0, n)
    tp = rng.uniform(12.0, 15.0, n)
    speed = rng.uniform(0.0, 10.0, n) * KNOT
    params = [S.roll_parameters(ship, lm, GM, float(u)) for u in speed]
    real = realisation.irregular_sea_batch(hs, tp, speed, np.full(n, math.pi), np.arange(n) + 1,
                                     a.duration, DT)
    elev = T.station_elevation(real, model.tables)
    ti = np.zeros(n, dtype=np.int64)
    print(f"{n} cases of {a.duration:g} s at dt {DT} s; radiation: {model.damping_source}")
    T.run_irregular([model], params[:2], ti[:2], elev[:2], 20.0, DT)  # compile
    best = math.inf
    for _ in range(3):
        t0 = time.perf_counter()
        res = T.run_irregular([model], params, ti, elev, a.duration, DT)
        best = min(best, time.perf_counter() - t0)
    steps = n * round(a.duration / DT)
    print(f"numba: {best:.3f} s, {steps / best:.3g} case-steps/s; max roll "
          f"{np.degrees(res.max_roll).min():.1f}-{np.degrees(res.max_roll).max():.1f} deg")
    # scipy reference on the cases with the largest roll (parametric roll, not just the start)
    k = min(a.scipy_cases, n)
    sel = [int(i) for i in np.argsort(-res.max_roll)[:k]]
    kw = dict(dt=DT, duration=a.duration, elevation=elev[sel], elevation_dt=DT,
              roll_0=math.radians(T.INITIAL_ROLL_IRREGULAR_DEG),
              capsize_angle=[params[i].capsize_angle_rad for i in sel])
    # the same per-case GM, inertia and damping as run_irregular gives the kernel
    mods = [dataclasses.replace(model, kg_m=params[i].kg_eff_m - model.free_surface_correction_m,
                                a44_kg_m2=params[i].inertia_kg_m2 - model.i44_kg_m2,
                                b1=params[i].b1, b2=params[i].b2, b3=params[i].b3) for i in sel]
    t0 = time.perf_counter()
    ref = run_3dof_reference(mods, **kw)
    t_ref = time.perf_counter() - t0
    cap = math.pi / 2
    a_ref = np.degrees(np.minimum(ref.max_roll, cap))
    a_nb = np.degrees(np.minimum(res.max_roll[sel], cap))
    diff = float(np.max(np.abs(a_ref - a_nb)))
    print("compared cases max roll [deg], numba / scipy: " + ", ".join(
        f"{x:.2f}/{y:.2f}" for x, y in zip(a_nb, a_ref)))
    speedup = (t_ref / k * n) / best
    print(f"scipy: {t_ref:.1f} s for {k} cases ({t_ref / k:.1f} s per case)")
    print(f"speedup_vs_scipy={speedup:.0f} case_steps_per_s={steps / best:.3g} "
          f"max_roll_diff_deg={diff:.2f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
