"""Validation of polarguide's roll models against xdyn (a 6-DOF peer code) on the demo ship.

xdyn (``lxdyn`` on PyPI, a CPython 3.10 wheel) runs in its own virtual environment
(``validation/.venv-xdyn``, created here when absent); nothing in ``src/`` imports it. This script

1. builds the hull mesh (STL) from the ship's own offsets (:func:`polarguide.hydro.bem.hull_surface`,
   closed to the deck), in xdyn's body axes (x forward, y starboard, z down, origin at G);
2. writes xdyn's YAML inputs for each case: gravity, non-linear hydrostatics ("fast"), non-linear
   Froude-Krylov, constant added masses, linear + quadratic damping, surge / sway / yaw blocked
   (surge at the ship speed), a regular Airy wave (dirac spectrum and direction);
3. runs xdyn (one process at a time: at most one core) and the project's 1.5-DOF and 3-DOF models
   on the same cases, with the same mass, inertia, added masses, damping and initial roll;
4. writes ``validation/results/xdyn_compare.csv``, ``.md`` and ``.png``.

The ship is the peer folder's frozen demo ship ``../shared/peers/xdyn-demo/demo_fair.toml``
(read in place): T 12 m, GM 1.50 m, roll damping b1, b2 given in its file. Its BEM coefficients
are cached in ``validation/results/hydro_fair.nc``.

Usage::

    python validation/xdyn_compare.py [--cases head8,head44,fol8,fol44] [--duration 900]
        [--dt 0.1] [--project-only] [--only CASE,...] [--long] [--upper-branch] [--peer-table]

The "...ikeda" case sets (head8ikeda, ...) give both codes the shipped demo ship's own roll
damping and inertia instead of the peer's; --upper-branch runs the lower band edge at H 8 m from
3 and 15 deg and hp driven by xdyn's own heave and pitch (results/xdyn_upper_branch.md);
--peer-table runs the peer's H 4.4 m head cases the way `polarguide simulate` does on the peer's
own ship file, and from xdyn's start (results/xdyn_peer_table.md).

xdyn results are cached per case in ``validation/results/xdyn_runs/<case>.csv`` (a case is rerun
only when its YAML changes), so the script can be interrupted and restarted. Those run files are
not kept in the repository: with ``--project-only`` and no run file, a case keeps xdyn's figures
from the last full run's ``results/xdyn_compare.csv`` and only the project's columns are
recomputed.
"""

from __future__ import annotations

import argparse
import csv
import functools
import hashlib
import json
import math
import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
REPO = HERE.parent
RESULTS = HERE / "results"
RUNS = RESULTS / "xdyn_runs"
VENV = HERE / ".venv-xdyn"
PEER = REPO.parent / "shared" / "peers" / "xdyn-demo"
SHIP_FILE = PEER / "demo_fair.toml"
LOADING = "fair"
G = 9.81
#: Initial roll on both sides (the peer's xdyn runs started at 3 deg). [deg]
INITIAL_ROLL_DEG = 3.0
#: Threshold of the parametric-roll band (steady amplitude). [deg]
BAND_DEG = 10.0
#: Mesh of the STL: points per half-section (keel to deck) and station step.
STL_N_GIRTH = 22
STL_STATION_STEP = 2
#: The cube's time step (data/grids/demo.toml, standard.toml): the hp model also runs at it. [s]
CUBE_DT_S = 0.5
#: Minimum half-breadth given to xdyn (it fails on zero-width sections, peer README). [m]
MIN_HALF_BREADTH_M = 0.05
#: The shipped demo ship whose own roll damping the "...ikeda" case sets use on both sides.
DEMO_SHIP_FILE = REPO / "data" / "ships" / "demo" / "demo.toml"
DEMO_LOADING = "full load"
#: The demo loading's GM in those sets: the peer's GM (same hull, same draft, T 12 m). [m]
DEMO_GM_M = 1.5


# ---------------------------------------------------------------------------------------------
# the xdyn environment


def xdyn_python() -> Path:
    """The venv's interpreter, creating the venv (CPython 3.10 from pyenv) when absent."""
    py = VENV / "bin" / "python"
    if py.exists():
        return py
    root = subprocess.run(["pyenv", "root"], capture_output=True, text=True, check=True).stdout.strip()
    cands = sorted(Path(root, "versions").glob("3.10.*/bin/python"))
    if not cands:
        raise SystemExit("no CPython 3.10 under pyenv: `pyenv install 3.10` first")
    subprocess.run([str(cands[-1]), "-m", "venv", str(VENV)], check=True)
    subprocess.run([str(py), "-m", "pip", "install", "-q", "lxdyn"], check=True)
    return py


def xdyn_version() -> str:
    out = subprocess.run([str(xdyn_python()), "-m", "pip", "show", "lxdyn"], capture_output=True,
                         text=True).stdout
    for line in out.splitlines():
        if line.startswith("Version:"):
            return line.split(":", 1)[1].strip()
    return "?"


RUNNER = r"""
import sys, xdyn
args = xdyn.XdynCommandLineArguments()
args.solver = "rk4"
args.yaml_filenames = [sys.argv[1]]
args.initial_timestep = float(sys.argv[2])
args.tstart = 0.0
args.tend = float(sys.argv[3])
ok = xdyn.run(args, xdyn.ErrorReporter())
sys.exit(0 if ok else 1)
"""


# ---------------------------------------------------------------------------------------------
# ship, mesh and coefficients


def local_ship_file() -> Path:
    """``validation/results/demo_fair.toml``: the peer's ship file with its offsets pointed at
    ``data/ships/demo/demo_offsets.csv`` (checked byte-identical to the peer's frozen copy), so
    that the BEM cache ``hydro_fair.nc`` sits beside it and every model finds it."""
    ours = REPO / "data" / "ships" / "demo" / "demo_offsets.csv"
    if (PEER / "demo_offsets.csv").read_bytes() != ours.read_bytes():
        raise SystemExit("data/ships/demo/demo_offsets.csv differs from the peer's frozen copy")
    text = SHIP_FILE.read_text()
    text = text.replace('offsets = "demo_offsets.csv"',
                        'offsets = "../../data/ships/demo/demo_offsets.csv"')
    out = RESULTS / "demo_fair.toml"
    header = ("# GENERATED by validation/xdyn_compare.py from ../shared/peers/xdyn-demo/demo_fair.toml"
              " (offsets pointed at data/ships/demo).\n")
    if not out.exists() or out.read_text() != header + text:
        out.write_text(header + text)
    return out


def load():
    from polarguide.hydro import bem as HD
    from polarguide.ship.hydrostatics import resolve_loading
    from polarguide.ship.model import load_ship

    if not SHIP_FILE.exists():
        raise SystemExit(f"{SHIP_FILE} not found: this validation needs ../shared beside the clone")
    ship = load_ship(local_ship_file())
    st = resolve_loading(ship, LOADING)
    rc = HD.ensure_coefficients(ship, LOADING)  # cached beside the generated ship file
    return ship, st, rc


