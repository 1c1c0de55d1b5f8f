"""Linear heave and pitch, and the relative-level fit (polarguide.roll.heavepitch).

Independent checks: closed-form limits (long-wave heave and pitch follow the wave; a rigid
motion lies in the span of the fit), the exact sums against their table, and the forward-speed
terms against their definition. Figures measured when written (demo ship, full load, BEM cache of
the repository): long-wave (lambda 100 km) head-sea heave and pitch within 0.5 % of the wave's;
the tabulated wave integrals within 0.8 % of the exact sums (20,000 random components).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import polarguide
from polarguide.constants import G
from polarguide.roll import heavepitch as HP
from polarguide.hydro.bem import cached_coefficients
from polarguide.roll.threedof import build_model


@pytest.fixture(scope="module")
def hp():
    ship = polarguide.load_ship("demo")
    rc = cached_coefficients(ship, "full load")
    return HP.heave_pitch_model(build_model(ship, "full load", radiation=rc), rc, ship.lpp_m)


@pytest.mark.independent
def test_long_waves_lift_and_tilt_the_ship_with_the_surface(hp):
    """k -> 0: the response is quasi-static, z = a and theta = the wave slope k a (closed form);
    the relative position then vanishes."""
    k = 2 * math.pi / 100000.0
    tf = HP.transfer(hp, [k], [math.pi], [math.sqrt(9.81 * k)], 0.0, exact=True)[0]
    assert abs(tf[0]) == pytest.approx(1.0, abs=0.005)
    assert abs(tf[1]) / k == pytest.approx(1.0, abs=0.005)
    assert abs(tf[2]) < 0.005 and abs(tf[3]) < 0.05 * k and np.all(np.abs(tf[4:]) < 0.005)


@pytest.mark.independent
def test_a_rigid_motion_is_fitted_exactly(hp):
    """The fit of -z + (x_G - x) theta returns c0 = -z + (x_G - x_ref) theta, c1 = -theta."""
    z, th = 0.7, 0.013
    level = -z + (hp.x_g_m - hp.x_m) * th
    c = hp.projection @ level
    np.testing.assert_allclose(c, [-z + (hp.x_g_m - hp.x_ref_m) * th, -th, 0, 0], atol=1e-12)


@pytest.mark.independent
def test_a_wave_of_ship_length_is_in_the_span_of_the_fit(hp):
    xi = hp.x_m - hp.x_ref_m
    k = 2 * math.pi / hp.lpp_m
    level = 2.0 * np.cos(k * xi - 0.3)
    np.testing.assert_allclose(hp.shapes() @ (hp.projection @ level), level, atol=1e-9)


@pytest.mark.equivalence
def test_tabulated_wave_integrals_match_the_exact_sums(hp):
    rng = np.random.default_rng(1)
    om = rng.uniform(0.25, 2.0, 20000)
    k = om ** 2 / 9.81
    mu = rng.uniform(0, 2 * np.pi, om.size)
    u = rng.uniform(0, 10, om.size)
    wes = om - k * u * np.cos(mu)
    a = HP.transfer(hp, k, mu, np.abs(wes), u, sign=np.sign(wes))
    b = HP.transfer(hp, k, mu, np.abs(wes), u, sign=np.sign(wes), exact=True)
    err = np.abs(a - b).max(axis=0) / np.abs(b).max(axis=0)
    assert np.all(err < 0.012), err


@pytest.mark.independent
def test_speed_terms_follow_their_definition(hp):
    """The heave row, pitch column gains -(B33 + i we A33) U: solve the 2x2 system by hand."""
    k = 2 * math.pi / 262.0
    om = math.sqrt(9.81 * k)
    u = 5.0
    we = om + k * u
    on = HP.transfer(hp, [k], [math.pi], [we], u, exact=True)[0]
    off = HP.transfer(hp, [k], [math.pi], [we], u, exact=True, speed_coupling=False)[0]
    a33, b33, a55, b55 = (float(v) for v in hp.coefficients_at(we))
    f = HP._wave_integrals(hp, np.array([k]), np.array([-k]), np.array([0.0]))[0]
    m = np.array([[-we ** 2 * (hp.mass_kg + a33) + 1j * we * b33 + hp.c33,
                   hp.c35 - (b33 + 1j * we * a33) * u],
                  [hp.c35, -we ** 2 * (hp.i55_kg_m2 + a55) + 1j * we * b55 + hp.c55]])
    np.testing.assert_allclose(on[:2], np.linalg.solve(m, f[:2]), rtol=1e-10)
    assert abs(on[0] - off[0]) > 0.05 * abs(off[0])  # the terms matter at 5 m/s
    at_rest = HP.transfer(hp, [k], [math.pi], [om], 0.0, exact=True)[0]
    at_rest_off = HP.transfer(hp, [k], [math.pi], [om], 0.0, exact=True, speed_coupling=False)[0]
    np.testing.assert_array_equal(at_rest, at_rest_off)


@pytest.mark.independent
def test_component_sea_series_are_the_sum_of_their_components(hp):
    """The FFT synthesis of a 3-component sea equals the direct sum of cosines (one case)."""
    from polarguide.sea.shortcrested import ComponentSea

    k = np.array([0.02, 0.03, 0.05])
    om = np.sqrt(9.81 * k)
    sea = ComponentSea(case=np.zeros(3, np.int64), omega=om, k=k, amplitude=np.array([1.0, 0.5, 0.3]),
                       phase=np.array([0.1, 1.0, 2.0]), mu=np.array([math.pi, 2.8, 3.0]),
                       system=np.zeros(3, np.int64), n_case=1, dt_s=0.5, n_t=400, n_fft=4096,
                       speed_m_s=np.array([3.0]))
    series = HP.relative_series(hp, sea)[0]
    we = sea.omega_e_signed
    sg = np.sign(we)
    tf = HP.transfer(hp, k, sea.mu, np.abs(we), 3.0, sign=sg)
    t = sea.time_s
    # each component's elevation factor a e^{-i s eps} e^{i |we| t}; bins round |we| to the grid
    w_bin = np.rint(np.abs(we) / sea.d_omega_e) * sea.d_omega_e
    direct = sum(np.real(tf[j, 2:][None, :] * sea.amplitude[j] * np.exp(-1j * sg[j] * sea.phase[j])
                         * np.exp(1j * w_bin[j] * t)[:, None]) for j in range(3))
    np.testing.assert_allclose(series, direct, atol=1e-9)


@pytest.mark.independent
def test_beam_sea_slope_is_the_breadth_mean_of_the_wave_slope(hp):
    """In beam seas the transverse slope is the same at every station: a k sinc(k B / 2)
    |sin(we t)| exactly (the shapes hold a constant exactly)."""
    length = 156.1
    k = 2 * math.pi / length
    we = math.sqrt(G * k)
    t = np.linspace(0.0, 2 * math.pi / we, 97)
    got = HP.regular_transverse_slope(hp, 8.0, length, 0.0, math.pi / 2, t)
    b = float(np.max(hp.breadth_m))
    want = 4.0 * k * math.sin(k * b / 2) / (k * b / 2) * np.abs(np.sin(we * t))
    np.testing.assert_allclose(got, want, atol=1e-12)


@pytest.mark.independent
def test_oblique_slope_is_the_inertia_weighted_rms_of_the_stations_slopes(hp):
    """At 60 deg the slope varies along the hull; the fitted shapes' rms is within 3 % of the
    rms of the stations' own slopes (weights w b^3, the waterplane's transverse inertia)."""
    length, mu = 224.8, math.radians(60.0)
    k = 2 * math.pi / length
    we = math.sqrt(G * k)
    t = np.linspace(0.0, 2 * math.pi / we, 49)
    got = HP.regular_transverse_slope(hp, 8.0, length, 0.0, mu, t)
    b = float(np.max(hp.breadth_m))
    xi = hp.x_m - hp.x_ref_m
    station = (-4.0 * k * math.sin(mu) * np.sinc(k * math.sin(mu) * b / (2 * np.pi))
               * np.sin(k * math.cos(mu) * xi[None, :] - we * t[:, None]))
    w = hp.weights_m * hp.breadth_m ** 3
    want = np.sqrt((station ** 2 * w).sum(axis=1) / w.sum())
    assert np.max(np.abs(got - want)) < 0.03 * want.max()
    assert np.ptp(want) > 0.2 * want.max()  # a case where the slope does vary in time


@pytest.mark.independent
def test_synthesised_slope_equals_the_regular_wave_slope(hp):
    """One component through the FFT synthesis (interpolated wave integrals) gives the regular
    wave's slope (exact station sums)."""
    from polarguide.sea.shortcrested import ComponentSea

    length, mu = 200.0, math.radians(70.0)
    k = np.array([2 * math.pi / length])
    om = np.sqrt(9.81 * k)
    n_fft = 4096
    dt = 0.5
    # a frequency on the FFT grid, so that binning does not move it
    d_om = 2 * math.pi / (n_fft * dt)
    om = np.rint(om / d_om) * d_om
    k = om ** 2 / 9.81
    sea = ComponentSea(case=np.zeros(1, np.int64), omega=om, k=k, amplitude=np.array([4.0]),
                       phase=np.array([0.0]), mu=np.array([mu]), system=np.zeros(1, np.int64),
                       n_case=1, dt_s=dt, n_t=400, n_fft=n_fft, speed_m_s=np.array([0.0]))
    got = HP.relative_series(hp, sea, transverse_slope=True)[0]
    plain = HP.relative_series(hp, sea)[0]
    np.testing.assert_array_equal(got[:, :4], plain)
    want = HP.regular_transverse_slope(hp, 8.0, 2 * math.pi / k[0], 0.0, mu, sea.time_s)
    np.testing.assert_allclose(got[:, 4], want, atol=0.01 * want.max())
    assert want.max() > 0.05


