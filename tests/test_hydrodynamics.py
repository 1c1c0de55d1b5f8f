"""Radiation coefficients (polarguide.hydro.bem): the mesh from stations and the BEM route.

Independent references:

* Hulme (1982), "The wave forces acting on a floating hemisphere undergoing forced periodic
  oscillations", J. Fluid Mech. 121, 443-463, heave table: added mass mu = A33 / (rho V) and
  damping lambda = B33 / (rho V omega), V = 2/3 pi a^3, at Ka = omega^2 a / g (published values).
* The high-frequency limit of the floating hemisphere (free surface phi = 0): by reflection in the
  free surface it is half a sphere in an unbounded fluid, A33 = 0.5 rho V exactly (closed form).
* The change of rotation centre of the roll mode, checked against a second BEM run about the other
  centre (the same solver, not the formula).
"""

from __future__ import annotations

import shutil
import warnings

import numpy as np
import pytest

from polarguide.hydro import bem as HD
from polarguide.errors import InputError
from polarguide.ship.hull import Hull
from polarguide.ship.model import load_ship

from conftest import REPO

try:
    import capytaine  # noqa: F401

    HAVE_CAPYTAINE = True
except ImportError:  # pragma: no cover
    HAVE_CAPYTAINE = False

needs_capytaine = pytest.mark.skipif(
    not HAVE_CAPYTAINE, reason="capytaine is not installed (pip install -e '.[bem]'; the test "
                               "extra includes it)")

#: Hulme (1982), heave of a floating hemisphere: Ka, mu = A33/(rho V), lambda = B33/(rho V omega).
HULME_HEAVE = ((0.2, 0.7938, 0.2793), (0.5, 0.5861, 0.3391), (1.0, 0.4284, 0.2484),
               (2.0, 0.3884, 0.1031))


def hemisphere_hull(a=1.0, n_stations=31, n_points=16) -> Hull:
    """A floating hemisphere of radius a as hull stations (the waterline at z = a)."""
    stations = []
    for x in -a * np.cos(np.linspace(0.0, np.pi, n_stations)):
        r = np.sqrt(max(a * a - x * x, 0.0))
        t = np.linspace(0.0, np.pi / 2, n_points)
        stations.append((x + a, np.append(r * np.sin(t), r), np.append(a - r * np.cos(t), 1.5 * a)))
    return Hull.from_stations(stations, depth_m=1.5 * a)


def hemisphere_mesh(a=1.0, n_stations=31, n_girth=14):
    hull = hemisphere_hull(a, n_stations)
    v, f = HD.hull_surface(hull, np.full(hull.n_stations, a), n_girth=n_girth, station_step=1,
                           half=True)
    v = v.copy()
    v[:, 0] -= a
    v[:, 2] -= a
    return v, f


# ---------------------------------------------------------------------------------------------
# mesh (no BEM)


@pytest.mark.independent
def test_hemisphere_mesh_volume_and_normals():
    """The hemisphere mesh against the closed-form volume 2/3 pi a^3 (inscribed chords fall a
    little short) and outward normals."""
    v, f = hemisphere_mesh()
    vol = 2.0 * HD.mesh_volume(v, f)
    # inscribed chords: a little less than 2/3 pi a^3
    assert vol == pytest.approx(2.0 / 3.0 * np.pi, rel=0.015)
    assert vol < 2.0 / 3.0 * np.pi
    n = HD.panel_normals(v, f)
    c = HD.panel_centres(v, f)
    # outward: the normal points away from the centre for every panel of a sphere
    assert np.all(np.sum(n * c, axis=1) > 0)
    assert np.all(c[:, 1] >= -1e-12) and np.all(c[:, 2] <= 1e-12)


@pytest.mark.equivalence
def test_demo_wetted_mesh_matches_hydrostatics():
    ship = load_ship("demo")
    v, f, rest = HD.wetted_mesh(ship, "full load", half=False)
    assert HD.mesh_volume(v, f) == pytest.approx(rest.volume_m3, rel=3e-3)
    assert np.max(v[:, 2]) <= 0.0
    # the closed hull to the deck has a positive volume (outward normals) larger than the
    # displacement
    vc, fc = HD.hull_surface(ship.hull)
    assert HD.mesh_volume(vc, fc) > 2.0 * rest.volume_m3
    # G: LCG = LCB, z of G from the surface = KG - T
    assert rest.z_g_m == pytest.approx(14.82 - 12.0)


@pytest.mark.regression
def test_mesh_bad_input():
    ship = load_ship("demo")
    with pytest.raises(InputError, match="n_girth"):
        HD.hull_surface(ship.hull, n_girth=2)
    with pytest.raises(InputError, match="wetted"):
        HD.hull_surface(ship.hull, np.zeros(ship.hull.n_stations))


