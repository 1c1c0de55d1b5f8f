"""xdyn and hp on the out-of-sample small ship with flare from the waterline (flare100).

    python validation/ships/make_flare100.py     # the ship files (once)
    python validation/flare100_compare.py        # xdyn runs (cached) + hp at heel steps 2, 1, 0.5 deg

The ship is ``validation/ships/flare100`` (Lpp 100 m, B 16 m at the waterline, T 6 m, GM 0.74
m, flare from the waterline; its BEM coefficients are computed beside it on first use). The
xdyn set-up is that of ``xdyn_compare.py`` (mesh from the ship's stations, nonlinear
hydrostatics and Froude-Krylov, constant added masses and damping at the case's encounter
frequency, surge held at the ship speed, sway and yaw rate held, RK4 at dt 0.2 s, 900 s, 3 deg
start). Both codes get the ship's own roll damping (simplified Ikeda with the BEM wave part, at
the case's speed) and the BEM added roll inertia, as ``polarguide simulate`` uses them. The
waves are regular head waves of length Lpp (Tw 8.0 s); the scan's speeds set the encounter
period. Writes ``results/flare100/compare.md``, ``.csv`` and ``.json``.
"""

from __future__ import annotations

import argparse
import csv
import functools
import json
import math
import sys
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

import xdyn_compare as X  # noqa: E402
from heel_convergence import decay_period, non_uniform  # noqa: E402

SHIP = HERE / "ships" / "flare100" / "flare100.toml"
LOADING = "design"
OUT = X.RESULTS / "flare100"
HEIGHTS = (4.0, 6.0)
TE_SCAN = (7.5, 7.0, 6.75, 6.5, 6.25, 6.0, 5.75, 5.5, 5.0)
DURATION_S = 900.0


@functools.lru_cache(maxsize=1)
def load():
    from polarguide.hydro import bem
    from polarguide.ship.hydrostatics import resolve_loading
    from polarguide.ship.model import load_ship

    ship = load_ship(SHIP)
    rc = bem.ensure_coefficients(ship, LOADING)
    return ship, resolve_loading(ship, LOADING), rc


def cases(ship, heights=HEIGHTS, te_scan=TE_SCAN):
    lpp = ship.lpp_m
    out = []
    for h in heights:
        for te in te_scan:
            u = X.speed_for_te(te, lpp, 180.0)
            if u < -1e-9:
                continue
            out.append({"case": f"flare100_head_H{h:g}_Te{te:g}", "kind": "head", "H_m": h,
                        "heading_deg": 180.0, "U_m_s": max(u, 0.0), "Te_s": te,
                        "length_m": lpp, "old": False, "ikeda": True})
    return out


def model_values(ship, st, rc, case):
    """The 3-DOF model of the case with the ship's own roll damping and BEM added inertia at
    the case's speed (:func:`polarguide.roll.simulate.roll_parameters`): both codes' inputs."""
    from polarguide.roll.simulate import loading_model, roll_parameters
    from polarguide.roll.threedof import build_model

    we = 2 * math.pi / case["Te_s"]
    kw = dict(speed_m_s=case["U_m_s"], radiation=rc, radiation_omega_rad_s=we)
    m = build_model(ship, LOADING, **kw)
    p = roll_parameters(ship, loading_model(ship, LOADING), st.gm_m, case["U_m_s"])
    if p.b3 != 0.0:
        raise SystemExit("cubic roll damping: xdyn has no cubic term")
    return build_model(ship, LOADING, a44_kg_m2=p.inertia_kg_m2 - m.i44_kg_m2, b1=p.b1,
                       b2=p.b2, b3=0.0, **kw)


