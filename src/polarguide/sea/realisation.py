"""Long-crested irregular seas synthesised by FFT in the encounter frequency: seeded realisations
along the hull, the surface elevation at stations, Grim's effective wave and the wave slopes.

Conventions (interfaces section 1): SI units; wave heading ``mu`` [rad] is the angle between the ship's
course and the direction the waves travel, 0 = following seas, pi/2 = beam seas, pi = head seas.

Geometry of the irregular sea
-----------------------------
In the earth frame the ship sails along +X at speed U; a long-crested component travels in the
direction (cos mu, sin mu) in ship axes (x forward, y to port), so for 0 < mu < pi it comes from
starboard.  Its elevation is ``a cos(k X cos mu + k Y sin mu - omega t + eps)``.  With the ship-fixed
coordinate ``xi = X - U t`` (relative to the reference point, midship, positive forward) this is

    eta(xi, t) = a cos(k xi cos mu - omega_e,s t + eps),   omega_e,s = omega - k U cos mu,

the *signed* encounter frequency.  Crests move along the hull at ``omega_e,s / (k cos mu)``: aft in head
seas, forward when waves overtake the ship in following seas, aft again when the ship overtakes them.

Synthesis by FFT
----------------
Realisations are built on a uniform grid of encounter frequencies ``omega_e = j d_omega_e`` with
``d_omega_e = 2 pi / T_rep`` and ``T_rep = n_fft dt >= duration`` (so the record never repeats within a
run).  For each bin every wave frequency root of ``omega_e = |omega - omega^2 U cos(mu)/g|`` carries
one component (1 root in head and beam seas, up to 3 in following seas).  The root's share of the
spectrum is the exact wave-frequency interval that maps into the bin, so the variance is conserved and
stays finite at the fold ``omega* = g/(2 U cos mu)`` where ``d omega_e / d omega = 0`` (see
:func:`irregular_sea`).  Time series are then one inverse real FFT per point (or per batch); nothing
is ever summed component by component at each time step.
"""

from __future__ import annotations


from collections.abc import Sequence
from dataclasses import dataclass
from functools import cached_property

import numpy as np
from numpy.typing import ArrayLike
from scipy import fft as _fft

from polarguide.sea._kernels import bin_spectrum as _bin_spectrum
from polarguide.constants import G
from polarguide.errors import InputError
from polarguide.sea.effective import _rho_of_x
from polarguide.sea.spectra import _PM_B, _X_PEAK, _peak_factor, _pm_moment, _pm_shape, _resolve_tp

__all__ = ["SeaRealisation", "irregular_sea", "irregular_sea_batch", "elevation", "effective_wave", "wave_slope_midship"]


# ------------------------------------------------------------------------------------------------
# irregular seas
class EncounterGrid:
    """Time and encounter-frequency axes of a sea synthesised on an FFT grid (``dt_s``, ``n_t``,
    ``n_fft`` attributes of the subclass)."""

    #: Precision of the series synthesised from the sea, "float64" or "float32"
    #: (:func:`_synthesise`; a component sea carries its own, :class:`polarguide.sea.shortcrested.ComponentSea`).
    series_dtype = "float64"

    @property
    def time_s(self) -> np.ndarray:
        """Sample times. [s]"""
        return np.arange(self.n_t) * self.dt_s

    @property
    def d_omega_e(self) -> float:
        """Encounter-frequency spacing ``2 pi / (n_fft dt)``. [rad s⁻¹]"""
        return 2.0 * np.pi / (self.n_fft * self.dt_s)


