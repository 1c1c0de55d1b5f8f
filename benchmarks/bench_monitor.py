"""Benchmark of the on-board monitor: parametric-roll onset detector and GM check.

Prints the figures quoted in the README (section "On board: the ship's motion sensors"):

* detector, on the project's own 1.5-DOF simulations of the demo ship with sensor noise
  (:mod:`support.monitor_evaluate` defines the sets and the scoring): the fraction of
  parametric-roll episodes detected before roll passes half the danger angle (goal >= 90 %), the
  lead times, and false alarms per 24 h of simulated sailing in synchronous beam-sea roll and in
  seas without resonance (goal <= 1);
* the same detector on the 3-DOF model's records (its own dynamic pitch and heave) as a
  cross-check of the quasi-static pitch synthesised for the 1.5-DOF records;
* GM check: the roll period and GM estimated from simulated rolling against the model's own
  natural period and GM, with the fraction of estimates within their stated 2-sigma band.

The detector's thresholds were set on sea seeds 0-3 (all sets), 100-119 and 400-439 (the
synchronous set's false alarms); this script measures on seeds from 500 on, which were not
looked at while tuning (``--seeds N``: N realisations per condition for the parametric set, 2N for the
false-alarm sets; ``--first-seed``).

    python benchmarks/bench_monitor.py [--seeds 10] [--json]
"""

from __future__ import annotations

import argparse
import json
import sys
import time

import numpy as np
import sys as _sys
from pathlib import Path as _Path

# test-only references (scipy kernels, synthetic monitor records) live in tests/support
_sys.path.insert(0, str(_Path(__file__).resolve().parents[1] / "tests"))