# ---------------------------------------------------------------------------------------------
# BEM against published and closed-form values


@pytest.mark.independent
@needs_capytaine
def test_hemisphere_heave_against_hulme_1982():
    """BEM heave added mass and damping of a floating hemisphere against Hulme (1982), and the
    high-frequency limit 0.5 rho V."""
    v, f = hemisphere_mesh()
    ka = np.array([k for k, _, _ in HULME_HEAVE])
    om = np.sqrt(ka * 9.81)
    ds = HD.solve_radiation(v, f, (0.0, 0.0, 0.0), np.append(om, np.inf), rho_kg_m3=1000.0,
                            dofs=("Heave",))
    rho_v = 1000.0 * 2.0 / 3.0 * np.pi
    a33 = ds["added_mass"].sel(radiating_dof="Heave", influenced_dof="Heave").values
    b33 = ds["radiation_damping"].sel(radiating_dof="Heave", influenced_dof="Heave").values
    mu = a33[:-1] / rho_v
    lam = b33[:-1] / (rho_v * om)
    mu_ref = np.array([m for _, m, _ in HULME_HEAVE])
    lam_ref = np.array([b for _, _, b in HULME_HEAVE])
    # 390 panels on the half hull: constant-panel BEM, within 3 % in added mass, 5 % in damping
    # (measured: mu +2.0..+2.6 %, lambda -4.4..+1.3 %, the high-frequency limit +2.9 %: the
    # discretisation error of this mesh, which the bounds just clear)
    np.testing.assert_allclose(mu, mu_ref, rtol=0.03)
    np.testing.assert_allclose(lam, lam_ref, rtol=0.05)
    # high-frequency limit: exactly half the displaced mass
    assert a33[-1] / rho_v == pytest.approx(0.5, rel=0.03)


@pytest.mark.equivalence
@needs_capytaine
def test_roll_about_another_centre_equals_a_second_bem_run():
    v, f = hemisphere_mesh(n_stations=21, n_girth=10)
    om = [1.5]
    dofs = ("Sway", "Heave", "Roll", "Pitch")
    low = HD.solve_radiation(v, f, (0.0, 0.0, -0.3), om, rho_kg_m3=1000.0, dofs=dofs)
    high = HD.solve_radiation(v, f, (0.0, 0.0, 0.4), om, rho_kg_m3=1000.0, dofs=dofs)
    low.attrs["kg_m"] = 0.7  # z = -0.3 about a keel 1 m below the surface
    rc = HD.RadiationCoefficients(low)
    for get, var in ((rc.added_mass, "added_mass"), (rc.damping, "radiation_damping")):
        direct = float(high[var].sel(radiating_dof="Roll", influenced_dof="Roll")[0])
        assert get("roll", "roll", 1.5, kg_m=1.4) == pytest.approx(direct, rel=1e-6)
        direct = float(high[var].sel(radiating_dof="Sway", influenced_dof="Roll")[0])
        assert get("sway", "roll", 1.5, kg_m=1.4) == pytest.approx(direct, rel=1e-6, abs=1e-9)
        direct = float(high[var].sel(radiating_dof="Heave", influenced_dof="Heave")[0])
        assert get("heave", "heave", 1.5, kg_m=1.4) == pytest.approx(direct, rel=1e-9)


# ---------------------------------------------------------------------------------------------
# cache


@pytest.fixture
def demo_copy(tmp_path):
    src = REPO / "data" / "ships" / "demo"
    for name in ("demo.toml", "demo_offsets.csv"):
        shutil.copy(src / name, tmp_path / name)
    return tmp_path


@pytest.mark.regression
@needs_capytaine
def test_cache_written_reused_and_stale(demo_copy):
    kw = dict(omegas_rad_s=(0.3, 0.6), n_girth=6, station_step=9)
    ship = load_ship(demo_copy / "demo.toml")
    rc = HD.ensure_coefficients(ship, "full load", **kw)
    path = demo_copy / "hydro_full-load.nc"
    assert path.exists()
    assert rc.attrs["input_sha256"] == HD.input_hash(ship, "full load", n_girth=6,
                                                      station_step=9, omegas=(0.3, 0.6))
    assert rc.attrs["capytaine_version"] and rc.attrs["n_panels"] > 0
    cached = HD.cached_coefficients(ship, "full load")
    assert cached is not None
    assert cached.added_mass("roll", "roll", 0.45) == pytest.approx(
        rc.added_mass("roll", "roll", 0.45))
    # other loading values: the hash differs, the cache is stale and not used
    text = (demo_copy / "demo.toml").read_text().replace("kg_m = 14.82", "kg_m = 14.50")
    (demo_copy / "demo.toml").write_text(text)
    moved = load_ship(demo_copy / "demo.toml")
    with pytest.warns(HD.StaleCoefficientsWarning):
        assert HD.cached_coefficients(moved, "full load") is None
    # ... and ensure_coefficients recomputes it
    rc2 = HD.ensure_coefficients(moved, "full load", **kw)
    assert rc2.kg_m == pytest.approx(14.50)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert HD.cached_coefficients(moved, "full load") is not None