@pytest.mark.equivalence
def test_compiled_wave_integral_lookup_equals_numpy_bilinear_bit_for_bit():
    """heavepitch._interp_integrals reads the wave-integral table with a compiled loop
    (_wave_kernels.bilinear_complex): it must give the bits of the numpy expression it replaced,
    clipping at the table's ends included."""
    from polarguide.sea._kernels import bilinear_complex

    rng = np.random.default_rng(2)
    tab = rng.normal(size=(201, 11, 6)) + 1j * rng.normal(size=(201, 11, 6))
    q = rng.uniform(-0.15, 0.15, 5000)
    ky = rng.uniform(-0.15, 0.15, 5000)
    q_max, q_step, ky_step = 0.1, 0.001, 0.01
    u = np.clip((q + q_max) / q_step, 0.0, tab.shape[0] - 1.000001)
    v = np.clip(np.abs(ky) / ky_step, 0.0, tab.shape[1] - 1.000001)
    i, j = u.astype(np.int64), v.astype(np.int64)
    fu, fv = (u - i)[:, None], (v - j)[:, None]
    want = ((tab[i, j] * (1 - fv) + tab[i, j + 1] * fv) * (1 - fu)
            + (tab[i + 1, j] * (1 - fv) + tab[i + 1, j + 1] * fv) * fu)
    got = np.empty_like(want)
    bilinear_complex(tab, q, ky, -q_max, q_step, ky_step, got)
    np.testing.assert_array_equal(got, want)


