"""Roll driven through dynamic heave and pitch, the cube's "hp" model (polarguide.roll.hproll).

Which checks are independent and which are regression:

* calm water: the table at c = 0 against the 1.5-DOF's KN from the hydrostatics' own balance
  (independent route: free-floating equilibrium per heel);
* the table against the direct strip sums of the sectional table at 300 random off-node points
  (|c0| < 4 m, |c1| < 0.06, |c2|, |c3| < 5 m; independent of the tabulation; the bounds are the
  measured interpolation error with a margin, regression figures: at 2, 10, 20, 40 deg heel
  rms 0.0021, 0.0052, 0.0046, 0.0055 m, max 0.017, 0.025, 0.021, 0.031 m, mean +0.0004,
  +0.0006, +0.0008, -0.0005 m, rms 0.3-1.4 % of the GZ range it spans; the plain simplex, before
  the second-order correction: rms 0.0020, 0.0092, 0.0116, 0.0140 m, mean up to +0.0031 and
  -0.0082 m);
* the numba kernel against the scipy reference (:mod:`support.roll_reference_hproll`, an
  independent implementation of the same equation and interpolation) and parallel = serial;
* xdyn (another code, 6-DOF, nonlinear Froude-Krylov on the hull mesh) in regular head waves of
  length Lpp: the band of parametric roll within 0.3 s of xdyn's and the steady amplitude within
  25 % inside it (the issue's goal), at H 8 m (dt 0.1 s and the cube's 0.5 s) and at H Lpp/60 =
  4.367 m (the cube's dt 0.5 s). Measured when written: H 8 m band [9.61, 12.18] s (dt 0.1 s),
  [9.61, 12.19] s (dt 0.5 s) against xdyn's [9.43, 12.14] s, amplitude +4 % .. +14 % at
  Te 9.75-12 s; H 4.367 m: band from 12.52 s (dt 0.1 s), 12.64 s (dt 0.5 s) against xdyn's
  12.69 s, amplitude -1 % .. 0 % at Te 12.75-12.95 s.
"""

from __future__ import annotations

import math
import sys

import numpy as np
import pytest

import polarguide
from polarguide.ship import hydrostatics as H
from polarguide.roll import hproll
from polarguide.roll.kernels_hproll import _axis_weight
from support.roll_reference_hproll import reference_hproll, simplex_gz
from polarguide.ship.sections import section_tables
from polarguide.roll.heavepitch import fit_shapes

from conftest import REPO, SHARED


@pytest.fixture(scope="module")
def ship():
    return polarguide.load_ship("demo")


@pytest.fixture(scope="module")
def model(ship):
    return hproll.hproll_model(ship, "full load")


@pytest.mark.equivalence
def test_calm_water_table_is_the_calm_gz_curve(ship, model):
    from polarguide.roll.simulate import loading_model

    lm = loading_model(ship, "full load")
    zero = tuple(int(np.argmin(np.abs(model.axis(d)))) for d in range(4))
    assert all(abs(model.axis(d)[zero[d]]) < 1e-9 for d in range(4))
    kn = model.moment_table[zero]
    ja = int(np.argmin(np.abs(lm.amp_axis_m)))
    ref = np.interp(model.heel_axis_rad, lm.heel_axis_rad, lm.kn_effective[:, ja])
    np.testing.assert_allclose(kn, ref, atol=3e-3)
    np.testing.assert_allclose(model.volume_table[zero], 1.0, atol=3e-4)