@pytest.mark.regression
def test_no_cache_means_none(demo_copy):
    assert HD.cached_coefficients(load_ship(demo_copy / "demo.toml"), "light load") is None


@pytest.mark.regression
def test_interpolation_outside_range_is_an_input_error():
    ship = load_ship("demo")
    rc = HD.cached_coefficients(ship, "full load")
    if rc is None:
        pytest.skip("data/ships/demo has no cached coefficients")
    with pytest.raises(InputError, match="outside"):
        rc.added_mass("roll", "roll", 5.0)


@pytest.mark.regression
def test_shipped_demo_cache_is_current():
    """The cache shipped beside the demo ship belongs to its current offsets and loadings."""
    ship = load_ship("demo")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        for ld in ship.loadings:
            assert HD.cached_coefficients(ship, ld.name) is not None, ld.name


@pytest.mark.regression
def test_loading_slug():
    assert HD.loading_slug("Full Load") == "full-load"
    assert HD.loading_slug("  light/load 2 ") == "light-load-2"


# ---------------------------------------------------------------------------------------------
# the wave part of the roll damping is counted once


def _particulars(**extra):
    return {"lpp_m": 262.0, "breadth_m": 40.0, "draft_m": 12.0, "cb": 0.6, "cm": 0.97,
            "gm_m": 1.5, "kxx_m": 15.6, "kg_m": 14.82, "bilge_keel_length_m": 40.0,
            "bilge_keel_breadth_m": 0.4, **extra}


@pytest.mark.equivalence
@pytest.mark.parametrize("speed", [0.0, 5.0])
def test_bem_wave_damping_replaces_ikeda_wave_component(speed):
    from polarguide.hydro import damping as D
    base = D.roll_damping_from_particulars(_particulars(speed_m_s=speed), check=False)
    vol = 0.6 * 262.0 * 40.0 * 12.0
    factor = float(D.wave_speed_factor(base.omega0_rad_s, speed, 12.0))
    bw0 = float(D.b44_from_hat(base.components.wave, vol, 40.0)) / factor  # Ikeda's own B_W0
    same = D.roll_damping_from_particulars(_particulars(speed_m_s=speed, wave_b44_nms=bw0),
                                           check=False)
    assert same.b44_nms == pytest.approx(base.b44_nms, rel=1e-10)
    assert (same.b1_nms, same.b2_nms2) == pytest.approx((base.b1_nms, base.b2_nms2), rel=1e-8)
    # a zero radiation damping removes exactly the wave part, once
    none = D.roll_damping_from_particulars(_particulars(speed_m_s=speed, wave_b44_nms=0.0),
                                           check=False)
    drop = base.b44_nms - none.b44_nms
    assert drop == pytest.approx(float(D.b44_from_hat(base.components.wave, vol, 40.0)),
                                 rel=1e-10)
    assert float(none.components.wave) == 0.0
    with pytest.raises(InputError, match="wave_b44_nms"):
        D.roll_damping_from_particulars(_particulars(wave_b44_nms=-1.0), check=False)


@pytest.mark.regression
def test_ship_file_damping_is_kept_with_bem():
    """A ship file with [damping] keeps its b1, b2; the BEM changes only the added inertia."""
    from polarguide.roll.threedof import build_model

    peer = REPO.parent / "shared" / "peers" / "xdyn-demo" / "demo_fair.toml"
    if not peer.exists():
        pytest.skip(f"{peer} not present (needs ../shared beside the clone)")
    ship = load_ship(peer)
    rc = HD.cached_coefficients(load_ship("demo"), "full load")
    m = build_model(ship, "fair", radiation=rc)
    assert (m.b1, m.b2) == (ship.damping.b1_nms, ship.damping.b2_nms2)
    assert m.damping_source.startswith("ship file b1/b2/b3")
    assert m.a44_kg_m2 == pytest.approx(rc.added_mass("roll", "roll", m.roll_omega_rad_s,
                                                      kg_m=m.kg_m), rel=1e-5)
