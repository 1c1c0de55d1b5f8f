"""Validation of polarguide's roll models against xdyn in irregular long-crested seas (JONSWAP).

The regular-wave comparison (``xdyn_compare.py``) is extended to a few irregular seas, on the very
same sea realisation on both sides:

1. xdyn gets a long-crested JONSWAP sea (``environment models: - model: waves``, an ``airy``
   spectrum, ``spectral density: jonswap`` with Hs, Tp, gamma, ``directional spreading: dirac``,
   ``discretization: n, omega min, omega max``, a fixed seed); the rest of its input (mesh, masses,
   added masses, damping, blocked surge / sway / yaw, initial roll 3 deg) is
   ``xdyn_compare.xdyn_yaml``'s, with the BEM heave and pitch coefficients at the peak encounter
   frequency. It writes heave, roll, pitch and its own x track (``x(ship)``), and the elevation of
   its sea on a line of fixed points at t = 0 (``waves.json``: xdyn writes the wave grid once).
2. The component list (amplitude, frequency, wave number, phase, direction) of that sea is rebuilt
   in the xdyn venv with xdyn's own Python API (``xdyn.env.wave.discretize`` and
   ``Airy(spectrum, seed)``: what its YAML builder calls) and checked against ``waves.json``.
3. From those components the script synthesises the elevation at the project 3-DOF's stations
   along xdyn's own track (``eta = sum a sin(k (x cos psi + y sin psi) - omega t + phase)``, up) and
   Grim's effective wave for the 1.5-DOF, and runs the 1.5-DOF (``simulate.run_irregular``), the
   3-DOF (``threedof.run_3dof`` with the elevation series) and the 3-DOF with the Smith correction
   on it: a deterministic comparison of time series.
4. As a measure of how much a single realisation says, the project's models are also run on
   ``--realisations`` other phase sets of the same discretised spectrum (same amplitudes and
   frequencies, phases from numpy): the 10-50-90 % range of their statistics.

Outputs: ``validation/results/xdyn_irregular.md``, ``.csv``, ``.json`` and ``.png``. xdyn runs are
cached in ``validation/results/xdyn_runs_irregular/`` (by the hash of their YAML, as
``xdyn_compare.run_xdyn``); the time series there are not committed.

Usage::

    python validation/xdyn_irregular.py [--cases head_Tp12_U3.6,head_Tp12_U6,fol_Tp14_U1.5,
        head_Hs12_Tp12_U1.5] [--duration 3600] [--n 80] [--dt 0.2] [--seed 1]
        [--realisations 20] [--project-only] [--xdyn-only]

``--duration`` and ``--seed`` apply to the cases that do not set their own (the extra Hs 12 m
case runs 1800 s on seed 2). Run at most one xdyn process at a time: about 0.21 s of wall time per
simulated second at n = 80 on this machine.
"""

from __future__ import annotations

import argparse
import base64
import contextlib
import csv
import hashlib
import json
import math
import re
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
if str(HERE) not in sys.path:
    sys.path.insert(0, str(HERE))

import xdyn_compare as XC  # noqa: E402

RESULTS = XC.RESULTS
RUNS = RESULTS / "xdyn_runs_irregular"
G = XC.G
#: JONSWAP peak enhancement. [-]
GAMMA = 3.3
#: Frequency range of xdyn's discretisation, in multiples of the peak frequency. [-]
OMEGA_RANGE = (0.6, 2.5)
#: xdyn's water depth (deep water for every component). [m]
DEPTH_M = 2000.0
#: Statistics are taken after this warm-up (the start from rest in a fully developed sea). [s]
WARMUP_S = 300.0
#: Time step of the project's models and sample interval of their elevation series. [s]
PROJECT_DT_S = 0.1
#: The project's models run on the other phase sets.
SPREAD_MODELS = ("pg15", "pg3smith", "hp")
#: Labels of the series.
LABELS = {"xdyn": "xdyn", "pg15": "1.5-DOF", "pg3": "3-DOF", "pg3smith": "3-DOF+Smith",
          "pg3smith0": "3-DOF+Smith, no speed term", "hp": "hp (cube)"}


def threedof_variants() -> dict:
    """The 3-DOF runs: without and with the Smith correction, and, where ``run_3dof`` has the
    forward-speed term of the heave damping (``speed_coupling``, on by default), the Smith one
    without it."""
    import inspect

    from polarguide.roll.threedof import run_3dof

    out = {"pg3": {"smith": False}, "pg3smith": {"smith": True}}
    if "speed_coupling" in inspect.signature(run_3dof).parameters:
        out["pg3smith0"] = {"smith": True, "speed_coupling": False}
    return out


def models_run() -> tuple:
    return ("pg15",) + tuple(threedof_variants()) + ("hp",)
#: Fixed NED points (x, y = 0) where xdyn writes its sea at t = 0, for the component check. [m]
CHECK_X_M = (-500.0, 500.0, 21)

