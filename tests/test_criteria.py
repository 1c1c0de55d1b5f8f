"""Regulatory checks (`polarguide check`): SGISC Level 1, Level 2 C1 and C2, ABS susceptibility.

Reference values and where they come from:

* R_PR examples (L 262 m, B 40 m): A_k 48 m2 with C_m 0.98 -> 0.3647, C_m 0.95 -> 0.3160,
  A_k 0 -> 0.17; the cap 0.17 + 0.425 * 4 = 1.87 equals the sharp-bilge value
  (methods-reference section 4.2, arithmetic CHECKED there).
* C1 wave cases and Rec.34: W_i = Rec.34 column sum / 100 000, H_i = 1.4 x the occurrence-weighted
  mean Hs, lambda_i = g (1.0864 Tz)^2 / (2 pi) (methods-reference sections 4.3 and 7). Both tables
  are recalled, not verified against their texts: the test checks them against each other only.
* Grim's effective wave, L = 262 m, Bretschneider: sigma_eff = 0.994 m at Hs 5.5 m, Tz 10.5 s and
  0.589 m at Hs 3.5 m, Tz 8.5 s (methods-reference section 8, CHECKED there).
* Level 1 on prismatic hulls whose waterplane inertia is closed form: a box (I = L B^3 / 12 at
  every draft, so delta GM = 0) and a flat-bottomed hull with linear flare y = b + s z
  (I(z) = L (2 (b + s z))^3 / 12).
* The demo ship and the KCS (imported from ../shared/ships/kcs; skipped when absent) are assessed;
  their figures are regression values of this implementation, not published results.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
from pathlib import Path

import numpy as np
import pytest

import polarguide
from polarguide.cli import check as cli_check
from polarguide.rules import abs_guide
from polarguide.rules import check as rules_check
from polarguide.rules import sgisc
from polarguide.rules import stability
from polarguide.rules import tables as tables_mod
from polarguide.constants import G
from polarguide.errors import InputError
from polarguide.ship.model import Appendages

REPO = Path(__file__).resolve().parents[1]
SHARED = REPO.parent / "shared"          # ../shared beside the clone
KCS_DIR = SHARED / "ships" / "kcs"


# ----------------------------------------------------------------------------------------------
# prismatic test hulls (every station the same section)

def prism_ship(tmp_path, section, *, lpp=100.0, breadth=None, depth=10.0, draft=5.0, kg=6.0,
               kxx=None, speed=12.0, name="prism", zeta=0.05, extra_loadings=(), stations=11):
    """A prismatic ship: ``section`` = [(y, z), ...] half-breadth points keel to deck."""
    ys = [p[0] for p in section]
    breadth = 2 * max(ys) if breadth is None else breadth
    kxx = 0.4 * breadth if kxx is None else kxx
    rows = ["x,y,z"]
    for x in np.linspace(0.0, lpp, stations):
        rows += [f"{x},{y},{z}" for y, z in section]
    (tmp_path / f"{name}.csv").write_text("\n".join(rows) + "\n")
    loads = [("even", draft)] + list(extra_loadings)
    text = f"""schema_version = 1
[ship]
name = "{name}"
lpp_m = {lpp}
breadth_m = {breadth}
depth_m = {depth}
service_speed_kn = {speed}
[hull]
offsets = "{name}.csv"
[damping]
zeta = {zeta}
"""
    for ln, d in loads:
        text += f"""[[loading]]