def _direct_gz(ship, model, kg, c, heel_index):
    """GZ from the sectional table summed over the stations at the fitted levels."""
    tabs = section_tables(ship.hull)
    st = H.resolve_loading(ship, "full load")
    heel = model.heel_axis_rad[heel_index]
    eq = H.balance(ship.hull, st.volume_m3, st.lcg_m, heel, x_ref_m=tabs.x_ref_m)
    xi = tabs.x_m - tabs.x_ref_m
    lev = (eq.level_m - xi * eq.tan_trim)[None, :] + c @ fit_shapes(xi, ship.lpp_m).T
    i = int(round(heel / tabs.heel_step_rad))
    y = np.clip((lev - tabs.level_first_m) / tabs.level_step_m, 0, tabs.n_level - 1.000001)
    j = y.astype(int)
    v = y - j
    s = np.arange(xi.size)[None, :]
    area = tabs.table[s, i, j, 0] * (1 - v) + tabs.table[s, i, j + 1, 0] * v
    s_xi = tabs.table[s, i, j, 1] * (1 - v) + tabs.table[s, i, j + 1, 1] * v
    w = tabs.weights_m
    return ((s_xi * w).sum(1) - kg * math.sin(heel) * (area * w).sum(1)) / st.volume_m3


@pytest.mark.independent
def test_table_matches_the_strip_sums_between_its_nodes(ship, model):
    kg = H.resolve_loading(ship, "full load").kg_m
    gz = model.gz_table(kg)
    rng = np.random.default_rng(3)
    n = 300
    c = np.column_stack([rng.uniform(-4, 4, n), rng.uniform(-0.06, 0.06, n),
                         rng.uniform(-5, 5, n), rng.uniform(-5, 5, n)])
    for heel_index in (1, 5, 10, 20):
        direct = _direct_gz(ship, model, kg, c, heel_index)
        table = simplex_gz(gz.values(), model.first, model.step, model.heel_step_rad, c,
                           np.full(n, model.heel_axis_rad[heel_index]))
        err = table - direct
        assert np.max(np.abs(err)) < 0.04 and np.sqrt(np.mean(err ** 2)) < 0.008, heel_index
        assert abs(err.mean()) < 0.0015, heel_index  # no bias (the plain simplex had 0.003-0.008)
        # the tabulation error is a small part of the GZ variation it resolves
        assert np.sqrt(np.mean(err ** 2)) < 0.02 * np.ptp(direct)


def _relative_sums_per_entry(sections, lev_first, inv_lev_step, weights, h_eq, xi, shapes, c0,
                             c1, c2, c3, volume, out):
    """The table sums in their first formulation: a pass over the stations per table entry;
    kept as the reference of the reordered kernel's bits."""
    n_lev = sections.shape[2]
    for i in range(h_eq.shape[0]):
        for j0 in range(c0.shape[0]):
            for j1 in range(c1.shape[0]):
                for j2 in range(c2.shape[0]):
                    for j3 in range(c3.shape[0]):
                        sn = 0.0
                        sv = 0.0
                        for s in range(xi.shape[0]):
                            lev = (h_eq[i, s] + c0[j0] + c1[j1] * xi[s] + c2[j2] * shapes[0, s]
                                   + c3[j3] * shapes[1, s])
                            j, v = _axis_weight(lev, lev_first, inv_lev_step, n_lev)
                            a0 = sections[s, i, j, 0]
                            x0 = sections[s, i, j, 1]
                            sv += weights[s] * (a0 + v * (sections[s, i, j + 1, 0] - a0))
                            sn += weights[s] * (x0 + v * (sections[s, i, j + 1, 1] - x0))
                        out[j0, j1, j2, j3, i, 0] = sn / volume
                        out[j0, j1, j2, j3, i, 1] = sv / volume