@dataclass(frozen=True)
class SeaRealisation(EncounterGrid):
    """One realisation (or a batch) of a long-crested irregular sea on an encounter-frequency grid.

    Arrays with a leading batch shape ``...`` (``()`` for a single realisation, ``(n_case,)`` for a
    batch); the last axis of the per-root arrays holds the up to three wave-frequency roots of a bin
    (slot 0: below the fold, the only root in head/beam seas; slot 1: between the fold and the
    speed-matching frequency ``g/(U cos mu)``; slot 2: above it, where the ship overtakes the waves).

    Attributes
    ----------
    omega_e : numpy.ndarray, (n_bins,)
        Encounter frequency of the bins, ``j * d_omega_e``, j = 0..n_bins-1.  Bin 0 holds the waves
        that travel with the ship (following seas, ``omega ~ g/(U cos mu)``): a steady pattern along
        the hull. [rad s⁻¹]
    omega : numpy.ndarray, (..., n_bins, 3)
        Wave frequency of each root, NaN where there is none. [rad s⁻¹]
    k : numpy.ndarray, (..., n_bins, 3)
        Wave number of each root, 0 where there is none. [rad m⁻¹]
    amplitude : numpy.ndarray, (..., n_bins, 3)
        Component amplitude ``sqrt(2 int S d_omega)`` over the root's wave-frequency interval
        (``~ sqrt(2 S(omega) d_omega)``), 0 where there is none. [m]
    phase : numpy.ndarray, (..., n_bins, 3)
        Random phase ``eps`` of the earth-frame component
        ``a cos(k (X cos mu + Y sin mu) - omega t + eps)``, uniform on [0, 2 pi). [rad]
    sign : numpy.ndarray, (..., n_bins, 3)
        Sign of the signed encounter frequency of the root (-1: the ship overtakes the waves). [-]
    speed_m_s, heading_rad, hs_m, tp_s : numpy.ndarray, (...)
        Ship speed [m s⁻¹], wave heading [rad], significant wave height [m], peak period [s].
    dt_s : float
        Time step. [s]
    n_t : int
        Number of time samples, ``t = arange(n_t) * dt``.
    n_fft : int
        FFT length; the record repeats after ``n_fft * dt >= duration``. [-]
    spectrum : str
        Spectrum family.
    gamma : float
        JONSWAP peak enhancement factor. [-]
    """

    omega_e: np.ndarray
    omega: np.ndarray
    k: np.ndarray
    amplitude: np.ndarray
    phase: np.ndarray
    sign: np.ndarray
    speed_m_s: np.ndarray
    heading_rad: np.ndarray
    hs_m: np.ndarray
    tp_s: np.ndarray
    dt_s: float
    n_t: int
    n_fft: int
    spectrum: str
    gamma: float

    @cached_property
    def _active(self):
        """The non-empty components, flat: (mask, flat (case, bin) index, a e^{-i s eps}, k, s, mu).

        Most root slots are empty outside following seas, and bins above a case's own cut hold
        nothing; every series is built from these entries only.
        """
        on = self.amplitude > 0
        idx = np.nonzero(on)
        cell = np.ravel_multi_index(idx[:-1], self.amplitude.shape[:-1])
        s = self.sign[on]
        ph = self.amplitude[on] * np.exp(-1j * (s * self.phase[on]))
        mu = np.broadcast_to(np.asarray(self.heading_rad)[..., None, None], on.shape)[on]
        return on, cell, ph, self.k[on], s, mu

    @property
    def phasor(self) -> np.ndarray:
        """Complex midship component ``a exp(-i s eps)`` of every root (0 where none). [m]"""
        on, _, ph, *_ = self._active
        out = np.zeros(self.amplitude.shape, dtype=complex)
        out[on] = ph
        return out

    @property
    def variance_m2(self) -> np.ndarray:
        """Variance carried by the components, ``sum a^2 / 2``; compare with ``(Hs/4)^2``. [m²]"""
        return 0.5 * np.sum(self.amplitude**2, axis=(-2, -1))


def _fft_length(duration_s, dt_s):
    n_t = int(np.floor(duration_s / dt_s + 1e-9)) + 1
    return n_t, _fft.next_fast_len(max(n_t, 16), real=True)


