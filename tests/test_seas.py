"""Short-crested, multi-system seas: the equal-energy components of polarguide.sea.synthesis.

Independent checks: the cos-2s normalisation and directional moments against their closed forms
(Gamma-function ratios), the synthesised sea's omnidirectional moments against quadrature of the
JONSWAP spectrum, its sample variances (FFT series) against the spectrum, and the slope variance
along the hull against the closed form ``m4/g^2 (1 + a2)/2``.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import integrate

from polarguide.sea import synthesis as seas
from polarguide.sea import spectra
from polarguide.constants import G
from polarguide.errors import InputError


@pytest.mark.independent
@pytest.mark.parametrize("s", [1.0, 2.5, 10.0, 25.0, 75.0])
def test_cos2s_integrates_to_one_and_moments_match_closed_form(s):
    """The cos-2s spreading function integrates to one, and its moments match the closed forms
    s/(s+1) and s(s-1)/((s+1)(s+2))."""
    th = np.linspace(-np.pi, np.pi, 200001)
    d = seas.cos2s(th, s)
    assert integrate.trapezoid(d, th) == pytest.approx(1.0, abs=1e-9)
    for n in (1, 2):
        num = integrate.trapezoid(d * np.cos(n * th), th)
        assert seas.cos2s_moment(s, n) == pytest.approx(num, abs=1e-8)
    # the familiar closed forms
    assert seas.cos2s_moment(s, 1) == pytest.approx(s / (s + 1))
    assert seas.cos2s_moment(s, 2) == pytest.approx(s * (s - 1) / ((s + 1) * (s + 2)))


def _target_moments(hs, tp, gamma=3.3):
    """Moments of the JONSWAP spectrum over the synthesised band, scaled to m0 = (Hs/4)^2."""
    wp = 2 * np.pi / tp
    om = np.linspace(seas.OMEGA_MIN_FACTOR * wp, seas.OMEGA_MAX_FACTOR * wp, 200001)
    s = spectra.jonswap(om, hs, tp, gamma)
    scale = (hs / 4) ** 2 / integrate.trapezoid(s, om)
    return {n: scale * integrate.trapezoid(s * om**n, om) for n in range(5)}


@pytest.mark.independent
@pytest.mark.parametrize("s_par,heading", [(2.0, 180.0), (10.0, 150.0), (25.0, 0.0),
                                           (math.inf, 180.0)])
def test_carried_moments_match_the_spectrum(s_par, heading):
    """Omnidirectional m0..m2 and directional a1, a2 of every realisation against quadrature of
    the spectrum and the cos-2s closed forms. Measured over the 24 cases: m1 within 0.009 %, m2
    0.028 %, a1 0.018 %, a2 0.0004 absolute, mean direction 0.00025 rad (the finite set of
    components drawn per realisation); the bounds are 3-4 times that."""
    w = seas.WaveSystem(7.0, 12.0, heading, spreading_s=s_par)
    sea = seas.short_crested_sea_batch([w], 4.0, [[5, r] for r in range(6)], 1800.0, 0.25)
    tgt = _target_moments(7.0, 12.0)
    a1, a2 = seas.cos2s_moment(s_par, 1), seas.cos2s_moment(s_par, 2)
    for c in range(6):
        m = seas.directional_moments(sea, c)
        assert m["m0"] == pytest.approx((7.0 / 4) ** 2, rel=1e-12)
        for n in (1, 2):
            assert m[f"m{n}"] == pytest.approx(tgt[n], rel=1e-3)
        assert m["a1"] == pytest.approx(a1, rel=7e-4)
        assert m["a2"] == pytest.approx(a2, rel=0, abs=1.2e-3)
        # mean direction: the system's heading
        mean = np.angle(np.sum(sea.amplitude[sea.case == c] ** 2
                               * np.exp(1j * sea.mu[sea.case == c])))
        assert abs(np.angle(np.exp(1j * (mean - np.deg2rad(heading))))) < 1e-3


@pytest.mark.independent
def test_synthesised_series_variances_match_the_spectrum():
    """FFT series, ensemble of 24 realisations: elevation variance = m0 and the variance of the
    slope along the hull d(eta)/dx = m4/g^2 (1 + a2)/2, each within 2 % (zero speed, so the
    encounter frequency is the wave frequency). Measured: +0.98 % and -0.78 %, the sampling
    error of 24 one-hour records, so 2 % is about twice the agreement."""
    s_par = 4.0
    w = seas.WaveSystem(6.0, 11.0, 180.0, spreading_s=s_par)
    sea = seas.short_crested_sea_batch([w], 0.0, [[9, r] for r in range(24)], 3600.0, 0.25)
    dx = 0.5
    eta = seas.elevation(sea, [-dx, 0.0, dx])
    var = eta[:, 1].var(axis=-1).mean()
    tgt = _target_moments(6.0, 11.0)
    assert var == pytest.approx(tgt[0], rel=0.02)
    slope_x = (eta[:, 2] - eta[:, 0]) / (2 * dx)
    expect = tgt[4] / G**2 * (1 + seas.cos2s_moment(s_par, 2)) / 2
    assert slope_x.var(axis=-1).mean() == pytest.approx(expect, rel=0.02)


@pytest.mark.regression
def test_head_sea_slope_moment_exists_only_when_short_crested():
    """At exactly 180 deg the hull-averaged transverse slope (the beam-sea roll moment) vanishes
    in a long-crested sea and not in a short-crested one."""
    kw = dict(speed_m_s=5.0, seeds=[[1, 0]], duration_s=1200.0, dt_s=0.25)
    long_ = seas.short_crested_sea_batch([seas.WaveSystem(8, 13, 180.0, math.inf)], **kw)
    short = seas.short_crested_sea_batch([seas.WaveSystem(8, 13, 180.0, 10.0)], **kw)
    s_long = seas.wave_slope_hull_averaged(long_, 262.0, 40.0)
    s_short = seas.wave_slope_hull_averaged(short, 262.0, 40.0)
    assert np.abs(s_long).max() < 1e-12
    assert s_short.std() > 1e-4


@pytest.mark.regression
def test_two_systems_add_their_variances():
    sys2 = [seas.WaveSystem(5.0, 9.0, 180.0), seas.WaveSystem(3.0, 16.0, 120.0, 25.0)]
    sea = seas.short_crested_sea_batch(sys2, 2.0, [[3, 1]], 600.0, 0.5)
    assert sea.variance_m2[0] == pytest.approx((5 / 4) ** 2 + (3 / 4) ** 2, rel=1e-12)
    assert set(np.unique(sea.system)) == {0, 1}


@pytest.mark.regression
def test_same_seed_same_sea_and_different_seed_different_sea():
    w = seas.WaveSystem(6.0, 12.0, 150.0)
    a = seas.effective_wave(seas.short_crested_sea_batch([w], 3.0, [[1, 2]], 600, 0.5), 262.0)
    b = seas.effective_wave(seas.short_crested_sea_batch([w], 3.0, [[1, 2]], 600, 0.5), 262.0)
    c = seas.effective_wave(seas.short_crested_sea_batch([w], 3.0, [[1, 3]], 600, 0.5), 262.0)
    assert np.array_equal(a, b)
    assert not np.allclose(a, c)


@pytest.mark.equivalence
def test_single_precision_series_round_the_double_ones():
    """The cube's heave-pitch path synthesises float32 series (simulate.SERIES_DTYPE_HP): the
    same float64 bin sums, one single-precision FFT. An equivalence check, not validation:
    against the float64 series of the same sea (the path the physics tests validate), the error
    stays at float32 rounding, below 1e-5 of the series' largest value, and is not zero (the
    single-precision path is really taken)."""
    w = seas.WaveSystem(7.0, 13.0, 165.0, spreading_s=10.0)
    kw = dict(speed_m_s=[0.0, 6.0, 12.0], seeds=[[4, r] for r in range(3)], duration_s=5400.0,
              dt_s=0.5)
    d64 = seas.short_crested_sea_batch([w], **kw)
    d32 = seas.short_crested_sea_batch([w], **kw, series_dtype="float32")
    for f in (lambda s: seas.elevation(s, [-100.0, 0.0, 120.0]),
              lambda s: seas.wave_slope_hull_averaged(s, 262.0, 40.0)):
        a, b = f(d64), f(d32)
        assert a.dtype == np.float64 and b.dtype == np.float32 and a.shape == b.shape
        err = np.abs(b.astype(float) - a).max() / np.abs(a).max()
        assert 0.0 < err < 1e-5


@pytest.mark.regression
def test_series_dtype_bad_value_names_the_field():
    with pytest.raises(InputError, match="series_dtype"):
        seas.short_crested_sea_batch([seas.WaveSystem(3.0, 10.0, 180.0)], 0.0, [[1]], 600.0, 0.5,
                                     series_dtype="float16")


@pytest.mark.regression
@pytest.mark.parametrize("kw,field", [
    (dict(hs_m=-1.0, tp_s=10.0, heading_deg=180.0), "hs_m"),
    (dict(hs_m=3.0, tp_s=0.0, heading_deg=180.0), "tp_s"),
    (dict(hs_m=3.0, tp_s=10.0, heading_deg=270.0), "heading_deg"),
    (dict(hs_m=3.0, tp_s=10.0, heading_deg=180.0, spreading_s=-2.0), "spreading_s"),
])
def test_wave_system_bad_input_names_the_field(kw, field):
    with pytest.raises(InputError, match=field):
        seas.WaveSystem(**kw)
