"""Benchmark: the cube's heave-pitch-driven roll kernel ("hp") against its scipy reference.

Cases: ``--cases`` (default 200) short-crested seas (cos-2s, s = 10) of the demo ship, full load,
GM 1.5 m: Hs 7..11 m, Tp 12..15 s, headings 150..180 deg, 0..12 kn, 1800 s at dt = 0.5 s (the
cube's step). The driving (relative-position series of the linear heave-pitch response, slope
moment) comes from :func:`polarguide.roll.simulate.hp_drive`, as in the cube; its time is printed but
not counted. Roll inertia and damping: :func:`polarguide.roll.simulate.roll_parameters` per speed.

Timing: the kernel is compiled (or loaded from cache) by a warm-up call on two cases, then the
batched call is timed, best of 3, all cores (``prange``); the serial kernel (one thread, as on a
Dask worker) is timed too. The scipy reference (:mod:`support.roll_reference_hproll`:
solve_ivp DOP853 rtol 1e-10 per sample interval, numpy interpolation from the node values) is
slow on these storm seas (the GZ surface is only piecewise smooth, so DOP853 at that tolerance
takes many short steps: about 0.2 s per 0.5 s step, 12 min per case of 1800 s), so it runs ``--ref-cases`` (default 4)
seeded random cases over their first ``--ref-duration-s`` (default 120 s) on two processes, and
the kernel runs the same cases over the same time for the comparison of max roll; the speed-up
compares the time per integrated case-step of the reference (wall, 2 processes) with the
kernel's (wall, all cores, the full batch). The last line is
``speedup_vs_scipy=X member_speedup_vs_scipy=XM case_steps_per_s=Y serial_case_steps_per_s=Z
member_case_steps_per_s=M serial_member_case_steps_per_s=S flat_member_case_steps_per_s=F
max_roll_diff_deg=D``
(D: largest difference of max roll over the compared cases, clipped at the capsize angle; Y and Z
count the RK4 steps actually integrated, a capsized case stopping at its capsize; X compares the
per-case kernel (Y) with the reference, XM the cube's path (M); F: M's seas read with the
level flat across the sections, without the transverse slope channel, the baseline of the
slope's cost). M and S: the cube's call
pattern, five GMs (1.0-3.0 m) in lockstep on each sea
(:func:`polarguide.roll.simulate.run_irregular_hp_members`); its GM 1.5 m column must equal the
per-case run bit for bit (checked).

Run: ``python benchmarks/bench_hproll.py [--cases 200] [--ref-cases 4] [--ref-duration-s 120]``.
The figures depend on what else runs on the machine: the load average is printed first.
"""

from __future__ import annotations

import argparse
import multiprocessing
import os
import time
from concurrent.futures import ProcessPoolExecutor

import numpy as np
import sys as _sys
from pathlib import Path as _Path

# test-only references (scipy kernels, synthetic monitor records) live in tests/support
_sys.path.insert(0, str(_Path(__file__).resolve().parents[1] / "tests"))

DT = 0.5
DURATION = 1800.0
GM = 1.5
#: The GMs run in lockstep on each sea, as the cube runs a loading's GMs (GM above among them).
GMS = [1.0, 1.5, 2.0, 2.5, 3.0]
LOADING = "full load"


def setup(n_case: int, seed: int):
    import polarguide
    from polarguide.roll.hproll import hproll_model
    from polarguide.sea.shortcrested import WaveSystem
    from polarguide.roll.simulate import hp_drive, loading_model, roll_parameters

    ship = polarguide.load_ship("demo")
    model = hproll_model(ship, LOADING)
    lm = loading_model(ship, LOADING)
    rng = np.random.default_rng(seed)
    hs = rng.uniform(7, 11, n_case)
    tp = rng.uniform(12, 15, n_case)
    heading = rng.uniform(150, 180, n_case)
    speed = rng.uniform(0, 12, n_case) * 0.514444
    systems = [[WaveSystem(float(h), float(t), float(m), spreading_s=10)]
               for h, t, m in zip(hs, tp, heading)]
    t0 = time.perf_counter()
    rel, slope = hp_drive([model], lm.lpp_m, lm.breadth_m, systems, speed,
                          [[seed, i] for i in range(n_case)], DURATION, DT)
    drive_s = time.perf_counter() - t0
    params = [roll_parameters(ship, lm, GM, float(v)) for v in speed]
    return ship, model, lm, params, rel[0], slope, drive_s, speed


