"""Benchmark: batched numba 1.5-DOF roll solver against the scipy reference, same cases.

Cases: ``--cases`` (default 200) irregular-sea runs of 1800 s at dt = 0.25 s, the step the cube
uses, for a post-Panamax container ship (the demo ship: displacement 7.68e7 kg,
V = 74,963 m3, total roll inertia m (16.5 m)^2, GM 1.5 m, T_phi = 27 s).

* KN table: from :func:`polarguide.ship.hydrostatics.kn_wave_table` for the demo ship when available
  (wave length = Lpp, crest amidships for a signed effective amplitude a > 0, trough amidships
  for a < 0, H = 2|a|), else the synthetic Mathieu-form table
  KN = GM (1 - a / 6 m) phi (1 - phi^2 / phi_v^2) + KG sin phi. The run says which.
* Driving: per case a JONSWAP sea (Hs 7..11 m, Tp 12..15 s, gamma 3.3) at 0..3 kn, storm
  conditions near the demo ship's head-sea parametric resonance, in head seas (mu = 180 deg)
  or bow seas (mu = 150 deg); random phases on a uniform encounter-frequency grid, one inverse
  FFT per series (numpy): the Grim effective-wave amplitude zeta_eff(t) (ratio
  rho(k L |cos mu|)) as the table parameter, and for bow seas also a roll moment
  Delta g GM sin(mu) sum(rho k a sin(...)) (a length-averaged slope; benchmark driving only,
  not the cube's physics).
* Damping: b1 = 2 * 0.02 * I w0, b2 = 2.0e9 N m s2.

Timing: the numba kernels are compiled (or loaded from the cache) by a warm-up call on two
cases first, so JIT time is excluded; the batched call is then timed (best of 3, all cores,
``prange``). The scipy reference (:mod:`support.roll_reference`: solve_ivp DOP853,
rtol 1e-10, restarted at every kink of the piecewise-linear driving) runs the same cases one by
one, spread over two worker processes (the two cores the numba call used); X compares the two
wall times. If the projected scipy time exceeds ``--scipy-budget-s``, the cases not started
are cancelled (at least 20 are done; they run in a seeded random order, so they are a random
subset) and the scipy time is extrapolated to all cases; the output says so.

The last line is ``speedup_vs_scipy=X case_steps_per_s=Y max_roll_diff_deg=Z`` with
X = scipy wall time / numba wall time for all cases, Y = integrated RK4 case-steps per second
of the numba call, Z = largest difference of max roll over the compared cases, both values
clipped at the capsize angle (so a capsize in only one solver counts fully).

Run: ``/work/venv/bin/python benchmarks/bench_roll.py [--cases 200] [--scipy-budget-s 900]``
(all 200 through scipy take about 13 min on the 2-core machine; ``--scipy-budget-s 60`` gives
the numba figures plus a 20-case scipy subset in about 2 min). The figures depend on what else
runs on the machine: the load average is printed first.
"""

from __future__ import annotations

import argparse
import os
import time
from concurrent.futures import ProcessPoolExecutor, as_completed

import numpy as np

from polarguide.constants import G, KNOT, RHO_SEAWATER
from polarguide.roll import simulate_15dof
import sys as _sys
from pathlib import Path as _Path

# test-only references (scipy kernels, synthetic monitor records) live in tests/support
_sys.path.insert(0, str(_Path(__file__).resolve().parents[1] / "tests"))
from support.roll_reference import reference_15dof

DT = 0.25            # solver and series step [s], as in the cube
DURATION = 1800.0    # [s]
GM = 1.5             # [m]
K_XX_TOTAL = 16.5    # radius of gyration including added inertia [m]
ZETA = 0.02
B2 = 2.0e9           # [N m s2]
AMP_MAX = 6.0        # signed effective amplitude range of the table [m]
N_AMP = 25
WORKERS = 2          # processes for the scipy reference (the cores the numba call uses)
HEEL_STEP_DEG = 2.5
# storm conditions near the demo ship's head-sea resonance (encounter ~0.46..0.52 rad/s)
HS_RANGE = (7.0, 11.0)         # [m]
TP_RANGE = (12.0, 15.0)        # [s]
SPEED_RANGE_KN = (0.0, 3.0)    # [kn]
HEEL_MAX_DEG = 90.0