CASES = {name: dict(zip(("kind", "hs_m", "tp_s", "U_m_s", "heading_deg"), v)) for name, v in {
    "head_Tp12_U3.6": ("head", 8.0, 12.0, 3.6, 180.0),
    "head_Tp12_U6": ("head", 8.0, 12.0, 6.0, 180.0),
    "fol_Tp14_U1.5": ("fol", 8.0, 14.0, 1.5, 0.0),
    "head_Hs12_Tp12_U1.5": ("head", 12.0, 12.0, 1.5, 180.0),
}.items()}
#: A harsher extra case with its own seed and duration: none of the models rolls at Hs 8 m, and
#: on the project side (seeds 1-6 of xdyn's sea, 1800 s, Hs 12 m, Tp 12 s, 1.5 m/s) the
#: 3-DOF+Smith rolls most on seed 2; xdyn is run on that sea to see whether it rolls too.
CASES["head_Hs12_Tp12_U1.5"].update(
    seed=2, duration_s=1800.0,
    note="extra case, seed chosen on the project side: the seed (of 1-6) on which the "
         "3-DOF+Smith rolls most in 1800 s")

#: Run in the xdyn venv: xdyn's discretised JONSWAP sea with random phases, as its YAML builder
#: makes it (discretize, then Airy(spectrum, seed)), written as a list of rays.
COMPONENTS = r"""
import csv, math, sys, xdyn
hs, tp, gamma, psi_deg, wmin, wmax, n, seed, depth, out = sys.argv[1:]
w = xdyn.env.wave
spec = w.discretize(w.JonswapSpectrum(float(hs), float(tp), float(gamma)),
                    w.DiracDirectionalSpreading(math.radians(float(psi_deg))), float(wmin),
                    float(wmax), int(n), 1, w.Stretching(1.0, 0.0), False, float(depth))
f = w.Airy(spec, int(seed)).get_spectrum()
with open(out, "w", newline="") as fh:
    wr = csv.writer(fh)
    wr.writerow(["a", "psi", "omega", "k", "phase"])
    for row in zip(f.a, f.psi, f.omega, f.k, f.phase):
        wr.writerow([repr(float(v)) for v in row])
"""


# ---------------------------------------------------------------------------------------------
# cases and xdyn input


def make_case(name: str, n: int, duration_s: float, seed: int) -> dict:
    """A case dict for ``xdyn_compare``'s helpers (``Te_s`` = peak encounter period)."""
    from polarguide.roll.simulate import peak_encounter_period

    c = dict(CASES[name])
    seed = c.pop("seed", seed)
    duration_s = c.pop("duration_s", duration_s)
    te = float(peak_encounter_period(c["tp_s"], c["U_m_s"], math.radians(c["heading_deg"])))
    wp = 2 * math.pi / c["tp_s"]
    c.update(case=name, run=f"{name}_n{n}_T{duration_s:g}_s{seed}", Te_s=te, H_m=c["hs_m"],
             length_m=2 * math.pi * G / wp ** 2, n=n, seed=seed, duration_s=duration_s,
             omega_min=round(OMEGA_RANGE[0] * wp, 6), omega_max=round(OMEGA_RANGE[1] * wp, 6))
    return c


def _set_keys(block: str, values: dict) -> str:
    """A YAML block with the values of some keys replaced (first occurrence of each key)."""
    for key, value in values.items():
        block, n = re.subn(rf"^(\s*{re.escape(key)}): .*$", lambda mt: f"{mt.group(1)}: {value}",
                           block, count=1, flags=re.M)
        if n != 1:
            raise RuntimeError(f"xdyn_compare.xdyn_yaml has no '{key}': adapt irregular_yaml")
    return block


def irregular_yaml(ship, st, m, case) -> str:
    """``xdyn_compare.xdyn_yaml`` with its regular wave made the JONSWAP sea (discretisation, seed
    and spectral density replaced) and its output extended with the x track and the t = 0 wave
    line."""
    text = XC.xdyn_yaml(ship, st, m, case, case["duration_s"])
    head, rest = text.split("environment models:\n", 1)
    env, rest = rest.split("bodies:\n", 1)
    body, _ = rest.split("\noutput:\n", 1)
    env, _ = env.split("        spectral density:\n", 1)
    env = _set_keys(env, {
        "n": case["n"], "omega min": f"{{value: {case['omega_min']}, unit: rad/s}}",
        "omega max": f"{{value: {case['omega_max']}, unit: rad/s}}", "energy fraction": "1.0",
        "depth": f"{{value: {DEPTH_M:g}, unit: m}}",
        "seed of the random data generator": case["seed"]})
    x0, x1, nx = CHECK_X_M
    sea = f"""        spectral density:
           type: jonswap
           Hs: {{value: {case['hs_m']}, unit: m}}
           Tp: {{value: {case['tp_s']}, unit: s}}
           gamma: {GAMMA}
    output:
        frame of reference: NED
        mesh:
            xmin: {{value: {x0:g}, unit: m}}
            xmax: {{value: {x1:g}, unit: m}}
            nx: {nx}
            ymin: {{value: 0, unit: m}}
            ymax: {{value: 0, unit: m}}
            ny: 1
"""
    output = """output:
   - format: csv
     filename: out.csv
     data: [t, 'x(ship)', 'z(ship)', 'phi(ship)', 'theta(ship)']
   - format: json
     filename: waves.json
     data: [t, waves]
"""
    return head + "environment models:\n" + env + sea + "bodies:\n" + body + "\n" + output