@pytest.mark.equivalence
def test_table_sums_equal_their_per_entry_formulation_bit_for_bit():
    """relative_sums loops over the stations outside a plane of sums (faster); each sum still
    runs over the stations in order, so the table has the bits of a pass per entry (levels
    below, inside and above the sectional table included)."""
    from numba import njit

    from polarguide.roll.kernels_hproll import relative_sums

    rng = np.random.default_rng(8)
    n_st, n_heel, n_lev = 17, 4, 30
    sections = rng.normal(size=(n_st, n_heel, n_lev, 2))
    h_eq = rng.uniform(5.0, 9.0, (n_heel, n_st))
    xi = np.linspace(-100.0, 100.0, n_st)
    shapes = rng.normal(size=(2, n_st))
    weights = rng.uniform(1.0, 8.0, n_st)
    axes = [np.linspace(-8, 8, 5), np.linspace(-0.1, 0.1, 3), np.linspace(-9, 9, 4),
            np.linspace(-9, 9, 6)]
    args = (sections, 0.5, 1.0 / 0.4, weights, h_eq, xi, shapes, *axes, 7.5e4)
    shape = tuple(a.size for a in axes) + (n_heel, 2)
    got = np.empty(shape, np.float32)
    want = np.empty(shape, np.float32)
    relative_sums(*args, got)
    # compiled as the kernel is (FMA contraction allowed, numpy's error model)
    njit(error_model="numpy", fastmath={"contract"})(_relative_sums_per_entry)(*args, want)
    np.testing.assert_array_equal(got, want)


def _drive(n, n_t, dt, seed=0):
    rng = np.random.default_rng(seed)
    t = dt * np.arange(n_t)
    rel = np.empty((n, n_t, 4))
    for d, amp in enumerate((3.0, 0.04, 4.0, 3.0)):
        ph = rng.uniform(0, 2 * np.pi, (n, 1))
        rel[:, :, d] = amp * np.sin(0.45 * t[None, :] + ph) * (1 + 0.2 * np.sin(0.05 * t))[None]
    moment = 2e8 * np.sin(0.23 * t)[None, :] * rng.uniform(0, 1, (n, 1))
    return rel, moment


@pytest.mark.independent
def test_kernel_matches_the_scipy_reference(ship, model):
    """Independent implementation (scipy DOP853, numpy interpolation from the node values).
    RK4 on the piecewise-smooth GZ converges to it: the bound at dt 0.1 s is its discretisation
    error (measured 1.8e-5 rad on the peak), at dt 0.025 s (the same series resampled) 10 times
    smaller."""
    kg = H.resolve_loading(ship, "full load").kg_m
    gz = model.gz_table(kg)
    dt, dur = 0.1, 60.0
    rel, moment = _drive(1, int(dur / dt) + 2, dt, seed=0)
    rel, moment = rel[:1], moment[:1]
    kw = dict(inertia=2.2e10, mass=7.7e7, b1=2e9, b2=1e9, b3=0.0)
    res = hproll.simulate_hproll(gz, model, capsize_angle=1.2, dt=dt, duration=dur, rel=rel,
                                 moment=moment, phi_0=0.05, record=[0], **kw)
    t = dt * np.arange(rel.shape[1])
    fine_t = np.arange(4 * (rel.shape[1] - 1) + 1) * dt / 4
    fine = hproll.simulate_hproll(
        gz, model, capsize_angle=1.2, dt=dt / 4, duration=dur,
        rel=np.stack([np.interp(fine_t, t, rel[0, :, d]) for d in range(4)], -1)[None],
        moment=np.interp(fine_t, t, moment[0])[None], phi_0=0.05, **kw)
    peak, capsized, hist = reference_hproll(gz.values(), model.first, model.step,
                                            model.heel_step_rad, phi_0=0.05, phi_dot_0=0.0,
                                            dt=dt, duration=dur, rel=rel[0], moment=moment[0],
                                            capsize_angle=1.2, **kw)
    assert not capsized and not res.capsized[0]
    assert abs(res.max_roll[0] - peak) < 3e-5
    assert abs(fine.max_roll[0] - peak) < 3e-6
    np.testing.assert_allclose(res.history[0], hist, atol=math.radians(4e-3))
    assert np.ptp(np.degrees(res.history)) > 4.0  # the roll swings through the table


