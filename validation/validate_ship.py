"""Validate the hp model (the cube's) against the 6-DOF peer code xdyn on an owner's ship.

    python validation/validate_ship.py SHIP --loading NAME [--gm M] [--quick]

SHIP is a ship TOML file (or a shipped ship name). The command

1. computes the loading's BEM coefficients beside the ship file if they are missing (capytaine,
   minutes) and meshes the hull for xdyn from its stations (``xdyn_compare.write_stl``);
2. runs the standard case set in xdyn (its own venv, ``validation/.venv-xdyn``; runs cached by
   the hash of their input) and in hp, with the same masses, added masses and damping on both
   sides: the ship's own roll damping (simplified Ikeda with the BEM wave part at the case's
   speed) and BEM added roll inertia, as ``polarguide simulate`` uses them;
3. writes ``validation/results/<ship>/report.md`` (tables, a verdict per goal), ``band.png``
   (steady roll against the encounter period per heading), ``cases.csv`` and ``report.json``.

Standard case set (regular Airy waves, 900 s from 3 deg; T_phi: hp's calm-decay roll period):

* head (180 deg) and following (0 deg) seas: wave length Lpp, height ``--wave-height``
  (default Lpp/30), speeds that put the encounter period on a scan around T_phi / 2 (within
  0 .. the service speed);
* beam (90 deg) and oblique (60 and 120 deg) seas at 0 kn: wave periods on the same scan
  (the encounter period is the wave period), same height. xdyn holds the heading with its
  simple heading controller, its gains set for the ship's yaw inertia (the controller takes
  the heave mass m + A33 as the yaw inertia: its period is scaled by sqrt((m + A33) / Izz)
  and its damping ratio by sqrt(Izz / (m + A33))); blocking the yaw rate alone lets the
  heading drift, since the heading rate also takes q sin(phi) / cos(theta);
* one irregular long-crested JONSWAP head sea (Hs = the wave height, Tp of the scan's middle,
  the speed of that case), 1800 s, the very same realisation on both sides
  (``xdyn_irregular``'s machinery).

Goals (per heading, regular waves): band edges (steady roll crossing 10 deg) within 0.3 s of
xdyn's in Te; steady amplitudes within 25 % of xdyn's where xdyn's is in the band; no spurious
roll: where xdyn's steady roll stays below 10 deg, hp's does too. The free-surface correction
of the loading (if any) is given to xdyn as a rise of its solid KG (xdyn has no free-surface
moment) and to hp the same way for the comparison; hp's own treatment (a constant weight moment
``m g FSC sin(phi)``, what the cube runs) is reported beside it.
"""

from __future__ import annotations

import argparse
import csv
import dataclasses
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
import xdyn_irregular as XI  # noqa: E402

DURATION_S = 900.0
IRREGULAR_DURATION_S = 1800.0
#: Encounter periods of the scan, as fractions of hp's calm-decay roll period. [-]
SCAN = (0.40, 0.44, 0.48, 0.52, 0.56, 0.60)
SCAN_QUICK = (0.44, 0.50, 0.56)
HEADINGS = (180.0, 0.0, 90.0, 60.0, 120.0)
#: Yaw period of xdyn's heading controller (on the ship's yaw inertia) and its damping. [s], [-]
YAW_TP_S, YAW_KSI = 20.0, 0.9
EDGE_TOL_S, AMP_TOL = 0.3, 0.25