def use_this_ship():
    """Point xdyn_compare's module-level settings at this ship."""
    X.LOADING = LOADING
    X.RUNS = OUT / "xdyn_runs"
    X.model_values = model_values


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--project-only", action="store_true", help="xdyn figures from the csv")
    ap.add_argument("--steps", default="2,1,0.5,0.5nu6",
                    help="heel axes of the hp tables: a uniform step [deg], or FINEnuDENSE: "
                         "FINE deg nodes to DENSE deg, 2 deg beyond")
    ap.add_argument("--heel-max", type=float, default=60.0)
    ap.add_argument("--on-xdyn-motions", action="store_true",
                    help="hp's roll driven by xdyn's own heave and pitch (cached runs): "
                         "results/flare100/on_xdyn_motions.md")
    a = ap.parse_args(argv)
    from polarguide.roll import hproll

    use_this_ship()
    ship, st, rc = load()
    if a.on_xdyn_motions:
        return on_xdyn_motions(ship, st, rc)
    OUT.mkdir(parents=True, exist_ok=True)
    cs = cases(ship)
    stl = OUT / "hull.stl"
    mesh = X.write_stl(ship, st, stl) if not stl.exists() or not a.project_only else {}
    old = {}
    if (OUT / "compare.csv").exists():
        with open(OUT / "compare.csv") as fh:
            old = {r["case"]: r for r in csv.DictReader(fh)}
    rows = []
    for c in cs:
        row = {k: c[k] for k in ("case", "H_m", "U_m_s", "Te_s")}
        if a.project_only and c["case"] in old:
            for k in ("xdyn_max_deg", "xdyn_steady_deg"):
                row[k] = float(old[c["case"]][k])
        else:
            m = model_values(ship, st, rc, c)
            path = X.run_xdyn(c, X.xdyn_yaml(ship, st, m, c, DURATION_S), stl, DURATION_S, 0.2)
            t, phi, _, _ = X.read_xdyn(path)
            row["xdyn_max_deg"] = float(np.degrees(np.nanmax(np.abs(phi))))
            row["xdyn_steady_deg"] = X.steady_amplitude(t, phi)
        rows.append(row)
    steps = a.steps.split(",")
    decay = {}
    m_calm = model_values(ship, st, rc, dict(cs[0], U_m_s=0.0, Te_s=8.0))
    built = {}
    for label in steps:
        t0 = time.perf_counter()
        if "nu" in label:  # e.g. "0.5nu6": 0.5 deg nodes to 6 deg, 2 deg beyond
            fine_step, dense = (float(v) for v in label.split("nu"))
            if fine_step not in built:
                built[fine_step] = hproll._build_model(ship, LOADING, rc, fine_step,
                                                       a.heel_max, cache=False)
            model = non_uniform(built[fine_step], dense, 2.0)
        else:
            step = float(label)
            hmax = 90.0 if step == 2.0 else a.heel_max
            model = hproll._build_model(ship, LOADING, rc, step, hmax, cache=step == 2.0)
            built[step] = model
        decay[label] = decay_period(model, m_calm)
        print(f"heel axis {label}: tables {time.perf_counter() - t0:.0f} s, decay period "
              f"{decay[label]:.3f} s", flush=True)
        for row, c in zip(rows, cs):
            for tag, dt in (("", 0.1), ("05", X.CUBE_DT_S)):
                t, roll, _, _ = X.hp_run(ship, st, rc, c, DURATION_S, dt, model=model)
                row[f"hp{label}{tag}_steady_deg"] = X.steady_amplitude(t, roll)
        built = {k: v for k, v in built.items() if k == 0.5}
    write(rows, steps, decay, mesh)
    return 0