name = "{ln}"
draft_m = {d}
kg_m = {kg}
kxx_m = {kxx}
"""
    (tmp_path / f"{name}.toml").write_text(text)
    return polarguide.load_ship(tmp_path / f"{name}.toml")


BOX = [(0.0, 0.0), (10.0, 0.0), (10.0, 10.0)]


# ----------------------------------------------------------------------------------------------
# R_PR

@pytest.mark.independent
def test_r_pr_examples_of_the_reference():
    """R_PR against the worked examples of methods-reference section 4.2 (its own arithmetic of
    the recalled formula): 0.3647, 0.3160 and 0.17."""
    assert sgisc.r_pr(262.0, 40.0, 0.98, 48.0) == pytest.approx(0.3647, abs=5e-5)
    assert sgisc.r_pr(262.0, 40.0, 0.95, 48.0) == pytest.approx(0.3160, abs=5e-5)
    assert sgisc.r_pr(262.0, 40.0, 0.98, 0.0) == pytest.approx(0.17, abs=1e-12)
    assert sgisc.r_pr(262.0, 40.0, 0.90, 0.0) == pytest.approx(0.17, abs=1e-12)


@pytest.mark.regression
def test_r_pr_each_branch_and_continuity():
    term = 100 * 48.0 / (262.0 * 40.0)
    assert sgisc.r_pr(262, 40, 0.97, 48) == pytest.approx(0.17 + 0.425 * term)      # C_m >= 0.96
    assert sgisc.r_pr(262, 40, 0.96, 48) == pytest.approx(0.17 + 0.425 * term)
    assert sgisc.r_pr(262, 40, 0.93, 48) == pytest.approx(0.17 + 0.2125 * term)     # C_m <= 0.94
    assert sgisc.r_pr(262, 40, 0.94, 48) == pytest.approx(0.17 + 0.2125 * term)
    assert sgisc.r_pr(262, 40, 0.95, 48) == pytest.approx(
        0.17 + (10.625 * 0.95 - 9.775) * term)                                  # between
    for cm in (0.94, 0.96):  # continuous at both ends of the interpolation
        assert sgisc.r_pr(262, 40, cm + 1e-9, 48) == pytest.approx(sgisc.r_pr(262, 40, cm - 1e-9, 48),
                                                               abs=1e-7)
    assert sgisc.r_pr(262, 40, 0.97, 48, sharp_bilge=True) == 1.87


@pytest.mark.regression
def test_r_pr_bilge_keel_cap():
    big = 262 * 40 * 4 / 100            # 100 A_k / (L B) = 4 exactly
    assert sgisc.r_pr(262, 40, 0.98, big) == pytest.approx(1.87)
    assert sgisc.r_pr(262, 40, 0.98, 3 * big) == pytest.approx(1.87)  # capped
    assert sgisc.r_pr(262, 40, 0.98, 3 * big) == pytest.approx(
        sgisc.r_pr(262, 40, 0.98, 0, sharp_bilge=True))
    assert sgisc.r_pr(262, 40, 0.90, 3 * big) == pytest.approx(0.17 + 0.2125 * 4)
    assert sgisc.r_pr(262, 40, 0.98, 0.5 * big) < sgisc.r_pr(262, 40, 0.98, big)


@pytest.mark.independent
def test_midship_coefficient_of_box_and_flare(tmp_path):
    """C_m against closed forms: 1 for a box, d^2 / (B d) for V sections."""
    box = prism_ship(tmp_path, BOX, name="box")
    assert stability.midship_coefficient(box, 5.0) == pytest.approx(1.0, abs=1e-12)
    # V sections y = z: the area below d is d^2, C_m = d^2 / (B d) with B = 2 z_top
    vee = prism_ship(tmp_path, [(0.0, 0.0), (10.0, 10.0)], name="vee")
    assert stability.midship_coefficient(vee, 6.0) == pytest.approx(36.0 / (vee.breadth_m * 6.0))


# ----------------------------------------------------------------------------------------------
# tables

@pytest.mark.regression
def test_c1_weights_consistent_with_recalled_rec34():
    """A consistency check of two recalled tables (methods-reference sections 4.3 and 7), not a
    check against a primary source: the C1 weights are the Rec.34 column sums exactly (measured
    difference 1e-16), the heights and lengths follow from the same table."""
    cases = tables_mod.c1_wave_cases()
    assert cases.weight.size == 16
    assert cases.weight.sum() == pytest.approx(1.0, abs=1e-6)
    tab = tables_mod.rec34_table()
    assert tab.occurrence.shape == (17, 18) and int((tab.occurrence > 0).sum()) == 197
    assert tab.occurrence.sum() == pytest.approx(100_000.0, abs=1.0)
    assert tab.weight.sum() == pytest.approx(1.0, abs=1e-5)
    col = tab.occurrence.sum(axis=0)[2:] / 100_000   # Tz 3.5 .. 18.5
    np.testing.assert_allclose(cases.weight, col, rtol=0, atol=1e-12)
    np.testing.assert_allclose(cases.tz_s, tab.tz_s[2:])
    mean_hs = (tab.occurrence[:, 2:] * tab.hs_m[:, None]).sum(0) / tab.occurrence[:, 2:].sum(0)
    np.testing.assert_allclose(cases.wave_height_m, 1.4 * mean_hs, atol=6e-4)
    # the tabulated lengths use g = 9.81 m/s2 (not the standard 9.80665 of polarguide.constants)
    np.testing.assert_allclose(cases.wave_length_m,
                               9.81 * (1.0864 * cases.tz_s) ** 2 / (2 * np.pi), rtol=2e-5)


@pytest.mark.regression
def test_tables_are_copies_of_the_shared_data():
    src = SHARED / "data"
    if not src.is_dir():
        pytest.skip(f"{src} not present: the copy check needs ../shared beside the clone")
    for name in ("iacs_rec34_north_atlantic.csv", "sgisc_pr_level2_c1_wave_cases.csv"):
        assert (REPO / "data" / "tables" / name).read_bytes() == (src / name).read_bytes()
    assert "IACS Recommendation No. 34" in (REPO / "data" / "tables" / "README.md").read_text()


@pytest.mark.independent
def test_effective_wave_worked_numbers():
    """Grim's effective wave against the worked numbers of methods-reference section 8 (0.994 m
    and 0.589 m)."""
    h = sgisc.effective_wave_heights(262.0, np.array([5.5, 3.5]), np.array([10.5, 8.5]))
    # measured -0.12 % for both, more than the printed digits (0.05 %): the reference's quadrature
    # differs a little; the bound is 2.5 times the measured difference
    np.testing.assert_allclose(h / (4 * stability.C2_EFFECTIVE_WAVE_FACTOR), [0.994, 0.589], rtol=3e-3)


# ----------------------------------------------------------------------------------------------
# Level 1 on closed-form hulls

@pytest.mark.independent
def test_level1_box_has_no_gm_variation(tmp_path):
    """Level 1 on a box against its closed form: I = L B^3 / 12 at every draft, so delta GM = 0."""
    box = prism_ship(tmp_path, BOX, name="box")
    r = sgisc.level1(box, "even")
    assert r.method == "formula"
    assert r.validity_ratio == pytest.approx(1.0, abs=1e-9)     # exactly wall-sided
    i_exact = 100.0 * 20.0 ** 3 / 12
    assert r.i_high_m4 == pytest.approx(i_exact, rel=1e-9)
    assert r.i_low_m4 == pytest.approx(i_exact, rel=1e-9)
    assert r.delta_gm_m == pytest.approx(0.0, abs=1e-9)
    assert not r.vulnerable and r.ratio == pytest.approx(0.0, abs=1e-9)
    assert r.r_pr == pytest.approx(0.17)                        # no bilge keels
    half = 100.0 * stability.S_W / 2
    assert r.d_high_m == pytest.approx(5.0 + half) and r.d_low_m == pytest.approx(5.0 - half)


def box_gm_on_wave(gm0, wave_height, draft, length, crest_x):
    """Closed-form GM of a wall-sided box on a wave of its own length, balanced in trim.

    With u the distance from midship and u_c the crest's, the wave a cos(k (u - u_c))
    (k = 2 pi / L, a = H/2) adds no volume but a pitch moment, balanced by the trim slope
    t = -6 a sin(k u_c) / (pi L). The waterplane is unchanged, KB = (T^2 + a^2/2 - t^2 L^2/12)/(2T):
    GM = GM_0 + H^2/(16 T) - (3/2) a^2 sin^2(k u_c) / (pi^2 T).
    """
    a = wave_height / 2
    s2 = np.sin(2 * np.pi * (np.asarray(crest_x) - length / 2) / length) ** 2
    return gm0 + wave_height ** 2 / (16 * draft) - 1.5 * a ** 2 * s2 / (np.pi ** 2 * draft)


@pytest.mark.independent
def test_level1_box_in_waves_closed_form(tmp_path):
    """The GM-in-waves route on a wall-sided box: only the wave's pitch moment (trim) varies GM."""
    box = prism_ship(tmp_path, BOX, name="fine", stations=201)
    w = sgisc.level1(box, "even", method="waves")
    assert w.method == "gm_in_waves" and len(w.gm_wave_m) == 10
    exact = box_gm_on_wave(w.gm_m, w.wave_height_m, 5.0, 100.0, np.arange(10) * 10.0)
    np.testing.assert_allclose(w.gm_wave_m, exact, rtol=0, atol=1e-5)
    assert w.delta_gm_m == pytest.approx(0.5 * (exact.max() - exact.min()), rel=1e-3)
    assert sgisc.level1(box, "even").delta_gm_m == pytest.approx(0.0, abs=1e-9)  # formula route