class Setup:
    """The ship, loading, GM and the derived inputs of both codes."""

    def __init__(self, ship_arg, loading, gm):
        from polarguide.hydro import bem
        from polarguide.roll import simulate as S
        from polarguide.ship.hydrostatics import resolve_loading
        from polarguide.ship.model import load_ship

        self.ship = load_ship(ship_arg)
        self.loading = loading
        st = resolve_loading(self.ship, loading)
        self.gm = st.gm_m if gm is None else float(gm)
        self.fsc = st.free_surface_correction_m
        km = st.kg_m + st.free_surface_correction_m + st.gm_m
        # xdyn's solid KG: the effective one (solid + free-surface correction)
        self.st = dataclasses.replace(st, kg_m=km - self.gm, gm_m=self.gm,
                                      free_surface_correction_m=0.0)
        self.kg_solid = km - self.gm - self.fsc
        t0 = time.perf_counter()
        self.rc = bem.ensure_coefficients(self.ship, loading)
        self.bem_s = time.perf_counter() - t0
        self.lm = S.loading_model(self.ship, loading)
        self.t_phi = S.calm_decay_period(self.ship, loading, self.gm, "hp")
        self.t_lin = S.roll_parameters(self.ship, self.lm, self.gm, 0.0).natural_period_s
        slug = "".join(ch if ch.isalnum() else "-" for ch in
                       Path(str(self.ship.path)).stem.lower()).strip("-")
        self.out = X.RESULTS / slug
        self.out.mkdir(parents=True, exist_ok=True)
        X.LOADING = loading
        X.RUNS = self.out / "xdyn_runs"
        X.model_values = self.model_values
        XI.RUNS = self.out / "xdyn_runs_irregular"

    @functools.lru_cache(maxsize=None)
    def hp_model(self, level="centreline"):
        """The loading's hp tables with the heave-pitch model of a transverse level
        (:data:`polarguide.roll.heavepitch.TRANSVERSE_LEVEL`)."""
        from polarguide.roll.heavepitch import heave_pitch_model
        from polarguide.roll.hproll import hproll_model
        from polarguide.roll.threedof import build_model

        base = hproll_model(self.ship, self.loading)
        if level == base.heave_pitch.transverse_level:
            return base
        m3 = build_model(self.ship, self.loading, radiation=self.rc)
        hp = heave_pitch_model(m3, self.rc, lpp_m=self.ship.lpp_m, transverse_level=level)
        return dataclasses.replace(base, heave_pitch=hp)

    @functools.lru_cache(maxsize=None)
    def params(self, speed_m_s):
        from polarguide.roll import simulate as S

        return S.roll_parameters(self.ship, self.lm, self.gm, speed_m_s)

    def model_values(self, ship, st, rc, case):
        """3-DOF model of the case (masses, BEM added masses and damping at the encounter
        frequency) with the ship's own roll damping and inertia at the case's speed."""
        from polarguide.roll.threedof import build_model

        we = 2 * math.pi / case["Te_s"]
        kw = dict(speed_m_s=case["U_m_s"], radiation=self.rc, radiation_omega_rad_s=we)
        m = build_model(self.ship, self.loading, self.gm, **kw)
        p = self.params(round(case["U_m_s"], 6))
        if p.b3 != 0.0:
            raise SystemExit("the ship's roll damping has a cubic term: xdyn takes b1, b2 only")
        return build_model(self.ship, self.loading, self.gm,
                           a44_kg_m2=p.inertia_kg_m2 - m.i44_kg_m2, b1=p.b1, b2=p.b2, b3=0.0,
                           **kw)


def cases(su: Setup, height, scan, headings, periods=None):
    """The regular cases: dicts for xdyn_compare's helpers (encounter periods ``periods`` [s]
    instead of the scan's fractions of T_phi when given)."""
    from polarguide.constants import G

    lpp = su.ship.lpp_m
    u_max = (su.ship.service_speed_kn or 20.0) * 0.514444
    out = []
    tes = [round(f * su.t_phi, 2) for f in scan] if periods is None else list(periods)
    for mu in headings:
        for te in tes:
            if mu in (0.0, 180.0):
                lam = lpp
                u = X.speed_for_te(te, lam, mu)
                if mu == 0.0 and (2 * math.pi / te) > X.wave_omega(lam):
                    u = -1.0  # following seas: Te above the wave period only
                if not (-1e-9 <= u <= u_max):
                    continue
            else:
                lam = G * te ** 2 / (2 * math.pi)
                u = 0.0
            out.append({"case": f"mu{mu:g}_H{height:g}_Te{te:g}", "kind": f"mu{mu:g}",
                        "H_m": height, "heading_deg": mu, "U_m_s": max(u, 0.0), "Te_s": te,
                        "length_m": lam, "old": False, "ikeda": True})
    return out