def write_stl(ship, st, path: Path) -> dict:
    """Closed hull mesh (to the deck) in xdyn's body axes about G, as an ASCII STL."""
    from polarguide.hydro import bem as HD
    from polarguide.ship.hull import Hull

    hull = ship.hull
    stations = []
    for x, y, z in zip(hull.x, hull.half_y, hull.half_z):
        yy = np.maximum(np.asarray(y, float), MIN_HALF_BREADTH_M)
        stations.append((float(x), yy, np.asarray(z, float)))
    fat = Hull.from_stations(stations, hull.depth_m, hull.x_mid_m)
    v, f = HD.hull_surface(fat, n_girth=STL_N_GIRTH, station_step=STL_STATION_STEP)
    vol = HD.mesh_volume(v, f)
    x_g, kg = float(st.lcg_m), float(st.kg_m)
    body = np.column_stack([v[:, 0] - x_g, -v[:, 1], -(v[:, 2] - kg)])
    tris = []
    for q in f:
        tris.append((q[0], q[1], q[2]))
        if q[3] != q[2]:
            tris.append((q[0], q[2], q[3]))
    with open(path, "w") as fh:
        fh.write("solid hull\n")
        for a, b, c in tris:
            pa, pb, pc = body[a], body[b], body[c]
            n = np.cross(pb - pa, pc - pa)
            n = n / (np.linalg.norm(n) or 1.0)
            fh.write(f" facet normal {n[0]:.6e} {n[1]:.6e} {n[2]:.6e}\n  outer loop\n")
            for p in (pa, pb, pc):
                fh.write(f"   vertex {p[0]:.6f} {p[1]:.6f} {p[2]:.6f}\n")
            fh.write("  endloop\n endfacet\n")
        fh.write("endsolid hull\n")
    return {"triangles": len(tris), "mesh_volume_m3": vol}


# ---------------------------------------------------------------------------------------------
# cases


def wave_omega(length_m: float) -> float:
    return math.sqrt(G * 2 * math.pi / length_m)


def speed_for_te(te_s: float, length_m: float, heading_deg: float) -> float:
    """Ship speed giving an encounter period in a wave of a length (deep water). [m s-1]"""
    om = wave_omega(length_m)
    k = 2 * math.pi / length_m
    we = 2 * math.pi / te_s
    c = math.cos(math.radians(heading_deg))
    # head seas: we = om - k U cos(mu) with cos = -1 -> U = (we - om) / k;
    # following: we = |om - k U| (U below the wave speed) -> U = (om - we) / k
    if c < 0:
        return (we - om) / (k * -c)
    return (om - we) / (k * c)


def cases(ship, sets):
    lpp = ship.lpp_m
    out = []
    scan = {"head": [12.95, 12.75, 12.5, 12.25, 12.0, 11.5, 11.0, 10.5, 10.0, 9.75, 9.5, 9.25,
                     9.0],
            "fol": [13.5, 14.0, 14.5, 15.0, 16.0, 17.0]}
    for name in sets:
        old = name.endswith("old")  # the assumed (pre-BEM) coefficients (the peer's runs)
        # the demo ship's own roll damping and inertia (simplified Ikeda + BEM) on both sides
        ikeda = name.endswith("ikeda")
        name = name[:-3] if old else name[:-5] if ikeda else name
        kind = "head" if name.startswith("head") else "fol"
        height = 8.0 if name.endswith("8") else round(lpp / 60, 3)
        mu = 180.0 if kind == "head" else 0.0
        for te in scan[kind]:
            # finer Te only where the band edges are: 12.25, 9.75, 9.25 s at H 8 m, 12.75 and
            # 12.25 s at Lpp/60
            if (te in (9.75, 9.25) and height != 8.0) or (te == 12.75 and height == 8.0):
                continue
            u = speed_for_te(te, lpp, mu)
            if u < -1e-9:
                continue
            if old and te not in (12.95, 12.0, 11.0, 10.0):
                continue
            tail = "_old" if old else "_ikeda" if ikeda else ""
            out.append({"case": f"{kind}_H{height:g}_Te{te:g}" + tail, "kind": kind + tail,
                        "H_m": height, "heading_deg": mu, "U_m_s": max(u, 0.0), "Te_s": te,
                        "length_m": lpp, "old": old, "ikeda": ikeda})
    return out


# ---------------------------------------------------------------------------------------------
# xdyn input


def model_values(ship, st, rc, case):
    """Masses, added masses and damping used on both sides (the project 3-DOF's own values).

    In an "ikeda" case the roll damping (b1, b2, b3) and the roll inertia with its added inertia
    are instead the demo ship's own at the case's speed (:func:`demo_roll_parameters`)."""
    from polarguide.roll.threedof import build_model

    we = 2 * math.pi / case["Te_s"]
    kw = dict(speed_m_s=case["U_m_s"], radiation=None if case.get("old") else rc,
              radiation_omega_rad_s=we)
    m = build_model(ship, LOADING, **kw)
    if case.get("ikeda"):
        p = demo_roll_parameters(case["U_m_s"])
        m = build_model(ship, LOADING, a44_kg_m2=p.inertia_kg_m2 - m.i44_kg_m2, b1=p.b1, b2=p.b2,
                        b3=p.b3, **kw)
    return m


@functools.lru_cache(maxsize=None)
def demo_ship():
    """The shipped demo ship and its :data:`DEMO_LOADING` model (loaded once)."""
    from polarguide.ship.model import load_ship
    from polarguide.roll.simulate import loading_model

    ship = load_ship(DEMO_SHIP_FILE)
    return ship, loading_model(ship, DEMO_LOADING)


def demo_roll_parameters(speed_m_s: float):
    """The shipped demo ship's roll parameters (:func:`polarguide.roll.simulate.roll_parameters`) of
    :data:`DEMO_LOADING` at :data:`DEMO_GM_M` and a speed [m s-1]: simplified Ikeda damping with
    the BEM wave part, BEM added inertia, as ``polarguide simulate demo`` uses them. xdyn takes
    linear and quadratic damping: this is refused if the ship's damping has a cubic term."""
    from polarguide.roll.simulate import roll_parameters

    p = roll_parameters(*demo_ship(), DEMO_GM_M, speed_m_s)
    if p.b3 != 0.0:
        raise SystemExit(f"{DEMO_SHIP_FILE}: cubic roll damping b3 {p.b3:g}, xdyn has no cubic term")
    return p


def start_deg(case) -> float:
    """Initial roll of a case on both sides: its ``initial_roll_deg``, else
    :data:`INITIAL_ROLL_DEG`. [deg]"""
    return case.get("initial_roll_deg", INITIAL_ROLL_DEG)