def run_numba(model, lm, params, rel, slope, parallel, duration=DURATION):
    from polarguide.roll.simulate import run_irregular_hp

    return run_irregular_hp(model, lm, params, rel, slope, duration, DT, parallel=parallel,
                            initial_roll_deg=1.0)


_SHARED = {}


def _init(seed, n_case):
    _SHARED["setup"] = setup(n_case, seed)


def _reference_case(c, duration):
    from support.roll_reference_hproll import reference_hproll
    from polarguide.roll.simulate import _slope_coefficient
    from polarguide.constants import G

    ship, model, lm, params, rel, slope, _, _ = _SHARED["setup"]
    p = params[c]
    fsc = lm.free_surface_correction_m
    # the series carry the transverse slope: the reference takes the tables without the FSC
    # and subtracts it at the true heel
    table = model.gz_table(p.kg_eff_m - fsc, 0.0).values()
    moment = p.mass_kg * G * p.gm_m * _slope_coefficient(lm, p.kg_eff_m) * slope[c]
    t0 = time.perf_counter()
    peak, capsized, _ = reference_hproll(
        table, model.first, model.step, model.heel_step_rad, inertia=p.inertia_kg_m2,
        mass=p.mass_kg, b1=p.b1, b2=p.b2, b3=p.b3, phi_0=np.radians(1.0), phi_dot_0=0.0, dt=DT,
        duration=duration, rel=rel[c], moment=moment, capsize_angle=p.capsize_angle_rad,
        fsc=fsc)
    return c, min(peak, p.capsize_angle_rad), time.perf_counter() - t0


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cases", type=int, default=200)
    ap.add_argument("--ref-cases", type=int, default=4)
    ap.add_argument("--ref-duration-s", type=float, default=120.0)
    ap.add_argument("--seed", type=int, default=2026)
    a = ap.parse_args()
    print(f"load average {os.getloadavg()}", flush=True)
    ship, model, lm, params, rel, slope, drive_s, speed = setup(a.cases, a.seed)
    n_steps = int(round(DURATION / DT))
    print(f"{a.cases} cases x {n_steps} steps; driving synthesis {drive_s:.2f} s (not counted)")
    run_numba(model, lm, params[:2], rel[:2], slope[:2], True)
    run_numba(model, lm, params[:2], rel[:2], slope[:2], False)
    times = {}
    for parallel in (True, False):
        best = np.inf
        for _ in range(3 if parallel else 1):
            t0 = time.perf_counter()
            res = run_numba(model, lm, params, rel, slope, parallel)
            best = min(best, time.perf_counter() - t0)
        times[parallel] = best
    numba_s = times[True]
    # integrated steps only: a capsized case stops at its capsize
    steps = np.where(res.capsized, np.ceil(np.nan_to_num(res.time_to_capsize) / DT), n_steps)
    done_steps = float(np.sum(np.minimum(steps, n_steps)))
    print(f"integrated steps {done_steps:.0f} of {a.cases * n_steps} "
          f"({int(res.capsized.sum())} capsized)")
    cs = done_steps / numba_s
    cs_serial = done_steps / times[False]
    print(f"numba: {numba_s:.3f} s all cores, {times[False]:.3f} s one thread")
    # the cube's call pattern: the GMs of a loading in lockstep on each sea's series
    from polarguide.roll.simulate import roll_parameters, run_irregular_hp_members

    members = [[roll_parameters(ship, lm, gm, float(v)) for gm in GMS] for v in speed]
    active = np.ones((a.cases, len(GMS)), bool)
    kw = dict(initial_roll_deg=1.0)
    run_irregular_hp_members(model, lm, members[:2], active[:2], rel[:2], slope[:2], DURATION,
                             DT, parallel=True, **kw)
    run_irregular_hp_members(model, lm, members[:2], active[:2], rel[:2], slope[:2], DURATION,
                             DT, parallel=False, **kw)
    m_times = {}
    for parallel in (True, False):
        best = np.inf
        for _ in range(3 if parallel else 1):
            t0 = time.perf_counter()
            m_roll, m_cap, m_tcap = run_irregular_hp_members(
                model, lm, members, active, rel, slope, DURATION, DT, parallel=parallel, **kw)
            best = min(best, time.perf_counter() - t0)
        m_times[parallel] = best
    # baseline in the same run: the same seas with the level flat across the sections (the
    # series without their slope channel), best of 3 all cores
    flat_rel = np.ascontiguousarray(rel[:, :, :4])
    flat_s = np.inf
    for _ in range(3):
        t0 = time.perf_counter()
        f_roll, f_cap, f_tcap = run_irregular_hp_members(
            model, lm, members, active, flat_rel, slope, DURATION, DT, parallel=True, **kw)
        flat_s = min(flat_s, time.perf_counter() - t0)
    f_steps = np.where(f_cap, np.ceil(np.nan_to_num(f_tcap) / DT), n_steps)
    cs_flat = float(np.sum(np.minimum(f_steps, n_steps))) / flat_s
    g15 = GMS.index(GM)
    assert np.array_equal(m_roll[:, g15], res.max_roll), "members must equal the cases alone"
    m_steps = np.where(m_cap, np.ceil(np.nan_to_num(m_tcap) / DT), n_steps)
    m_done = float(np.sum(np.minimum(m_steps, n_steps)))
    cs_m, cs_m_serial = m_done / m_times[True], m_done / m_times[False]
    print(f"members (GM {GMS} m on each sea, the cube's path): {m_done:.0f} integrated steps "
          f"({int(m_cap.sum())} capsized) in {m_times[True]:.3f} s all cores, "
          f"{m_times[False]:.3f} s one thread; GM {GM} m equals the cases alone bit for bit")
    print(f"the same without the transverse slope (level flat across the sections): "
          f"{flat_s:.3f} s all cores, {cs_flat:.3g} member case-steps/s")
    sub = np.sort(np.random.default_rng(a.seed).permutation(a.cases)[:a.ref_cases])
    t_wall = time.perf_counter()
    # spawn: the numba threading layer of this process must not be forked
    with ProcessPoolExecutor(2, mp_context=multiprocessing.get_context("spawn"),
                             initializer=_init, initargs=(a.seed, a.cases)) as ex:
        done = list(ex.map(_reference_case, [int(c) for c in sub],
                           [a.ref_duration_s] * len(sub)))
    wall = time.perf_counter() - t_wall
    short = run_numba(model, lm, [params[c] for c in sub], rel[sub], slope[sub], False,
                      duration=a.ref_duration_s)
    cap = np.array([params[c].capsize_angle_rad for c in sub])
    ref_peak = np.array([peak for _, peak, _ in done])
    diff = float(np.max(np.abs(np.minimum(short.max_roll, cap) - ref_peak)))
    ref_steps = len(sub) * int(round(a.ref_duration_s / DT))
    ref_per_step = wall / ref_steps
    print(f"scipy reference: cases {sub.tolist()} over {a.ref_duration_s:g} s, {ref_steps} "
          f"case-steps in {wall:.1f} s on 2 processes ({ref_per_step * 1e3:.1f} ms per "
          f"case-step); max roll there: reference {np.degrees(ref_peak).round(3).tolist()} deg, "
          f"kernel {np.degrees(np.minimum(short.max_roll, cap)).round(3).tolist()} deg")
    print(f"speedup_vs_scipy={ref_per_step * cs:.3g} "
          f"member_speedup_vs_scipy={ref_per_step * cs_m:.3g} case_steps_per_s={cs:.3g} "
          f"serial_case_steps_per_s={cs_serial:.3g} member_case_steps_per_s={cs_m:.3g} "
          f"serial_member_case_steps_per_s={cs_m_serial:.3g} "
          f"flat_member_case_steps_per_s={cs_flat:.3g} "
          f"max_roll_diff_deg={np.degrees(diff):.4f}")


if __name__ == "__main__":
    main()