def heading_yaml(su: Setup, m, case) -> str:
    """xdyn_compare's input with the waves at the case's heading and the heading held by
    xdyn's controller instead of a blocked yaw rate."""
    text = X.xdyn_yaml(su.ship, su.st, m, case, DURATION_S)
    mu = case["heading_deg"]
    if mu in (0.0, 180.0):
        return text
    import re

    text, n = re.subn(r"waves propagating to: \{value: [-0-9.]+, unit: deg\}",
                      f"waves propagating to: {{value: {mu:g}, unit: deg}}", text, count=1)
    if n != 1:
        raise RuntimeError("xdyn_compare.xdyn_yaml changed: adapt heading_yaml")
    block = f"""         - state: r
           t: [0, {DURATION_S + 10}]
           value: [0, 0]
           interpolation: piecewise constant
"""
    if block not in text:
        raise RuntimeError("xdyn_compare.xdyn_yaml changed: adapt heading_yaml")
    text = text.replace(block, "")
    kzz = su.ship.loading(su.loading).kyy_m or 0.25 * su.ship.lpp_m
    izz = m.mass_kg * kzz ** 2
    m33 = m.mass_kg + m.a33_kg
    tp = YAW_TP_S * math.sqrt(m33 / izz)
    ksi = YAW_KSI * math.sqrt(izz / m33)
    ctrl = f"""      - model: simple heading controller
        name: controller
        ksi: {ksi:.6f}
        Tp: {{value: {tp:.6f}, unit: s}}
"""
    text = text.replace("      - model: gravity\n", "      - model: gravity\n" + ctrl, 1)
    text = text.replace("output:\n", f"""commands:
  - name: controller
    t: [0]
    psi_co: {{unit: deg, values: [0]}}
output:
""", 1)
    return text.replace("data: [t, 'z(ship)', 'phi(ship)', 'theta(ship)']",
                        "data: [t, 'z(ship)', 'phi(ship)', 'theta(ship)', 'psi(ship)']")


def xdyn_case(su: Setup, stl, case):
    m = su.model_values(su.ship, su.st, su.rc, case)
    path = X.run_xdyn(case, heading_yaml(su, m, case), stl, DURATION_S, 0.2)
    t, phi, z, th = X.read_xdyn(path)
    out = {"xdyn_steady_deg": X.steady_amplitude(t, phi),
           "xdyn_max_deg": float(np.degrees(np.nanmax(np.abs(phi))))}
    with open(path) as fh:
        head = [h.strip() for h in fh.readline().split(",")]
    if any(h.startswith("psi") for h in head):
        psi = np.loadtxt(path, delimiter=",", skiprows=1, usecols=[
            next(i for i, h in enumerate(head) if h.startswith("psi"))])
        out["xdyn_heading_error_deg"] = float(np.degrees(np.nanmax(np.abs(psi))))
    return out


#: The ``--levels`` name of the tables read with the level flat across each section.
FLAT_LEVEL = "flat"


def hp_case(su: Setup, case, fsc_as_moment: bool, dt_s=0.1, level="centreline"):
    """hp in the case's regular wave (linear heave and pitch, the slope moment of the beam
    component), with the inputs given to xdyn. ``fsc_as_moment``: the loading's free-surface
    correction as hp's constant weight moment (the cube's treatment) instead of a KG rise."""
    from polarguide.roll.heavepitch import regular_relative_series, regular_transverse_slope
    from polarguide.roll import simulate as S
    from polarguide.roll.hproll import simulate_hproll
    from polarguide.sea import regular as regular_mod

    # "flat": the tables read with the water level flat across every section (no transverse
    # slope), the model before the slope was taken into account
    flat = level == FLAT_LEVEL
    hp = su.hp_model("centreline" if flat else level)
    m = su.model_values(su.ship, su.st, su.rc, case)
    mu = math.radians(case["heading_deg"])
    wave = regular_mod.regular_wave(case["H_m"], case["U_m_s"], mu, length_m=case["length_m"])
    t = np.arange(int(round(DURATION_S / dt_s)) + 2) * dt_s
    series = regular_relative_series(hp.heave_pitch, case["H_m"], case["length_m"],
                                     case["U_m_s"], mu, t)
    rel = series[:, 2:]
    if not flat:
        slope = regular_transverse_slope(hp.heave_pitch, case["H_m"], case["length_m"],
                                         case["U_m_s"], mu, t)
        rel = np.concatenate([rel, slope[:, None]], axis=1)
    p = su.params(round(case["U_m_s"], 6))
    moment = S._regular_slope_moment(su.ship, su.lm, p, su.gm, wave, mu, t)
    kg_eff = su.st.kg_m
    fsc = su.fsc if fsc_as_moment else 0.0
    res = simulate_hproll(hp.gz_table(kg_eff - fsc, fsc), hp, inertia=m.i44_kg_m2 + m.a44_kg_m2,
                          mass=m.mass_kg, capsize_angle=m.capsize_angle_rad, dt=dt_s,
                          duration=DURATION_S, rel=rel[None], moment=moment[None],
                          b1=m.b1, b2=m.b2, b3=m.b3, phi_0=math.radians(X.INITIAL_ROLL_DEG),
                          record=[0], parallel=False)
    return X.steady_amplitude(res.history_time[0], res.history[0])