@contextlib.contextmanager
def _irregular_runs():
    """``xdyn_compare.run_xdyn`` caching into this script's folder."""
    old = XC.RUNS
    XC.RUNS = RUNS
    try:
        yield
    finally:
        XC.RUNS = old


def run_case_xdyn(case, yaml_text, stl, dt_s) -> tuple[Path, dict | None]:
    """Run (or reuse) one xdyn case; returns its CSV and its wall-time record when it ran."""
    RUNS.mkdir(parents=True, exist_ok=True)
    key = {"case": case["run"]}
    t0 = time.time()
    with _irregular_runs():
        out = XC.run_xdyn(key, yaml_text, stl, case["duration_s"], dt_s)
    cost_file = RUNS / f"{case['run']}.cost.json"
    if out.stat().st_mtime >= t0:
        cost = {"wall_s": round(time.time() - t0, 1), "simulated_s": case["duration_s"],
                "n": case["n"], "dt_s": dt_s}
        cost_file.write_text(json.dumps(cost) + "\n")
    return out, (json.loads(cost_file.read_text()) if cost_file.exists() else None)


def read_track(path: Path):
    """t, x, z, phi, theta of an xdyn CSV (SI, xdyn's axes)."""
    with open(path) as fh:
        head = [h.strip() for h in fh.readline().split(",")]
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    col = {h.split("(")[0]: data[:, i] for i, h in enumerate(head)}
    return col["t"], col["x"], col["z"], col["phi"], col["theta"]


# ---------------------------------------------------------------------------------------------
# the sea's components


def components(case) -> dict:
    """xdyn's components of a case (cached beside its run): arrays a, psi, omega, k, phase."""
    path = RUNS / f"{case['run']}.rays.csv"
    if not path.exists():
        RUNS.mkdir(parents=True, exist_ok=True)
        to = 180.0 if case["heading_deg"] == 180.0 else 0.0
        args = [case["hs_m"], case["tp_s"], GAMMA, to, case["omega_min"], case["omega_max"],
                case["n"], case["seed"], DEPTH_M, path]
        subprocess.run([str(XC.xdyn_python()), "-c", COMPONENTS] + [str(a) for a in args],
                       check=True)
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    return dict(zip(("a", "psi", "omega", "k", "phase"), data.T))


def elevation_up(comp, x_track, t, offsets):
    """Wave elevation (up) at points ``offsets`` ahead of a track x_track(t) on the NED x axis.

    xdyn's surface: z (down) = - sum a sin(k (x cos psi + y sin psi) - omega t + phase), here
    at y = 0 and x = x_track(t) + offset, as one complex product over the components.

    Returns
    -------
    numpy.ndarray, (n_t, n_offsets)
        Elevation, positive up. [m]
    """
    kc = comp["k"] * np.cos(comp["psi"])
    moving = np.exp(1j * (np.outer(np.asarray(x_track, float), kc)
                          - np.outer(np.asarray(t, float), comp["omega"])))
    fixed = comp["a"][:, None] * np.exp(1j * (np.outer(kc, np.asarray(offsets, float))
                                              + comp["phase"][:, None]))
    return (moving @ fixed).imag


def check_components(case, comp) -> float:
    """Largest |difference| between xdyn's t = 0 wave line and the rebuilt components. [m]"""
    path = RUNS / f"work_{case['run']}" / "waves.json"
    with open(path) as fh:
        rec = json.loads(fh.readline())
    z = np.frombuffer(base64.b64decode(rec["waves"]["z"]), dtype=np.float32).astype(float)
    x = np.linspace(rec["waves"]["xmin"], rec["waves"]["xmax"], rec["waves"]["nx"])
    mine = -elevation_up(comp, [0.0], [0.0], x)[0]
    return float(np.max(np.abs(mine - z)))


def random_phases(comp, seed) -> dict:
    """The same amplitudes and frequencies with other (uniform) phases."""
    out = dict(comp)
    out["phase"] = np.random.default_rng(seed).uniform(0.0, 2 * math.pi, comp["a"].size)
    return out


# ---------------------------------------------------------------------------------------------
# project models on a sea


def project_inputs(ship, st, rc, case):
    """Models and per-case constants shared by every realisation of a case."""
    from polarguide.roll import simulate as S
    m = XC.model_values(ship, st, rc, case)
    lm = S.loading_model(ship, XC.LOADING)
    p = S.roll_parameters(ship, lm, m.gm_m, case["U_m_s"])
    tb = m.tables
    return {"m": m, "lm": lm, "p": p, "ship": ship, "rc": rc,
            "xb_stations": tb.x_m - st.lcg_m,  # body x (forward from G) of the stations
            "xb_ref": tb.x_ref_m - st.lcg_m,   # the 1.5-DOF's effective-wave centre
            "kp": (2 * math.pi / case["tp_s"]) ** 2 / G, "lpp_m": ship.lpp_m}


