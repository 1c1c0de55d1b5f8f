"""The ship-level roll simulation: parameters, regular-wave parametric roll of the demo ship,
irregular-sea realisations."""

from __future__ import annotations

import numpy as np
import pytest
from numpy.testing import assert_allclose

import polarguide as pg
from polarguide.hydro import damping as D
from polarguide.roll import simulate as S
from polarguide.constants import KNOT


@pytest.fixture(scope="module")
def demo():
    return pg.load_ship("demo")


@pytest.fixture(scope="module")
def full(demo):
    return S.loading_model(demo, "full load")


@pytest.mark.equivalence
def test_effective_wave_table_is_the_calm_curve_at_zero_amplitude(demo, full):
    from polarguide.ship import hydrostatics as H
    st = H.resolve_loading(demo, "full load")
    calm = H.stability_curve(demo.hull, st.volume_m3, st.lcg_m, 0.0, full.heel_axis_rad)
    j = int(np.argmin(np.abs(full.amp_axis_m)))
    assert full.amp_axis_m[j] == 0.0
    assert_allclose(full.kn_effective[:, j], calm.kn_m, atol=1e-9)
    # trough amidships raises GM, crest amidships lowers it (flared ends)
    crest = int(np.argmin(np.abs(full.amp_axis_m - 2.2)))
    trough = int(np.argmin(np.abs(full.amp_axis_m + 2.2)))
    assert full.gm_effective_rise_m[trough] > 0.2
    assert full.gm_effective_rise_m[crest] < -0.1


@pytest.mark.equivalence
def test_roll_parameters_period_and_capsize_angle(demo, full):
    p = S.roll_parameters(demo, full, 1.5, 0.0)
    # added inertia from the BEM cache at the natural frequency it gives (else the 20 %)
    from polarguide.hydro.bem import ship_roll_radiation

    rad = ship_roll_radiation(demo, full.name, full.mass_kg, full.kxx_m, 1.5,
                              float(full.kg_eff(1.5)) - full.free_surface_correction_m)
    a44 = D.added_roll_inertia(full.mass_kg, full.kxx_m) if rad is None else rad.a44_kg_m2
    assert_allclose(p.natural_period_s, D.natural_roll_period(full.mass_kg, 1.5, full.kxx_m, a44),
                    rtol=1e-12)
    assert 20 < p.natural_period_s < 30
    assert np.deg2rad(60) < p.capsize_angle_rad <= np.deg2rad(90)
    assert p.b1 > 0 and p.b2 > 0
    # forward speed adds lift damping
    assert S.roll_parameters(demo, full, 1.5, 10 * KNOT).b1 > p.b1


@pytest.mark.regression
def test_imo_roll_period_comparison(demo, full):
    """The natural period against the IMO weather-criterion formula (a coarse fit for large ships)."""
    p = S.roll_parameters(demo, full, 1.5, 0.0)
    t_imo = D.imo_roll_period(demo.breadth_m, full.draft_m, full.waterline_length_m, 1.5)
    assert 0.7 < t_imo / p.natural_period_s < 1.0


def _regular(demo, gm, tw, speed_kn, heading):
    return S.simulate_regular(demo, "full load", gm, 8.0, speed_kn, heading, wave_period_s=tw,
                              duration_s=1200.0)


@pytest.mark.regression
def test_parametric_roll_head_seas_near_half_roll_period(demo):
    """Head seas, wave length ~ Lpp: roll grows near Te = T_phi/2 (in waves) and not away."""
    tuned = _regular(demo, 1.5, 12.5, 0.0, 180.0)
    detuned = _regular(demo, 1.5, 12.5, 12.0, 180.0)   # Te = 8.4 s, far below T_phi/2
    assert tuned["max_roll_deg"] > 15.0
    assert detuned["max_roll_deg"] < 6.0


@pytest.mark.regression
def test_parametric_roll_following_seas(demo):
    """Following seas: the ship's speed stretches Te up to T_phi/2; beyond it roll dies out."""
    tuned = _regular(demo, 1.5, 11.5, 2.0, 0.0)       # Te = 12.1 s
    detuned = _regular(demo, 1.5, 11.5, 14.0, 0.0)    # Te = 19 s
    assert tuned["encounter_period_s"] > 11.5
    assert tuned["max_roll_deg"] > 15.0
    assert detuned["max_roll_deg"] < 8.0