def on_xdyn_motions(ship, st, rc) -> int:
    """hp (2 deg tables) on xdyn's heave and pitch of each cached run
    (:func:`xdyn_compare.hp_on_xdyn_motions`), with xdyn's pitch only, and the first-harmonic
    ratios of xdyn's motions to hp's linear ones."""
    rows = []
    with open(OUT / "compare.csv") as fh:
        base = {r["case"]: r for r in csv.DictReader(fh)}
    for c in cases(ship):
        path = X.RUNS / f"{c['case']}.csv"
        both, rz, rth = X.hp_on_xdyn_motions(ship, st, rc, c, path, DURATION_S)
        pitch, _, _ = X.hp_on_xdyn_motions(ship, st, rc, c, path, DURATION_S, use=("pitch",))
        b = base[c["case"]]
        rows.append((c, float(b["xdyn_steady_deg"]), float(b["hp2_steady_deg"]), both, pitch,
                     rz, rth))
        print(c["case"], f"{both:.2f} {pitch:.2f} heave {rz:.3f} pitch {rth:.3f}", flush=True)
    lines = ["# flare100: hp's roll on xdyn's own heave and pitch", "",
             "Made by `python validation/flare100_compare.py --on-xdyn-motions`. hp's tables "
             "(2 deg heel step) driven by the heave and pitch of xdyn's run of the same case "
             "(`xdyn_compare.hp_on_xdyn_motions`: hp's wave phased onto xdyn's heave, the "
             "motion difference put into the station levels); steady roll [deg] as in "
             "`compare.md`; ratios: xdyn's first harmonic over hp's linear one.", "",
             "| case | Te [s] | xdyn | hp | hp on xdyn's heave and pitch | hp on xdyn's pitch | "
             "heave xdyn/hp | pitch xdyn/hp |", "|---|---|---|---|---|---|---|---|"]
    for c, x, h, both, pitch, rz, rth in rows:
        lines.append(f"| {c['case']} | {c['Te_s']:g} | {x:.2f} | {h:.2f} | {both:.2f} | "
                     f"{pitch:.2f} | {rz:.2f} | {rth:.2f} |")
    sel = lambda hh, i: [r for r in rows if r[0]["H_m"] == hh]  # noqa: E731
    lines += ["", "Band edges [s] (steady roll above 10 deg):", ""]
    for hh in HEIGHTS:
        rr = sel(hh, 0)
        te = [r[0]["Te_s"] for r in rr]
        lines.append(f"- H {hh:g} m: xdyn {X.band_edges(te, [r[1] for r in rr])}, hp "
                     f"{X.band_edges(te, [r[2] for r in rr])}, hp on xdyn's heave and pitch "
                     f"{X.band_edges(te, [r[3] for r in rr])}, on xdyn's pitch "
                     f"{X.band_edges(te, [r[4] for r in rr])}")
    (OUT / "on_xdyn_motions.md").write_text("\n".join(lines) + "\n")
    return 0


def write(rows, steps, decay, mesh):
    keys = list(rows[0])
    with open(OUT / "compare.csv", "w", newline="") as fh:
        w = csv.DictWriter(fh, keys)
        w.writeheader()
        w.writerows(rows)
    info = {"ship": str(SHIP.relative_to(X.REPO)), "loading": LOADING, "duration_s": DURATION_S,
            "xdyn": X.xdyn_version(), "mesh": mesh, "decay_period_s": decay}
    (OUT / "compare.json").write_text(json.dumps(info, indent=1))
    lines = ["# flare100: xdyn and hp in regular head waves of length Lpp", "",
             "Made by `python validation/flare100_compare.py` (see its docstring). Steady: mean "
             "|roll| peak over the last quarter of 900 s from 3 deg; band: steady above 10 deg. "
             "hp columns: heel axis of the tables (a uniform step [deg]; FINEnuDENSE: FINE deg "
             "nodes to DENSE deg, 2 deg beyond), dt 0.1 s (the cube's 0.5 s).", "",
             "## Band edges [s]", "", "| | " + " | ".join(f"H {h:g} m" for h in HEIGHTS)
             + " |", "|---|" + "---|" * len(HEIGHTS)]
    sel = lambda h: [r for r in rows if r["H_m"] == h]  # noqa: E731
    edges = lambda h, k: X.band_edges([r["Te_s"] for r in sel(h)],  # noqa: E731
                                      [r[k] for r in sel(h)])
    lines.append("| xdyn | " + " | ".join(str(edges(h, "xdyn_steady_deg")) for h in HEIGHTS)
                 + " |")
    for s in steps:
        lines.append(f"| hp {s} (decay period {decay[s]:.2f} s) | " + " | ".join(
            f"{edges(h, f'hp{s}_steady_deg')} ({edges(h, f'hp{s}05_steady_deg')})"
            for h in HEIGHTS) + " |")
    lines += ["", "## Steady roll [deg]", "",
              "| case | U [m/s] | Te [s] | xdyn | " + " | ".join(f"hp {s}" for s in steps)
              + " |", "|---|---|---|---|" + "---|" * len(steps)]
    for r in rows:
        lines.append(f"| {r['case']} | {r['U_m_s']:.2f} | {r['Te_s']:g} | "
                     f"{r['xdyn_steady_deg']:.2f} | " + " | ".join(
                         f"{r[f'hp{s}_steady_deg']:.2f} ({r[f'hp{s}05_steady_deg']:.2f})"
                         for s in steps) + " |")
    (OUT / "compare.md").write_text("\n".join(lines) + "\n")


if __name__ == "__main__":
    sys.exit(main())