def _transfer_numpy(hp, k, mu, w, u, speed_coupling, sign):
    """The numpy formulation that heavepitch.transfer compiled, kept as the
    reference of its bits."""
    q = sign * k * np.cos(mu)
    ky = k * np.sin(mu)
    ints = HP._interp_integrals(hp, q, ky)
    f3, f5 = ints[:, 0], ints[:, 1]
    wc = np.clip(np.abs(w), hp.omega_bem[0], hp.omega_bem[-1])
    a33, b33, a55, b55 = (np.interp(wc, hp.omega_bem, c)
                          for c in (hp.a33, hp.b33, hp.a55, hp.b55))
    h33 = -w * w * (hp.mass_kg + a33) + 1j * w * b33 + hp.c33
    h55 = -w * w * (hp.i55_kg_m2 + a55) + 1j * w * b55 + hp.c55
    h35 = hp.c35 - ((b33 + 1j * w * a33) * u if speed_coupling else 0.0)
    h53 = hp.c35
    det = h33 * h55 - h35 * h53
    out = np.empty((k.size, 6), complex)
    out[:, 0] = z = (f3 * h55 - h35 * f5) / det
    out[:, 1] = th = (h33 * f5 - h53 * f3) / det
    out[:, 2] = ints[:, 2] - z + (hp.x_g_m - hp.x_ref_m) * th
    out[:, 3] = ints[:, 3] - th
    out[:, 4:] = ints[:, 4:]
    return out


