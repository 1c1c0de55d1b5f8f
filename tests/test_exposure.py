"""Exposure statistics (polarguide.risk.exposure, the Clopper-Pearson bounds of polarguide.risk.zones) and
the properties the zones rely on: the sea alone rolls the ship at 180 deg, the statistics do not
depend on the starting heel, and they converge in run length and in the number of realisations.

Independent checks: the bounds against closed forms (k = 0, k = n) and against inverting the
binomial CDF by bisection; the most probable maximum against the Gumbel mode. The simulation
checks run the cube's model ("hp") and compare it with itself under changed starts, warm-ups, time
steps and counts (regression checks of the method's own premises): each holds within the
confidence intervals the method states (not a frozen regression value).

Power: two binomial estimates from n realisations each "disagree" when their two-sided 90 %
Clopper-Pearson intervals do not overlap. Telling p = 0.5 from p = 0.25 that way has a power of
38 % at n = 24, 71 % at n = 48 and 84 % at n = 64 (exact binomial sums; the false-alarm rate at
p = 0.5 on both sides is 3-5 %). The checks compare p at 22 deg, near the median of the maxima
(about 22 deg in this sea), where p is near 0.5 and an estimate carries most information; the
zone thresholds 15 and 25 deg sit where p is near 1 and 0.1 in this sea and would tell little.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import optimize, stats

from polarguide.risk import exposure

from polarguide.risk import zones
from polarguide.sea.shortcrested import WaveSystem
from polarguide.roll.simulate import simulate_statistics


@pytest.mark.independent
@pytest.mark.parametrize("n", [1, 4, 9, 22, 50])
@pytest.mark.parametrize("conf", [0.8, 0.9, 0.95])
def test_clopper_pearson_closed_forms_and_binomial_inversion(n, conf):
    """Clopper-Pearson bounds against their closed forms at k = 0 and k = n and against scipy's
    binomial CDF inverted by bisection."""
    assert zones.clopper_pearson_upper(0, n, conf) == pytest.approx(1 - (1 - conf) ** (1 / n))
    assert zones.clopper_pearson_lower(n, n, conf) == pytest.approx((1 - conf) ** (1 / n))
    assert zones.clopper_pearson_upper(n, n, conf) == 1.0
    assert zones.clopper_pearson_lower(0, n, conf) == 0.0
    for k in range(1, n):
        # p_u solves P(X <= k | n, p_u) = 1 - conf; p_l solves P(X >= k | n, p_l) = 1 - conf
        pu = optimize.brentq(lambda p: stats.binom.cdf(k, n, p) - (1 - conf), 1e-12, 1 - 1e-12)
        pl = optimize.brentq(lambda p: stats.binom.sf(k - 1, n, p) - (1 - conf), 1e-12,
                             1 - 1e-12)
        assert zones.clopper_pearson_upper(k, n, conf) == pytest.approx(pu, rel=1e-7)
        assert zones.clopper_pearson_lower(k, n, conf) == pytest.approx(pl, rel=1e-7)


@pytest.mark.regression
def test_clear_safe_needs_22_event_free_realisations_at_the_defaults():
    n = zones.realizations_for_clear_safe()
    assert n == 22
    assert zones.clopper_pearson_upper(0, n) < zones.DEFAULT_P_LIMIT
    assert zones.clopper_pearson_upper(0, n - 1) >= zones.DEFAULT_P_LIMIT


@pytest.mark.independent
def test_upper_bound_covers_the_true_probability_at_its_confidence():
    """Coverage of the one-sided 90 % bound, 4000 binomial experiments: at least 90 %."""
    rng = np.random.default_rng(7)
    for p_true, n in ((0.05, 22), (0.3, 9), (0.1, 40)):
        k = rng.binomial(n, p_true, 4000)
        cover = np.mean(zones.clopper_pearson_upper(k, n, 0.9) >= p_true)
        assert cover >= 0.9


@pytest.mark.independent
def test_most_probable_maximum_is_the_gumbel_mode():
    """The most probable maximum of Gumbel samples (scipy) against the distribution's mode."""
    rng = np.random.default_rng(3)
    x = stats.gumbel_r.rvs(loc=12.0, scale=2.0, size=20000, random_state=rng)
    assert exposure.most_probable_maximum(x) == pytest.approx(12.0, abs=0.1)


@pytest.mark.regression
def test_exceedance_counts_treat_capsize_and_missing_runs():
    roll = np.array([[5.0, 20.0, 30.0, np.nan], [1.0, 2.0, 3.0, 4.0]])
    cap = np.array([[False, False, True, False], [False, False, False, True]])
    k, n, nc = exposure.exceedance_counts(roll, cap, [15.0, 25.0, 89.0])
    assert n.tolist() == [3, 4] and nc.tolist() == [1, 1]
    assert k.tolist() == [[2, 1, 1], [1, 1, 1]]
    st = exposure.summarise(roll, cap, [15.0, 25.0], 0.9, 60.0)
    assert st["p"][0].tolist() == pytest.approx([2 / 3, 1 / 3])
    assert np.all(st["p_upper"] >= st["p"])


@pytest.mark.regression
def test_verdict_unclear_where_the_interval_straddles_the_limit():
    assert exposure.verdict_unclear(0, 4)          # 0/4: upper bound 0.44
    assert not exposure.verdict_unclear(0, 22)     # clear: below the limit
    assert not exposure.verdict_unclear(4, 4)      # clear: lower bound 0.56
    assert exposure.verdict_unclear(1, 22)


