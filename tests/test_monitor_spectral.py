"""Roll period and GM check.

Independent check: the period of a linear oscillator driven by white noise (its natural period
is known in closed form), and the coverage of the stated uncertainty on records other than those
its factor was calibrated on. Regression: the GM relations invert the package's own forward
formulas (polarguide.hydro.damping.imo_roll_period, whose coefficient is the same recalled
constant, and natural_roll_period), and the GM check on the demo ship's simulated rolling.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import signal

from polarguide.hydro import damping
from polarguide.monitor import spectral as P


def oscillator_roll(t_n=25.0, zeta=0.05, duration=900.0, fs=4.0, seed=0, sd_deg=3.0):
    """Roll of phi'' + 2 zeta w phi' + w^2 phi = white noise (discretised exactly)."""
    w = 2 * math.pi / t_n
    sys_c = signal.lti([1.0], [1.0, 2 * zeta * w, w * w])
    t = np.arange(0, duration + 300, 1 / fs)
    u = np.random.default_rng(seed).standard_normal(t.size)
    _, y, _ = signal.lsim(sys_c, u, t)
    y = y[int(300 * fs):]
    return t[: y.size], np.radians(sd_deg) * y / y.std()


@pytest.mark.independent
def test_period_of_a_linear_oscillator_within_its_uncertainty():
    """Out of sample: spectral.UNCERTAINTY_FACTOR was calibrated on this oscillator with seeds
    0..29, so the coverage is checked on seeds 1000..1059, which played no part in it."""
    t_n, zeta = 25.0, 0.05
    t_d = t_n / math.sqrt(1 - zeta ** 2)      # the spectral peak of a damped oscillator
    z = []
    for seed in range(1000, 1060):
        t, r = oscillator_roll(t_n, zeta, seed=seed)
        e = P.roll_period(t, r, window_s=600.0)
        # 15 roll cycles: a rough record; measured at most 7.9 % off over seeds 1000..1099
        assert e.period_s == pytest.approx(t_n, rel=0.15)
        assert e.period_sd_s > 0
        z.append((e.period_s - t_d) / e.period_sd_s)
    z = np.abs(z)
    # the stated uncertainty covers the scatter: about 95 % within 2 sigma is the aim; measured
    # 100 % with median |z| 0.38 (a Gaussian with the right sigma gives 0.67: the stated
    # uncertainty is conservative out of sample). 0.9 is 2 binomial sigma below 95 % for 60 records.
    assert np.mean(z <= 2.0) >= 0.9 and np.median(z) < 0.8


@pytest.mark.regression
def test_gm_relations_invert_the_forward_formulas():
    b, d, lwl, gm = 40.0, 12.0, 255.0, 1.5
    t = float(damping.imo_roll_period(b, d, lwl, gm))
    assert P.gm_from_period_imo(t, b, d, lwl) == pytest.approx(gm, rel=1e-12)
    assert P.imo_roll_coefficient(b, d, lwl) == pytest.approx(
        float(damping.imo_roll_coefficient(b, d, lwl)), rel=1e-12)
    mass, kxx = 7.5e7, 15.6
    a44 = 0.2 * mass * kxx ** 2
    t2 = float(damping.natural_roll_period(mass, gm, kxx, a44))
    assert P.gm_from_period_model(t2, mass * kxx ** 2 + a44, mass) == pytest.approx(gm, rel=1e-12)


@pytest.mark.equivalence
def test_ship_roll_data_uses_the_roll_models_inertia():
    """The GM check's natural-period model is the one the roll simulations use."""
    from polarguide.roll import simulate as S
    from polarguide.ship.model import load_ship

    ship = load_ship("demo")
    sd = P.ShipRollData.from_ship(ship, "full load", 2.0)
    p = S.roll_parameters(ship, S.loading_model(ship, "full load"), 2.0, 0.0)
    assert sd.inertia_kgm2 == pytest.approx(p.inertia_kg_m2, rel=1e-9)
    assert sd.natural_period_s == pytest.approx(p.natural_period_s, rel=1e-9)
    assert P.gm_from_period_model(sd.natural_period_s, sd.inertia_kgm2, sd.mass_kg) == \
        pytest.approx(2.0, rel=1e-9)


@pytest.mark.regression
def test_gm_check_flags_disagreement_only_beyond_uncertainty():
    sd = P.ShipRollData("x", gm_m=1.5, mass_kg=7.5e7, inertia_kgm2=1.2 * 7.5e7 * 15.6 ** 2,
                        breadth_m=40.0, draft_m=12.0, lwl_m=255.0, natural_period_s=28.0)
    t_true = 2 * math.pi * math.sqrt(sd.inertia_kgm2 / (sd.mass_kg * 9.80665 * 1.5))
    ok = P.gm_check(P.PeriodEstimate(t_true, 0.3, t_true, 3.0, 600, 5), sd)
    assert not ok.disagree and ok.gm_model_m == pytest.approx(1.5, rel=1e-3)
    off = P.gm_check(P.PeriodEstimate(t_true * 1.2, 0.3, t_true, 3.0, 600, 5), sd)
    assert off.disagree and "CHECK GM" in off.message
    flagged = P.gm_check(P.PeriodEstimate(t_true * 1.2, 0.3, t_true, 3.0, 600, 5,
                                          ["forced roll dominates"]), sd)
    assert not flagged.disagree and "not judged" in flagged.message


@pytest.mark.regression
def test_forced_roll_is_flagged_not_taken_for_the_natural_period():
    """Roll purely at the encounter period (pitch has the same period) gives no natural peak."""
    t = np.arange(0, 900, 0.25)
    roll = np.radians(2.0) * np.sin(2 * np.pi * t / 11.0) + np.radians(0.05) * \
        np.random.default_rng(1).standard_normal(t.size)
    pitch = np.radians(1.0) * np.sin(2 * np.pi * t / 11.0 + 0.3)
    e = P.roll_period(t, roll, pitch_rad=pitch)
    assert e.quality, e


@pytest.mark.regression
@pytest.mark.slow
def test_gm_check_on_simulated_rolling_of_the_demo_ship():
    """Regression: bow-quartering seas where the natural roll shows beside the forced roll."""
    from support import monitor_synthetic as Y
    from polarguide.ship.model import load_ship

    ship = load_ship("demo")
    sd = P.ShipRollData.from_ship(ship, "full load")
    rng = np.random.default_rng(3)
    good = 0
    for r in Y.irregular_records(ship, "full load", None, 4.0, 12.0, 12.0, 120.0, range(6), 600):
        r = r.with_noise(rng)
        e = P.roll_period(r.t_s, r.roll_rad, pitch_rad=r.pitch_rad, heave_m=r.heave_m)
        g = P.gm_check(e, sd)
        if "no clear natural roll peak" in e.quality:
            continue
        good += 1
        assert e.period_s == pytest.approx(sd.natural_period_s, rel=0.03)
        assert g.gm_model_m == pytest.approx(sd.gm_m, rel=0.06)
        assert not g.disagree
    assert good >= 3