def project_runs(case, inp, comp, t, x_track, models=None):
    """The project's models on one sea seen along a track x_track(t) (NED, ship heading north).

    Returns {model: dict(time_s, roll_rad, heave_m (up), pitch_rad (bow up))}.
    """
    from polarguide.roll import simulate as S
    from polarguide.sea import effective as effective_mod
    from polarguide.roll import threedof as T3

    models = models_run() if models is None else models
    out = {}
    dur = float(t[-1])
    roll0 = math.radians(XC.INITIAL_ROLL_DEG)
    if "pg15" in models:
        rho = effective_mod.effective_wave_ratio(comp["omega"], inp["lpp_m"],
                                     math.radians(case["heading_deg"]))
        weighted = dict(comp, a=comp["a"] * rho)
        zeta = elevation_up(weighted, x_track, t, [inp["xb_ref"]])[:, 0]
        res = S.run_irregular([inp["lm"]], [inp["p"]], [0], zeta[None], np.zeros((1, t.size)),
                              dur, PROJECT_DT_S, record=[0], parallel=False,
                              initial_roll_deg=XC.INITIAL_ROLL_DEG)
        out["pg15"] = {"time_s": res.history_time[0], "roll_rad": res.history[0]}
    if "hp" in models:
        out["hp"] = hp_run(case, inp, comp, t, x_track)
    need3 = {k: v for k, v in threedof_variants().items() if k in models}
    if need3:
        elev = elevation_up(comp, x_track, t, inp["xb_stations"])
        for key, kw in need3.items():
            r = T3.run_3dof(inp["m"], dt=PROJECT_DT_S, duration=dur, elevation=elev,
                            elevation_dt=PROJECT_DT_S, roll_0=roll0, record=[0], parallel=False,
                            wave_number=inp["kp"] if kw["smith"] else None, **kw)
            out[key] = {"time_s": r.history_time[0], "roll_rad": r.history[0],
                        "heave_m": r.heave_history[0], "pitch_rad": r.pitch_history[0]}
    return out


def hp_run(case, inp, comp, t, x_track):
    """The cube's model ("hp") on xdyn's components along xdyn's track.

    Each component's elevation at body offset xi from x_ref is Re(C(t) e^{-i q xi}) with
    C(t) = conj(B) or B, B = -i a e^{i phase} e^{i (kc (x_track + x_ref - x_G) - omega t)},
    whichever turns with e^{+i |we| t} (q = sign(we) kc); the relative-position series are then
    Re(T C(t)) summed over the components, T from :func:`polarguide.roll.heavepitch.transfer`.
    """
    from polarguide.roll.heavepitch import transfer
    from polarguide.roll.hproll import hproll_model, simulate_hproll

    m = inp["m"]
    model = hproll_model(inp["ship"], XC.LOADING, inp["rc"])
    kc = comp["k"] * np.cos(comp["psi"])
    u = case["U_m_s"]
    we = comp["omega"] - kc * u
    sign = np.where(we >= 0, 1.0, -1.0)
    tf = transfer(model.heave_pitch, comp["k"], comp["psi"], np.abs(we), u, sign=sign)
    shift = inp["xb_ref"]
    b = (-1j * comp["a"] * np.exp(1j * comp["phase"]))[None, :] * np.exp(
        1j * (np.outer(np.asarray(x_track, float) + shift, kc) - np.outer(t, comp["omega"])))
    c = np.where(sign[None, :] > 0, np.conj(b), b)
    series = np.real(c @ tf)  # (n_t, 6): z, theta, c0..c3
    dur = float(t[-1])
    res = simulate_hproll(model.gz_table(m.kg_m, m.free_surface_correction_m), model,
                          inertia=m.i44_kg_m2 + m.a44_kg_m2, mass=m.mass_kg,
                          capsize_angle=m.capsize_angle_rad, dt=PROJECT_DT_S, duration=dur,
                          rel=np.ascontiguousarray(series[None, :, 2:]), b1=m.b1, b2=m.b2,
                          b3=m.b3, phi_0=math.radians(XC.INITIAL_ROLL_DEG), record=[0],
                          parallel=False)
    return {"time_s": res.history_time[0], "roll_rad": res.history[0],
            "heave_m": series[:res.history.shape[1], 0],
            "pitch_rad": series[:res.history.shape[1], 1]}


# ---------------------------------------------------------------------------------------------
# statistics


def stats(series: dict) -> dict:
    """max |roll|, roll std [deg], heave std [m], pitch std [deg] after the warm-up."""
    t = np.asarray(series["time_s"])
    sel = t >= WARMUP_S
    roll = np.degrees(np.asarray(series["roll_rad"])[sel])
    finite = np.any(np.isfinite(roll))
    out = {"max_roll_deg": float(np.nanmax(np.abs(roll))) if finite else float("nan"),
           "max_roll_t_s": float(t[sel][np.nanargmax(np.abs(roll))]) if finite
           else float("nan"),
           "roll_std_deg": float(np.nanstd(roll)),
           "capsized": bool(np.any(~np.isfinite(roll)))}
    for key, name, f in (("heave_m", "heave_std_m", 1.0), ("pitch_rad", "pitch_std_deg",
                                                            180 / math.pi)):
        if key in series:
            out[name] = float(np.nanstd(np.asarray(series[key])[sel]) * f)
    return out


