"""'Assess this sea now': a live multi-realisation simulation of the combined
sea at the own course and speed and at the recommended alternatives, classified by the cube's
zone rule, clearly marked live, within a time budget."""

from __future__ import annotations

import math
import time

import numpy as np
import pytest

from polarguide.guidance import live
from polarguide.errors import InputError
from polarguide.risk.zones import CAUTION, DANGER, NO_DATA, SAFE, Thresholds, clopper_pearson_upper

THR = Thresholds(15.0, 25.0, exposure_h=1.0)


class FakeSim:
    """Stand-in of simulate_statistics: exceedances grow as the heading nears head seas, and
    the calls are recorded."""

    def __init__(self, delay_s=0.0):
        self.calls = []
        self.delay_s = delay_s

    def __call__(self, ship, loading, gm_m, systems, speed_kn, *, realizations, exposure_h,
                 seed, thresholds_deg, confidence, model="1.5dof"):
        self.calls.append({"systems": systems, "speed_kn": speed_kn, "n": realizations,
                           "exposure_h": exposure_h, "thresholds": thresholds_deg,
                           "model": model})
        if self.delay_s:
            time.sleep(self.delay_s)
        mu = abs(systems[0].heading_deg)
        k = {15.0: 0, 25.0: 0}
        if mu > 150:
            k = {15.0: realizations, 25.0: realizations // 2}
        elif mu > 120:
            k = {15.0: 5, 25.0: 0}
        return {"p_exceed": [{"threshold_deg": t, "p": k[t] / realizations,
                              "p_upper": float(clopper_pearson_upper(k[t], realizations,
                                                                     confidence))}
                             for t in thresholds_deg],
                "p_capsize": 0.0, "most_probable_max_deg": 10.0 + mu / 10,
                "realizations": [{"max_roll_deg": 1.0, "capsized": False}] * realizations}


@pytest.mark.regression
def test_signed_heading_convention():
    assert live.signed_wave_heading_deg(0.0, 0.0) == pytest.approx(180.0)      # head seas
    assert live.signed_wave_heading_deg(0.0, 90.0) == pytest.approx(90.0)      # from stbd
    assert live.signed_wave_heading_deg(0.0, 270.0) == pytest.approx(-90.0)    # from port
    assert live.signed_wave_heading_deg(0.0, 180.0) == pytest.approx(0.0)      # following
    assert live.signed_wave_heading_deg(90.0, 135.0) == pytest.approx(135.0)   # bow, stbd


@pytest.mark.regression
def test_assess_now_classifies_each_point_with_the_cube_rule():
    sim = FakeSim()
    pts = [("own ship", 0.0, 12.0), ("option 1", 40.0, 12.0), ("option 2", 90.0, 12.0)]
    res = live.assess_now("demo", "full load", 1.5, [(4.0, 10.0, 0.0), (2.0, 16.0, 30.0)],
                          pts, THR, realizations=22, spreading_s=math.inf, simulate=sim)
    assert res.ok and [p.zone for p in res.points] == [DANGER, CAUTION, SAFE]
    assert "LIVE ASSESSMENT" in res.message and "not from the cube" in res.message
    c = sim.calls[0]
    assert len(c["systems"]) == 2 and c["n"] == 22 and c["exposure_h"] == 1.0
    assert c["thresholds"] == (15.0, 25.0)
    assert c["systems"][1].heading_deg == pytest.approx(150.0)     # swell from 030, stbd bow
    assert math.isinf(c["systems"][0].spreading)
    rows = live.result_rows(res)
    assert rows[0][3] == "DANGER" and "at most" in rows[0][4]


@pytest.mark.regression
def test_budget_leaves_points_not_assessed_never_safe():
    ticks = iter(np.arange(0.0, 1000.0, 40.0))
    res = live.assess_now("demo", "full load", 1.5, [(4.0, 10.0, 0.0)],
                          [("own ship", 0.0, 12.0), ("option 1", 90.0, 12.0),
                           ("option 2", 120.0, 12.0)], THR, budget_s=90.0,
                          simulate=FakeSim(), clock=lambda: float(next(ticks)))
    zones = [p.zone for p in res.points]
    assert zones[0] != NO_DATA and NO_DATA in zones and SAFE not in zones[zones.index(NO_DATA):]
    assert "budget" in live.result_rows(res)[-1][4]


@pytest.mark.regression
def test_bad_sea_gives_a_message_not_a_traceback():
    res = live.assess_now("demo", "full load", 1.5, [(-1.0, 10.0, 0.0)],
                          [("own ship", 0.0, 12.0)], THR, simulate=FakeSim())
    assert not res.ok and "hs_m" in res.message
    assert res.points[0].zone == NO_DATA


pn = pytest.importorskip("panel")


@pytest.fixture(scope="module")
def dash():
    from polarguide.dashboard.app import build_dashboard

    return build_dashboard("demo", initial={"course_deg": 0.0, "wave_from_deg": 0.0,
                                            "speed_kn": 12.0, "hs_m": 8.0, "tp_s": 12.0})


@pytest.mark.regression
def test_dashboard_live_assessment_and_staleness(dash):
    sim = FakeSim()
    dash.swell_hs.value, dash.swell_tp.value, dash.swell_dir.value = 2.0, 16.0, 30.0
    status = str(dash.status.object)
    assert "second wave system" in status and "first system alone" in status
    res = dash.live_assessment(simulate=sim)
    assert res.ok and res.points[0].label == "own ship"
    assert len(res.points) == 1 + min(len(dash.advice.options), 4)
    assert len(sim.calls[0]["systems"]) == 2
    # the live zones come from the cube's own model (the demo cube's: "hp")
    assert {c["model"] for c in sim.calls} == {dash.guide.attrs["model"]} == {"hp"}
    dash.show_live(res)
    html = str(dash.live_result.object)
    assert "data-live='done'" in html and "LIVE ASSESSMENT" in html and "zone (live)" in html
    dash.speed.value = 10.0                                # any input change: out of date
    assert "OUT OF DATE" in str(dash.live_result.object)
    old = res
    dash.show_live(old)                                    # a result for old inputs is refused
    assert "DISCARDED" in str(dash.live_result.object)
    dash.swell_hs.value = None
    assert "second wave system" not in str(dash.status.object) or "incomplete" in str(
        dash.status.object)


@pytest.mark.regression
@pytest.mark.slow
def test_live_assessment_real_simulation_within_budget():
    """Measured: the real 1.5-DOF simulation of swell + wind sea at own ship and options
    (a demo-cube point in caution with three recommended changes)."""
    pytest.importorskip("numba")
    from polarguide.dashboard.app import build_dashboard

    from polarguide.cube import query
    from cube_points import point_with_options

    ini = point_with_options(query.load_guide("demo"))
    if ini is None:
        pytest.skip("the demo cube has no point in caution or danger with two safe changes")
    dash = build_dashboard("demo", initial=ini)
    assert len(dash.advice.options) >= 2
    dash.swell_hs.value, dash.swell_tp.value, dash.swell_dir.value = 2.5, 16.0, 20.0
    t0 = time.perf_counter()
    res = dash.live_assessment()
    took = time.perf_counter() - t0
    assert res.ok, res.message
    assert res.points[0].zone != NO_DATA
    assert took < live.DEFAULT_BUDGET_S + 30.0, took      # one point may start near the end
    print(f"live assessment: {len(res.points)} points, {took:.1f} s; {res.message}")
    with pytest.raises(InputError):
        from polarguide.sea.shortcrested import WaveSystem
        WaveSystem(1.0, 10.0, 200.0)


@pytest.mark.regression
def test_every_option_is_assessed_within_the_budget_with_progress():
    """The own ship uses most of the budget: the options share the rest with fewer
    realisations (never below the floor), each is assessed, and progress is reported."""
    now = [0.0]

    def clock():
        return now[0]

    sim = FakeSim()

    def slow(*a, **k):               # 0.5 s of the fake clock per realisation
        now[0] += 0.5 * k["realizations"]
        return sim(*a, **k)
    seen = []
    pts = [("own ship", 0.0, 12.0), ("option 1", 40.0, 12.0), ("option 2", 90.0, 12.0),
           ("option 3", 120.0, 12.0)]
    res = live.assess_now("demo", "full load", 1.5, [(4.0, 10.0, 0.0)], pts, THR,
                          realizations=22, budget_s=30.0, simulate=slow, clock=clock,
                          progress=lambda d, n, e: seen.append((d, n, e)))
    assert [p.zone != NO_DATA for p in res.points] == [True] * 4
    assert res.points[0].realizations == 22
    assert all(live.MIN_OPTION_REALIZATIONS <= p.realizations < 22 for p in res.points[1:])
    assert seen[0] == (0, 4, 0.0) and [d for d, _, _ in seen] == [0, 1, 2, 3, 4]
    assert res.elapsed_s <= 30.0 + 0.5 * live.MIN_OPTION_REALIZATIONS
    rows = live.result_rows(res)
    assert "realisations" in rows[1][4] and "realisations" not in rows[0][4]


@pytest.mark.regression
def test_prepare_and_readiness(monkeypatch):
    calls = []
    import polarguide.roll.simulate as simulate

    monkeypatch.setattr(simulate, "simulate_statistics", lambda *a, **k: calls.append(k))
    key = ("ship-for-readiness", "full load", "hp")
    assert live.readiness(*key) == ("cold", 0.0)
    import polarguide.ship.model as model
    monkeypatch.setattr(model, "load_ship", lambda s: object())
    monkeypatch.setattr(model, "Ship", type("Ship", (), {}))
    live.prepare(*key)
    assert live.readiness(*key)[0] == "ready" and calls and calls[0]["model"] == "hp"
    assert live.prepare(*key) == 0.0 and len(calls) == 1          # once per process