@pytest.mark.independent
@pytest.mark.parametrize("b, s", [(8.0, 0.3), (0.0, 1.0)])
def test_level1_linear_flare_closed_form(tmp_path, b, s):
    """y = b + s z above a flat bottom of half-breadth b (b = 0: a V prism)."""
    L, D, d = 100.0, 10.0, 5.0
    section = [(0.0, 0.0), (b, 0.0), (b + s * D, D)] if b > 0 else [(0.0, 0.0), (s * D, D)]
    ship = prism_ship(tmp_path, section, depth=D, draft=d, kg=4.0, name="flare")
    r = sgisc.level1(ship, "even")
    half = L * stability.S_W / 2
    dh, dl = d + min(D - d, half), d - min(d - 0.25 * d, half)

    def inertia(z):
        return L * (2 * (b + s * z)) ** 3 / 12

    vol = L * (2 * b * d + s * d ** 2)
    assert r.volume_m3 == pytest.approx(vol, rel=1e-9)
    assert r.i_high_m4 == pytest.approx(inertia(dh), rel=1e-9)
    assert r.i_low_m4 == pytest.approx(inertia(dl), rel=1e-9)
    assert r.delta_gm_m == pytest.approx((inertia(dh) - inertia(dl)) / (2 * vol), rel=1e-9)
    ratio = (2 * b + s * (D + d)) / (2 * (b + s * d))          # (V_D - V) / (A_W (D - d))
    assert r.validity_ratio == pytest.approx(ratio, rel=1e-9)
    assert r.method == "formula" and r.validity_ratio > 1
    assert r.ratio == pytest.approx(r.delta_gm_m / r.gm_m)
    assert r.vulnerable == (r.ratio > r.r_pr)