def correlation(t_ref, ref, t, y) -> float:
    """Correlation coefficient of two series after the warm-up, on the reference's times."""
    sel = t_ref >= WARMUP_S
    yy = np.interp(t_ref[sel], t, y)
    ok = np.isfinite(yy) & np.isfinite(ref[sel])
    if ok.sum() < 10:
        return float("nan")
    return float(np.corrcoef(ref[sel][ok], yy[ok])[0, 1])


# ---------------------------------------------------------------------------------------------
# main


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--cases", default=",".join(CASES))
    ap.add_argument("--duration", type=float, default=3600.0)
    ap.add_argument("--n", type=int, default=80, help="xdyn's number of wave components")
    ap.add_argument("--dt", type=float, default=0.2, help="xdyn's time step [s]")
    ap.add_argument("--seed", type=int, default=1, help="xdyn's random-phase seed")
    ap.add_argument("--realisations", type=int, default=20,
                    help="other phase sets for the project's spread (0: none)")
    ap.add_argument("--project-only", action="store_true",
                    help="skip xdyn (use its cached runs where present)")
    ap.add_argument("--xdyn-only", action="store_true", help="run xdyn only (no tables)")
    a = ap.parse_args(argv)
    RESULTS.mkdir(parents=True, exist_ok=True)
    ship, st, rc = XC.load()
    stl = RESULTS / "hull.stl"
    info = XC.write_stl(ship, st, stl)
    rows, series = [], {}
    for name in a.cases.split(","):
        case = make_case(name, a.n, a.duration, a.seed)
        m = XC.model_values(ship, st, rc, case)
        path = RUNS / f"{case['run']}.csv"
        cost = None
        if not a.project_only:
            path, cost = run_case_xdyn(case, irregular_yaml(ship, st, m, case), stl, a.dt)
            if cost:
                print(f"  xdyn {case['run']}: {cost['wall_s']:.0f} s wall for "
                      f"{cost['simulated_s']:g} s simulated", flush=True)
        if a.xdyn_only:
            continue
        cost_file = RUNS / f"{case['run']}.cost.json"
        if cost is None and cost_file.exists():
            cost = json.loads(cost_file.read_text())
        row, ser = compare_case(ship, st, rc, case, path, a)
        row.update(triangles=info["triangles"], xdyn_dt_s=a.dt,
                   xdyn_wall_s=cost["wall_s"] if cost else float("nan"))
        rows.append(row)
        series[name] = ser
        print("  " + ", ".join(f"{k}={v:.3g}" if isinstance(v, float) else f"{k}={v}"
                               for k, v in row.items()), flush=True)
    if rows:
        write_outputs(rows, series, info, a)
    return 0


def compare_case(ship, st, rc, case, path, a):
    """One case: xdyn's statistics, the project's models on the same sea and on other phases."""
    comp = components(case)
    inp = project_inputs(ship, st, rc, case)
    row = {k: case[k] for k in ("case", "kind", "hs_m", "tp_s", "U_m_s", "heading_deg", "Te_s",
                                "n", "seed", "duration_s", "omega_min", "omega_max")}
    if "note" in case:
        row["note"] = case["note"]
    row["hs_components_m"] = 4 * math.sqrt(0.5 * float(np.sum(comp["a"] ** 2)))
    row["repeat_period_s"] = 2 * math.pi / float(np.diff(comp["omega"]).mean())
    tp = np.arange(int(round(case["duration_s"] / PROJECT_DT_S)) + 1) * PROJECT_DT_S
    ser = {}
    if path.exists():
        row["component_check_m"] = check_components(case, comp)
        t, x, z, phi, th = read_track(path)
        ser["xdyn"] = {"time_s": t, "roll_rad": phi, "heave_m": -z, "pitch_rad": th}
        row["x_drift_m"] = float(x[-1] - case["U_m_s"] * t[-1])
        x_track = np.interp(tp, t, x)
        for k, v in stats(ser["xdyn"]).items():
            row[f"xdyn_{k}"] = v
    else:
        x_track = case["U_m_s"] * tp
    ser.update(project_runs(case, inp, comp, tp, x_track))
    for key in models_run():
        for k, v in stats(ser[key]).items():
            row[f"{key}_{k}"] = v
        if "xdyn" in ser:
            for q in ("roll_rad", "heave_m", "pitch_rad"):
                if q in ser[key]:
                    row[f"{key}_corr_{q.split('_')[0]}"] = correlation(
                        ser["xdyn"]["time_s"], ser["xdyn"][q], ser[key]["time_s"], ser[key][q])
    # the project's spread over other phase sets of the same discretised spectrum
    ser["spread"] = spread = {k: [] for k in SPREAD_MODELS}
    for r in range(a.realisations):
        other = random_phases(comp, [case["seed"], r])
        runs = project_runs(case, inp, other, tp, case["U_m_s"] * tp, models=SPREAD_MODELS)
        for key in SPREAD_MODELS:
            spread[key].append(stats(runs[key]))
    for key, lst in spread.items():
        if not lst:
            continue
        for q in ("max_roll_deg", "roll_std_deg"):
            v = np.array([s[q] for s in lst])
            for pc in (10, 50, 90):
                row[f"{key}_{q}_p{pc}"] = float(np.nanpercentile(v, pc))
            if f"xdyn_{q}" in row:
                row[f"{key}_{q}_below_xdyn"] = float(np.mean(v < row[f"xdyn_{q}"]))
        row[f"{key}_capsized_realisations"] = int(sum(s["capsized"] for s in lst))
    return row, ser