def _branches(c, we):
    """Wave-frequency roots of |omega - c omega^2| = we on the three branches.

    c = U cos(mu)/g broadcast against we.  Branch 1 ``2we/(1 + sqrt(1 - 4c we))`` is the only root for
    c <= 0 and the root below the fold for c > 0; branch 2 ``(1 + sqrt(1 - 4c we))/(2c)`` lies between
    the fold and 1/c; branch 3 ``(1 + sqrt(1 + 4c we))/(2c)`` above 1/c (signed encounter < 0).
    Returns the three root arrays (NaN where absent) for we clipped to the branch's domain.
    """
    pos = c > 0
    cs = np.where(pos, c, 1.0)
    d1 = np.sqrt(np.maximum(1.0 - 4.0 * c * we, 0.0))
    w1 = 2.0 * we / (1.0 + d1)
    w2 = np.where(pos, (1.0 + d1) / (2.0 * cs), np.nan)
    w3 = np.where(pos, (1.0 + np.sqrt(1.0 + 4.0 * cs * we)) / (2.0 * cs), np.nan)
    return w1, w2, w3


def _roots_and_intervals(c, we, dwe):
    """Roots, signs and the exact wave-frequency interval of each root of each encounter bin.

    Returns ``omega`` (NaN where no root), ``lo`` and ``hi`` (interval ends, 0 where no root) and
    ``sign``, each shaped like ``broadcast(c, we) + (3,)``.
    """
    pos = c > 0
    fold = np.where(pos, 1.0 / (4.0 * np.where(pos, c, 1.0)), np.inf)  # largest we on branches 1, 2
    # bin edges; the last bin below the fold takes the encounter range up to the fold, so the
    # interval between the two branches near omega* is counted once and never lost
    lo = np.maximum(we - 0.5 * dwe, 0.0)
    hi = np.where(we + dwe > fold, fold, we + 0.5 * dwe)
    has = (we <= fold, (we <= fold) & pos, pos)
    r = _branches(c, we)
    at_lo = _branches(c, np.minimum(lo, fold))
    at_hi = _branches(c, np.minimum(hi, fold))
    at_lo3 = _branches(c, lo)[2]
    at_hi3 = _branches(c, we + 0.5 * dwe)[2]
    ends = ((at_lo[0], at_hi[0]), (at_hi[1], at_lo[1]), (at_lo3, at_hi3))  # branch 2 decreases
    omega = np.stack([np.where(h, ri, np.nan) for h, ri in zip(has, r)], -1)
    lo_w = np.stack([np.where(h, e[0], 0.0) for h, e in zip(has, ends)], -1)
    hi_w = np.stack([np.where(h, e[1], 0.0) for h, e in zip(has, ends)], -1)
    sign = np.broadcast_to(np.array([1.0, 1.0, -1.0]), omega.shape)
    return omega, lo_w, hi_w, sign


def _cumulative_shape(x, gamma):
    """``int_0^x s(x') gamma^r(x') dx' / I0(gamma)``: the fraction of m0 below omega = x omega_p.

    Pierson-Moskowitz part in closed form, ``exp(-b x^-4)/(4b)``; the peak's excess by a cumulative
    trapezoid on the peak grid (zero below it, complete above it).
    """
    x = np.asarray(x, dtype=float)
    pos = x > 0
    with np.errstate(over="ignore", under="ignore", divide="ignore"):
        pm = np.where(pos, np.exp(-_PM_B / np.where(pos, x, 1.0) ** 4), 0.0) / (4.0 * _PM_B)
    if gamma == 1.0:
        return pm / _pm_moment(0)
    xp = _X_PEAK
    f = _pm_shape(xp, 1.0) * (_peak_factor(xp, 1.0, gamma) - 1.0)
    cum = np.concatenate([[0.0], np.cumsum(0.5 * (f[1:] + f[:-1]) * np.diff(xp))])
    return (pm + np.interp(x, xp, cum)) / (_pm_moment(0) + cum[-1])