@pytest.mark.regression
def test_irregular_case_is_deterministic_and_seeded(demo):
    a = S.simulate_case(demo, "full load", 1.5, 6.0, 13.0, 0.0, 180.0, duration_s=600, seed=4)
    b = S.simulate_case(demo, "full load", 1.5, 6.0, 13.0, 0.0, 180.0, duration_s=600, seed=4)
    c = S.simulate_case(demo, "full load", 1.5, 6.0, 13.0, 0.0, 180.0, duration_s=600, seed=5)
    assert np.array_equal(a["roll_deg"], b["roll_deg"])
    assert not np.array_equal(a["roll_deg"], c["roll_deg"])
    assert a["time_s"][-1] == pytest.approx(600.0)
    assert a["max_roll_deg"] == pytest.approx(np.nanmax(np.abs(a["roll_deg"])), rel=1e-12)


@pytest.mark.regression
def test_beam_seas_roll_from_wave_slope(demo):
    """At 90 deg there is no parametric excitation; roll comes from the wave slope moment."""
    beam = S.simulate_case(demo, "full load", 1.5, 6.0, 14.0, 10.0, 90.0, duration_s=600, seed=2)
    assert beam["max_roll_deg"] > 1.5
    ts = S.peak_encounter_period(14.0, 10 * KNOT, np.pi / 2)
    assert ts == pytest.approx(14.0)


@pytest.mark.regression
def test_bad_input_messages(demo):
    with pytest.raises(pg.InputError, match="heading_deg"):
        S.simulate_case(demo, "full load", 1.5, 6.0, 13.0, 0.0, 200.0, duration_s=100)
    with pytest.raises(pg.InputError, match="gm_m"):
        S.simulate_case(demo, "full load", -0.5, 6.0, 13.0, 0.0, 180.0, duration_s=100)
    with pytest.raises(pg.InputError, match="'nope'"):
        S.simulate_case(demo, "nope", 1.5, 6.0, 13.0, 0.0, 180.0, duration_s=100)


@pytest.mark.equivalence
def test_regular_hp_crest_offset_is_the_start_phase_of_the_wave(demo):
    """``simulate_regular_hp(crest_offset_m=...)``: a crest moved along the hull by the wave's
    length along x, L / |cos(mu)|, is the same wave (the same run to rounding); half of it turns
    the wave's phase by pi, which changes the run; the default is an offset of 0 (bit for bit).
    Oblique seas, so that the slope moment is shifted with the rest."""
    along = 262.0 / abs(np.cos(np.radians(150.0)))
    kw = dict(wave_length_m=262.0, duration_s=200.0, initial_roll_deg=3.0)
    args = (demo, "full load", 1.5, 6.0, 8.0, 150.0)
    base = S.simulate_regular_hp(*args, **kw)
    zero = S.simulate_regular_hp(*args, **kw, crest_offset_m=0.0)
    np.testing.assert_array_equal(base["roll_deg"], zero["roll_deg"])
    one = S.simulate_regular_hp(*args, **kw, crest_offset_m=along)
    assert_allclose(one["roll_deg"], base["roll_deg"], atol=1e-6)
    assert_allclose(one["heave_m"], base["heave_m"], atol=1e-9)
    half = S.simulate_regular_hp(*args, **kw, crest_offset_m=along / 2)
    assert_allclose(half["heave_m"][:-1], -base["heave_m"][:-1], atol=1e-9)  # phase turned by pi
    assert np.abs(half["roll_deg"] - base["roll_deg"]).max() > 0.1


# ---------------------------------------------------------------------------------------------
# the model a user gets, its start angle and its own roll period


@pytest.mark.regression
def test_default_model_is_the_cubes_where_bem_coefficients_exist(demo, tmp_path):
    import shutil

    model, why = S.default_model(demo, "full load")
    assert model == "hp" and "BEM" in why and "hydro_full-load.nc" in why
    # the same ship without its BEM cache: the 1.5-DOF, and the reason says how to get hp
    for f in ("demo.toml", "demo_offsets.csv"):
        shutil.copy(demo.path.parent / f, tmp_path / f)
    bare = pg.load_ship(tmp_path / "demo.toml")
    model, why = S.default_model(bare, "full load")
    assert model == "1.5dof" and "bem SHIP" in why


@pytest.mark.regression
@pytest.mark.parametrize("start_deg", [2.0, 8.0])
def test_3dof_front_end_starts_at_the_initial_roll_given(demo, start_deg):
    out = S.simulate_regular_3dof(demo, "full load", None, 0.0, 0.0, 180.0, duration_s=5.0,
                                  initial_roll_deg=start_deg)
    assert out["roll_deg"][0] == pytest.approx(start_deg, abs=1e-12)
    assert out["initial_roll_deg"] == start_deg
    assert "roll_rad" not in out and "max_roll_deg" in out