@pytest.mark.independent
def test_level1_high_draft_limited_by_depth(tmp_path):
    """The high draft capped at the depth, and the box's closed-form inertia there."""
    box = prism_ship(tmp_path, BOX, draft=9.5, kg=5.0, name="deep")
    r = sgisc.level1(box, "even")
    assert r.d_high_m == pytest.approx(10.0)                   # D - d = 0.5 < L S_W / 2
    assert r.i_high_m4 == pytest.approx(100.0 * 20.0 ** 3 / 12, rel=1e-6)
    assert r.delta_gm_m == pytest.approx(0.0, abs=1e-6)


@pytest.mark.regression
def test_level1_light_draft_uses_full_load_draft(tmp_path):
    ship = prism_ship(tmp_path, BOX, draft=5.0, name="two", extra_loadings=[("light", 1.0)])
    r = sgisc.level1(ship, "light")
    assert r.d_full_m == 5.0
    assert r.d_low_m == pytest.approx(1.0)                     # d - 0.25 d_full < 0: no lower
    r2 = sgisc.level1(ship, "light", d_full_m=2.0)
    assert r2.d_low_m == pytest.approx(1.0 - (1.0 - 0.25 * 2.0))


@pytest.mark.regression
def test_level1_tumblehome_switches_to_gm_in_waves(tmp_path):
    section = [(0.0, 0.0), (10.0, 0.0), (10.0, 5.5), (7.0, 10.0)]
    ship = prism_ship(tmp_path, section, draft=5.0, kg=5.0, name="tumble")
    r = sgisc.level1(ship, "even")
    assert r.validity_ratio < 1.0
    assert r.method == "gm_in_waves" and len(r.gm_wave_m) == 10
    gm = np.array(r.gm_wave_m)
    assert r.delta_gm_m == pytest.approx(0.5 * (gm.max() - gm.min()))
    assert r.delta_gm_m > 1e-3                                 # the crest reaches the tumblehome
    assert r.wave_height_m == pytest.approx(100.0 * stability.S_W)