def _realise(hs, tp, speed, heading, seeds, duration_s, dt_s, spectrum, gamma, omega_max_factor):
    """Shared core of :func:`irregular_sea` and :func:`irregular_sea_batch` (1-D case arrays)."""
    n_t, n_fft = _fft_length(duration_s, dt_s)
    n_half = n_fft // 2 - 1  # positive bins below Nyquist (Nyquist carries nothing)
    dwe = 2.0 * np.pi / (n_fft * dt_s)
    c = speed * np.cos(heading) / G
    omega_cut = omega_max_factor * 2.0 * np.pi / tp
    # highest encounter frequency of any wave below the cut: at the cut itself, or at the fold
    # omega* = 1/(2c) when that lies below the cut
    we_cut = np.abs(omega_cut - c * omega_cut**2)
    fold_below_cut = (c > 0) & (2.0 * c * omega_cut > 1.0)
    we_cut = np.where(fold_below_cut, np.maximum(we_cut, 1.0 / (4.0 * np.where(c > 0, c, 1.0))),
                      we_cut)
    # only the (case, bin) pairs below each case's own cut are worked on
    n_need = np.minimum(n_half + 1, np.ceil(we_cut / dwe).astype(int) + 2)
    n_bins = int(n_need.max())
    n = len(hs)
    ci = np.repeat(np.arange(n), n_need)
    bi = np.arange(ci.size) - np.repeat(np.cumsum(n_need) - n_need, n_need)
    we = dwe * np.arange(n_bins)
    om_p, lo, hi, _ = _roots_and_intervals(c[ci, None], we[bi, None], dwe)
    om_p, lo, hi = om_p.reshape(-1, 3), lo.reshape(-1, 3), hi.reshape(-1, 3)
    valid = np.isfinite(om_p) & (om_p <= omega_cut[ci, None])
    vi, vs = np.nonzero(valid)
    case = ci[vi]
    # a^2/2 = the spectrum integrated over the root's interval (= S(omega_r) d_omega_r to first order;
    # exact in the variance even where a few wide bins at the fold span the spectral peak)
    g_eff = 1.0 if spectrum == "bretschneider" else float(gamma)
    wp = 2.0 * np.pi / tp[case]
    share = (_cumulative_shape(hi[vi, vs] / wp, g_eff) - _cumulative_shape(lo[vi, vs] / wp, g_eff))
    omega = np.full((n, n_bins, 3), np.nan)
    k = np.zeros((n, n_bins, 3))
    amplitude = np.zeros((n, n_bins, 3))
    where = (case, bi[vi], vs)
    omega[where] = om_p[vi, vs]
    k[where] = om_p[vi, vs] ** 2 / G
    amplitude[where] = np.sqrt(2.0 * (hs[case] / 4.0) ** 2 * np.maximum(share, 0.0))
    sign = np.broadcast_to(np.array([1.0, 1.0, -1.0]), (n, n_bins, 3))
    phase = np.empty((n, n_bins, 3))
    for i, seed in enumerate(seeds):
        # filled bin by bin in order, so bin j gets the same phases whatever n_bins the batch needs
        phase[i] = np.random.default_rng(seed).uniform(0.0, 2.0 * np.pi, (n_bins, 3))
    return SeaRealisation(
        omega_e=we, omega=omega, k=k,
        amplitude=amplitude, phase=phase, sign=np.array(sign), speed_m_s=speed, heading_rad=heading,
        hs_m=hs, tp_s=tp, dt_s=float(dt_s), n_t=n_t, n_fft=n_fft, spectrum=spectrum,
        gamma=float(gamma))


def _check_run(duration_s, dt_s):
    if not (np.isfinite(dt_s) and dt_s > 0):
        raise InputError("must be finite and > 0", field="dt_s", value=dt_s)
    if not (np.isfinite(duration_s) and duration_s >= dt_s):
        raise InputError("must be finite and >= dt_s", field="duration_s", value=duration_s)