@pytest.mark.independent
def test_kernel_with_a_transverse_slope_matches_the_scipy_reference(ship, model):
    """With the fifth channel (the hull's transverse wave slope) the kernel reads the tables at
    the heels relative to the surface; the scipy reference computes that arm from its own
    definition (free-surface correction at the true heel)."""
    st = H.resolve_loading(ship, "full load")
    fsc = 0.3
    gz = model.gz_table(st.kg_m, fsc)
    dt, dur = 0.1, 60.0
    rel, moment = _drive(1, int(dur / dt) + 2, dt, seed=2)
    t = dt * np.arange(rel.shape[1])
    slope = np.abs(0.14 * np.sin(0.45 * t + 0.3))  # up to 8 deg, through zero
    rel = np.concatenate([rel, slope[None, :, None]], axis=2)
    kw = dict(inertia=2.2e10, mass=7.7e7, b1=2e9, b2=1e9, b3=0.0)
    res = hproll.simulate_hproll(gz, model, capsize_angle=1.2, dt=dt, duration=dur, rel=rel,
                                 moment=moment, phi_0=0.05, record=[0], **kw)
    flat = hproll.simulate_hproll(gz, model, capsize_angle=1.2, dt=dt, duration=dur,
                                  rel=rel[:, :, :4], moment=moment, phi_0=0.05, record=[0], **kw)
    solid = model.gz_table(st.kg_m, 0.0).values()
    peak, capsized, hist = reference_hproll(solid, model.first, model.step,
                                            model.heel_step_rad, phi_0=0.05, phi_dot_0=0.0,
                                            dt=dt, duration=dur, rel=rel[0], moment=moment[0],
                                            capsize_angle=1.2, fsc=fsc, **kw)
    assert not capsized and not res.capsized[0]
    assert abs(res.max_roll[0] - peak) < 3e-5
    np.testing.assert_allclose(res.history[0], hist, atol=math.radians(4e-3))
    # the slope changes the answer well beyond that tolerance
    assert np.max(np.abs(res.history[0] - flat.history[0])) > math.radians(0.05)


@pytest.mark.equivalence
def test_a_zero_slope_channel_gives_the_flat_answer_bit_for_bit(ship, model):
    kg = H.resolve_loading(ship, "full load").kg_m
    rel, moment = _drive(3, 2002, 0.5, seed=5)
    kw = dict(inertia=2.2e10, mass=7.7e7, capsize_angle=1.2, dt=0.5, duration=1000.0,
              moment=moment, b1=1e9, phi_0=0.02)
    a = hproll.simulate_hproll(model.gz_table(kg, 0.2), model, rel=rel, **kw)
    zero = np.concatenate([rel, np.zeros(rel.shape[:2] + (1,))], axis=2)
    b = hproll.simulate_hproll(model.gz_table(kg, 0.2), model, rel=zero, **kw)
    np.testing.assert_array_equal(a.max_roll, b.max_roll)


@pytest.mark.equivalence
def test_parallel_equals_serial_bit_for_bit(ship, model):
    kg = H.resolve_loading(ship, "full load").kg_m
    rel, moment = _drive(6, 2002, 0.5, seed=4)
    kw = dict(inertia=2.2e10, mass=7.7e7, capsize_angle=1.2, dt=0.5, duration=1000.0, rel=rel,
              moment=moment, b1=1e9, phi_0=0.02)
    a = hproll.simulate_hproll(model.gz_table(kg), model, parallel=True, **kw)
    b = hproll.simulate_hproll(model.gz_table(kg), model, parallel=False, **kw)
    np.testing.assert_array_equal(a.max_roll, b.max_roll)