# ----------------------------------------------------------------------------------------------
# C1 pieces

@pytest.mark.independent
def test_resonance_speed_tunes_encounter_to_half_the_roll_period():
    """The resonance speed against the deep-water encounter relation: T_E = T_phi' / 2 in head
    and following seas."""
    lam, gm, gmw = 200.0, 1.5, 1.8
    c = math.sqrt(G * lam / (2 * math.pi))
    # head seas (positive bracket): T_E = lambda/(c + v) = T_phi'/2, T_phi' = T_phi sqrt(GM/GM_w)
    v = float(sgisc.resonance_speed(lam, gmw, gm, 20.0))
    assert lam / (c + v) == pytest.approx(20.0 * math.sqrt(gm / gmw) / 2, rel=1e-12)
    # following seas (negative bracket): the waves overtake the ship, lambda / (c - v)
    v = float(sgisc.resonance_speed(lam, gmw, gm, 25.0))
    assert 0 < v < c
    assert lam / (c - v) == pytest.approx(25.0 * math.sqrt(gm / gmw) / 2, rel=1e-12)
    assert np.isnan(sgisc.resonance_speed(lam, -0.1, gm, 20.0))


@pytest.mark.independent
def test_crest_phase_rate_matches_encounter_period():
    """The crest phase rate against the closed form (c +- v) / L."""
    L, v = 262.0, 10.0
    c = math.sqrt(G * L / (2 * math.pi))
    assert sgisc.crest_phase_rate(L, v, math.pi) == pytest.approx(-(c + v) / L)
    assert sgisc.crest_phase_rate(L, v, 0.0) == pytest.approx((c - v) / L)
    assert len(sgisc.c2_conditions(24.0)) == 7


@pytest.mark.regression
def test_c1_box_is_zero_and_in_range(tmp_path):
    box = prism_ship(tmp_path, BOX, name="box")
    r = sgisc.level2_c1(box, "even")
    assert r.c1 == 0.0 and np.all(r.delta_gm_m / r.gm_mean_m < 0.03)    # trim effect only
    assert r.c_i.shape == (16,) and set(np.unique(r.c_i)) <= {0.0, 1.0}


@pytest.fixture(scope="module")
def demo():
    return polarguide.load_ship("demo")


@pytest.mark.regression
def test_c1_never_rises_with_bilge_keel_area(demo):
    values = []
    for bkb in (0.0, 0.1, 0.2, 0.3, 0.4, 0.6, 0.8, 1.2, 2.0):
        ship = dataclasses.replace(demo, appendages=Appendages(80.0, bkb))
        r = sgisc.level2_c1(ship, "full load", gm_m=0.8, natural_period_s=40.0)
        assert 0.0 <= r.c1 <= 1.0
        values.append(r.c1)
    assert np.all(np.diff(values) <= 1e-15), values
    assert values[0] > values[-1] == 0.0                        # the test is not vacuous


@pytest.mark.regression
def test_c1_logic_per_case(demo):
    r = sgisc.level2_c1(demo, "full load", gm_m=0.8)
    small = (r.gm_mean_m > 0) & (r.delta_gm_m / r.gm_mean_m < r.r_pr)
    fast = r.v_pr_m_s > r.service_speed_m_s
    np.testing.assert_array_equal(r.c_i, np.where(small | fast, 0.0, 1.0))
    assert r.c1 == pytest.approx(float(np.sum(r.weight * r.c_i)))
    assert 0.0 < r.c1 < 1.0


# ----------------------------------------------------------------------------------------------
# C2 and ABS on the box: no GM variation, no parametric roll