# ---------------------------------------------------------------------------------------------
# the demo ship in a head sea near parametric resonance (full load, GM 1.0 m, T_phi ~ 34 s,
# Hs 9 m, Tp 14 s, 0 kn), in the cube's roll model

HEAD = dict(loading="full load", gm_m=1.0, speed_kn=0.0, thresholds_deg=(15.0, 22.0, 25.0),
            model="hp")
N_AGREE = 64          # realisations per estimate: power 84 % for p = 0.5 against 0.25 (above)


def _stats(spreading=10.0, **kw):
    args = dict(HEAD)
    args.update(kw)
    return simulate_statistics("demo", args.pop("loading"), args.pop("gm_m"),
                               [WaveSystem(9.0, 14.0, 180.0, spreading_s=spreading)],
                               args.pop("speed_kn"), **args)


def _overlap(a, b, conf=0.9):
    """Two-sided intervals (each side at ``conf``) of two binomial estimates overlap."""
    (ka, na), (kb, nb) = a, b
    lo_a, hi_a = zones.clopper_pearson_lower(ka, na, conf), zones.clopper_pearson_upper(ka, na, conf)
    lo_b, hi_b = zones.clopper_pearson_lower(kb, nb, conf), zones.clopper_pearson_upper(kb, nb, conf)
    return lo_a <= hi_b and lo_b <= hi_a


def _k(res, i=1):       # i = 1: p(22 deg)
    n = len(res["realizations"])
    return int(round(res["p_exceed"][i]["p"] * n)), n


@pytest.mark.regression
@pytest.mark.slow
def test_the_sea_alone_rolls_the_ship_at_180_deg_from_rest():
    """Short-crested: roll grows from rest with no initial heel; long-crested at exactly 180 deg
    there is no roll moment at all, so a run from rest stays upright."""
    short = _stats(realizations=6, exposure_h=0.5, initial_roll_deg=0.0)
    maxima = [r["max_roll_deg"] for r in short["realizations"]]
    assert max(maxima) > 15.0
    assert min(maxima) > 0.5
    long_ = _stats(spreading=math.inf, realizations=2, exposure_h=0.25, initial_roll_deg=0.0)
    assert max(r["max_roll_deg"] for r in long_["realizations"]) < 1e-6


@pytest.mark.regression
@pytest.mark.slow
def test_statistics_do_not_depend_on_the_starting_heel():
    """At rest, 0.01 deg and 5 deg: p(22 deg within 1 h) agree within their 90 % intervals
    (64 realisations each, the same seeds; power 84 % against p = 0.5 vs 0.25)."""
    res = {phi: _stats(realizations=N_AGREE, exposure_h=1.0, initial_roll_deg=phi)
           for phi in (0.0, 0.01, 5.0)}
    ks = {phi: _k(r) for phi, r in res.items()}
    for a in ks:
        for b in ks:
            assert _overlap(ks[a], ks[b]), (ks, a, b)
    # p is mid-range in all three, where the comparison has the power stated: not an agreement
    # on 0 or 1
    assert all(0.25 * n <= k <= 0.75 * n for k, n in ks.values()), ks


@pytest.mark.regression
@pytest.mark.slow
def test_statistics_converge_in_run_length():
    """Warm-ups of 1800 s (the default) and 3600 s give the same p(22 deg) within the intervals
    (the start has leaked out): 64 realisations each, power 84 % against p = 0.5 vs 0.25."""
    by_warm = {w: _k(_stats(realizations=N_AGREE, exposure_h=1.0, warmup_s=w, seed=11))
               for w in (1800.0, 3600.0)}
    assert _overlap(by_warm[1800.0], by_warm[3600.0]), by_warm
    assert all(0.25 * n <= k <= 0.75 * n for k, n in by_warm.values()), by_warm


@pytest.mark.regression
@pytest.mark.slow
def test_statistics_converge_in_the_number_of_realisations():
    """p(22 deg) from the first 16, 32 and 64 of 128 realisations agrees with all 128 within the
    intervals, which shrink. Three nested subsets of one run are compared, so each pair of
    intervals is taken at 99 % per side: at 90 % a subset of 16 falls outside by chance too
    often for a test (5 of 16 against 75 of 128 is 2.2 standard deviations off, not a sign of
    non-convergence)."""
    big = _stats(realizations=2 * N_AGREE, exposure_h=1.0, seed=5)
    k_all = _k(big)
    assert 0.25 * k_all[1] <= k_all[0] <= 0.75 * k_all[1], k_all
    widths = []
    for n in (16, 32, 64):
        maxima = np.array([r["max_roll_deg"] for r in big["realizations"][:n]])
        k = int(np.sum(maxima > 22.0))
        assert _overlap((k, n), k_all, conf=0.99)
        widths.append(zones.clopper_pearson_upper(k, n) - zones.clopper_pearson_lower(k, n))
    assert widths[2] < widths[1] < widths[0]


@pytest.mark.regression
@pytest.mark.slow
def test_cube_time_step_half_a_second_keeps_the_statistics():
    """The cube's dt 0.5 s against the solver's default 0.25 s, same seeds, 64 realisations:
    p(15, 22, 25 deg) within their intervals (power 84 % against p = 0.5 vs 0.25 at 22 deg), and
    most probable maxima within 1.5 deg."""
    a = _stats(realizations=N_AGREE, exposure_h=1.0, dt_s=0.25, seed=21)
    b = _stats(realizations=N_AGREE, exposure_h=1.0, dt_s=0.5, seed=21)
    for i in (0, 1, 2):
        assert _overlap(_k(a, i), _k(b, i))
    assert abs(a["most_probable_max_deg"] - b["most_probable_max_deg"]) < 1.5