@pytest.mark.equivalence
def test_members_in_lockstep_equal_cases_run_alone_bit_for_bit(ship, model):
    """The cube runs the GMs of a loading on one sea in lockstep (simulate_hproll_members, one
    simplex per time node for all): each member must give exactly what simulate_hproll gives for
    it alone (moment scaled from the sea's series, some members capsizing, one inactive)."""
    kg = H.resolve_loading(ship, "full load").kg_m
    kgs = [kg - 1.0, kg, kg + 1.5]
    tables = model.gz_tables(kgs)
    rel, moment = _drive(4, 2002, 0.5, seed=7)
    # with the transverse slope channel (the cube's series), zero in one sea
    slope = np.abs(0.1 * np.sin(0.4 * 0.5 * np.arange(2002)))[None, :, None] * [[[1]], [[0]],
                                                                                 [[0.5]], [[2]]]
    rel = np.concatenate([rel, slope], axis=2)
    rng = np.random.default_rng(3)
    shape = (4, 3)
    inertia = rng.uniform(1.8e10, 2.6e10, shape)
    mass = np.full(shape, 7.7e7)
    b1 = rng.uniform(0.5e9, 2e9, shape)
    b2 = rng.uniform(0, 1e9, shape)
    cap = np.full(shape, 0.9)
    scale = rng.uniform(0.2, 3.0, shape)
    phi0 = rng.uniform(-0.1, 0.1, shape)
    ti = np.tile([0, 1, 2], (4, 1))
    active = np.ones(shape, bool)
    active[2, 1] = False
    roll, capsized, t_cap = hproll.simulate_hproll_members(
        tables, model, active=active, table_index=ti, inertia=inertia, mass=mass,
        capsize_angle=cap, b1=b1, b2=b2, b3=0.0, dt=0.5, duration=1000.0, rel=rel,
        moment=moment, moment_scale=scale, phi_0=phi0, skip=100.0, parallel=False)
    assert np.isnan(roll[2, 1]) and not capsized[2, 1]
    assert capsized[active].any() and not capsized[active].all()
    for c in range(4):
        for g in range(3):
            if not active[c, g]:
                continue
            alone = hproll.simulate_hproll(
                model.gz_table(kgs[g]), model, inertia=inertia[c, g], mass=mass[c, g],
                capsize_angle=cap[c, g], b1=b1[c, g], b2=b2[c, g], dt=0.5, duration=1000.0,
                rel=rel[c:c + 1], moment=scale[c, g] * moment[c:c + 1], phi_0=phi0[c, g],
                skip=100.0, parallel=False)
            assert alone.max_roll[0] == roll[c, g]
            assert alone.capsized[0] == capsized[c, g]
            np.testing.assert_array_equal(alone.time_to_capsize[0], t_cap[c, g])
    par = hproll.simulate_hproll_members(
        tables, model, active=active, table_index=ti, inertia=inertia, mass=mass,
        capsize_angle=cap, b1=b1, b2=b2, b3=0.0, dt=0.5, duration=1000.0, rel=rel,
        moment=moment, moment_scale=scale, phi_0=phi0, skip=100.0, parallel=True)[0]
    np.testing.assert_array_equal(par, roll)


@pytest.mark.regression
def test_bad_series_shape_is_refused(model):
    from polarguide.errors import InputError

    with pytest.raises(InputError, match="rel"):
        hproll.simulate_hproll(model.gz_table(15.0), model, inertia=1e10, mass=1e7,
                               capsize_angle=1.0, dt=0.5, duration=10.0, rel=np.zeros((1, 30, 3)))


@pytest.mark.regression
def test_table_that_does_not_vanish_upright_is_refused(model):
    """The kernel takes GZ = 0 at heel node 0 (odd in heel) without reading the tables there."""
    import dataclasses

    from polarguide.errors import InputError

    mv = np.array(model.mv_table)
    mv[3, 4, 5, 6, 0, 0] = 1e-3
    bad = dataclasses.replace(model, mv_table=mv)
    with pytest.raises(InputError, match="vanish upright"):
        hproll.simulate_hproll(bad.gz_table(15.0), bad, inertia=1e10, mass=1e7,
                               capsize_angle=1.0, dt=0.5, duration=10.0,
                               rel=np.zeros((1, 30, 4)))


@pytest.mark.regression
@pytest.mark.skipif(not (SHARED / "peers" / "xdyn-demo" / "demo_fair.toml").exists(),
                    reason="needs ../shared/peers/xdyn-demo beside the clone (the peer's ship)")