@pytest.mark.regression
def test_c2_box_is_zero(tmp_path):
    box = prism_ship(tmp_path, BOX, name="box")
    cells = np.zeros((17, 18), bool)
    cells[4:12, 6:12] = True
    r = sgisc.level2_c2(box, "even", cells=cells, duration_roll_periods=30)
    assert r.c2 == 0.0 and 0.0 <= r.c2 <= 1.0
    roll = r.max_roll_deg[:, cells & (tables_mod.rec34_table().occurrence > 0)]
    assert np.all(roll < stability.C2_INITIAL_ROLL_DEG)                # the initial roll decays
    assert np.all(np.isnan(r.max_roll_deg[:, ~cells]))


@pytest.mark.independent
def test_abs_box_not_susceptible(tmp_path):
    """The ABS GM amplitude of a box against its closed form 1.5 a^2 / (pi^2 T) / 2 on the
    design wave."""
    box = prism_ship(tmp_path, BOX, name="box", stations=201)
    r = abs_guide.abs_susceptibility(box, "even")
    hw = stability.ABS_DESIGN_WAVE_STEEPNESS * 100.0
    assert r.gm_amplitude_m == pytest.approx(1.5 * (hw / 2) ** 2 / (np.pi ** 2 * 5.0) / 2,
                                             rel=2e-3)
    assert r.h < 0.01 and not r.susceptible
    assert r.speed_kn[0] == 0.0 and r.speed_kn[-1] == pytest.approx(12.0)


# ----------------------------------------------------------------------------------------------
# errors

@pytest.mark.regression
def test_bad_loading_name_is_a_clear_error(demo):
    for fn in (sgisc.level1, sgisc.level2_c1, sgisc.level2_c2, abs_guide.abs_susceptibility, rules_check.check):
        with pytest.raises(InputError, match="unknown loading 'nope'.*full load"):
            fn(demo, "nope")


@pytest.mark.regression
@pytest.mark.parametrize("field, value", [("service_speed_kn", float("nan")),
                                          ("breadth_m", 0.0), ("depth_m", None)])
def test_missing_particulars_are_a_clear_error(demo, field, value):
    ship = dataclasses.replace(demo, **{field: value})
    with pytest.raises(InputError, match=f"ship.{field}"):
        sgisc.level1(ship, "full load")
    with pytest.raises(InputError, match=f"ship.{field}"):
        rules_check.check(ship, "full load", c2=False)


@pytest.mark.regression
def test_nonpositive_gm(demo):
    r = sgisc.level1(demo, "full load", gm_m=-0.2)
    assert r.vulnerable and math.isinf(r.ratio)
    with pytest.raises(InputError, match="GM must be positive"):
        sgisc.level2_c1(demo, "full load", gm_m=-0.2)


@pytest.mark.regression
def test_cli_subparser(demo, capsys):
    parser = argparse.ArgumentParser(prog="polarguide")
    sub = parser.add_subparsers(dest="command")
    cli_check.add_subparser(sub)
    args = parser.parse_args(["check", "demo", "--loading", "full load", "--no-c2", "--json"])
    assert args.func(args) == 0
    out = json.loads(capsys.readouterr().out)
    assert set(out["level1"]) >= {"delta_gm_m", "gm_m", "ratio", "r_pr", "vulnerable"}
    assert set(out["level2"]) >= {"c1", "c1_limit", "c2", "c2_limit", "vulnerable"}
    assert out["level2"]["c2"] is None and out["abs"]["susceptible"] in (True, False)
    args = parser.parse_args(["check", "demo", "--loading", "full load", "--no-c2"])
    assert args.func(args) == 0
    text = capsys.readouterr().out
    assert "Level 1" in text and "C1 =" in text and "not verified against their texts" in text
    args = parser.parse_args(["check", "demo", "--loading", "nope"])
    with pytest.raises(InputError, match="nope"):
        args.func(args)


@pytest.mark.regression
def test_speed_ranges_text():
    v = np.arange(6) * 0.5
    assert rules_check.speed_ranges(v, [0, 1, 1, 0, 0, 1]) == "0.5..1.0, 2.5 kn"
    assert rules_check.speed_ranges(v, [0] * 6) == "none"


