"""Figures behind the exposure statistics, printed: the starting heel, the warm-up,
the number of realisations and the time step, on the demo ship in the issue's sea (full load,
GM 1.0 m, Hs 9 m, Tp 14 s, 0 kn, head seas, cos-2s s = 10, exposure 1 h).

These figures are of the 1.5-DOF model (simulate_statistics' default). The tests
(tests/test_exposure.py) make the same comparisons with the cube's model "hp", 64 realisations
each and p at 22 deg, near the median maximum in that model.

Run:  python validation/exposure_checks.py [--realizations 40]
"""

from __future__ import annotations

import argparse
import math

from polarguide.risk import zones
from polarguide.sea.shortcrested import WaveSystem
from polarguide.roll.simulate import simulate_statistics


def line(label, r):
    n = len(r["realizations"])
    parts = []
    for p in r["p_exceed"]:
        k = round(p["p"] * n)
        lo = float(zones.clopper_pearson_lower(k, n))
        parts.append(f"p({p['threshold_deg']:g} deg) {k}/{n} [{lo:.2f}, {p['p_upper']:.2f}]")
    print(f"{label:34s} " + "  ".join(parts) + f"  MPM {r['most_probable_max_deg']:.1f} deg")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--realizations", type=int, default=40)
    a = ap.parse_args()
    sea = [WaveSystem(9.0, 14.0, 180.0, spreading_s=10.0)]
    kw = dict(realizations=a.realizations, exposure_h=1.0, thresholds_deg=(15.0, 25.0))
    print("90 % one-sided Clopper-Pearson intervals in brackets")
    for phi in (0.0, 0.01, 5.0):
        line(f"start {phi:g} deg, warm-up 1800 s", simulate_statistics(
            "demo", "full load", 1.0, sea, 0.0, initial_roll_deg=phi, **kw))
    for warm in (600.0, 1800.0, 3600.0):
        for phi in (0.0, 5.0):
            line(f"warm-up {warm:g} s, start {phi:g} deg", simulate_statistics(
                "demo", "full load", 1.0, sea, 0.0, warmup_s=warm, initial_roll_deg=phi,
                seed=7, **kw))
    for dt in (0.25, 0.5):
        line(f"dt {dt:g} s", simulate_statistics("demo", "full load", 1.0, sea, 0.0, dt_s=dt,
                                                 seed=21, **kw))
    line("long-crested, start 0 deg", simulate_statistics(
        "demo", "full load", 1.0, [WaveSystem(9.0, 14.0, 180.0, spreading_s=math.inf)], 0.0,
        **dict(kw, realizations=4)))


if __name__ == "__main__":
    main()