def xdyn_yaml(ship, st, m, case, duration_s) -> str:
    rho = m.rho_kg_m3
    om = wave_omega(case["length_m"])
    to = 180.0 if case["heading_deg"] == 180.0 else 0.0
    u = case["U_m_s"]
    mass = m.mass_kg
    kzz = ship.loading(LOADING).kyy_m or 0.25 * ship.lpp_m
    z0 = -(st.kg_m - st.upright.draft_m)  # G above the surface: negative z (down positive)
    diag = lambda vals: "\n".join(  # noqa: E731
        f"            row {i + 1}: [{', '.join(f'{v:.6e}' if j == i else '0' for j in range(6))}]"
        for i, v in enumerate(vals))
    lin = [0.0, 0.0, m.b33, m.b1, m.b55, 0.0]
    quad = [0.0, 0.0, 0.0, m.b2, 0.0, 0.0]
    return f"""rotations convention: [psi, theta', phi'']
environmental constants:
    g: {{value: {G}, unit: m/s^2}}
    rho: {{value: {rho}, unit: kg/m^3}}
    nu: {{value: 1.18e-6, unit: m^2/s}}
environment models:
  - model: waves
    discretization:
       n: 1
       omega min: {{value: {0.5 * om:.6f}, unit: rad/s}}
       omega max: {{value: {2.0 * om:.6f}, unit: rad/s}}
       energy fraction: 0.999
    spectra:
      - model: airy
        depth: {{value: 2000, unit: m}}
        seed of the random data generator: 0
        stretching:
          delta: 1
          h: {{unit: m, value: 0}}
        directional spreading:
           type: dirac
           waves propagating to: {{value: {to}, unit: deg}}
        spectral density:
           type: dirac
           omega0: {{value: {om:.9f}, unit: rad/s}}
           Hs: {{value: {case['H_m']}, unit: m}}
bodies:
  - name: ship
    mesh: hull.stl
    position of body frame relative to mesh:
        frame: mesh
        x: {{value: 0, unit: m}}
        y: {{value: 0, unit: m}}
        z: {{value: 0, unit: m}}
        phi: {{value: 0, unit: rad}}
        theta: {{value: 0, unit: rad}}
        psi: {{value: 0, unit: rad}}
    initial position of body frame relative to NED:
        frame: NED
        x: {{value: 0, unit: m}}
        y: {{value: 0, unit: m}}
        z: {{value: {z0:.6f}, unit: m}}
        phi: {{value: {start_deg(case)}, unit: deg}}
        theta: {{value: 0, unit: rad}}
        psi: {{value: 0, unit: rad}}
    initial velocity of body frame relative to NED:
        frame: ship
        u: {{value: {u:.6f}, unit: m/s}}
        v: {{value: 0, unit: m/s}}
        w: {{value: 0, unit: m/s}}
        p: {{value: 0, unit: rad/s}}
        q: {{value: 0, unit: rad/s}}
        r: {{value: 0, unit: rad/s}}
    dynamics:
        hydrodynamic forces calculation point in body frame:
            x: {{value: 0, unit: m}}
            y: {{value: 0, unit: m}}
            z: {{value: 0, unit: m}}
        centre of inertia:
            frame: ship
            x: {{value: 0, unit: m}}
            y: {{value: 0, unit: m}}
            z: {{value: 0, unit: m}}
        rigid body inertia matrix at the center of gravity and projected in the body frame:
{diag([mass, mass, mass, m.i44_kg_m2, m.i55_kg_m2, mass * kzz ** 2])}
        added mass matrix at the center of gravity and projected in the body frame:
{diag([0.0, 0.0, m.a33_kg, m.a44_kg_m2, m.a55_kg_m2, 0.0])}
    external forces:
      - model: gravity
      - model: non-linear hydrostatic (fast)
      - model: non-linear Froude-Krylov
      - model: linear damping
        damping matrix at the center of gravity projected in the body frame:
{diag(lin)}
      - model: quadratic damping
        damping matrix at the center of gravity projected in the body frame:
{diag(quad)}
    blocked dof:
       from YAML:
         - state: u
           t: [0, {duration_s + 10}]
           value: [{u:.6f}, {u:.6f}]
           interpolation: piecewise constant
         - state: v
           t: [0, {duration_s + 10}]
           value: [0, 0]
           interpolation: piecewise constant
         - state: r
           t: [0, {duration_s + 10}]
           value: [0, 0]
           interpolation: piecewise constant
output:
   - format: csv
     filename: out.csv
     data: [t, 'z(ship)', 'phi(ship)', 'theta(ship)']
"""


def run_xdyn(case, yaml_text, stl: Path, duration_s, dt_s) -> Path:
    """Run one xdyn case (cached by the hash of its YAML and mesh); returns its CSV."""
    RUNS.mkdir(parents=True, exist_ok=True)
    digest = hashlib.sha256((yaml_text + stl.read_text()[:0] + f"{dt_s}").encode()).hexdigest()[:16]
    out = RUNS / f"{case['case']}.csv"
    tag = RUNS / f"{case['case']}.sha"
    if out.exists() and tag.exists() and tag.read_text().strip() == digest:
        return out
    work = RUNS / f"work_{case['case']}"
    work.mkdir(exist_ok=True)
    (work / "case.yml").write_text(yaml_text)
    if not (work / "hull.stl").exists():
        os.symlink(stl, work / "hull.stl")
    (work / "runner.py").write_text(RUNNER)
    t0 = time.time()
    env = dict(os.environ, OMP_NUM_THREADS="1")
    res = subprocess.run([str(xdyn_python()), "runner.py", "case.yml", str(dt_s), str(duration_s)],
                         cwd=work, capture_output=True, text=True, env=env)
    if res.returncode != 0 or not (work / "out.csv").exists():
        raise RuntimeError(f"xdyn failed on {case['case']}: {res.stderr[-2000:]}")
    (work / "out.csv").replace(out)
    tag.write_text(digest + "\n")
    print(f"  xdyn {case['case']}: {time.time() - t0:.0f} s", flush=True)
    return out


def read_xdyn(path: Path):
    with open(path) as fh:
        rows = list(csv.reader(fh))
    head = [h.strip() for h in rows[0]]
    data = np.array([[float(v) for v in r] for r in rows[1:] if r], float)
    col = {h: data[:, i] for i, h in enumerate(head)}
    t = col["t"]
    find = lambda k: next(v for h, v in col.items() if h.startswith(k))  # noqa: E731
    return t, find("phi"), find("z"), find("theta")


# ---------------------------------------------------------------------------------------------
# statistics


def steady_amplitude(t, roll_rad) -> float:
    """Mean |roll| peak over the last quarter of the run (as the peer's results.csv). [deg]"""
    t = np.asarray(t)
    r = np.degrees(np.asarray(roll_rad))
    ok = np.isfinite(r)
    t, r = t[ok], r[ok]
    if t.size < 10:
        return float("nan")
    sel = t >= t[-1] - 0.25 * (t[-1] - t[0])
    a = np.abs(r[sel])
    pk = (a[1:-1] >= a[:-2]) & (a[1:-1] > a[2:])
    peaks = a[1:-1][pk]
    return float(peaks.mean()) if peaks.size else float(a.max())


def band_edges(te, amp, level=BAND_DEG):
    """Te where the steady amplitude crosses ``level`` (linear interpolation). [s]"""
    order = np.argsort(te)
    te = np.asarray(te, float)[order]
    amp = np.asarray(amp, float)[order]
    edges = []
    for i in range(te.size - 1):
        a0, a1 = amp[i] - level, amp[i + 1] - level
        if a0 == 0:
            edges.append(te[i])
        elif a0 * a1 < 0:
            edges.append(te[i] + (te[i + 1] - te[i]) * a0 / (a0 - a1))
    return [round(float(e), 2) for e in edges]


# ---------------------------------------------------------------------------------------------
# project models


def project_runs(ship, rc, case, duration_s):
    """1.5-DOF (cached BEM added inertia), 3-DOF with BEM coefficients, 3-DOF with the old
    assumed values (half-circle strips, 20 % added roll inertia, 20 % heave/pitch damping), the
    3-DOF with the BEM coefficients and the Smith correction of its heave force and pitch moment
    (``run_3dof(smith=True)``), and the latter without the forward-speed term of the heave
    damping (``speed_coupling=False``: ``-b33 z'`` instead of ``-b33 (z' - U th)``). Every other
    3-DOF run has that term (the model's default), as xdyn, whose damping matrix acts on the
    body-frame velocities (w = z' - U th with surge held at U)."""
    from polarguide.roll.threedof import simulate_3dof
    from polarguide.roll.simulate import simulate_regular

    out = {}
    kn = case["U_m_s"] / 0.514444
    if case.get("ikeda"):
        return ikeda_runs(ship, rc, case, duration_s)
    r15 = simulate_regular(ship, LOADING, None, case["H_m"], kn, case["heading_deg"],
                           wave_length_m=case["length_m"], duration_s=duration_s,
                           initial_roll_deg=INITIAL_ROLL_DEG)
    t = np.asarray(r15.get("time_s", []))
    roll = np.asarray(r15.get("roll_rad", r15.get("roll_deg", [])))
    if "roll_deg" in r15 and "roll_rad" not in r15:
        roll = np.radians(roll)
    out["pg15_max_deg"] = math.degrees(float(r15["max_roll_rad"])) if "max_roll_rad" in r15 \
        else float(r15.get("max_roll_deg", float("nan")))
    out["pg15_steady_deg"] = steady_amplitude(t, roll) if t.size else float("nan")
    rad = None if case.get("old") else rc
    for tag, kw, smith, coupling in (("pg3", {"radiation": rad}, False, True),
                                     ("pg3old", {"radiation": None}, False, True),
                                     ("pg3smith", {"radiation": rad}, True, True),
                                     ("pg3smith0", {"radiation": rad}, True, False)):
        r3 = simulate_3dof(ship, LOADING, wave_height_m=case["H_m"], wave_length_m=case["length_m"],
                           speed_m_s=case["U_m_s"], heading_rad=math.radians(case["heading_deg"]),
                           duration_s=duration_s, dt_s=0.1,
                           initial_roll_rad=math.radians(INITIAL_ROLL_DEG), model_kwargs=kw,
                           smith=smith, speed_coupling=coupling)
        _store(out, tag, r3)
    if not case.get("old"):
        _store_hp(out, ship, rc, case, duration_s)
    return out