def irregular_sea(hs_m: float, tp_s: float | None, speed_m_s: float, heading_rad: float,
                  duration_s: float, dt_s: float, seed: int | Sequence[int],
                  spectrum: str = "jonswap", gamma: float = 3.3, tz_s: float | None = None,
                  omega_max_factor: float = 8.0) -> SeaRealisation:
    """A seeded realisation of a long-crested irregular sea, built for FFT synthesis in the ship frame.

    The encounter axis is ``omega_e = j d_omega_e``, ``d_omega_e = 2 pi/(n_fft dt)``, with
    ``n_fft >= duration/dt + 1`` so the record does not repeat within the run.  Each bin carries one
    component per root ``omega_r`` of ``|omega - omega^2 U cos(mu)/g| = omega_e``.  Its share of the
    spectrum is the exact wave-frequency interval that maps into the bin, of length
    ``d_omega_r ~ d_omega_e / |1 - 2 omega U cos(mu)/g|`` away from the fold, and its amplitude is
    ``sqrt(2 int S d_omega)`` over that interval (``= sqrt(2 S(omega_r) d_omega_r)`` to first order;
    integrating, via the spectrum's cumulative m0, keeps the variance exact where wide bins span the
    peak).  At the fold ``omega* = g/(2 U cos mu)`` (following seas) the Jacobian is infinite: this
    regularises it, the interval stays finite (of order ``sqrt(d_omega_e g/(U cos mu))`` each side of
    omega*) and the last bin below the fold takes the encounter range up to it, so the bins partition
    the wave-frequency axis.  Near the fold a few wide intervals are lumped into one component each, at
    the root's k.  Lost are only waves above ``omega_max_factor`` times the peak frequency
    (< 0.05 % of m0 at 8) and encounter frequencies above Nyquist ``pi/dt``; check
    :attr:`SeaRealisation.variance_m2` against ``(Hs/4)^2``.  Bin 0 carries the waves that travel with
    the ship, a steady pattern along the hull.

    Parameters
    ----------
    hs_m : float
        Significant wave height. [m]
    tp_s : float or None
        Peak period. [s]  Exactly one of ``tp_s`` and ``tz_s``.
    speed_m_s : float
        Ship speed. [m s⁻¹]
    heading_rad : float
        Wave heading, 0 = following, pi = head seas. [rad]
    duration_s : float
        Length of the record. [s]
    dt_s : float
        Time step. [s]
    seed : int or sequence of int
        Seed of :func:`numpy.random.default_rng` for the phases: equal seeds give equal seas,
        different seeds independent ones.
    spectrum : {"jonswap", "bretschneider"}
        Spectrum family.
    gamma : float, default 3.3
        JONSWAP peak enhancement factor. [-]
    tz_s : float, optional
        Zero up-crossing period instead of ``tp_s``. [s]
    omega_max_factor : float, default 8
        Wave frequencies above this multiple of the peak frequency are left out. [-]

    Returns
    -------
    SeaRealisation
        Bins and components (batch shape ``()``); feed it to :func:`elevation`,
        :func:`effective_wave` and :func:`wave_slope_midship`.
    """
    real = irregular_sea_batch(hs_m, tp_s, speed_m_s, heading_rad, [seed], duration_s, dt_s,
                               spectrum=spectrum, gamma=gamma, tz_s=tz_s,
                               omega_max_factor=omega_max_factor)
    return SeaRealisation(**{f: (getattr(real, f)[0] if f in _CASE_FIELDS else getattr(real, f))
                             for f in real.__dataclass_fields__})


_CASE_FIELDS = {"omega", "k", "amplitude", "phase", "sign", "speed_m_s", "heading_rad", "hs_m", "tp_s"}