@pytest.mark.regression
def test_recalled_constants_are_registered_with_their_status():
    """The check's constants come from the registry, each with its status and source."""
    from polarguide.constants import REGISTRY

    for name in ("S_W", "R_PR1", "R_PR2", "C2_ROLL_THRESHOLD_DEG", "C2_SPEED_FACTORS",
                 "C2_EFFECTIVE_WAVE_FACTOR", "ABS_DESIGN_WAVE_STEEPNESS", "R_PR_BILGE_KEEL_CAP"):
        assert getattr(stability, name) == REGISTRY[name].value, name
        assert REGISTRY[name].recalled and name in rules_check.USED_CONSTANTS, name
        assert "Circ.1627" in REGISTRY[name].source or "ABS" in REGISTRY[name].source, name
    assert (stability.S_W, stability.R_PR1, stability.R_PR2, stability.C2_ROLL_THRESHOLD_DEG) == (0.0167, 0.06, 0.025, 25.0)
    assert stability.C2_SPEED_FACTORS == (1.0, 0.866, 0.5) and stability.C2_EFFECTIVE_WAVE_FACTOR == 1.0


# ----------------------------------------------------------------------------------------------
# the demo ship

@pytest.mark.regression
def test_demo_level1_c1_abs(demo):
    """The demo ship through Level 1, C1 and ABS: consistency, not pinned numbers (its lines are
    synthetic and still being tuned; the measured figures are quoted in the README)."""
    for loading in ("full load", "light load"):
        r = rules_check.check(demo, loading, c2=False)
        l1 = r.level1
        up = polarguide.ship.hydrostatics.resolve_loading(demo, loading)
        assert l1.gm_m == pytest.approx(up.gm_m)
        assert l1.method == "formula" and l1.validity_ratio > 1.0        # flared topsides
        assert l1.d_high_m - l1.draft_m == pytest.approx(262 * stability.S_W / 2)
        assert 0.0 < l1.delta_gm_m < l1.gm_m
        assert l1.delta_gm_m == pytest.approx((l1.i_high_m4 - l1.i_low_m4) / (2 * l1.volume_m3))
        assert 0.95 < l1.cm < 1.0
        assert l1.r_pr == pytest.approx(sgisc.r_pr(262, 40, l1.cm,
                                               demo.appendages.bilge_keel_area_total_m2))
        assert l1.vulnerable == (l1.ratio > l1.r_pr)
        assert 0.0 <= r.c1.c1 <= 1.0
        assert 15.0 < r.c1.natural_period_s < 40.0
        assert r.level2_vulnerable is (False if r.c1.c1 <= stability.R_PR1 else None)
        ab = r.abs
        assert ab.gm_mean_m > 0 and 0 < ab.h < 1
        assert ab.susceptible == bool(ab.unstable_head.any() or ab.unstable_following.any())
        # the GM-in-waves route of Level 1 on the same wave gives the ABS amplitude to ~10 %
        w = sgisc.level1(demo, loading, method="waves")
        assert w.delta_gm_m == pytest.approx(ab.gm_amplitude_m, rel=0.1)


@pytest.mark.independent
def test_demo_abs_agrees_with_first_order_mathieu(demo):
    """Away from the zone edges, the Floquet test agrees with (we/2 - wm)^2 < (wm h/4)^2 - d^2."""
    for loading in ("full load", "light load"):
        r = abs_guide.abs_susceptibility(demo, loading)
        w_m = 2 * math.pi / r.natural_period_s * math.sqrt(r.gm_mean_m / r.gm_m)
        for ratio, unstable in ((r.frequency_ratio_head, r.unstable_head),
                                (r.frequency_ratio_following, r.unstable_following)):
            we = ratio * w_m
            bound = (w_m * r.h / 4) ** 2
            margin = bound - (r.zeta * w_m) ** 2 - (we / 2 - w_m) ** 2
            clear = np.abs(margin) > 0.3 * bound
            assert clear.sum() > 10
            np.testing.assert_array_equal(unstable[clear], margin[clear] > 0)