def test_ikeda_cases_give_xdyn_the_demo_ships_own_roll_damping():
    """Wiring of the "...ikeda" validation sets: xdyn's input carries the demo ship's own roll
    damping and roll inertia (those of ``polarguide simulate demo`` at the case's speed), not the
    peer's b1, b2, and hp runs with the same values."""
    sys.path.insert(0, str(REPO / "validation"))
    import xdyn_compare as X

    ship, st, rc = X.load()
    case = [c for c in X.cases(ship, ["head44ikeda"]) if c["Te_s"] == 12.5][0]
    p = X.demo_roll_parameters(case["U_m_s"])
    m = X.model_values(ship, st, rc, case)
    assert (m.b1, m.b2, m.b3) == (p.b1, p.b2, p.b3)
    assert m.i44_kg_m2 + m.a44_kg_m2 == pytest.approx(p.inertia_kg_m2, rel=1e-12)
    peer = ship.damping
    assert abs(m.b1 - peer.b1_nms) > 0.5 * peer.b1_nms  # the peer's 3 % of critical is not used
    text = X.xdyn_yaml(ship, st, m, case, 900.0)
    assert f"{p.b1:.6e}" in text and f"{p.b2:.6e}" in text


@pytest.mark.independent
@pytest.mark.skipif(not (SHARED / "peers" / "xdyn-demo" / "results.csv").exists(),
                    reason="needs ../shared/peers/xdyn-demo beside the clone (the peer's runs)")
def test_peer_h44_head_cases_by_the_cli_route_against_the_peers_xdyn():
    """Independent (another code, the peer's published runs): ``polarguide simulate`` with
    ``--model hp`` on the peer's own ship file (the peer's inputs: assumed heave/pitch
    coefficients, 20 % added inertia, the file's damping) in the peer's H 4.4 m head waves, from
    xdyn's 3 deg start. Where xdyn decays (Te 12.5, 12, 11, 10 s) hp decays too; the reported 5.0-5.4
    deg were the CLI's 5 deg start. At 0 kn the steady roll after 1800 s is within 10 % of xdyn's
    (14.6 deg); its 900 s maximum depends on the wave phase at the start, so it is not compared."""
    import csv
    import math

    sys.path.insert(0, str(REPO / "validation"))
    import xdyn_compare as X

    peer = {r["name"]: r for r in csv.DictReader(open(X.PEER / "results.csv"))}
    for name in ("H4.4_head_Te12.5", "H4.4_head_Te12", "H4.4_head_Te11", "H4.4_head_Te10"):
        assert float(peer[name]["xdyn_steady_amp_deg"]) < 0.1
        r, = X.peer_route_runs(float(peer[name]["U_m_s"]) / 0.514444, X.INITIAL_ROLL_DEG, 900.0)
        t, roll = r["time_s"], r["roll_deg"]
        assert X.steady_amplitude(t, np.radians(roll)) < 0.1, name
        assert np.abs(roll).max() <= X.INITIAL_ROLL_DEG * 1.25, name
    r, = X.peer_route_runs(0.0, X.INITIAL_ROLL_DEG, 1800.0)
    t, roll = r["time_s"], r["roll_deg"]
    theirs = float(peer["H4.4_head_U0_long"]["xdyn_steady_amp_deg"])
    assert X.steady_amplitude(t, np.radians(roll)) == pytest.approx(theirs, rel=0.10)


@pytest.mark.regression
@pytest.mark.skipif(not (SHARED / "peers" / "xdyn-demo" / "demo_fair.toml").exists(),
                    reason="needs ../shared/peers/xdyn-demo beside the clone (the peer's ship)")