def irregular_sea_batch(hs_m: ArrayLike, tp_s: ArrayLike | None, speed_m_s: ArrayLike,
                        heading_rad: ArrayLike, seeds: Sequence[int | Sequence[int]],
                        duration_s: float, dt_s: float, spectrum: str = "jonswap",
                        gamma: ArrayLike = 3.3, tz_s: ArrayLike | None = None,
                        omega_max_factor: float = 8.0) -> SeaRealisation:
    """Many realisations at once (different seeds and/or sea states, speeds, headings).

    Case ``i`` equals ``irregular_sea(hs_m[i], ..., seeds[i])`` exactly; all cases share one encounter
    grid (same duration and time step), so every series of the batch comes from one batched irfft.

    Parameters
    ----------
    hs_m, tp_s, speed_m_s, heading_rad : array_like
        Significant wave height [m], peak period [s] (or None with ``tz_s``), ship speed [m s⁻¹] and
        wave heading [rad] of each case; broadcast against ``seeds``.
    seeds : sequence
        One :func:`numpy.random.default_rng` seed per case (int or sequence of int).
    duration_s, dt_s : float
        Record length and time step. [s]
    spectrum, gamma, tz_s, omega_max_factor
        As in :func:`irregular_sea`.

    Returns
    -------
    SeaRealisation
        Batch shape ``(n_case,)``.
    """
    _check_run(duration_s, dt_s)
    if spectrum not in ("jonswap", "bretschneider"):
        raise InputError("must be 'jonswap' or 'bretschneider'", field="spectrum", value=spectrum)
    seeds = list(seeds)
    n = len(seeds)
    tp = _resolve_tp(tp_s, tz_s, spectrum, gamma)
    hs = np.asarray(hs_m, dtype=float)
    if not np.all(np.isfinite(hs)) or np.any(hs < 0):
        raise InputError("must be finite and >= 0", field="hs_m", value=hs_m)
    speed = np.asarray(speed_m_s, dtype=float)
    if not np.all(np.isfinite(speed)) or np.any(speed < 0):
        raise InputError("must be finite and >= 0", field="speed_m_s", value=speed_m_s)
    heading = np.asarray(heading_rad, dtype=float)
    if not np.all(np.isfinite(heading)):
        raise InputError("must be finite", field="heading_rad", value=heading_rad)
    try:
        hs, tp, speed, heading = (np.broadcast_to(a, (n,)).astype(float)
                                  for a in (hs, tp, speed, heading))
    except ValueError:
        raise InputError(f"hs_m, tp_s, speed_m_s and heading_rad must be scalars or have one value "
                         f"per seed ({n})", field="seeds", value=n) from None
    return _realise(hs, tp, speed, heading, seeds, duration_s, dt_s, spectrum, gamma,
                    omega_max_factor)