@pytest.mark.independent
def test_hp_decay_period_is_that_of_its_tables_slope_at_the_first_heel_node(demo, full):
    """Within the first heel node (2 deg) the hp tables are linear in heel, GZ = GZ(h) phi / h,
    so a decay from 1 deg is a linear oscillator: T = 2 pi / sqrt(w0^2 - (b1 / 2 I)^2) with
    w0^2 = m g GZ(h) / (h I) (closed form; quadratic damping is below 1e-4 of the restoring
    there)."""
    from polarguide.constants import G
    from polarguide.ship import hydrostatics as H
    from polarguide.roll.hproll import hproll_model

    gm = H.resolve_loading(demo, "full load").gm_m
    p = S.roll_parameters(demo, full, gm, 0.0)
    hp = hproll_model(demo, "full load")
    fsc = full.free_surface_correction_m
    gz = hp.gz_table(p.kg_eff_m - fsc, fsc).values(0)
    zero = tuple(int(np.argmin(np.abs(hp.axis(d)))) for d in range(4))
    w0sq = p.mass_kg * G * gz[zero][1] / hp.heel_step_rad / p.inertia_kg_m2
    want = 2 * np.pi / np.sqrt(w0sq - (p.b1 / (2 * p.inertia_kg_m2)) ** 2)
    got = S.calm_decay_period(demo, "full load", None, "hp")
    assert got == pytest.approx(want, rel=2e-4)


@pytest.mark.independent
def test_1dof_decay_period_is_the_linear_period(demo, full):
    """The 1-DOF restores with GM (closed form 2 pi sqrt(I / (m g GM)), damped)."""
    from polarguide.ship import hydrostatics as H

    gm = H.resolve_loading(demo, "full load").gm_m
    p = S.roll_parameters(demo, full, gm, 0.0)
    zeta = p.b1 * p.natural_period_s / (4 * np.pi * p.inertia_kg_m2)
    want = p.natural_period_s / np.sqrt(1 - zeta ** 2)
    assert S.calm_decay_period(demo, "full load", None, "1dof") == pytest.approx(want, rel=1e-3)


@pytest.mark.regression
def test_reported_period_is_the_models_own_with_the_linear_one_beside(demo):
    out = S.add_model_periods({"natural_roll_period_s": 27.5}, demo, "full load", None, "hp",
                              0.0)
    assert out["natural_roll_period_linear_s"] == 27.5
    assert out["natural_roll_period_s"] == pytest.approx(
        S.calm_decay_period(demo, "full load", None, "hp"), rel=1e-12)
    assert out["natural_roll_period_s"] != 27.5
    with pytest.raises(pg.InputError):
        S.calm_decay_period(demo, "full load", None, "6dof")


def _cli_json(capsys, *argv):
    import json

    from polarguide.cli import main

    assert main(list(argv) + ["--json"]) == 0
    return json.loads(capsys.readouterr().out)


@pytest.mark.regression
def test_cli_simulate_defaults_to_the_cubes_model_and_says_so(capsys):
    out = _cli_json(capsys, "simulate", "demo", "--loading", "full load", "--wave-height", "4",
                    "--wave-period", "12", "--speed-kn", "5", "--heading-deg", "180",
                    "--duration", "60")
    assert out["model"] == "hp" and out["model_choice"].startswith("hp, the cube's model")
    assert out["natural_roll_period_s"] == pytest.approx(
        S.calm_decay_period(pg.load_ship("demo"), "full load", None, "hp", speed_kn=5.0),
        rel=1e-12)
    assert out["natural_roll_period_linear_s"] != out["natural_roll_period_s"]


@pytest.mark.regression
@pytest.mark.parametrize("model", ["1dof", "1.5dof", "3dof", "hp"])
def test_cli_every_model_honours_the_initial_roll(capsys, tmp_path, model):
    """Calm water (a wave of 1 mm) at 0 kn: the roll starts at the given angle."""
    series = tmp_path / "s.csv"
    out = _cli_json(capsys, "simulate", "demo", "--loading", "full load", "--wave-height",
                    "0.001", "--wave-period", "12", "--speed-kn", "0", "--heading-deg", "180",
                    "--duration", "20", "--model", model, "--initial-roll-deg", "2.5",
                    "--out", str(series))
    assert out["model_choice"] == f"{model} (--model)"
    first = np.genfromtxt(series, delimiter=",", names=True, max_rows=1)
    assert float(first["roll_deg"]) == pytest.approx(2.5, abs=1e-9)