def test_hp_on_xdyn_motions_reproduces_hp_when_given_its_own_motions(tmp_path):
    """Wiring of the lower-edge diagnostic (``validation/xdyn_compare.hp_on_xdyn_motions``): a
    run file in xdyn's conventions (z down at G, same pitch sign) made of hp's own linear heave
    and pitch, in a wave whose crest is 40 m off, must give back hp's roll (the phase is
    realigned) and motion ratios of 1. Not validation: a check of signs and phase."""
    import math

    sys.path.insert(0, str(REPO / "validation"))
    import xdyn_compare as X
    from polarguide.roll.heavepitch import regular_relative_series
    from polarguide.roll.hproll import hproll_model

    ship, st, rc = X.load()
    case = [c for c in X.cases(ship, ["head8ikeda"]) if c["Te_s"] == 10.0][0]
    hpm = hproll_model(ship, X.LOADING, rc).heave_pitch
    t = 0.2 * np.arange(4502)
    lin = regular_relative_series(hpm, case["H_m"], case["length_m"], case["U_m_s"], math.pi, t,
                                  crest_x0_m=hpm.x_ref_m + 40.0)
    z_down = -lin[:, 0] - (st.kg_m - st.upright.draft_m)
    run = tmp_path / "run.csv"
    np.savetxt(run, np.column_stack([t, z_down, np.zeros_like(t), lin[:, 1]]), delimiter=",",
               header="t,z(ship),phi(ship),theta(ship)", comments="")
    roll, heave_ratio, pitch_ratio = X.hp_on_xdyn_motions(ship, st, rc, case, run, 900.0)
    # 1e-3 below 1: the linear interpolation from xdyn's 0.2 s output to hp's 0.1 s steps
    assert heave_ratio == pytest.approx(1.0, abs=2e-3) and pitch_ratio == pytest.approx(1.0, abs=2e-3)
    assert roll == pytest.approx(X.hp_steady(ship, st, rc, case, 900.0), rel=0.02)
    assert roll > X.BAND_DEG  # inside the band: a case where the check means something


@pytest.mark.independent
@pytest.mark.skipif(not (SHARED / "peers" / "xdyn-demo" / "demo_fair.toml").exists(),
                    reason="needs ../shared/peers/xdyn-demo beside the clone (the peer's ship)")
@pytest.mark.parametrize("set_name, dt_s, inside_s", [
    ("head8", 0.1, (9.75, 12.0)), ("head8", 0.5, (9.75, 12.0)), ("head44", 0.1, (12.75, 12.95)),
    ("head44", 0.5, (12.75, 12.95)), ("head8ikeda", 0.1, (9.75, 12.0)),
    ("head8ikeda", 0.5, (9.75, 12.0)), ("head44ikeda", 0.1, (12.25, 12.95)),
    ("head44ikeda", 0.5, (12.25, 12.95))])
def test_band_of_parametric_roll_against_xdyn(set_name, dt_s, inside_s):
    """Independent: xdyn's cached steady amplitudes (validation/results/xdyn_compare.csv). The
    issue's goal for the cube's model: band edges within 0.3 s of xdyn's, steady amplitude within
    25 % inside the band, at H 8 m and Lpp/60 = 4.367 m, at dt 0.1 s and the cube's 0.5 s. The
    "...ikeda" sets give both codes the demo ship's own roll damping and inertia (simplified
    Ikeda + BEM, what ``polarguide simulate demo`` and the cube use) instead of the peer's b1, b2."""
    import csv

    sys.path.insert(0, str(REPO / "validation"))
    import xdyn_compare as X

    ship, st, rc = X.load()
    rows = {r["case"]: r for r in csv.DictReader(open(X.RESULTS / "xdyn_compare.csv"))}
    te, ours, theirs = [], [], []
    for case in X.cases(ship, [set_name]):
        te.append(case["Te_s"])
        ours.append(X.hp_steady(ship, st, rc, case, 900.0, dt_s))
        theirs.append(float(rows[case["case"]]["xdyn_steady_deg"]))
    ours, theirs, te = np.array(ours), np.array(theirs), np.array(te)
    e_ours, e_xdyn = X.band_edges(te, ours), X.band_edges(te, theirs)
    assert len(e_ours) == len(e_xdyn) >= 1, (e_ours, e_xdyn)
    assert np.all(np.abs(np.array(e_ours) - np.array(e_xdyn)) <= 0.3), (e_ours, e_xdyn)
    inside = (te >= inside_s[0]) & (te <= inside_s[1])
    assert inside.any() and np.all(theirs[inside] > X.BAND_DEG)
    ratio = ours[inside] / theirs[inside]
    assert np.all(np.abs(ratio - 1) <= 0.25), ratio