def _synthesise(real, values):
    """Time series ``sum Re(C_j e^{i we_j t})`` of the active components' complex ``values``.

    The bin coefficients ``C_j`` are the sums of ``values`` over the roots of each bin; the last axis
    of ``values`` may carry extra series (e.g. points along the hull), which come out before time.
    The series are float64, or float32 where the sea says so (``series_dtype``, the cube's
    heave-pitch path): the bin sums are float64 either way, then one single-precision FFT.
    """
    _, cell, *_ = real._active
    # (..., n_bins); component seas (polarguide.sea.shortcrested) say their own
    shape = getattr(real, "cell_shape", None) or real.amplitude.shape[:-1]
    single = real.series_dtype == "float32"
    values = np.asarray(values)
    extra = values.shape[1:]
    n_extra = int(np.prod(extra))
    v = np.ascontiguousarray(values.reshape(len(cell), n_extra), dtype=complex)
    n_bins = shape[-1]
    n_lead = int(np.prod(shape[:-1]))
    spec = np.zeros((n_lead, n_extra, real.n_fft // 2 + 1), dtype=complex)
    if single:
        out = np.empty(spec.shape, np.complex64)  # bins below n_bins: written by _bin_spectrum
        out[..., n_bins:] = 0.0
    else:
        out = spec
    # the bins' sums times n / 2 (irfft divides by n and halves the pair), the DC term real times
    # n: one compiled pass instead of a bincount per series and part
    _bin_spectrum(np.ascontiguousarray(cell, dtype=np.int64), v, n_bins, real.n_fft / 2.0,
                  float(real.n_fft), spec, out)
    out = out.reshape(tuple(shape[:-1]) + tuple(extra) + (out.shape[-1],))
    return _fft.irfft(out, n=real.n_fft, axis=-1, overwrite_x=True)[..., :real.n_t]


def elevation(realisation: SeaRealisation, x_m: ArrayLike) -> np.ndarray:
    """Wave elevation at ship-fixed points along the centreline. [m]

    ``eta(xi, t) = sum a cos(k xi cos mu - omega_e,s t + eps)``: at mu = pi crests move from bow to stern.
    Bin coefficient ``C_j(xi) = sum_r a_r exp(-i s_r (k_r xi cos mu + eps_r))``, s_r the sign of the
    root's signed encounter frequency, then one irfft.

    Parameters
    ----------
    realisation : SeaRealisation
        From :func:`irregular_sea` or :func:`irregular_sea_batch`.
    x_m : array_like, (n_x,)
        Positions relative to the reference point (midship), positive forward. [m]

    Returns
    -------
    numpy.ndarray, (..., n_x, n_t)
        Elevation, positive up. [m]
    """
    x = np.atleast_1d(np.asarray(x_m, dtype=float))
    _, _, ph, k, s, mu = realisation._active
    values = ph[:, None] * np.exp(-1j * (s * k * np.cos(mu))[:, None] * x[None, :])
    return _synthesise(realisation, values)


def effective_wave(realisation: SeaRealisation, lpp_m: ArrayLike) -> np.ndarray:
    """Time series of Grim's effective wave amplitude ``zeta_eff(t)``, positive = crest amidships. [m]

    Each component is weighted by ``rho(omega_r)`` of :func:`effective_wave_ratio` with
    ``k -> k |cos mu|``: ``zeta_eff(t)`` is the least-squares amplitude of ``cos(2 pi xi / L)`` fitted to
    the elevation over ``-L/2 <= xi <= L/2`` (hull centred on the reference point).

    Parameters
    ----------
    realisation : SeaRealisation
        From :func:`irregular_sea` or :func:`irregular_sea_batch`.
    lpp_m : array_like
        Ship length, scalar or one per case. [m]

    Returns
    -------
    numpy.ndarray, (..., n_t)
        Effective wave amplitude. [m]
    """
    r = realisation
    on, _, ph, k, _, mu = r._active
    if hasattr(r, "component_case_values"):  # a short-crested component sea
        lpp = r.component_case_values(lpp_m)
    else:
        lpp = np.broadcast_to(np.asarray(lpp_m, dtype=float)[..., None, None], on.shape)[on]
    return _synthesise(r, _rho_of_x(k * np.abs(np.cos(mu)) * lpp / 2.0) * ph)


def wave_slope_midship(realisation: SeaRealisation) -> np.ndarray:
    """Transverse wave slope ``d eta / d y`` at midship on the centreline (y to port). [rad]

    ``sum a k sin(mu) sin(omega_e,s t - eps)``; zero in head and following seas.  The slope variance
    grows with the frequency cut (the ``k^2 S`` spectrum decays only as omega^-1), so it depends on
    ``omega_max_factor`` and the time step; roll responds only near its natural frequency.

    Parameters
    ----------
    realisation : SeaRealisation
        From :func:`irregular_sea` or :func:`irregular_sea_batch`.

    Returns
    -------
    numpy.ndarray, (..., n_t)
        Wave slope. [rad]
    """
    _, _, ph, k, s, mu = realisation._active
    # Re(-i s a k sin(mu) e^{i(we t - s eps)}) = s a k sin(mu) sin(we t - s eps)
    return _synthesise(realisation, -1j * s * k * np.sin(mu) * ph)


def wave_slope_hull_averaged(realisation: SeaRealisation, lpp_m: float,
                             breadth_m: float) -> np.ndarray:
    """Transverse wave slope averaged over the waterplane of a ship of length L and beam B. [rad]

    As :func:`wave_slope_midship`, with each component weighted by the mean of
    ``cos(k x cos mu) cos(k y sin mu)`` over ``|x| <= L/2, |y| <= B/2``, i.e.
    ``sinc(k cos(mu) L/2) sinc(k sin(mu) B/2)`` (sinc(u) = sin(u)/u): waves much shorter than the
    ship cancel along it and do not roll it. The roll-exciting moment of the slope is then
    ``Delta g GM r slope`` with the effective-slope coefficient r of the caller's choice.

    Parameters
    ----------
    realisation : SeaRealisation
    lpp_m, breadth_m : float
        Ship length and breadth. [m]

    Returns
    -------
    numpy.ndarray, (..., n_t)
        Hull-averaged slope. [rad]
    """
    _, _, ph, k, s, mu = realisation._active
    avg = (np.sinc(k * np.cos(mu) * lpp_m / (2.0 * np.pi))
           * np.sinc(k * np.sin(mu) * breadth_m / (2.0 * np.pi)))
    return _synthesise(realisation, -1j * s * k * np.sin(mu) * avg * ph)