def demo_table():
    """(kn [n_heel, n_amp], heel [rad], amp [m], mass, kg_eff, lpp, avs, source)."""
    heel_deg = np.arange(0.0, HEEL_MAX_DEG + 1e-9, HEEL_STEP_DEG)
    amp = np.linspace(-AMP_MAX, AMP_MAX, N_AMP)
    try:
        from polarguide.ship import hydrostatics as hs
        from polarguide import load_ship
        ship = load_ship("demo")
        st = hs.resolve_loading(ship, ship.loadings[0].name, GM)
        heights = 2.0 * np.abs(amp[amp >= 0])
        kn, conv, _ = hs.kn_wave_table(ship.hull, st.volume_m3, st.lcg_m, heel_deg, heights,
                                       np.array([0.0, 0.5]), ship.lpp_m, ship.lpp_m)
        if not conv.all():
            raise RuntimeError("no equilibrium for some table entries")
        crest_mid = kn[:, :, 1]                 # a >= 0: crest amidships
        trough_mid = kn[:, ::-1, 0][:, :-1]     # a < 0: trough amidships (a = -6 .. -0.5)
        table = np.concatenate([trough_mid, crest_mid], axis=1)
        mass = st.volume_m3 * RHO_SEAWATER
        source = f"polarguide.ship.hydrostatics.kn_wave_table, ship '{ship.name}', '{st.name}'"
        kg_eff, lpp = st.kg_eff_m, ship.lpp_m
    except Exception as exc:  # hydrostatics not available: the synthetic table
        phi_v, kg_eff, lpp = 0.9, 18.0, 262.0
        ph, aa = np.meshgrid(np.radians(heel_deg), amp, indexing="ij")
        table = GM * (1 - aa / 6.0) * ph * (1 - ph**2 / phi_v**2) + kg_eff * np.sin(ph)
        mass = 7.5e7
        source = f"synthetic Mathieu-form table ({type(exc).__name__}: {exc})"
    heel = np.radians(heel_deg)
    calm = np.interp(0.0, amp, np.arange(amp.size))
    gz_calm = table[:, int(round(calm))] - kg_eff * np.sin(heel)
    negative = np.flatnonzero((gz_calm[1:] <= 0))
    avs = heel[negative[0] + 1] if negative.size else heel[-1]
    return table, heel, amp, mass, kg_eff, lpp, float(avs), source


def grim_ratio(k, lpp):
    """Grim effective-wave ratio rho = 2x sin x / (pi^2 - x^2), x = k L / 2 (-> 1 at x = pi)."""
    x = 0.5 * k * lpp
    with np.errstate(invalid="ignore", divide="ignore"):
        r = 2 * x * np.sin(x) / (np.pi**2 - x**2)
    return np.where(np.abs(x - np.pi) < 1e-9, 1.0, r)


def jonswap(omega, hs, tp, gamma=3.3):
    wp = 2 * np.pi / tp
    sigma = np.where(omega <= wp, 0.07, 0.09)
    with np.errstate(divide="ignore", over="ignore", invalid="ignore"):
        pm = 5.0 / 16.0 * hs**2 * wp**4 / omega**5 * np.exp(-1.25 * (wp / omega) ** 4)
        s = pm * gamma ** np.exp(-((omega - wp) ** 2) / (2 * sigma**2 * wp**2))
    s = np.nan_to_num(s)
    return s * (1 - 0.287 * np.log(gamma))  # Goda's normalisation, ~Hs preserving