def source_state() -> dict:
    """The commit of the project's models, and their uncommitted changes (the 3-DOF is being
    developed in the same tree)."""
    def git(*args):
        return subprocess.run(["git", "-C", str(XC.REPO), *args], capture_output=True,
                              text=True).stdout

    diff = git("diff", "HEAD", "--", "src")
    return {"head": git("rev-parse", "--short", "HEAD").strip(),
            "uncommitted_src_files": [ln[3:] for ln in git("status", "--porcelain",
                                                             "--untracked-files=no", "--",
                                                             "src").splitlines()],
            "uncommitted_src_diff_sha256": hashlib.sha256(diff.encode()).hexdigest()[:12]
            if diff else None}


def _fmt(v, nd=2):
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return "-"
    return f"{v:.{nd}f}" if isinstance(v, float) else str(v)


def _table(header, rows):
    return ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)] + [
        "| " + " | ".join(r) + " |" for r in rows]


def verdict_lines(r) -> list[str]:
    """Plain sentences from the numbers of one case: does each model roll beyond the band level
    (10 deg) where xdyn does, and how close are its statistics and time series."""
    if "xdyn_roll_std_deg" not in r:
        return [f"- **{r['case']}**: no xdyn run."]
    keys = models_run()
    xm, xs = r["xdyn_max_roll_deg"], r["xdyn_roll_std_deg"]
    big = {k: r[f"{k}_max_roll_deg"] >= XC.BAND_DEG for k in keys}
    ratio = {k: r[f"{k}_roll_std_deg"] / xs for k in keys}
    out = []
    if xm < XC.BAND_DEG and not any(big.values()):
        mx = [r[f"{k}_max_roll_deg"] for k in keys]
        out.append(f"no parametric roll in xdyn (max {xm:.1f} deg after the warm-up, at t = "
                   f"{r['xdyn_max_roll_t_s']:.0f} s) nor in any "
                   f"of the project's models (max {min(mx):.1f}-{max(mx):.1f} deg): they agree "
                   "on its absence; the roll std ratios at these sub-degree levels ("
                   + ", ".join(f"{LABELS[k]} {ratio[k]:.2f}" for k in keys)
                   + " x xdyn's) say little about parametric roll")
    else:
        out.append(f"xdyn {'rolls' if xm >= XC.BAND_DEG else 'does not roll'} beyond "
                   f"{XC.BAND_DEG:g} deg (max {xm:.1f} deg, roll std {xs:.2f} deg)")
        for k in keys:
            same = "as xdyn" if big[k] == (xm >= XC.BAND_DEG) else "unlike xdyn"
            out.append(f"{LABELS[k]} {'rolls' if big[k] else 'does not roll'} beyond it, {same}"
                       f" (max {r[f'{k}_max_roll_deg']:.1f} deg, roll std {ratio[k]:.2f} x "
                       f"xdyn's, roll correlation {r.get(f'{k}_corr_roll', float('nan')):.2f})")
    for k in keys:
        if f"{k}_corr_heave" in r:
            out.append(f"{LABELS[k]} heave std {r[f'{k}_heave_std_m'] / r['xdyn_heave_std_m']:.2f}"
                       f" x and pitch std {r[f'{k}_pitch_std_deg'] / r['xdyn_pitch_std_deg']:.2f}"
                       f" x xdyn's, correlations {r[f'{k}_corr_heave']:.2f} (heave) and "
                       f"{r[f'{k}_corr_pitch']:.2f} (pitch)")
    return [f"- **{r['case']}**: {out[0]}."] + [f"  {t}." for t in out[1:]]


