"""Parametric-roll onset detector: alarm logic (acknowledge, self-clearing), features on clean
signals, and the goals on a reduced set of the benchmark's simulated records (regression on the
project's own simulations; the full figures come from benchmarks/bench_monitor.py)."""

from __future__ import annotations

import numpy as np
import pytest

from polarguide.monitor import detector as D
from support import monitor_evaluate as E

# the alarm logic, the features against the package's own thresholds, and the goals on the project's
# own simulations
pytestmark = pytest.mark.regression


def test_alarm_logic_acknowledge_and_clear():
    a = D.AlarmLogic()
    t = 0.0
    while a.state == "normal":
        t += D.STEP_S
        a.update(t, D.CUSUM_DRIFT + 1.0)
        assert t < 60
    assert a.state == "alarm" and a.raised_at_s == t
    assert a.acknowledge() == "acknowledged" and a.active
    # condition gone: clears after the CUSUM has been zero for CLEAR_S
    t_gone = t
    while a.active:
        t += D.STEP_S
        a.update(t, 0.0)
        assert t - t_gone < 200
    assert a.state == "normal" and t - t_gone >= D.CLEAR_S
    # a new onset alarms again (not silenced by the old acknowledgement)
    for _ in range(20):
        t += D.STEP_S
        a.update(t, D.CUSUM_DRIFT + 1.0)
    assert a.state == "alarm"


def _signals(ratio, grow=True, n_s=240.0, fs=2.0, t_r=26.0, seed=0):
    t = np.arange(0, n_s, 1 / fs)
    rng = np.random.default_rng(seed)
    amp = np.radians(2.0) * (np.exp(t / 150) if grow else 1.0)
    roll = amp * np.cos(2 * np.pi * t / t_r) + np.radians(0.1) * rng.standard_normal(t.size)
    pitch = np.radians(1.5) * np.cos(2 * np.pi * ratio * t / t_r + 0.7) + \
        np.radians(0.05) * rng.standard_normal(t.size)
    return roll, pitch


def test_features_separate_parametric_from_synchronous():
    """Closed-form signals: roll at half the pitch frequency (phase locked) vs at the same one."""
    r, p = _signals(2.0)
    f = D.window_features(r, p)
    assert f.coupling[0] > 0.8 and f.forced_share[0] < 0.02
    assert abs(f.peak_ratio[0] - 1) < 0.05 and f.coherence[0] > 0.6
    assert f.evidence()[0] > D.CUSUM_DRIFT
    r, p = _signals(1.0)
    f = D.window_features(r, p)
    assert f.forced_share[0] > 0.8 and f.evidence()[0] == 0.0
    r, p = _signals(3.0)
    assert D.window_features(r, p).evidence()[0] == 0.0


@pytest.mark.slow
def test_goals_on_a_reduced_set():
    """Reduced benchmark on sea seeds not used for tuning: goals >= 90 % and <= 1 / 24 h."""
    from polarguide.ship.model import load_ship

    ship = load_ship("demo")
    par = [c for c in E.PARAMETRIC_CONDITIONS if c[1] in (1.0, 1.25) and c[2] == 12.0]
    res = E.measure(ship, seeds_parametric=range(200, 202), seeds_false=range(200, 202),
                    parametric=par, synchronous=E.SYNCHRONOUS_CONDITIONS[:3],
                    non_resonant=E.NON_RESONANT_CONDITIONS[:3], seed=2)
    p = res["parametric"]
    assert p["episodes"] >= 3
    assert p["detection_fraction"] >= 0.9, p
    assert p["lead_half_median_s"] > 30.0
    hours = res["synchronous"]["hours"] + res["non_resonant"]["hours"]
    fa = res["synchronous"]["false_alarms"] + res["non_resonant"]["false_alarms"]
    assert hours >= 5.9
    # <= 1 per 24 h; over these 6 h any alarm would exceed it
    assert fa == 0, res