def _store_hp(out, ship, rc, case, duration_s):
    """The hp columns of a case: "hp" at dt 0.1 s and "hp05" at the cube's dt."""
    for tag, dt in (("hp", 0.1), ("hp05", CUBE_DT_S)):
        t, roll, heave, pitch = hp_run(ship, load_state(ship), rc, case, duration_s, dt)
        _store(out, tag, {"max_roll_rad": float(np.nanmax(np.abs(roll))), "time_s": t,
                          "roll_rad": roll, "heave_m": heave, "pitch_rad": pitch})


def ikeda_runs(ship, rc, case, duration_s):
    """The project's side of an "ikeda" case: hp on the peer's hull with the demo ship's roll
    damping and inertia (:func:`hp_run`, as given to xdyn), and ``polarguide simulate demo
    --model hp`` itself (:func:`polarguide.roll.simulate.simulate_regular_hp` on the shipped demo ship,
    "full load" at GM 1.5 m, its own heave-pitch coefficients; column "hpdemo")."""
    from polarguide.roll.simulate import simulate_regular_hp

    out = {}
    _store_hp(out, ship, rc, case, duration_s)
    demo, _ = demo_ship()
    r = simulate_regular_hp(demo, DEMO_LOADING, DEMO_GM_M, case["H_m"], case["U_m_s"] / 0.514444,
                            case["heading_deg"], wave_length_m=case["length_m"],
                            duration_s=duration_s, initial_roll_deg=INITIAL_ROLL_DEG)
    _store(out, "hpdemo", {"max_roll_rad": math.radians(r["max_roll_deg"]), "time_s": r["time_s"],
                           "roll_rad": np.radians(r["roll_deg"]), "heave_m": r["heave_m"],
                           "pitch_rad": np.radians(r["pitch_deg"])})
    return out


def load_state(ship):
    from polarguide.ship.hydrostatics import resolve_loading

    return resolve_loading(ship, LOADING)


def hp_run(ship, st, rc, case, duration_s, dt_s=0.1, model=None):
    """The cube's model ("hp", :mod:`polarguide.roll.hproll`) in the case's regular wave, with the
    3-DOF's roll inertia and damping of the case (as xdyn): (time [s], roll [rad], heave [m],
    pitch [rad]). Heave and pitch are its linear steady response (from t = 0). ``model``: the
    loading's hp tables instead of :func:`~polarguide.roll.hproll.hproll_model`'s (another
    heel axis)."""
    from polarguide.roll.heavepitch import regular_relative_series
    from polarguide.roll.hproll import hproll_model, simulate_hproll

    model = hproll_model(ship, LOADING, rc) if model is None else model
    m3 = model_values(ship, st, rc, case)
    t = dt_s * np.arange(int(round(duration_s / dt_s)) + 2)
    series = regular_relative_series(model.heave_pitch, case["H_m"], case["length_m"],
                                     case["U_m_s"], math.radians(case["heading_deg"]), t)
    res = simulate_hproll(model.gz_table(m3.kg_m, m3.free_surface_correction_m), model,
                          inertia=m3.i44_kg_m2 + m3.a44_kg_m2, mass=m3.mass_kg,
                          capsize_angle=m3.capsize_angle_rad, dt=dt_s, duration=duration_s,
                          rel=series[None, :, 2:], b1=m3.b1, b2=m3.b2, b3=m3.b3,
                          phi_0=math.radians(start_deg(case)), record=[0])
    return res.history_time[0], res.history[0], series[:, 0], series[:, 1]


def first_harmonic(t, y, omega):
    """Complex amplitude of ``y`` at ``omega`` over the second half of a run (mean removed)."""
    sel = t > t[-1] / 2
    return 2.0 * np.mean((y[sel] - y[sel].mean()) * np.exp(-1j * omega * t[sel]))


def hp_on_xdyn_motions(ship, st, rc, case, xdyn_csv: Path, duration_s, dt_s=0.1,
                       use=("heave", "pitch")):
    """hp's roll driven by xdyn's own heave and pitch instead of its linear ones (diagnostic).

    The hp wave is phased so that its linear heave has xdyn's heave phase (xdyn's wave phase at
    the ship is not in its output); then the station levels get the difference of the motions,
    ``dr_s = -(z_x - z) + (x_G - x_s)(theta_x - theta)``, projected on the four shapes. ``use``
    picks heave, pitch or both. Returns (steady roll [deg], xdyn/hp first-harmonic heave ratio,
    the same for pitch)."""
    from polarguide.roll.heavepitch import regular_relative_series
    from polarguide.roll.hproll import hproll_model, simulate_hproll

    model = hproll_model(ship, LOADING, rc)
    hpm = model.heave_pitch
    m3 = model_values(ship, st, rc, case)
    t = dt_s * np.arange(int(round(duration_s / dt_s)) + 2)
    tx, _, zx, thx = read_xdyn(xdyn_csv)
    z_up = -(np.interp(t, tx, zx) + (st.kg_m - st.upright.draft_m))  # xdyn z is down, at G
    th = np.interp(t, tx, thx)
    we = 2 * math.pi / case["Te_s"]
    k = 2 * math.pi / case["length_m"]
    mu = math.radians(case["heading_deg"])
    args = (hpm, case["H_m"], case["length_m"], case["U_m_s"], mu, t)
    lin = regular_relative_series(*args)
    shift = np.angle(first_harmonic(t, z_up, we) / first_harmonic(t, lin[:, 0], we))
    # the series' phase factor is exp(i s q (x0 - x_ref)), q = k cos(mu), s = sign(we) = +1 here
    q = k * math.cos(mu) * (1.0 if k * case["U_m_s"] * math.cos(mu) < math.sqrt(G * k) else -1.0)
    lin = regular_relative_series(*args, crest_x0_m=hpm.x_ref_m + shift / q)
    dz = (z_up - lin[:, 0]) if "heave" in use else np.zeros_like(t)
    dth = (th - lin[:, 1]) if "pitch" in use else np.zeros_like(t)
    rel = lin[:, 2:] + (hpm.projection @ (-dz[None, :]
                                          + (hpm.x_g_m - hpm.x_m)[:, None] * dth[None, :])).T
    res = simulate_hproll(model.gz_table(m3.kg_m, m3.free_surface_correction_m), model,
                          inertia=m3.i44_kg_m2 + m3.a44_kg_m2, mass=m3.mass_kg,
                          capsize_angle=m3.capsize_angle_rad, dt=dt_s, duration=duration_s,
                          rel=np.ascontiguousarray(rel[None]), b1=m3.b1, b2=m3.b2, b3=m3.b3,
                          phi_0=math.radians(start_deg(case)), record=[0])
    ratio = [abs(first_harmonic(t, a, we) / first_harmonic(t, b, we))
             for a, b in ((z_up, lin[:, 0]), (th, lin[:, 1]))]
    return steady_amplitude(res.history_time[0], res.history[0]), ratio[0], ratio[1]