@pytest.mark.regression
@pytest.mark.slow
def test_demo_full_check_with_c2(demo):
    r = rules_check.check(demo, "full load")
    assert 0.0 <= r.c2.c2 <= 1.0 and len(r.c2.conditions) == 7
    assert r.c2.c2 == pytest.approx(np.mean([c["c2"] for c in r.c2.conditions]))
    assert r.c2.threshold_deg == 25.0
    tab = tables_mod.rec34_table()
    for i, c in enumerate(r.c2.conditions):
        roll = r.c2.max_roll_deg[i][tab.occurrence > 0]
        assert np.all(np.isfinite(roll))
        assert c["cells_exceeding"] == int((roll > 25.0).sum())
        assert c["c2"] == pytest.approx(float(tab.weight[tab.occurrence > 0][roll > 25.0].sum()))
    assert r.level2_vulnerable == (r.c1.c1 > stability.R_PR1 and r.c2.c2 > stability.R_PR2)
    d = r.to_dict()
    assert d["level2"]["c2"] == r.c2.c2
    json.dumps(d)


# ----------------------------------------------------------------------------------------------
# KCS (../shared/ships/kcs)

@pytest.fixture(scope="module")
def kcs(tmp_path_factory):
    files = [KCS_DIR / "kcs_bow2.dat", KCS_DIR / "kcs_stn2.dat"]
    if not all(f.is_file() for f in files):
        pytest.skip(f"{KCS_DIR} not present: the KCS checks need the ../shared folder beside "
                    "the clone")
    from polarguide.ship.gridimport import import_grid

    path = import_grid(files, 230.0, name="kcs", out_dir=tmp_path_factory.mktemp("kcs"),
                       x_aft=True, deck_z_m=19.0, service_speed_kn=24.0, draft_m=10.8,
                       kg_m=14.35, kxx_m=13.36)
    return polarguide.load_ship(path)


@pytest.mark.regression
def test_kcs_level1_c1_abs(kcs):
    r = rules_check.check(kcs, "design", c2=False)
    l1 = r.level1
    assert l1.gm_m == pytest.approx(0.60, abs=0.01)
    assert l1.r_pr == pytest.approx(0.17)                      # no bilge keels
    assert l1.method == "formula"
    assert l1.delta_gm_m == pytest.approx(1.04, abs=0.02)
    assert l1.vulnerable and l1.ratio == pytest.approx(1.74, abs=0.05)
    assert r.c1.c1 == pytest.approx(0.998, abs=0.002) and r.c1.c1 > stability.R_PR1
    assert r.c1.natural_period_s == pytest.approx(38.0, abs=0.2)
    assert r.abs.susceptible and r.abs.unstable_following.any()


@pytest.mark.independent
def test_kcs_midship_coefficient_against_published(kcs):
    """The published C_M 0.9849 (../shared/ships/kcs/README.md); the imported grid's midship
    section gives 0.9838 (measured -0.0011, the grid's bilge resolution); bound about twice that."""
    l1 = sgisc.level1(kcs, "design")
    assert l1.cm == pytest.approx(0.9849, abs=0.0025)


@pytest.mark.regression
def test_kcs_c2_subset(kcs):
    """Zero speed and 0.5 V_S following seas in the most frequent sea states."""
    cells = np.zeros((17, 18), bool)
    cells[2:7, 6:10] = True                                     # Hs 2.5..6.5 m, Tz 7.5..10.5 s
    r = sgisc.level2_c2(kcs, "design", cells=cells, conditions=[3, 6])
    assert 0.0 <= r.c2 <= 1.0
    foll = r.conditions[1]
    assert foll["label"] == "following 0.5 V_S" and foll["cells_exceeding"] > 0
    roll = r.max_roll_deg[1][cells]
    assert np.nanmax(roll) > 25.0
    # a higher effective wave at the same period never lowers the roll much (ordered in Hs)
    # (above ~55 deg the runs end at the capsize angle, reached between two steps)
    col = np.minimum(r.max_roll_deg[1][2:7, 8], 55.0)
    assert np.all(col[1:] >= col[:-1] - 1.0), col