def irregular(su: Setup, stl, scan_case):
    """One long-crested JONSWAP head sea on both sides (xdyn_irregular's route)."""
    from polarguide.constants import G

    te = scan_case["Te_s"]
    u = scan_case["U_m_s"]
    # the peak period whose peak encounter period at this speed is the case's
    we = 2 * math.pi / te
    wp = (-1 + math.sqrt(1 + 4 * u * we / G)) / (2 * u / G) if u > 0 else we
    tp = round(2 * math.pi / wp, 2)
    name = f"irr_head_Hs{scan_case['H_m']:g}_Tp{tp:g}_U{u:.2f}"
    XI.CASES[name] = {"kind": "head", "hs_m": scan_case["H_m"], "tp_s": tp, "U_m_s": u,
                      "heading_deg": 180.0}
    case = XI.make_case(name, 80, IRREGULAR_DURATION_S, 1)
    m = su.model_values(su.ship, su.st, su.rc, case)
    path, _ = XI.run_case_xdyn(case, XI.irregular_yaml(su.ship, su.st, m, case), stl, 0.2)
    t, x, z, phi, th = XI.read_track(path)
    comp = XI.components(case)
    inp = XI.project_inputs(su.ship, su.st, su.rc, case)
    hp = XI.hp_run(case, inp, comp, t, x)
    sx = XI.stats({"time_s": t, "roll_rad": phi})
    sh = XI.stats(hp)
    return {"case": name, "Hs_m": case["hs_m"], "Tp_s": tp, "U_m_s": u, "Te_peak_s": case["Te_s"],
            "xdyn_max_deg": sx["max_roll_deg"], "hp_max_deg": sh["max_roll_deg"],
            "xdyn_std_deg": sx["roll_std_deg"], "hp_std_deg": sh["roll_std_deg"],
            "correlation": XI.correlation(t, np.degrees(phi), np.asarray(hp["time_s"]),
                                          np.degrees(np.asarray(hp["roll_rad"])))}


#: A case whose xdyn run turned further from its heading than this is not the case asked (the
#: heading was lost): left out of the verdicts and listed. [deg]
HEADING_LOST_DEG = 10.0
#: xdyn's steady roll from which its run is taken as a capsize: no amplitude to compare, the
#: goal is then that hp rolls in the band too. [deg]
CAPSIZE_DEG = 90.0


def verdicts(rows, headings):
    out = []
    for mu in headings:
        every = sorted((r for r in rows if r["heading_deg"] == mu), key=lambda r: r["Te_s"])
        if not every:
            continue
        lost = [r["Te_s"] for r in every
                if r.get("xdyn_heading_error_deg", 0.0) > HEADING_LOST_DEG]
        sel = [r for r in every if r["Te_s"] not in lost]
        te = [r["Te_s"] for r in sel]
        ex = X.band_edges(te, [r["xdyn_steady_deg"] for r in sel])
        eh = X.band_edges(te, [r["hp_steady_deg"] for r in sel])
        edge_ok = len(ex) == len(eh) and all(abs(a - b) <= EDGE_TOL_S for a, b in zip(ex, eh))
        inside = [r for r in sel if X.BAND_DEG <= r["xdyn_steady_deg"] < CAPSIZE_DEG]
        ratios = [r["hp_steady_deg"] / r["xdyn_steady_deg"] - 1 for r in inside]
        capsizes = [r for r in sel if r["xdyn_steady_deg"] >= CAPSIZE_DEG]
        amp_ok = (all(abs(q) <= AMP_TOL for q in ratios)
                  and all(r["hp_steady_deg"] >= X.BAND_DEG for r in capsizes))
        spurious = [r["Te_s"] for r in sel if r["xdyn_steady_deg"] < X.BAND_DEG
                    <= r["hp_steady_deg"]]
        out.append({"heading_deg": mu, "xdyn_edges_s": ex, "hp_edges_s": eh,
                    "edges_ok": edge_ok, "amplitude_ratios": ratios, "amplitudes_ok": amp_ok,
                    "xdyn_capsize_hp_steady_deg": [[r["Te_s"], r["hp_steady_deg"]]
                                                   for r in capsizes],
                    "heading_lost_Te_s": lost,
                    "spurious_Te_s": spurious, "no_spurious_ok": not spurious})
    return out


