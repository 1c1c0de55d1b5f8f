"""Benchmark: a full SGISC Level 2 check (C1 + C2) of the demo ship, per loading.

C2 is the expensive part: KN tables over 25 heels x ~25 wave heights x 16 crest phases, balanced
in sinkage and trim, then 197 sea states x 7 speed/heading conditions = 1,379 roll simulations of
100 natural roll periods each (1.5-DOF, numba). Goal on a 2-core machine: 5 minutes or less for
the full check. JIT compilation is excluded (a warm-up call first).

The baseline in the same run is the KN-table stage done with
:func:`polarguide.ship.hydrostatics.kn_wave_table` (every position balanced from the even-keel guess)
instead of the heel-by-heel continuation of :func:`polarguide.rules.sgisc.kn_wave_tables`; the two
agree to 1e-9 m and the speed-up is printed.

Run:  python benchmarks/bench_criteria.py
"""

from __future__ import annotations

import math
import time

import numpy as np

import polarguide as pg
from polarguide.rules import abs_guide
from polarguide.rules import sgisc
from polarguide.rules import stability
from polarguide.rules import tables as tables_mod
from polarguide.ship import hydrostatics as H
GOAL_S = 300.0


def main():
    ship = pg.load_ship("demo")
    cells = np.zeros((17, 18), bool)
    cells[5, 8] = True
    sgisc.level2_c2(ship, "full load", cells=cells, conditions=[0], duration_roll_periods=2)  # JIT
    abs_guide.abs_susceptibility(ship, "full load")
    total = 0.0
    for loading in ("full load", "light load"):
        t0 = time.perf_counter()
        c1 = sgisc.level2_c1(ship, loading)
        t1 = time.perf_counter()
        c2 = sgisc.level2_c2(ship, loading)
        t2 = time.perf_counter()
        l1 = sgisc.level1(ship, loading)
        ab = abs_guide.abs_susceptibility(ship, loading)
        t3 = time.perf_counter()
        total += t3 - t0
        print(f"{loading!r}: C1 {c1.c1:.4f} in {t1 - t0:.2f} s; C2 {c2.c2:.4f} in {t2 - t1:.2f} s;"
              f" Level 1 + ABS {t3 - t2:.2f} s  (Level 1 ratio {l1.ratio:.3f} vs R_PR "
              f"{l1.r_pr:.3f}; ABS {'susceptible' if ab.susceptible else 'not susceptible'})")

    # KN-table stage against the baseline (same grid as level2_c2 uses for the full load)
    st = H.resolve_loading(ship, "full load")
    tab = tables_mod.rec34_table()
    mask = tab.occurrence > 0
    hs, tz = np.meshgrid(tab.hs_m, tab.tz_s, indexing="ij")
    h_max = float(sgisc.effective_wave_heights(ship.lpp_m, hs[mask], tz[mask]).max())
    heights = np.arange(int(math.ceil(h_max / stability.C2_HEIGHT_STEP_M)) + 2) * stability.C2_HEIGHT_STEP_M
    heel = np.arange(0.0, stability.C2_HEEL_MAX_DEG + stability.C2_HEEL_STEP_DEG / 2, stability.C2_HEEL_STEP_DEG)
    crest = np.arange(stability.C2_CREST_NODES) / stability.C2_CREST_NODES
    t0 = time.perf_counter()
    kn = sgisc.kn_wave_tables(ship, st, np.radians(heel), heights, crest)
    t_cont = time.perf_counter() - t0
    t0 = time.perf_counter()
    kn_b, conv, _ = H.kn_wave_table(ship.hull, st.volume_m3, st.lcg_m, heel, heights, crest,
                                    ship.lpp_m, ship.lpp_m)
    t_base = time.perf_counter() - t0
    print(f"KN tables {kn.size} positions: continuation {t_cont:.2f} s, baseline "
          f"kn_wave_table {t_base:.2f} s (x{t_base / t_cont:.1f}); max |difference| "
          f"{np.abs(kn - kn_b).max():.1e} m")
    print(f"full Level 2 check (C1 + C2 + Level 1 + ABS), both demo loadings: {total:.1f} s "
          f"(goal <= {GOAL_S:.0f} s per ship: {'met' if total <= GOAL_S else 'NOT met'})")


if __name__ == "__main__":
    main()