@pytest.mark.equivalence
@pytest.mark.parametrize("speed_coupling", [True, False])
def test_compiled_heave_pitch_solve_equals_numpy_bit_for_bit(hp, speed_coupling):
    """transfer's per-component solve and its np.interp of the BEM curves are compiled
    (_wave_kernels.heave_pitch_response, interp_columns): the same bits as the numpy
    expressions they replaced (numpy's complex products are fused on a CPU with FMA; the kernel
    asks numpy which), on frequencies below, inside and above the BEM range and on its nodes."""
    from polarguide.sea._kernels import numpy_complex_product_is_fused

    rng = np.random.default_rng(4)
    n = 4000
    k = rng.uniform(0.002, 0.3, n)
    mu = rng.uniform(0.0, np.pi, n)
    w = np.concatenate([rng.uniform(0.0, 3.5, n - 10), hp.omega_bem[:10]])
    u = rng.uniform(0.0, 12.0, n)
    sign = rng.choice([-1.0, 1.0], n)
    want = _transfer_numpy(hp, k, mu, w, u, speed_coupling, sign)
    got = HP.transfer(hp, k, mu, w, u, speed_coupling=speed_coupling, sign=sign)
    assert isinstance(numpy_complex_product_is_fused(), bool)
    np.testing.assert_array_equal(got.view(float), want.view(float))


# ---------------------------------------------------------------------------------------------
# the station level across the breadth


@pytest.mark.equivalence
def test_transverse_level_changes_nothing_without_a_transverse_wave(hp):
    """Head and following seas (k_y = 0): every transverse level gives the centreline's bits."""
    import dataclasses

    k = np.array([0.01, 0.024, 0.05])
    for level in ("sides", "mean"):
        other = dataclasses.replace(hp, transverse_level=level, wave_integrals=None)
        for mu in (0.0, math.pi):
            a = HP.transfer(hp, k, mu, np.sqrt(9.81 * k), 3.0, exact=True)
            b = HP.transfer(other, k, mu, np.sqrt(9.81 * k), 3.0, exact=True)
            np.testing.assert_array_equal(a, b)


@pytest.mark.independent
@pytest.mark.parametrize("level", ["sides", "mean"])
def test_transverse_level_is_the_level_of_the_waterline_ends_or_mean(hp, level):
    """Beam-sea projections against their definition summed station by station: the level of
    station s is the mean of the elevation at the waterline ends y = +-b_s/2 (sides: the cosine
    of k_y b_s / 2) or over the breadth (mean: sin(x) / x), fitted by the projection."""
    import dataclasses

    other = dataclasses.replace(hp, transverse_level=level, wave_integrals=None)
    k = np.array([0.02, 0.045])
    mu = np.array([math.pi / 2, math.pi / 3])
    q, ky = k * np.cos(mu), k * np.sin(mu)
    got = HP._wave_integrals(other, k, q, ky)[:, 2:]
    xi = hp.x_m - hp.x_ref_m
    for n in range(k.size):
        lev = np.empty(xi.size, complex)
        for s in range(xi.size):
            half = 0.5 * hp.breadth_m[s]
            if level == "sides":
                f = 0.5 * (np.cos(ky[n] * half) + np.cos(-ky[n] * half))
            else:
                y = np.linspace(-half, half, 2001)
                f = np.trapezoid(np.cos(ky[n] * y), y) / (2 * half) if half > 0 else 1.0
            lev[s] = f * np.exp(-1j * q[n] * xi[s])
        np.testing.assert_allclose(got[n], hp.projection @ lev, rtol=1e-6, atol=1e-9)