def gm_check_figures(ship, seeds):
    """Period / GM estimates on simulated rolling where the natural roll shows (records of 600 s)."""
    from polarguide.monitor import spectral as P
    from support import monitor_synthetic as Y

    rng = np.random.default_rng(7)
    rows = []
    conditions = [("full load", None, 4.0, 12.0, 12.0, 120.0), ("full load", None, 4.0, 11.0, 12.0, 30.0),
                  ("full load", None, 4.0, 10.0, 12.0, 90.0), ("full load", 2.0, 4.0, 12.0, 12.0, 120.0),
                  ("full load", 2.5, 4.0, 11.0, 12.0, 30.0), ("light load", None, 4.0, 12.0, 12.0, 120.0),
                  ("light load", None, 4.0, 11.0, 12.0, 30.0)]
    for c in conditions:
        sd = P.ShipRollData.from_ship(ship, c[0], c[1])
        for r in Y.irregular_records(ship, *c, seeds, 600.0):
            r = r.with_noise(rng, roll_offset_deg=float(rng.uniform(-0.5, 0.5)))
            e = P.roll_period(r.t_s, r.roll_rad, pitch_rad=r.pitch_rad, heave_m=r.heave_m)
            g = P.gm_check(e, sd)
            # the same record against a GM entered 20 % too high: should warn
            import dataclasses
            wrong = P.gm_check(e, dataclasses.replace(sd, gm_m=1.2 * sd.gm_m))
            rows.append(dict(cond=c, tn=sd.natural_period_s, gm=sd.gm_m, t=e.period_s,
                             wrong_warned=wrong.disagree,
                             tsd=e.period_sd_s, gm_model=g.gm_model_m, gm_model_sd=g.gm_model_sd_m,
                             gm_imo=g.gm_imo_m, usable=not e.quality, disagree=g.disagree))
    use = [r for r in rows if r["usable"]]
    out = {"records": len(rows), "usable": len(use)}
    if use:
        err_t = np.array([(r["t"] - r["tn"]) / r["tn"] for r in use])
        err_g = np.array([(r["gm_model"] - r["gm"]) / r["gm"] for r in use])
        err_i = np.array([(r["gm_imo"] - r["gm"]) / r["gm"] for r in use])
        z = np.array([(r["t"] - r["tn"]) / r["tsd"] for r in use])
        out.update(period_error_median_pct=100 * float(np.median(err_t)),
                   period_error_abs_p90_pct=100 * float(np.percentile(np.abs(err_t), 90)),
                   gm_model_error_median_pct=100 * float(np.median(err_g)),
                   gm_model_error_abs_p90_pct=100 * float(np.percentile(np.abs(err_g), 90)),
                   gm_imo_error_median_pct=100 * float(np.median(err_i)),
                   within_2sigma=float(np.mean(np.abs(z) <= 2.0)),
                   false_gm_warnings=int(sum(r["disagree"] for r in use)),
                   wrong_gm_warned=float(np.mean([r["wrong_warned"] for r in use])))
        per = {}
        for r in rows:
            k = f"{r['cond'][0]} GM {r['gm']:.2f} Hs {r['cond'][2]} Tp {r['cond'][3]} mu {r['cond'][5]}"
            per.setdefault(k, [0, 0])
            per[k][0] += 1
            per[k][1] += r["usable"]
        out["usable_by_condition"] = {k: f"{v[1]}/{v[0]}" for k, v in per.items()}
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--seeds", type=int, default=10, help="realisations per parametric condition")
    ap.add_argument("--first-seed", type=int, default=500, help="first sea seed (default 500)")
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args(argv)
    from support import monitor_evaluate as E
    from polarguide.ship.model import load_ship

    ship = load_ship("demo")
    t0 = time.perf_counter()
    n = args.seeds
    s0 = args.first_seed
    res = E.measure(ship, seeds_parametric=range(s0, s0 + n),
                    seeds_false=range(s0, s0 + 2 * n), seed=1)
    res["gm_check"] = gm_check_figures(ship, range(s0, s0 + n))
    res["threedof"] = E.measure_threedof(ship, seeds=range(s0, s0 + max(2, n // 2)), seed=3)
    res["wall_time_s"] = time.perf_counter() - t0
    if args.json:
        print(json.dumps(res, default=str))
        return 0
    p = res["parametric"]
    print(f"parametric episodes (roll reaches 25 deg): {p['episodes']} "
          f"(+{p['excluded_short_history']} within the first window, not scored)")
    print(f"  detected before roll passes 12.5 deg: {p['detected']}/{p['episodes']} = "
          f"{100 * p['detection_fraction']:.1f} % (goal >= 90 %)")
    print(f"  lead time to 12.5 deg: median {p['lead_half_median_s']:.0f} s, 10th percentile "
          f"{p['lead_half_p10_s']:.0f} s; to 25 deg: median {p['lead_danger_median_s']:.0f} s, "
          f"10th percentile {p['lead_danger_p10_s']:.0f} s")
    for name in ("synchronous", "non_resonant"):
        s = res[name]
        print(f"{name.replace('_', '-')} seas: {s['hours']:.0f} h simulated (max roll "
              f"{s['max_roll_deg']:.1f} deg), {s['false_alarms']} false alarms = "
              f"{s['per_24h']:.2f} per 24 h (goal <= 1)")
    t3 = res["threedof"]
    print(f"3-DOF cross-check (dynamic pitch and heave, head seas): {t3['detected']}/"
          f"{t3['episodes']} episodes detected before 12.5 deg (+{t3['excluded_short_history']} "
          f"within the first window), median lead {t3['lead_half_median_s']:.0f} s; "
          f"{t3['non_resonant_false_alarms']} false alarms in {t3['non_resonant_hours']:.0f} h "
          "of non-resonant head and following seas")
    g = res["gm_check"]
    print(f"GM check on simulated rolling (600 s records): {g['usable']}/{g['records']} usable")
    if g["usable"]:
        print(f"  period error median {g['period_error_median_pct']:+.2f} %, |error| 90th pct "
              f"{g['period_error_abs_p90_pct']:.2f} %; within the stated 2 sigma: "
              f"{100 * g['within_2sigma']:.0f} %")
        print(f"  GM (ship model) error median {g['gm_model_error_median_pct']:+.2f} %, |error| "
              f"90th pct {g['gm_model_error_abs_p90_pct']:.2f} %; GM (IMO relation) error median "
              f"{g['gm_imo_error_median_pct']:+.1f} %; false 'check GM' warnings "
              f"{g['false_gm_warnings']}; a GM entered 20 % too high warned in "
              f"{100 * g['wrong_gm_warned']:.0f} % of the usable estimates")
        for k, v in g["usable_by_condition"].items():
            print(f"    {k}: {v} usable")
    for m in p["missed"]:
        print(f"  missed: GM {m['gm_m']} Hs {m['hs_m']} Tp {m['tp_s']} {m['speed_kn']} kn "
              f"mu {m['heading_deg']} seed {m['seed']} (t_half {m['t_half_s']:.0f} s)")
    print(f"wall time {res['wall_time_s']:.0f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
