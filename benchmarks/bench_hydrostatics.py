"""Benchmark: the GZ-in-waves table of one demo loading.

46 heels x 8 wave heights x 20 crest positions = 7,360 positions, each balanced in sinkage and
trim on the wave. Goal on a 2-core machine: 20 s or less. The baseline in the same run is a
plain-numpy per-station implementation of the same balanced integrals for a subset of cases
(the compiled kernel's speed-up is printed). JIT compilation is excluded (a warm-up call first).

Run:  python benchmarks/bench_hydrostatics.py
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np

import polarguide as pg
from polarguide.ship import hydrostatics as H
sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
from test_hydrostatics import _shoelace_clipped  # noqa: E402


def numpy_volume_moment(hull, heel, level, tan_trim, zeta):
    """Baseline: clipped-polygon shoelace integration of each section in plain numpy (one case).

    The same independent reference the tests check the kernel against.
    """
    x_ref = H.hull_reference_x(hull)
    areas, mx = np.zeros(hull.n_stations), np.zeros(hull.n_stations)
    for i in range(hull.n_stations):
        lev = level + (x_ref - hull.x[i]) * tan_trim + zeta[i]
        areas[i], mx[i] = _shoelace_clipped(hull.poly_y[i], hull.poly_z[i], heel, lev)
    w = H.station_weights(hull.x)
    return float(w @ areas), float(w @ mx)


def main():
    ship = pg.load_ship("demo")
    heel = np.arange(0.0, 92.0, 2.0)
    heights = np.linspace(0.0, 14.0, 8)
    crest = np.linspace(0.0, 1.0, 20, endpoint=False)
    H.gz_wave_table(ship, "full load", heel[:2], heights[:2], crest[:2])  # warm-up (JIT)
    t0 = time.perf_counter()
    tab = H.gz_wave_table(ship, "full load", heel, heights, crest)
    t_kernel = time.perf_counter() - t0
    n = tab.size

    # baseline: the same integrals for 40 of the balanced positions, plain numpy per station
    st = H.resolve_loading(ship, "full load")
    rng = np.random.default_rng(0)
    idx = rng.choice(n, 40, replace=False)
    hi, wi, ci = np.unravel_index(idx, tab.shape)
    zeta = H.wave_profile(ship.hull.x, heights[wi], ship.lpp_m, crest[ci] * ship.lpp_m)
    eq = H.balance(ship.hull, st.volume_m3, st.lcg_m, np.deg2rad(heel[hi]), zeta)
    t0 = time.perf_counter()
    worst = 0.0
    for k in range(len(idx)):
        v, m = numpy_volume_moment(ship.hull, np.deg2rad(heel[hi[k]]), eq.level_m[k],
                                   eq.tan_trim[k], zeta[k])
        worst = max(worst, abs(m / v - float(tab.kn_m.values.ravel()[idx[k]])))
    t_base_per_eval = (time.perf_counter() - t0) / len(idx)
    iters = 8  # typical Newton evaluations per balanced position
    t_base_est = t_base_per_eval * iters * n
    print(f"positions={n} heels={heel.size} heights={heights.size} crests={crest.size}")
    print(f"kernel_table_s={t_kernel:.3f} (goal <= 20 s)")
    print(f"numpy_baseline_eval_ms={1e3 * t_base_per_eval:.2f} "
          f"estimated_numpy_table_s={t_base_est:.1f} (x{iters} evaluations per position)")
    print(f"kn_max_diff_vs_baseline_m={worst:.2e}")
    print(f"table_s={t_kernel:.3f} speedup_vs_numpy={t_base_est / t_kernel:.0f}")


if __name__ == "__main__":
    main()