# ---------------------------------------------------------------------------------------------
# disk cache of the tables


def _small(ship, tmp_path, **kw):
    """Tables to 10 deg heel only (6 heel nodes: the code path of the full tables in ~1/8 of
    the time)."""
    return hproll._build_model(ship, "full load", "auto", 2.0, 10.0, cache_dir=tmp_path, **kw)


@pytest.mark.equivalence
def test_cached_tables_are_the_built_ones_bit_for_bit(ship, tmp_path):
    built = _small(ship, tmp_path, cache=False)
    assert not list(tmp_path.iterdir())
    written = _small(ship, tmp_path)  # builds and writes
    stem = hproll.table_cache_path(ship, "full load", tmp_path, 2.0, 10.0)
    assert {p.name[len(stem.name):] for p in tmp_path.iterdir() if p.name.startswith(
        stem.name)} == {".json", ".mv.npy", ".curv.npy"}
    assert not [p for p in tmp_path.iterdir() if p.suffix == ".tmp"]
    read = _small(ship, tmp_path)  # reads (memory-mapped)
    for m in (written, read):
        np.testing.assert_array_equal(m.mv_table, built.mv_table)
        np.testing.assert_array_equal(m.curv_table, built.curv_table)
        assert not m.mv_table.flags.writeable and not m.curv_table.flags.writeable
        np.testing.assert_array_equal(m.heave_pitch.wave_integrals,
                                      built.heave_pitch.wave_integrals)
    assert isinstance(read.mv_table, np.ndarray) and not isinstance(read.mv_table, np.memmap)


@pytest.mark.regression
def test_stale_or_broken_cache_warns_and_is_made_again(ship, tmp_path):
    import json

    good = _small(ship, tmp_path)
    stem = hproll.table_cache_path(ship, "full load", tmp_path, 2.0, 10.0)
    meta_path = stem.with_name(stem.name + ".json")
    meta = json.loads(meta_path.read_text())
    digest = meta["input_sha256"]
    meta["input_sha256"] = "0" * 64
    meta_path.write_text(json.dumps(meta))
    with pytest.warns(hproll.StaleTablesWarning, match="other inputs"):
        again = _small(ship, tmp_path)
    np.testing.assert_array_equal(again.mv_table, good.mv_table)
    assert json.loads(meta_path.read_text())["input_sha256"] == digest  # replaced
    stem.with_name(stem.name + ".mv.npy").write_bytes(b"not an array")
    with pytest.warns(hproll.StaleTablesWarning, match="unreadable"):
        again = _small(ship, tmp_path)
    np.testing.assert_array_equal(again.mv_table, good.mv_table)


@pytest.mark.regression
def test_table_hash_follows_the_inputs(ship):
    h = hproll.table_input_hash(ship, "full load")
    assert h == hproll.table_input_hash(ship, "full load")
    assert h != hproll.table_input_hash(ship, "light load")
    assert h != hproll.table_input_hash(ship, "full load", heel_step_deg=1.0)
    assert h != hproll.table_input_hash(ship, "full load", heel_max_deg=60.0)
    assert (hproll.table_cache_path(ship, "full load")
            != hproll.table_cache_path(ship, "full load", heel_step_deg=1.0))
    with pytest.raises(polarguide.InputError):
        hproll.table_input_hash(ship, "full load", heel_step_deg=0.7)


@pytest.mark.regression
def test_hp_run_is_unchanged_by_the_table_cache(ship):
    """The figure of this run with the tables built in the process, without a disk cache
    (polarguide simulate demo --loading "full load" --model hp --wave-height 8
    --wave-period 12.95 --speed-kn 5 --heading-deg 180 --duration 600)."""
    from polarguide.roll.simulate import simulate_regular_hp

    out = simulate_regular_hp(ship, "full load", None, 8.0, 5.0, 180.0, wave_period_s=12.95,
                              duration_s=600.0)
    assert out["max_roll_deg"] == 17.519458501217315