def write_outputs(rows, series, info, a):
    with open(RESULTS / "xdyn_irregular.csv", "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(dict.fromkeys(k for r in rows for k in r)))
        w.writeheader()
        w.writerows(rows)
    spread = {r["case"]: {k: [s["max_roll_deg"] for s in v]
                          for k, v in series[r["case"]].get("spread", {}).items()} for r in rows}
    meta = {"mesh": info, "warmup_s": WARMUP_S, "project_dt_s": PROJECT_DT_S,
            "xdyn_dt_s": a.dt, "omega_range_over_omega_p": OMEGA_RANGE, "gamma": GAMMA,
            "depth_m": DEPTH_M, "initial_roll_deg": XC.INITIAL_ROLL_DEG,
            "xdyn_version": XC.xdyn_version(), "realisations": a.realisations,
            "source": source_state(), "spread_max_roll_deg": spread, "cases": rows}
    (RESULTS / "xdyn_irregular.json").write_text(json.dumps(meta, indent=1) + "\n")
    (RESULTS / "xdyn_irregular.md").write_text("\n".join(markdown(rows, a, meta)) + "\n")
    plot(rows, series)


def markdown(rows, a, meta) -> list[str]:
    lines = [
        "# polarguide against xdyn: irregular long-crested seas on the demo ship (GM 1.50 m)", "",
        "Generated by `validation/xdyn_irregular.py`. Same sea on both sides: xdyn's JONSWAP "
        f"(gamma {GAMMA:g}) realisation, discretised by xdyn into n components equally spaced "
        f"over {OMEGA_RANGE[0]:g}-{OMEGA_RANGE[1]:g} omega_p with a fixed seed; its component "
        "list is rebuilt with xdyn's Python API and checked against xdyn's own wave output "
        "(column 'check'), and the project's models are driven by the elevation of those "
        "components along xdyn's own x track (1.5-DOF: Grim's effective wave of it; 3-DOF: the "
        "elevation at its stations). Masses, added masses (BEM heave and pitch coefficients at "
        "the peak encounter frequency) and damping as `xdyn_compare.model_values`; initial roll "
        f"{XC.INITIAL_ROLL_DEG:g} deg on both sides, from rest in the full sea (no ramp). xdyn RK4 "
        f"at dt {a.dt:g} s, the project's models at {PROJECT_DT_S:g} s. Statistics after a "
        f"{WARMUP_S:g} s warm-up; correlation = correlation coefficient of the time series with "
        "xdyn's over the same interval. 3-DOF+Smith = the 3-DOF with the Smith correction of "
        "its heave force and pitch moment at the peak wave number."
        + (" Every 3-DOF row has the forward-speed term of the heave damping, -b33 (z' - U th) "
           "(the model's default), except '3-DOF+Smith, no speed term'."
           if "pg3smith0" in threedof_variants() else ""), "",
        f"xdyn {meta['xdyn_version']}; project models from commit {meta['source']['head']}"
        + (f" with uncommitted changes in {', '.join(meta['source']['uncommitted_src_files'])} "
           f"(diff sha256 {meta['source']['uncommitted_src_diff_sha256']})"
           if meta["source"]["uncommitted_src_files"] else "") + ".", "",
        "## Set-up", ""]
    lines += _table(
        ["case", "heading", "Hs [m]", "Tp [s]", "U [m/s]", "peak Te [s]", "duration [s]",
         "n", "omega [rad/s]", "seed", "Hs of the components [m]", "check [m]",
         "xdyn wall [s]", "x drift [m]"],
        [[r["case"], "head" if r["kind"] == "head" else "following", _fmt(r["hs_m"], 1),
          _fmt(r["tp_s"], 1), _fmt(r["U_m_s"], 1), _fmt(r["Te_s"], 2),
          _fmt(r["duration_s"], 0), str(r["n"]),
          f"{r['omega_min']:.3f}-{r['omega_max']:.3f}", str(r["seed"]),
          _fmt(r["hs_components_m"]), f"{r.get('component_check_m', float('nan')):.1e}",
          _fmt(r.get("xdyn_wall_s"), 0), _fmt(r.get("x_drift_m"), 1)] for r in rows])
    lines += ["", "'check': largest difference between xdyn's elevation at 21 fixed points at "
              "t = 0 and the rebuilt components (float32 output). 'x drift': xdyn's x at the "
              "end minus U t (surge is held at U along the pitching body axis); the project's "
              "elevation follows xdyn's x."]
    lines += [""] + [f"- {r['case']}: {r['note']}." for r in rows if r.get("note")]
    lines += ["", "## Same sea: statistics and correlation with "
              "xdyn", ""]
    body = []
    for r in rows:
        for key in ("xdyn",) + models_run():
            if f"{key}_max_roll_deg" not in r:
                continue
            body.append([r["case"], LABELS[key], _fmt(r[f"{key}_max_roll_deg"], 1),
                         _fmt(r[f"{key}_max_roll_t_s"], 0), _fmt(r[f"{key}_roll_std_deg"]),
                         _fmt(r.get(f"{key}_heave_std_m")),
                         _fmt(r.get(f"{key}_pitch_std_deg")),
                         _fmt(r.get(f"{key}_corr_roll")), _fmt(r.get(f"{key}_corr_heave")),
                         _fmt(r.get(f"{key}_corr_pitch")),
                         "yes" if r.get(f"{key}_capsized") else "no"])
    lines += _table(["case", "model", "max roll [deg]", "at t [s]", "roll std [deg]",
                     "heave std [m]",
                     "pitch std [deg]", "corr roll", "corr heave", "corr pitch", "capsized"],
                    body)
    if a.realisations > 0:
        lines += ["", f"## The project's models on {a.realisations} other phase sets of the "
                  "same discretised spectrum", "",
                  "Same components (amplitudes, frequencies), phases uniform from numpy "
                  "(`default_rng([seed, r])`), straight track x = U t. 10 / 50 / 90 % of the "
                  "realisations' values; 'below xdyn' = fraction of them below xdyn's value on "
                  "its own realisation.", ""]
        body = []
        for r in rows:
            for key in SPREAD_MODELS:
                if f"{key}_max_roll_deg_p50" not in r:
                    continue
                def q(name, key=key, r=r):
                    return "/".join(_fmt(r[f"{key}_{name}_p{p}"], 1) for p in (10, 50, 90))
                body.append([r["case"], LABELS[key], q("max_roll_deg"), q("roll_std_deg"),
                             _fmt(r.get("xdyn_max_roll_deg"), 1),
                             _fmt(r.get(f"{key}_max_roll_deg_below_xdyn")),
                             _fmt(r.get("xdyn_roll_std_deg")),
                             _fmt(r.get(f"{key}_roll_std_deg_below_xdyn")),
                             str(r.get(f"{key}_capsized_realisations", "-"))])
        lines += _table(["case", "model", "max roll 10/50/90 [deg]", "roll std 10/50/90 [deg]",
                         "xdyn max roll", "below xdyn", "xdyn roll std", "below xdyn",
                         "capsizes"], body)
    lines += ["", "## Verdict (from the numbers above)", ""]
    for r in rows:
        lines += verdict_lines(r)
    return lines


def plot(rows, series):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    n = len(rows)
    fig, axes = plt.subplots(n, 3, figsize=(15, 3.3 * n), squeeze=False,
                             gridspec_kw={"width_ratios": [2.4, 1.1, 0.8]})
    colours = {"xdyn": ("k", 1.0), "pg15": ("C0", 0.7), "pg3": ("C2", 0.7),
               "pg3smith": ("C3", 0.8), "pg3smith0": ("C1", 0.6), "hp": ("C5", 0.9)}
    for (ax, az, ah), r in zip(axes, rows):
        ser = series[r["case"]]
        ref = ser.get("xdyn", ser["pg3smith"])
        t_ref = np.asarray(ref["time_s"])
        k = int(np.nanargmax(np.where(t_ref >= WARMUP_S, np.abs(ref["roll_rad"]), -1)))
        win = (max(float(t_ref[k]) - 200, 0), float(t_ref[k]) + 200)
        for key, (col, lw) in colours.items():
            if key not in ser:
                continue
            s = ser[key]
            tt = np.asarray(s["time_s"])
            step = max(int(round(1.0 / (tt[1] - tt[0]))), 1)  # 1 s is enough for the overview
            ax.plot(tt[::step], np.degrees(s["roll_rad"][::step]), color=col, lw=lw * 0.5,
                    label=LABELS[key])
            sel = (tt >= win[0]) & (tt <= win[1])
            az.plot(tt[sel], np.degrees(s["roll_rad"][sel]), color=col, lw=lw)
        ax.axvspan(*win, color="0.9", zorder=0)
        ax.set_title(f"{r['case']}: Hs {r['hs_m']:g} m, Tp {r['tp_s']:g} s, U {r['U_m_s']:g} "
                     f"m/s, peak Te {r['Te_s']:.1f} s (same sea)", fontsize=9)
        ax.set_ylabel("roll [deg]")
        az.set_title("zoom on the largest roll", fontsize=9)
        for i, key in enumerate(SPREAD_MODELS):
            vals = [s["max_roll_deg"] for s in ser.get("spread", {}).get(key, [])]
            if vals:
                ah.plot(np.full(len(vals), i) + np.linspace(-0.15, 0.15, len(vals)), vals, "o",
                        color=colours[key][0], ms=3)
                ah.plot([i], [r[f"{key}_max_roll_deg"]], "D", color=colours[key][0], ms=6,
                        mfc="none")
        if "xdyn_max_roll_deg" in r:
            ah.axhline(r["xdyn_max_roll_deg"], color="k", lw=1)
        ah.set_xticks(range(len(SPREAD_MODELS)), [LABELS[k] for k in SPREAD_MODELS], fontsize=8)
        ah.set_xlim(-0.5, len(SPREAD_MODELS) - 0.5)
        ah.set_title("max roll: other phases (dots),\nsame sea (diamond), xdyn (line)",
                     fontsize=8)
        for x in (ax, az, ah):
            x.grid(alpha=0.3)
        ax.set_xlabel("t [s]")
        az.set_xlabel("t [s]")
        ah.set_ylabel("max roll [deg]")
    axes[0][0].legend(fontsize=7, ncol=4, loc="upper left")
    fig.tight_layout()
    fig.savefig(RESULTS / "xdyn_irregular.png", dpi=90)
    plt.close(fig)


if __name__ == "__main__":
    sys.exit(main())