def hp_steady(ship, st, rc, case, duration_s, dt_s=0.1) -> float:
    """Steady roll amplitude of the cube's model in a case (at time step ``dt_s`` [s]). [deg]"""
    t, roll, _, _ = hp_run(ship, st, rc, case, duration_s, dt_s)
    return steady_amplitude(t, roll)


def _store(out, tag, r3):
    out[f"{tag}_max_deg"] = math.degrees(r3["max_roll_rad"])
    out[f"{tag}_steady_deg"] = steady_amplitude(r3["time_s"], r3["roll_rad"])
    out[f"{tag}_heave_range_m"] = float(np.ptp(r3["heave_m"][len(r3["heave_m"]) // 2:]))
    out[f"{tag}_pitch_range_deg"] = math.degrees(float(np.ptp(
        r3["pitch_rad"][len(r3["pitch_rad"]) // 2:])))


# ---------------------------------------------------------------------------------------------
# main


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--cases", default="head8,head8old,fol8,head44,head44old,fol44,head8ikeda,"
                                           "head44ikeda,fol8ikeda,fol44ikeda")
    ap.add_argument("--duration", type=float, default=900.0)
    ap.add_argument("--dt", type=float, default=0.2)
    ap.add_argument("--project-only", action="store_true",
                    help="skip xdyn (use its cached runs where present)")
    ap.add_argument("--only", default="",
                    help="run xdyn only for these comma-separated case names (the others as "
                         "--project-only)")
    ap.add_argument("--long", action="store_true",
                    help="only the slow build-up at Te 12.95 s, 0 kn, H Lpp/60: xdyn with the BEM "
                         "and with the assumed coefficients and hp over 1800 s "
                         "(results/xdyn_long.md, .json)")
    ap.add_argument("--upper-branch", action="store_true",
                    help="only the lower band edge at H 8 m with the demo ship's damping: xdyn and "
                         "hp from 3 and from 15 deg at Te 8.75-9.75 s (results/xdyn_upper_branch.md)")
    ap.add_argument("--peer-table", action="store_true",
                    help="only the peer's H 4.4 m head-sea cases by `polarguide simulate` on the "
                         "peer's own ship file, as reported, and from xdyn's start "
                         "(results/xdyn_peer_table.md)")
    a = ap.parse_args(argv)
    RESULTS.mkdir(parents=True, exist_ok=True)
    ship, st, rc = load()
    stl = RESULTS / "hull.stl"
    info = write_stl(ship, st, stl)
    if a.long:
        return long_runs(ship, st, rc, stl, a.dt)
    if a.upper_branch:
        return upper_branch_runs(ship, st, rc, stl, a.dt)
    if a.peer_table:
        return peer_table(stl, a.dt)
    print(f"mesh: {info['triangles']} triangles, volume {info['mesh_volume_m3']:.1f} m3 "
          f"(hydrostatics {st.volume_m3:.1f})", flush=True)
    # xdyn's figures of the last full run, for cases whose run file is not here (the runs are not
    # kept in the repository: --project-only then recomputes the project's columns only)
    cached = {}
    if (RESULTS / "xdyn_compare.csv").exists():
        with open(RESULTS / "xdyn_compare.csv") as fh:
            cached = {r["case"]: r for r in csv.DictReader(fh)}
    only = {c for c in a.only.split(",") if c}
    rows = []
    for case in cases(ship, a.cases.split(",")):
        m = model_values(ship, st, rc, case)
        row = dict(case)
        row.update(a33_kg=m.a33_kg, a44_kg_m2=m.a44_kg_m2, a55_kg_m2=m.a55_kg_m2, b33=m.b33,
                   b55=m.b55, b1=m.b1, b2=m.b2)
        path = RUNS / f"{case['case']}.csv"
        if not a.project_only and (not only or case["case"] in only):
            path = run_xdyn(case, xdyn_yaml(ship, st, m, case, a.duration), stl, a.duration, a.dt)
        if path.exists():
            t, phi, z, th = read_xdyn(path)
            row["xdyn_max_deg"] = float(np.degrees(np.max(np.abs(phi))))
            row["xdyn_steady_deg"] = steady_amplitude(t, phi)
            half = t >= t[-1] / 2
            row["xdyn_heave_range_m"] = float(np.ptp(z[half]))
            row["xdyn_pitch_range_deg"] = float(np.degrees(np.ptp(th[half])))
        elif case["case"] in cached and cached[case["case"]].get("xdyn_steady_deg"):
            for k in ("xdyn_max_deg", "xdyn_steady_deg", "xdyn_heave_range_m",
                      "xdyn_pitch_range_deg"):
                row[k] = float(cached[case["case"]][k])
        row.update(project_runs(ship, rc, case, a.duration))
        rows.append(row)
        print("  " + ", ".join(f"{k}={v:.3g}" if isinstance(v, float) else f"{k}={v}"
                               for k, v in row.items() if k.endswith("_deg") or k == "case"),
              flush=True)
        write_outputs(_with_cached(rows, cached), info, a)
    return 0


LONG_S = 1800.0
"""Length of the slow build-up runs (the peer's long run). [s]"""


def long_runs(ship, st, rc, stl: Path, dt_s: float) -> int:
    """Te 12.95 s at 0 kn, H Lpp/60, head seas, over :data:`LONG_S` from 3 deg: the peer's own
    run (assumed (pre-BEM) coefficients) is still building up at 900 s, so a 900 s maximum
    compares a transient. Writes ``results/xdyn_long.md`` and ``.json``."""
    rows = []
    for sets, label in (("head44", "BEM coefficients (the hp's)"),
                        ("head44old", "assumed (pre-BEM) coefficients (the peer's)")):
        case = [c for c in cases(ship, [sets]) if c["Te_s"] == 12.95][0]
        case = dict(case, case=case["case"] + f"_long{LONG_S:.0f}")
        m = model_values(ship, st, rc, case)
        t, phi, _, _ = read_xdyn(run_xdyn(case, xdyn_yaml(ship, st, m, case, LONG_S), stl,
                                          LONG_S, dt_s))
        row = {"model": f"xdyn, {label}", **_long_figures(t, phi)}
        rows.append(row)
        if not case["old"]:  # hp has no assumed-coefficient variant: its heave-pitch is BEM
            for dt in (0.1, CUBE_DT_S):
                th, roll, _, _ = hp_run(ship, st, rc, case, LONG_S, dt)
                rows.append({"model": f"hp (cube), dt {dt:g} s", **_long_figures(th, roll)})
    peer = {}
    with open(PEER / "results.csv") as fh:
        for r in csv.DictReader(fh):
            peer[r["name"]] = r
    for name in ("H4.4_head_U0", "H4.4_head_U0_long"):
        if name in peer:
            r = peer[name]
            rows.append({"model": f"peer's xdyn run {name} (H {r['H_m']} m, "
                                  f"{float(r['duration_s']):.0f} s)",
                         "max_deg": float(r["xdyn_max_roll_deg"]),
                         "steady_deg": float(r["xdyn_steady_amp_deg"])})
    (RESULTS / "xdyn_long.json").write_text(json.dumps(rows, indent=1))
    lines = [f"# Slow build-up: head seas, Te 12.95 s (0 kn), H {round(ship.lpp_m / 60, 3):g} m, "
             f"{LONG_S:.0f} s from {INITIAL_ROLL_DEG:g} deg", "",
             "Roll [deg]: max over the first 900 s, max over the run, steady (mean |roll| peak "
             "over the last quarter). Generated by `python validation/xdyn_compare.py --long`.", "",
             "| model | max, first 900 s | max | steady |", "|---|---|---|---|"]
    for r in rows:
        first = f"{r['max_900_deg']:.2f}" if "max_900_deg" in r else "-"
        lines.append(f"| {r['model']} | {first} | {r['max_deg']:.2f} | {r['steady_deg']:.2f} |")
    (RESULTS / "xdyn_long.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))
    return 0


#: Initial roll of the large-amplitude starts near the lower band edge. [deg]
UPPER_START_DEG = 15.0
#: Te of the lower-edge scan (head seas, H 8 m, the demo ship's damping). [s]
UPPER_TE_S = (9.75, 9.5, 9.25, 9.0, 8.75)


def upper_branch_runs(ship, st, rc, stl: Path, dt_s: float) -> int:
    """Near the lower band edge (head seas, H 8 m, 13-19 kn) a small and a large steady roll
    coexist, so the 3-deg starts of the band scan find only the edge of the small one. Both codes
    are run from 3 and from :data:`UPPER_START_DEG` at :data:`UPPER_TE_S` with the demo ship's
    own damping ("head8ikeda"): the large state is the one a disturbance at sea can reach.
    Writes ``results/xdyn_upper_branch.md`` and ``.json``."""
    base = [c for c in cases(ship, ["head8ikeda"]) if c["Te_s"] == 9.0][0]
    rows = []
    for te in UPPER_TE_S:
        case0 = dict(base, Te_s=te, U_m_s=speed_for_te(te, base["length_m"], 180.0))
        row = {"Te_s": te, "U_kn": case0["U_m_s"] / 0.514444}
        for start in (INITIAL_ROLL_DEG, UPPER_START_DEG):
            case = dict(case0, initial_roll_deg=start, case=f"head_H8_Te{te:g}_ikeda" + (
                "" if start == INITIAL_ROLL_DEG else f"_phi{start:g}"))
            m = model_values(ship, st, rc, case)
            t, phi, _, _ = read_xdyn(run_xdyn(case, xdyn_yaml(ship, st, m, case, 900.0), stl,
                                              900.0, dt_s))
            tag = f"from{start:g}"
            row[f"xdyn_{tag}_deg"] = steady_amplitude(t, phi)
            row[f"hp_{tag}_deg"] = hp_steady(ship, st, rc, case, 900.0, 0.1)
            row[f"hp05_{tag}_deg"] = hp_steady(ship, st, rc, case, 900.0, CUBE_DT_S)
            run = RUNS / f"{case['case']}.csv"
            row[f"hpx_{tag}_deg"], row[f"heave_ratio_{tag}"], row[f"pitch_ratio_{tag}"] = \
                hp_on_xdyn_motions(ship, st, rc, case, run, 900.0)
            row[f"hpxp_{tag}_deg"] = hp_on_xdyn_motions(ship, st, rc, case, run, 900.0,
                                                        use=("pitch",))[0]
        rows.append(row)
        print("  " + ", ".join(f"{k}={v:.3g}" for k, v in row.items()), flush=True)
    (RESULTS / "xdyn_upper_branch.json").write_text(json.dumps(rows, indent=1))
    lines = ["# Lower band edge, head seas, H 8 m, the demo ship's own roll damping: two starts",
             "", f"Steady roll [deg] (mean |roll| peak over the last quarter of 900 s) from 3 deg "
             f"and from {UPPER_START_DEG:g} deg. Generated by `python validation/xdyn_compare.py "
             "--upper-branch`.", "",
             "'hp on xdyn's motions': hp's roll tables driven by xdyn's own heave and pitch of "
             "the same run (`hp_on_xdyn_motions`, dt 0.1 s; 'pitch only': xdyn's pitch, hp's "
             "heave). Heave and pitch ratios: xdyn / hp linear, first harmonic at the encounter "
             "frequency over the second half of the run.", "",
             f"| Te [s] | U [kn] | start [deg] | xdyn | hp (dt 0.1 / 0.5 s) | hp on xdyn's motions "
             f"| hp on xdyn's pitch only | heave xdyn/hp | pitch xdyn/hp |",
             "|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        for start in (3.0, UPPER_START_DEG):
            u = f"from{start:g}"
            lines.append(f"| {r['Te_s']:g} | {r['U_kn']:.1f} | {start:g} | {r[f'xdyn_{u}_deg']:.2f}"
                         f" | {r[f'hp_{u}_deg']:.2f} / {r[f'hp05_{u}_deg']:.2f} | "
                         f"{r[f'hpx_{u}_deg']:.2f} | {r[f'hpxp_{u}_deg']:.2f} | "
                         f"{r[f'heave_ratio_{u}']:.3f} | {r[f'pitch_ratio_{u}']:.3f} |")
    (RESULTS / "xdyn_upper_branch.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))
    return 0


#: The CLI's default start of a regular-wave run (polarguide.roll.simulate.INITIAL_ROLL_REGULAR_DEG)
#: and duration of simulate_regular_hp, as in the reported hp column. [deg], [s]
CLI_START_DEG = 5.0
CLI_DURATION_S = 1800.0
#: Crest positions of the start-phase scan (fractions of Lpp from x_ref).
N_CREST_PHASES = 8


def peer_route_runs(speed_kn, start_deg=CLI_START_DEG, duration_s=CLI_DURATION_S,
                    crest_offsets_m=(0.0,), height_m=4.4, length_m=None, period_s=12.95):
    """``polarguide simulate PEER/demo_fair.toml --loading fair --model hp`` in the peer's
    H 4.4 m head wave (:func:`polarguide.roll.simulate.simulate_regular_hp`, what the command runs):
    the peer's ship file read in place, so without a BEM cache beside it hp takes the first
    round's assumed heave/pitch coefficients and 20 % added roll inertia, and the file's b1, b2:
    the peer's own inputs. One run per crest offset at t = 0 [m]; returns the result dicts."""
    from polarguide.ship.model import load_ship
    from polarguide.roll.simulate import simulate_regular_hp

    ship = load_ship(SHIP_FILE)
    return [simulate_regular_hp(ship, LOADING, None, height_m, speed_kn, 180.0,
                                wave_length_m=length_m,
                                wave_period_s=None if length_m else period_s,
                                duration_s=duration_s, initial_roll_deg=start_deg,
                                crest_offset_m=x0) for x0 in crest_offsets_m]


def _steady(r) -> float:
    """Steady amplitude of a simulate_regular_* result. [deg]"""
    return steady_amplitude(r["time_s"], np.radians(r["roll_deg"]))


def peer_table(stl: Path, dt_s: float) -> int:
    """The peer's H 4.4 m head-sea cases (``../shared/peers/xdyn-demo/results.csv``) against hp
    by the route of the reported figures (:func:`peer_route_runs`: 5 deg start, 1800 s), and
    from xdyn's 3 deg over 900 s, over :data:`N_CREST_PHASES` crest positions at t = 0, and (at
    0 kn) with the wave phased as in this set-up's own xdyn run with the same inputs (its heave
    phase). Writes ``results/xdyn_peer_table.md`` and ``.json``."""
    peer = {}
    with open(PEER / "results.csv") as fh:
        for r in csv.DictReader(fh):
            peer[r["name"]] = r
    lpp = 262.0
    crest = [j * lpp / N_CREST_PHASES for j in range(N_CREST_PHASES)]
    rows = []
    for name in ("H4.4_head_U0", "H4.4_head_Te12.5", "H4.4_head_Te12", "H4.4_head_Te11",
                 "H4.4_head_Te10"):
        r = peer[name]
        kn = float(r["U_m_s"]) / 0.514444
        rep, = peer_route_runs(kn)
        row = {"case": name, "Te_s": float(r["Te_s"]), "U_kn": kn,
               "xdyn_max_deg": float(r["xdyn_max_roll_deg"]),
               "xdyn_steady_deg": float(r["xdyn_steady_amp_deg"]),
               "reported_route_max_deg": rep["max_roll_deg"],
               "reported_route_steady_deg": _steady(rep)}
        runs = peer_route_runs(kn, INITIAL_ROLL_DEG, 900.0, crest)
        m9 = [rr["max_roll_deg"] for rr in runs]
        row.update(from3_max_deg=m9[0], from3_steady_deg=_steady(runs[0]),
                   from3_max_min_deg=min(m9), from3_max_max_deg=max(m9))
        rows.append(row)
    long_name = "H4.4_head_U0_long"
    xrun = RUNS / "head_H4.367_Te12.95_old_long1800.csv"
    aligned = None
    if xrun.exists():  # this set-up's xdyn with the peer's inputs (--long): its wave phase
        tx, _, zx, _ = read_xdyn(xrun)
        ship, st, _ = load()
        # the wave of that run (H Lpp/60, length Lpp), so that only the start phase is matched
        same = dict(height_m=round(lpp / 60, 3), length_m=lpp)
        ref, = peer_route_runs(0.0, INITIAL_ROLL_DEG, LONG_S, **same)
        ts = ref["time_s"]
        z_up = -(np.interp(ts, tx, zx) + (st.kg_m - st.upright.draft_m))
        we = 2 * math.pi / ref["encounter_period_s"]
        shift = np.angle(first_harmonic(ts, z_up, we) / first_harmonic(ts, ref["heave_m"], we))
        # head seas (s = +1, cos(mu) = -1): a crest offset d turns the series' phase by
        # s k cos(mu) d = -k d
        x0 = -shift / (2 * math.pi / lpp)
        run, = peer_route_runs(0.0, INITIAL_ROLL_DEG, LONG_S, (x0,), **same)
        tl, rl, *_ = read_xdyn(xrun)
        xdyn_long = _long_figures(tl, rl)
        aligned = {"crest_offset_m": x0,
                   **_long_figures(run["time_s"], np.radians(run["roll_deg"]))}
        peer_long = peer[long_name]
    (RESULTS / "xdyn_peer_table.json").write_text(json.dumps({"rows": rows, "aligned_0kn": aligned},
                                                             indent=1))
    lines = ["# The peer's H 4.4 m head-sea runs against hp by the reported route", "",
             "Peer: `../shared/peers/xdyn-demo/results.csv` (xdyn, 900 s from 3 deg, assumed (pre-BEM) "
             "heave/pitch coefficients and 20 % added roll inertia, roll damping b1, b2 of "
             "the ship file). hp: `polarguide simulate ../shared/peers/xdyn-demo/demo_fair.toml "
             "--loading fair --heading-deg 180 --wave-height 4.4 --wave-period 12.95 --model hp "
             "--speed-kn U` (no BEM cache beside that file: the same assumed coefficients; "
             f"defaults: {CLI_START_DEG:g} deg start, {CLI_DURATION_S:g} s), and the same hp from "
             f"{INITIAL_ROLL_DEG:g} deg over 900 s, with the wave crest at t = 0 at "
             f"{N_CREST_PHASES} positions along the hull. Generated by `python "
             "validation/xdyn_compare.py --peer-table`.", "",
             "| case | Te [s] | U [kn] | xdyn max / steady | hp as reported (5 deg, 1800 s): max / "
             "steady | hp from 3 deg, 900 s: max / steady | hp from 3 deg, 900 s max over the "
             "crest positions |", "|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['case']} | {r['Te_s']:g} | {r['U_kn']:.2f} | {r['xdyn_max_deg']:.1f} / "
                     f"{r['xdyn_steady_deg']:.1f} | {r['reported_route_max_deg']:.1f} / "
                     f"{r['reported_route_steady_deg']:.1f} | {r['from3_max_deg']:.1f} / "
                     f"{r['from3_steady_deg']:.1f} | {r['from3_max_min_deg']:.1f}-"
                     f"{r['from3_max_max_deg']:.1f} |")
    if aligned:
        aligned["xdyn"] = xdyn_long
        lines += ["", f"0 kn, H {same['height_m']:g} m, length Lpp, {LONG_S:g} s from "
                  f"{INITIAL_ROLL_DEG:g} deg, the peer's inputs on both sides, hp's wave phased as "
                  "this set-up's own xdyn run of that case (`--long`, its heave phase; crest "
                  f"{aligned['crest_offset_m']:+.1f} m from x_ref): max in the first 900 s, max "
                  "over the run, steady: "
                  f"hp {aligned['max_900_deg']:.2f}, {aligned['max_deg']:.2f}, "
                  f"{aligned['steady_deg']:.2f} deg; xdyn {xdyn_long['max_900_deg']:.2f}, "
                  f"{xdyn_long['max_deg']:.2f}, {xdyn_long['steady_deg']:.2f} deg. The peer's own "
                  f"xdyn run (H 4.4 m, finer mesh): {float(peer['H4.4_head_U0']['xdyn_max_roll_deg']):.1f}"
                  f" in 900 s, {float(peer_long['xdyn_max_roll_deg']):.1f} and steady "
                  f"{float(peer_long['xdyn_steady_amp_deg']):.1f} after 1800 s."]
    (RESULTS / "xdyn_peer_table.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))
    return 0


def _long_figures(t, roll_rad) -> dict:
    a = np.degrees(np.abs(roll_rad))
    return {"max_900_deg": float(a[t <= 900.0].max()), "max_deg": float(a.max()),
            "steady_deg": steady_amplitude(t, roll_rad)}


def _with_cached(rows, cached):
    """``rows`` followed by the cached rows of the cases not run now (so that a run of some cases
    keeps the others in the outputs), their numbers as floats."""
    def value(v):
        if v in ("True", "False"):
            return v == "True"
        try:
            return float(v)
        except ValueError:
            return v

    done = {r["case"] for r in rows}
    return rows + [{k: value(v) for k, v in r.items() if v != ""} for c, r in cached.items()
                   if c not in done]


def write_outputs(rows, info, a):
    keys = list(dict.fromkeys(k for r in rows for k in r))
    with open(RESULTS / "xdyn_compare.csv", "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=keys)
        w.writeheader()
        for r in rows:
            w.writerow(r)
    groups = {}
    for r in rows:
        groups.setdefault((r["kind"], r["H_m"]), []).append(r)
    lines = ["# polarguide against xdyn: regular waves of length Lpp on the demo ship (GM 1.50 m)",
             "", f"Runs of {a.duration:g} s, xdyn dt {a.dt:g} s (project 0.1 s), initial roll "
             f"{INITIAL_ROLL_DEG:g} deg on both sides; steady = mean |roll| peak over the last "
             "quarter. 1.5-DOF; 3-DOF = with the BEM coefficients; 3-DOF old = with the assumed "
             "(pre-BEM) values; 3-DOF+Smith = the 3-DOF with the Smith correction of its "
             "heave force and pitch moment (run_3dof(smith=True)). Every 3-DOF column has the "
             "forward-speed term of the heave damping, -b33 (z' - U th) instead of -b33 z' (the "
             "damping on the vertical velocity relative to the water in the ship's axes, as xdyn "
             "applies its damping matrix to the body-frame velocities with surge held at U; the "
             "model's default), except '3-DOF+Smith, no speed term' (speed_coupling=False: the "
             "3-DOF+Smith as it was before the term). xdyn used the 3-DOF's masses, "
             "added masses and damping of each case (the old ones in the 'assumed (pre-BEM)' tables). "
             "Heave and pitch: ranges over the second half of the run. 'hp (cube)' = the cube's "
             "model (polarguide.roll.hproll): roll on tables over the hull's position relative "
             "to the surface, driven by linear heave and pitch (BEM added mass and damping at the "
             "encounter frequency, Smith-corrected Froude-Krylov force, forward-speed terms "
             "-(B33 + i we A33) U), with the 3-DOF's roll inertia and damping of the case, at dt 0.1 s "
             f"and at the cube's dt {CUBE_DT_S:g} s. In the tables 'the demo ship's own roll "
             "damping and inertia', both codes get instead the shipped demo ship's roll damping "
             "(simplified Ikeda with the BEM wave part, at the case's speed: b1, b2) and roll "
             "inertia (with the BEM added inertia) of 'full load' at GM 1.5 m, what the cube and "
             "`polarguide simulate demo` use; 'polarguide simulate demo --model hp' is "
             "simulate_regular_hp on the shipped demo ship itself (its own heave-pitch "
             "coefficients), from 3 deg.", ""]
    cols = [("Te_s", "Te [s]"), ("U_m_s", "U [m/s]"), ("xdyn_max_deg", "xdyn max"),
            ("xdyn_steady_deg", "xdyn steady"), ("hp_steady_deg", "hp (cube) steady"),
            ("hp05_steady_deg", f"hp (cube) at the cube's dt {CUBE_DT_S:g} s, steady"),
            ("hpdemo_max_deg", "polarguide simulate demo --model hp, max"),
            ("hpdemo_steady_deg", "polarguide simulate demo --model hp, steady"),
            ("pg15_steady_deg", "1.5-DOF steady"),
            ("pg3_steady_deg", "3-DOF steady"), ("pg3old_steady_deg", "3-DOF old steady"),
            ("pg3smith_steady_deg", "3-DOF+Smith steady"),
            ("pg3smith0_steady_deg", "3-DOF+Smith, no speed term, steady"),
            ("xdyn_heave_range_m", "xdyn heave [m]"), ("hp_heave_range_m", "hp heave [m]"),
            ("pg3_heave_range_m", "3-DOF heave [m]"),
            ("xdyn_pitch_range_deg", "xdyn pitch [deg]"), ("hp_pitch_range_deg", "hp pitch [deg]"),
            ("pg3_pitch_range_deg", "3-DOF pitch [deg]"),
            ("pg3smith_heave_range_m", "3-DOF+Smith heave [m]"),
            ("pg3smith_pitch_range_deg", "3-DOF+Smith pitch [deg]"),
            ("pg3smith0_heave_range_m", "3-DOF+Smith, no speed term, heave [m]"),
            ("pg3smith0_pitch_range_deg", "3-DOF+Smith, no speed term, pitch [deg]")]
    order = ["head", "head_ikeda", "head_old", "fol", "fol_ikeda", "fol_old"]
    for (kind, h), rs in sorted(groups.items(), key=lambda g: (order.index(g[0][0]), -g[0][1])):
        title = {"head": "head seas", "fol": "following seas",
                 "head_old": "head seas, assumed (pre-BEM) coefficients (the peer's set-up)",
                 "fol_old": "following seas, assumed (pre-BEM) coefficients",
                 "head_ikeda": "head seas, the demo ship's own roll damping and inertia "
                               "(simplified Ikeda + BEM, full load, GM 1.5 m) on both sides",
                 "fol_ikeda": "following seas, the demo ship's own roll damping and inertia"}[kind]
        def blank(r, k):
            return r.get(k) is None or (isinstance(r.get(k), float) and math.isnan(r[k]))

        # only the columns this group has (the "ikeda" sets run hp alone on the project's side)
        gcols = [c for c in cols if not all(blank(r, c[0]) for r in rs)]
        lines += [f"## {title}, H {h:g} m", "",
                  "| " + " | ".join(c[1] for c in gcols) + " |",
                  "|" + "---|" * len(gcols)]
        for r in sorted(rs, key=lambda r: -r["Te_s"]):
            lines.append("| " + " | ".join("-" if blank(r, k) else f"{r[k]:.2f}"
                                           for k, _ in gcols) + " |")
        te = [r["Te_s"] for r in rs]
        edges = {k: band_edges(te, [r.get(k, float("nan")) for r in rs])
                 for k in ("xdyn_steady_deg", "hp_steady_deg", "hp05_steady_deg",
                           "hpdemo_steady_deg",
                           "pg15_steady_deg", "pg3_steady_deg",
                           "pg3old_steady_deg", "pg3smith_steady_deg", "pg3smith0_steady_deg")
                 if all(k in r for r in rs)}
        lines += ["", "Band edges (steady amplitude = 10 deg), Te [s]: " + "; ".join(
            f"{k.split('_')[0]} {v if v else 'none'}" for k, v in edges.items()), ""]
    (RESULTS / "xdyn_compare.md").write_text("\n".join(lines) + "\n")
    meta = {"mesh": info, "duration_s": a.duration, "dt_s": a.dt,
            "ship_file": str(SHIP_FILE.relative_to(REPO.parent)),
            "initial_roll_deg": INITIAL_ROLL_DEG}
    (RESULTS / "xdyn_compare.json").write_text(json.dumps(meta, indent=1) + "\n")
    plot(rows)


def plot(rows):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    groups = {}
    for r in rows:
        groups.setdefault((r["kind"], r["H_m"]), []).append(r)
    ncol = min(4, len(groups))
    nrow = -(-len(groups) // ncol)
    fig, axes = plt.subplots(nrow, ncol, figsize=(4.2 * ncol, 3.6 * nrow), squeeze=False)
    order = ["head", "head_ikeda", "head_old", "fol", "fol_ikeda", "fol_old"]
    items = sorted(groups.items(), key=lambda g: (order.index(g[0][0]), -g[0][1]))
    for ax in axes.flat[len(items):]:
        ax.set_visible(False)
    for ax, ((kind, h), rs) in zip(axes.flat, items):
        rs = sorted(rs, key=lambda r: r["Te_s"])
        te = [r["Te_s"] for r in rs]
        for key, lab, sty in (("xdyn_steady_deg", "xdyn", "k-o"),
                              ("hp_steady_deg", "hp (cube)", "C5-D"),
                              ("hp05_steady_deg", "hp (cube, dt 0.5 s)", "C6:d"),
                              ("hpdemo_steady_deg", "simulate demo --model hp", "C7-.*"),
                              ("pg15_steady_deg", "1.5-DOF", "C0--s"),
                              ("pg3_steady_deg", "3-DOF (BEM)", "C1-^"),
                              ("pg3old_steady_deg", "3-DOF (old)", "C2:v"),
                              ("pg3smith_steady_deg", "3-DOF+Smith", "C3-.x"),
                              ("pg3smith0_steady_deg", "3-DOF+Smith, no U th", "C4:+")):
            if all(key in r for r in rs):
                ax.plot(te, [r[key] for r in rs], sty, label=lab, ms=4)
        ax.axhline(BAND_DEG, color="0.6", lw=0.8)
        label = (kind.replace("fol", "following").replace("_old", " (old coeff.)")
                 .replace("_ikeda", " (demo damping)"))
        ax.set_title(f"{label}, H {h:g} m", fontsize=9)
        ax.set_xlabel("Te [s]")
        ax.set_ylabel("steady roll amplitude [deg]")
        ax.grid(alpha=0.3)
    axes[0][0].legend(fontsize=7)
    first_ikeda = next((i for i, ((kind, _), _) in enumerate(items) if kind.endswith("ikeda")), None)
    if first_ikeda:  # its own legend: the "simulate demo" line appears in those panels only
        axes.flat[first_ikeda].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(RESULTS / "xdyn_compare.png", dpi=120)
    plt.close(fig)


if __name__ == "__main__":
    sys.exit(main())