def plot(rows, headings, path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, len(headings), figsize=(3.2 * len(headings), 3.2), sharey=True)
    for ax, mu in zip(np.atleast_1d(axes), headings):
        sel = sorted((r for r in rows if r["heading_deg"] == mu), key=lambda r: r["Te_s"])
        te = [r["Te_s"] for r in sel]
        ax.plot(te, [r["xdyn_steady_deg"] for r in sel], "ko-", label="xdyn")
        ax.plot(te, [r["hp_steady_deg"] for r in sel], "s--", color="tab:red", label="hp")
        ax.axhline(X.BAND_DEG, color="0.6", lw=0.8)
        ax.set_title(f"heading {mu:g} deg")
        ax.set_xlabel("Te [s]")
    np.atleast_1d(axes)[0].set_ylabel("steady roll [deg]")
    np.atleast_1d(axes)[0].legend()
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def report(su, rows, verd, irr, info):
    name = su.ship.name
    ok = lambda b: "holds" if b else "FAILS"  # noqa: E731
    lines = [f"# Validation of the hp model against xdyn: {name}, loading \"{su.loading}\", "
             f"GM {su.gm:.3f} m", "",
             f"Made by `python validation/validate_ship.py {info['argv']}`. Regular Airy waves, "
             f"H {info['height_m']:g} m, {DURATION_S:g} s from {X.INITIAL_ROLL_DEG:g} deg; steady: "
             "mean |roll| peak over the last quarter; band: steady roll above 10 deg. Both codes "
             "get the ship's own roll damping (simplified Ikeda, BEM wave part) and BEM added "
             "inertia at each case's speed. hp's calm-decay roll period "
             f"{su.t_phi:.2f} s (linear estimate {su.t_lin:.2f} s).", "",
             "## Verdict per goal", "",
             "| heading [deg] | xdyn band edges [s] | hp band edges [s] | edges within 0.3 s | "
             "amplitudes within 25 % (hp/xdyn - 1) | no spurious roll |",
             "|---|---|---|---|---|---|"]
    for v in verd:
        amps = [f"{q:+.0%}" for q in v["amplitude_ratios"]]
        amps += [f"xdyn capsizes at Te {te:g} s, hp {roll:.1f} deg"
                 for te, roll in v.get("xdyn_capsize_hp_steady_deg", [])]
        amps = ", ".join(amps) or "no case in the band"
        lost = v.get("heading_lost_Te_s", [])
        where = f"{v['heading_deg']:g}" + (
            f" (Te {', '.join(f'{te:g}' for te in lost)} s left out: xdyn lost the heading)"
            if lost else "")
        lines.append(f"| {where} | {v['xdyn_edges_s']} | {v['hp_edges_s']} | "
                     f"{ok(v['edges_ok'])} | {ok(v['amplitudes_ok'])} ({amps}) | "
                     f"{ok(v['no_spurious_ok'])}"
                     + (f" (hp in the band at Te {v['spurious_Te_s']} s)"
                        if v["spurious_Te_s"] else "") + " |")
    lines += ["", "## Cases", "",
              "| heading [deg] | U [m/s] | wave length [m] | Te [s] | xdyn steady [deg] | "
              f"hp steady [deg] ({info['levels'][0]}) | "
              + "".join(f"hp, {lv} level [deg] | " for lv in info["levels"][1:])
              + "hp, FSC as a weight moment [deg] | xdyn heading error [deg] |",
              "|---|---|---|---|---|---|---|---|" + "---|" * (len(info["levels"]) - 1)]
    for r in rows:
        lines.append(f"| {r['heading_deg']:g} | {r['U_m_s']:.2f} | {r['length_m']:.1f} | "
                     f"{r['Te_s']:g} | {r['xdyn_steady_deg']:.2f} | {r['hp_steady_deg']:.2f} | "
                     + "".join(f"{r[f'hp_{lv}_steady_deg']:.2f} | "
                               for lv in info["levels"][1:])
                     + f"{r['hp_fsc_moment_steady_deg']:.2f} | "
                     f"{r.get('xdyn_heading_error_deg', float('nan')):.2f} |")
    if irr:
        lines += ["", "## Irregular sea (long-crested JONSWAP, the same realisation)", "",
                  "| case | Hs [m] | Tp [s] | U [m/s] | peak Te [s] | xdyn max / std [deg] | "
                  "hp max / std [deg] | correlation |", "|---|---|---|---|---|---|---|---|",
                  f"| {irr['case']} | {irr['Hs_m']:g} | {irr['Tp_s']:g} | {irr['U_m_s']:.2f} | "
                  f"{irr['Te_peak_s']:.2f} | {irr['xdyn_max_deg']:.2f} / "
                  f"{irr['xdyn_std_deg']:.2f} | {irr['hp_max_deg']:.2f} / "
                  f"{irr['hp_std_deg']:.2f} | {irr['correlation']:.2f} |"]
    lines += ["", "![steady roll against Te](band.png)", ""]
    (su.out / "report.md").write_text("\n".join(lines) + "\n")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("ship", metavar="SHIP")
    ap.add_argument("--loading", required=True)
    ap.add_argument("--gm", type=float, help="GM instead of the loading's [m]")
    ap.add_argument("--wave-height", type=float, help="regular wave height (default Lpp/30) [m]")
    ap.add_argument("--quick", action="store_true", help="3 periods per heading, no irregular")
    ap.add_argument("--headings", help="comma-separated headings [deg] (default 180,0,90,60,120)")
    ap.add_argument("--periods", help="comma-separated encounter periods [s] instead of the scan")
    ap.add_argument("--levels", default="centreline",
                    help="hp's transverse levels to report, comma-separated (centreline, "
                         "sides, mean, or flat: the level flat across each section, without "
                         "the transverse slope; the first is the verdicts')")
    ap.add_argument("--no-irregular", action="store_true")
    ap.add_argument("--cases", help="explicit cases HEADING:TE,... [deg]:[s] instead of "
                                    "--headings x --periods")
    a = ap.parse_args(argv)
    su = Setup(a.ship, a.loading, a.gm)
    height = a.wave_height or round(su.ship.lpp_m / 30, 2)
    scan = SCAN_QUICK if a.quick else SCAN
    headings = tuple(float(h) for h in a.headings.split(",")) if a.headings else HEADINGS
    stl = su.out / "hull.stl"
    mesh = X.write_stl(su.ship, su.st, stl)
    periods = [float(v) for v in a.periods.split(",")] if a.periods else None
    if a.cases:
        pairs = [tuple(float(v) for v in item.split(":")) for item in a.cases.split(",")]
        headings = tuple(dict.fromkeys(mu for mu, _ in pairs))
        cs = [c for mu, te in pairs for c in cases(su, height, scan, (mu,), [te])]
    else:
        cs = cases(su, height, scan, headings, periods)
    levels = a.levels.split(",")
    print(f"{su.ship.name}: T_phi {su.t_phi:.2f} s (hp decay), {len(cs)} regular cases",
          flush=True)
    rows = []
    for c in cs:
        row = {k: c[k] for k in ("case", "heading_deg", "U_m_s", "Te_s", "length_m", "H_m")}
        row.update(xdyn_case(su, stl, c))
        row["hp_steady_deg"] = hp_case(su, c, False, level=levels[0])
        for lv in levels[1:]:
            row[f"hp_{lv}_steady_deg"] = hp_case(su, c, False, level=lv)
        row["hp_fsc_moment_steady_deg"] = (hp_case(su, c, True, level=levels[0]) if su.fsc
                                           else row["hp_steady_deg"])
        print(f"  {c['case']}: xdyn {row['xdyn_steady_deg']:.2f}, hp {row['hp_steady_deg']:.2f}"
              f" deg", flush=True)
        rows.append(row)
    irr = None
    if not (a.quick or a.no_irregular):
        heads = [c for c in cs if c["heading_deg"] == 180.0 and c["U_m_s"] > 0]
        if heads:
            irr = irregular(su, stl, heads[len(heads) // 2])
    verd = verdicts(rows, headings)
    with open(su.out / "cases.csv", "w", newline="") as fh:
        w = csv.DictWriter(fh, sorted({k for r in rows for k in r}))
        w.writeheader()
        w.writerows(rows)
    import shlex

    info = {"argv": " ".join(shlex.quote(v) for v in (sys.argv[1:] if argv is None else argv)), "height_m": height, "scan": list(scan),
            "t_phi_decay_s": su.t_phi, "t_phi_linear_s": su.t_lin, "mesh": mesh,
            "xdyn": X.xdyn_version(), "yaw_controller": {"Tp_s": YAW_TP_S, "ksi": YAW_KSI}}
    (su.out / "report.json").write_text(json.dumps(
        {"info": info, "verdicts": verd, "irregular": irr, "cases": rows}, indent=1))
    plot(rows, headings, su.out / "band.png")
    info["levels"] = levels
    report(su, rows, verd, irr, info)
    print(f"wrote {su.out / 'report.md'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