def driving_series(n_case, lpp, mass, seed):
    """Per case: zeta_eff(t) [m], roll moment [N m] (zeros in head seas), and the conditions."""
    rng = np.random.default_rng(seed)
    n_fft = int(round(DURATION / DT))               # record period = duration: no repeat
    n_t = n_fft + 1
    d_we = 2 * np.pi / (n_fft * DT)
    we = np.arange(1, n_fft // 2) * d_we           # encounter frequencies (no DC, no Nyquist)
    hs = rng.uniform(HS_RANGE[0], HS_RANGE[1], n_case)
    tp = rng.uniform(TP_RANGE[0], TP_RANGE[1], n_case)
    speed = rng.uniform(SPEED_RANGE_KN[0], SPEED_RANGE_KN[1], n_case) * KNOT
    mu = np.where(np.arange(n_case) % 2 == 0, np.pi, np.radians(150.0))
    zeta_eff = np.empty((n_case, n_t))
    moment = np.empty((n_case, n_t))
    for c in range(n_case):
        u_cos = -speed[c] * np.cos(mu[c])            # >= 0 for head and bow seas
        # head/bow seas: we = w + w^2 U|cos mu| / g, monotonic; invert for w
        w = we if u_cos == 0 else (np.sqrt(1 + 4 * u_cos * we / G) - 1) * G / (2 * u_cos)
        dwe_dw = 1 + 2 * w * u_cos / G
        s_e = jonswap(w, hs[c], tp[c]) / dwe_dw
        a = np.sqrt(2 * s_e * d_we)
        k = w**2 / G
        rho = grim_ratio(k * abs(np.cos(mu[c])), lpp)
        phase = rng.uniform(0, 2 * np.pi, we.size)

        def synth(amplitude, shift=0.0):
            spec = np.zeros(n_fft // 2 + 1, dtype=complex)
            spec[1:n_fft // 2] = amplitude * np.exp(1j * (phase + shift)) * n_fft / 2
            x = np.fft.irfft(spec, n_fft)
            return np.append(x, x[0])  # periodic: t = duration repeats t = 0
        zeta_eff[c] = synth(rho * a)
        slope = synth(rho * k * a * np.sin(mu[c]), -np.pi / 2)
        moment[c] = mass * G * GM * slope
    return zeta_eff, moment, dict(hs=hs, tp=tp, speed=speed, mu=mu)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cases", type=int, default=200)
    parser.add_argument("--scipy-budget-s", type=float, default=900.0)
    parser.add_argument("--seed", type=int, default=2024)
    args = parser.parse_args()
    n_case = args.cases

    table, heel, amp, mass, kg_eff, lpp, avs, source = demo_table()
    inertia = mass * K_XX_TOTAL**2
    w0 = np.sqrt(mass * G * GM / inertia)
    capsize = min(avs, np.pi / 2, heel[-1])
    zeta_eff, moment, cond = driving_series(n_case, lpp, mass, args.seed)
    sigma = zeta_eff.std(axis=1)
    kwargs = dict(inertia=inertia, mass=mass, kg_eff=kg_eff, b1=2 * ZETA * inertia * w0, b2=B2,
                  capsize_angle=capsize, dt=DT, duration=DURATION, phi_0=np.radians(2.0))
    print(f"table: {source}")
    print(f"ship: mass {mass:.4g} kg, I_total {inertia:.4g} kg m2, GM {GM} m, KG_eff "
          f"{kg_eff:.3f} m, T_phi {2 * np.pi / w0:.2f} s, capsize angle "
          f"{np.degrees(capsize):.1f} deg")
    print(f"cases: {n_case} x {DURATION:.0f} s at dt = {DT} s ({int(DURATION / DT)} steps); "
          f"Hs {cond['hs'].min():.1f}..{cond['hs'].max():.1f} m, sigma(zeta_eff) "
          f"{sigma.min():.2f}..{sigma.max():.2f} m; half head seas, half 150 deg with moment")
    import numba
    print(f"threads: numba {numba.get_num_threads()}, cpus {os.cpu_count()}, load average "
          f"before the run {os.getloadavg()[0]:.2f} (other processes share these cores)")

    # warm-up: compile or load the cached kernels (excluded from timing)
    t0 = time.perf_counter()
    simulate_15dof(table, heel, amp, s_series=zeta_eff[:2], moment=moment[:2],
                   **dict(kwargs, duration=10.0))
    print(f"numba warm-up (JIT or cache load, excluded): {time.perf_counter() - t0:.2f} s")

    best = np.inf
    for _ in range(3):
        t0 = time.perf_counter()
        fast = simulate_15dof(table, heel, amp, s_series=zeta_eff, moment=moment, **kwargs)
        best = min(best, time.perf_counter() - t0)
    n_steps_run = np.where(fast.capsized, np.ceil(fast.time_to_capsize / DT),
                           round(DURATION / DT))
    case_steps = float(n_steps_run.sum())
    print(f"numba: {best:.4f} s for {n_case} cases (best of 3), {case_steps:.4g} case-steps, "
          f"{case_steps / best:.4g} case-steps/s; max roll "
          f"{np.degrees(fast.max_roll).min():.1f}..{np.degrees(fast.max_roll).max():.1f} deg, "
          f"median {np.degrees(np.median(fast.max_roll)):.1f} deg, "
          f"{int(fast.capsized.sum())} capsized")

    # scipy reference: every case separately, two worker processes (the cores numba used)
    order = np.random.default_rng(args.seed + 1).permutation(n_case)
    shared = (table, heel, amp, zeta_eff, moment, kwargs)
    results = {}
    t_start = time.perf_counter()
    stopped_early = False
    with ProcessPoolExecutor(max_workers=WORKERS, initializer=_init_worker,
                             initargs=shared) as pool:
        futures = [pool.submit(_reference_case, int(c)) for c in order]
        for fut in as_completed(futures):
            if fut.cancelled():
                continue
            c, max_roll, capsized, elapsed = fut.result()
            results[c] = (max_roll, capsized, elapsed)
            n = len(results)
            wall = time.perf_counter() - t_start
            if n % 20 == 0:
                print(f"  scipy {n}/{n_case} after {wall:.0f} s", flush=True)
            if (not stopped_early and n >= 20 and n < n_case
                    and wall / n * n_case > args.scipy_budget_s):
                stopped_early = True
                print(f"scipy: projected {wall / n * n_case:.0f} s exceeds the budget "
                      f"{args.scipy_budget_s:.0f} s: cancelling the cases not started")
                for f in futures:
                    f.cancel()
    wall_scipy = time.perf_counter() - t_start
    done = np.array(sorted(results))
    n_ref = done.size
    ref_max = np.array([results[c][0] for c in done])
    ref_cap = np.array([results[c][1] for c in done])
    per_case_cpu = np.array([results[c][2] for c in done])
    diffs = np.abs(np.minimum(fast.max_roll[done], capsize) - np.minimum(ref_max, capsize))
    mismatched = int(np.sum(fast.capsized[done] != ref_cap))
    max_diff_deg = float(np.degrees(diffs.max()))
    wall_all = wall_scipy * n_case / n_ref  # extrapolated if a subset
    speedup = wall_all / best
    print(f"scipy: {wall_scipy:.1f} s wall for {n_ref} cases on {WORKERS} processes"
          + (f" (random subset; extrapolated {wall_all:.0f} s for {n_case})" if n_ref < n_case
             else "")
          + f"; {per_case_cpu.mean():.3f} s per case in one process")
    print(f"compared {n_ref} cases: max |max roll difference| {max_diff_deg:.3e} deg, median "
          f"{np.degrees(np.median(diffs)):.3e} deg; capsize flag differs in {mismatched}")
    print(f"speedup on one core: {per_case_cpu.mean() / (best * WORKERS / n_case):.0f} "
          f"(scipy one process vs numba time x {WORKERS} threads); on {WORKERS} cores: "
          f"{speedup:.0f} (wall vs wall)")
    print(f"speedup_vs_scipy={speedup:.0f} case_steps_per_s={case_steps / best:.3g} "
          f"max_roll_diff_deg={max_diff_deg:.2g}")


_SHARED = None


def _init_worker(*shared):
    global _SHARED
    _SHARED = shared


def _reference_case(c):
    table, heel, amp, zeta_eff, moment, kwargs = _SHARED
    t0 = time.perf_counter()
    ref = reference_15dof(table, heel, amp, s_series=zeta_eff[c:c + 1], moment=moment[c:c + 1],
                          **kwargs)
    return c, float(ref.max_roll[0]), bool(ref.capsized[0]), time.perf_counter() - t0


if __name__ == "__main__":
    main()
