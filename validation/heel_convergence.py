"""Convergence of the hp model's band of parametric roll and steady amplitudes with the heel
step of its GZ tables, against xdyn's stored runs.

    python validation/heel_convergence.py                 # demo hull, head8ikeda + head44ikeda
    python validation/heel_convergence.py --steps 2,1,0.5 --heel-max 60

The hull, loading and cases are those of ``xdyn_compare.py`` (the peer's demo hull, "fair",
the demo ship's own roll damping and inertia on both sides); xdyn's figures are read from
``results/xdyn_compare.csv`` (no xdyn run here). For each heel step the tables are built
(not cached) and hp runs every case at dt 0.1 s and the cube's 0.5 s from 3 deg. The tables
end at ``--heel-max`` (every case stays below it; the 2 deg tables are run to 90 deg as well,
which shows that the end does not matter). Also printed: the calm-water decay period of each
table from 1 deg (the small-amplitude roll period of the model). Writes
``results/heel_convergence.md`` and ``.json``.
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import sys
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

import xdyn_compare as X  # noqa: E402


def decay_period(model, m3, dt_s=0.05, start_deg=1.0, cycles=4):
    """Calm-water decay period of hp on ``model``'s tables with the 3-DOF's values. [s]"""
    from polarguide.roll.hproll import simulate_hproll
    from polarguide.roll.simulate import _period_from_crossings

    t_lin = 2 * math.pi * math.sqrt((m3.i44_kg_m2 + m3.a44_kg_m2) / (m3.mass_kg * 9.81 * 1.5))
    duration = (cycles + 1.5) * 1.4 * t_lin
    n = int(round(duration / dt_s)) + 2
    res = simulate_hproll(model.gz_table(m3.kg_m, m3.free_surface_correction_m), model,
                          inertia=m3.i44_kg_m2 + m3.a44_kg_m2, mass=m3.mass_kg,
                          capsize_angle=m3.capsize_angle_rad, dt=dt_s, duration=duration,
                          rel=np.zeros((1, n, 4)), b1=m3.b1, b2=m3.b2, b3=m3.b3,
                          phi_0=math.radians(start_deg), record=[0], parallel=False)
    return _period_from_crossings(res.history_time[0], res.history[0], cycles)


def non_uniform(fine, dense_to_deg: float, coarse_step_deg: float):
    """The tables of a non-uniform heel grid, ``fine``'s nodes up to ``dense_to_deg`` and every
    ``coarse_step_deg`` beyond, written on ``fine``'s uniform axis: its nodes beyond
    ``dense_to_deg`` that are not coarse nodes take the values linear between the coarse
    nodes on either side. The kernel is linear in heel between nodes, so it then interpolates
    exactly as on the non-uniform grid (the curvature table is linear in the values, so its
    nodes follow). Returns an :class:`~polarguide.roll.hproll.HpRollModel`."""
    from polarguide.roll.hproll import HpRollModel

    step = math.degrees(fine.heel_step_rad)
    heel = step * np.arange(fine.shape[-1])
    ratio = int(round(coarse_step_deg / step))
    mv = np.array(fine.mv_table)
    for i, h in enumerate(heel):
        if h <= dense_to_deg + 1e-9 or i % ratio == 0:
            continue
        lo = (i // ratio) * ratio
        hi = min(lo + ratio, heel.size - 1)
        w = (i - lo) / (hi - lo)
        mv[..., i, :] = ((1.0 - w) * mv[..., lo, :].astype(float)
                         + w * mv[..., hi, :].astype(float)).astype(np.float32)
    mv.setflags(write=False)
    return HpRollModel(loading=fine.loading, heave_pitch=fine.heave_pitch,
                       volume_m3=fine.volume_m3, heel_step_rad=fine.heel_step_rad,
                       first=fine.first, step=fine.step, mv_table=mv)


def xdyn_rows():
    with open(X.RESULTS / "xdyn_compare.csv") as fh:
        return {r["case"]: r for r in csv.DictReader(fh)}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sets", default="head8ikeda,head44ikeda")
    ap.add_argument("--steps", default="2,1,0.5")
    ap.add_argument("--heel-max", type=float, default=60.0)
    ap.add_argument("--duration", type=float, default=900.0)
    a = ap.parse_args(argv)
    from polarguide.roll import hproll

    ship, st, rc = X.load()
    cases = X.cases(ship, a.sets.split(","))
    xd = xdyn_rows()
    configs = [(2.0, 90.0)] + [(float(s), a.heel_max) for s in a.steps.split(",")]
    m3_calm = X.model_values(ship, st, rc, dict(cases[0], U_m_s=0.0))
    out = {"sets": a.sets, "duration_s": a.duration, "configs": []}
    for step, hmax in configs:
        t0 = time.perf_counter()
        model = hproll._build_model(ship, X.LOADING, rc, step, hmax, cache=False)
        build_s = time.perf_counter() - t0
        conf = {"heel_step_deg": step, "heel_max_deg": hmax, "build_s": round(build_s, 1),
                "decay_period_s": decay_period(model, m3_calm), "cases": []}
        for c in cases:
            row = {"case": c["case"], "Te_s": c["Te_s"], "H_m": c["H_m"]}
            for tag, dt in (("hp", 0.1), ("hp05", X.CUBE_DT_S)):
                t, roll, _, _ = X.hp_run(ship, st, rc, c, a.duration, dt, model=model)
                row[tag] = X.steady_amplitude(t, roll)
            x = xd.get(c["case"], {})
            row["xdyn"] = float(x["xdyn_steady_deg"]) if x else float("nan")
            conf["cases"].append(row)
        print(f"heel step {step:g} deg to {hmax:g}: built in {build_s:.0f} s, decay period "
              f"{conf['decay_period_s']:.3f} s", flush=True)
        out["configs"].append(conf)
        del model
    write(out)
    return 0


def _edges(rows, key, height):
    sel = [r for r in rows if r["H_m"] == height]
    return X.band_edges([r["Te_s"] for r in sel], [r[key] for r in sel])


def write(out):
    (X.RESULTS / "heel_convergence.json").write_text(json.dumps(out, indent=1))
    heights = sorted({r["H_m"] for r in out["configs"][0]["cases"]}, reverse=True)
    lines = ["# hp band edges and steady roll against the heel step of its tables", "",
             f"Case sets {out['sets']} (`xdyn_compare.py`: the peer's demo hull, loading "
             f"\"fair\", the demo ship's own roll damping and inertia on both sides), "
             f"{out['duration_s']:g} s from 3 deg; xdyn from `results/xdyn_compare.csv`. "
             "Band: steady roll above 10 deg. Made by `python validation/heel_convergence.py`.",
             "", "## Band edges [s] and calm decay period", "",
             "| heel step [deg] | heel max [deg] | decay period from 1 deg [s] | "
             + " | ".join(f"H {h:g} m edges, dt 0.1 / 0.5 s" for h in heights) + " |",
             "|---|---|---|" + "---|" * len(heights)]
    first = out["configs"][0]["cases"]
    lines.append("| xdyn | | | " + " | ".join(
        str(_edges(first, "xdyn", h)) for h in heights) + " |")
    for conf in out["configs"]:
        rows = conf["cases"]
        lines.append(f"| {conf['heel_step_deg']:g} | {conf['heel_max_deg']:g} | "
                     f"{conf['decay_period_s']:.3f} | " + " | ".join(
                         f"{_edges(rows, 'hp', h)} / {_edges(rows, 'hp05', h)}"
                         for h in heights) + " |")
    lines += ["", "## Steady roll [deg], dt 0.1 s (0.5 s)", "",
              "| case | xdyn | " + " | ".join(
                  f"{c['heel_step_deg']:g} deg to {c['heel_max_deg']:g}"
                  for c in out["configs"]) + " |",
              "|---|---|" + "---|" * len(out["configs"])]
    for i, r in enumerate(first):
        lines.append(f"| {r['case']} | {r['xdyn']:.2f} | " + " | ".join(
            f"{c['cases'][i]['hp']:.2f} ({c['cases'][i]['hp05']:.2f})"
            for c in out["configs"]) + " |")
    (X.RESULTS / "heel_convergence.md").write_text("\n".join(lines) + "\n")


if __name__ == "__main__":
    sys.exit(main())
