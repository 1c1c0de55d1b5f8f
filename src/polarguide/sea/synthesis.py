"""Irregular seas synthesised on the ship's encounter FFT grid: long-crested, short-crested and
multi-system seas as one set of wave components, and every series of the ship (elevation along
the hull, Grim's effective wave, wave slopes) from one inverse FFT per series.

Conventions (interfaces section 1): SI units; wave heading ``mu`` [rad] is the angle between the ship's
course and the direction the waves travel, 0 = following seas, pi/2 = beam seas, pi = head seas;
positive when the waves come from starboard.

Geometry
--------
In the earth frame the ship sails along +X at speed U; a component travels in the direction
(cos mu, sin mu) in ship axes (x forward, y to port), so for 0 < mu < pi it comes from starboard.
Its elevation is ``a cos(k X cos mu + k Y sin mu - omega t + eps)``.  With the ship-fixed coordinate
``xi = X - U t`` (relative to the reference point, midship, positive forward) this is

    eta(xi, t) = a cos(k xi cos mu - omega_e,s t + eps),   omega_e,s = omega - k U cos mu,

the *signed* encounter frequency.  Crests move along the hull at ``omega_e,s / (k cos mu)``: aft in head
seas, forward when waves overtake the ship in following seas, aft again when the ship overtakes them.

Wave systems
------------
A sea state is one or more wave systems (a wind sea, a swell), each a JONSWAP (or Bretschneider)
spectrum with a cos-2s directional spreading about its mean direction:

    S(omega, theta) = S(omega) D(theta - theta0),
    D(theta) = C(s) cos^(2s)(theta / 2),  C(s) = Gamma(s + 1) / (2 sqrt(pi) Gamma(s + 1/2)),

on -pi..pi (Longuet-Higgins et al. 1963; Mitsuyasu et al. 1975). ``s = inf`` is long-crested.

One synthesis
-------------
A realisation (or a batch of them) is a flat list of components, :class:`SeaRealisation`.  The
encounter axis is ``omega_e = j d_omega_e``, ``d_omega_e = 2 pi / (n_fft dt)``, ``n_fft dt >= duration``
(so the record never repeats within a run).  Each component lands in the bin nearest to the
modulus of its signed encounter frequency; the bin coefficients are the sums of the components'
complex amplitudes, and a time series is one inverse real FFT per point (or per batch): nothing
is summed component by component at each time step.

Two ways of drawing the components from a spectrum
--------------------------------------------------
* **On the encounter grid** (:func:`irregular_sea_batch`; one long-crested system per case): every
  bin carries one component per wave-frequency root of ``|omega - omega^2 U cos(mu)/g| = omega_e``
  (1 root in head and beam seas, up to 3 in following seas), of amplitude ``sqrt(2 int S d_omega)``
  over the exact wave-frequency interval that maps into the bin, with a random phase.  The
  components sit on their bins exactly, the variance is conserved and stays finite at the fold
  ``omega* = g/(2 U cos mu)`` where ``d omega_e / d omega = 0``.  The roots depend on the direction,
  so the method takes one direction per case.
* **Equal energy** (:func:`short_crested_sea_batch`; any spreading and number of systems): each
  system is ``n_components`` waves of energy ``a^2 / 2 = m0 / n``, frequencies stratified in the
  spectrum's cumulative energy (one random frequency inside each of ``n`` equal-energy slices),
  directions likewise in the spreading's cumulative distribution, the two paired by a random
  permutation, so every component has its own frequency and direction and no two share a phase
  relation.  Binning moves each component's encounter frequency by at most half a bin,
  ``pi / (n_fft dt)``.  A long-crested system (``s = inf``) is its one-direction case.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from dataclasses import dataclass
from functools import cached_property

import numpy as np
from numpy.typing import ArrayLike
from scipy import fft as _fft
from scipy import special

from polarguide.constants import G
from polarguide.errors import InputError
from polarguide.sea import encounter as encounter_mod
from polarguide.sea import spectra
from polarguide.sea._kernels import bin_spectrum as _bin_spectrum
from polarguide.sea.effective import _rho_of_x
from polarguide.sea.spectra import _PM_B, _X_PEAK, _peak_factor, _pm_moment, _pm_shape, _resolve_tp

__all__ = ["WaveSystem", "SeaRealisation", "ComponentSea", "irregular_sea", "irregular_sea_batch",
           "short_crested_sea_batch", "elevation", "effective_wave", "wave_slope_midship",
           "wave_slope_hull_averaged", "cos2s", "cos2s_normalisation", "cos2s_moment",
           "directional_moments", "DEFAULT_SPREADING_S", "DEFAULT_SWELL_SPREADING_S"]

DEFAULT_SPREADING_S = 10.0
"""Default cos-2s spreading parameter: about 10 for a wind sea, 25-75 for swell (Mitsuyasu's
s_max as Goda recommends it; methods-reference 12a.1, RECALLED, UNVERIFIED). Frequency
independent here. [-]"""

DEFAULT_SWELL_SPREADING_S = 25.0
"""Default cos-2s parameter of a second (swell) system: the low end of the 25-75 that
methods-reference 12a.1 gives for swell (RECALLED, UNVERIFIED). [-]"""

N_COMPONENTS = 1024
"""Wave components per system and realisation (equal energy, stratified). [-]"""

OMEGA_MAX_FACTOR = 4.0
"""Equal-energy components: waves above this multiple of the peak frequency are left out
(0.5 % of m0 for Pierson-Moskowitz): the effective wave and the hull-averaged slope of waves
that short cancel along a ship. [-]"""

OMEGA_MIN_FACTOR = 0.3
"""Equal-energy components: waves below this multiple of the peak frequency are left out
(< 1e-8 of m0). [-]"""

_N_CDF = 4001


# ------------------------------------------------------------------------------------------------
# wave systems and the cos-2s spreading
@dataclass(frozen=True)
class WaveSystem:
    """One wave system of a sea state.

    Attributes
    ----------
    hs_m : float
        Significant wave height. [m]
    tp_s : float
        Peak period. [s]
    heading_deg : float
        Mean direction relative to the ship: 180 = head seas, 0 = following, positive when the
        waves come from the starboard side (signed -180..180; 0..180 alone is starboard). [deg]
    spreading_s : float or None
        cos-2s spreading parameter; None = :data:`DEFAULT_SPREADING_S`, ``math.inf`` =
        long-crested. [-]
    gamma : float
        JONSWAP peak enhancement factor. [-]
    """

    hs_m: float
    tp_s: float
    heading_deg: float
    spreading_s: float | None = None
    gamma: float = 3.3

    def __post_init__(self):
        for name, v in (("hs_m", self.hs_m), ("tp_s", self.tp_s)):
            if not (np.isfinite(v) and v > 0):
                raise InputError("must be a positive number", field=name, value=v)
        if not (np.isfinite(self.heading_deg) and -180.0 <= self.heading_deg <= 180.0):
            raise InputError("must lie in -180..180 (180 = head seas, positive from starboard)",
                             field="heading_deg", value=self.heading_deg)
        s = self.spreading
        if not (s > 0):
            raise InputError("cos-2s spreading parameter must be > 0 (inf = long-crested)",
                             field="spreading_s", value=self.spreading_s)

    @property
    def spreading(self) -> float:
        """The spreading parameter in use. [-]"""
        return DEFAULT_SPREADING_S if self.spreading_s is None else float(self.spreading_s)

    @property
    def long_crested(self) -> bool:
        return math.isinf(self.spreading)


def cos2s_normalisation(s: ArrayLike) -> np.ndarray:
    """``C(s) = Gamma(s + 1) / (2 sqrt(pi) Gamma(s + 1/2))`` so that D integrates to 1. [rad⁻¹]"""
    s = np.asarray(s, float)
    return np.exp(special.gammaln(s + 1) - special.gammaln(s + 0.5)) / (2.0 * np.sqrt(np.pi))


def cos2s(theta_rad: ArrayLike, s: ArrayLike) -> np.ndarray:
    """cos-2s spreading function D(theta) on -pi..pi. [rad⁻¹]"""
    th = np.asarray(theta_rad, float)
    return cos2s_normalisation(s) * np.cos(0.5 * th) ** (2.0 * np.asarray(s, float))


def cos2s_moment(s: float, n: int = 1) -> float:
    """``int D(theta) cos(n theta) d theta`` of the cos-2s spreading, closed form. [-]

    ``Gamma(s + 1)^2 / (Gamma(s + 1 - n) Gamma(s + 1 + n))``: s / (s + 1) for n = 1,
    s (s - 1) / ((s + 1)(s + 2)) for n = 2.
    """
    s = float(s)
    if math.isinf(s):
        return 1.0
    return float(np.exp(2 * special.gammaln(s + 1) - special.gammaln(s + 1 - n)
                        - special.gammaln(s + 1 + n))) if s + 1 - n > 0 else float(
        special.gamma(s + 1) ** 2 / (special.gamma(s + 1 - n) * special.gamma(s + 1 + n)))


# ------------------------------------------------------------------------------------------------
# the sea as components on the encounter grid
@dataclass(frozen=True)
class SeaRealisation:
    """A realisation, or a batch of them, of an irregular sea as flat wave components.

    Attributes
    ----------
    case : numpy.ndarray of int, (n_comp,)
        Realisation (case) each component belongs to.
    omega, k, amplitude, phase : numpy.ndarray, (n_comp,)
        Wave frequency [rad s⁻¹], wave number [rad m⁻¹], amplitude [m] and earth-frame phase
        eps [rad] of each component ``a cos(k (X cos mu + Y sin mu) - omega t + eps)``.
    mu : numpy.ndarray, (n_comp,)
        Direction of each component relative to the ship (0 = following, pi = head, positive
        from starboard). [rad]
    system : numpy.ndarray of int, (n_comp,)
        Wave system of each component.
    n_case : int
        Number of realisations. [-]
    dt_s : float
        Time step. [s]
    n_t : int
        Number of time samples, ``t = arange(n_t) * dt``.
    n_fft : int
        FFT length; the record repeats after ``n_fft * dt >= duration``. [-]
    speed_m_s : numpy.ndarray, (n_case,)
        Ship speed of each case. [m s⁻¹]
    series_dtype : {"float64", "float32"}
        Precision of the series synthesised from it (the bin sums are float64 either way).
    single : bool
        One realisation (:func:`irregular_sea`): its series carry no case axis.
    """

    case: np.ndarray
    omega: np.ndarray
    k: np.ndarray
    amplitude: np.ndarray
    phase: np.ndarray
    mu: np.ndarray
    system: np.ndarray
    n_case: int
    dt_s: float
    n_t: int
    n_fft: int
    speed_m_s: np.ndarray
    series_dtype: str = "float64"
    single: bool = False

    @property
    def time_s(self) -> np.ndarray:
        """Sample times. [s]"""
        return np.arange(self.n_t) * self.dt_s

    @property
    def d_omega_e(self) -> float:
        """Encounter-frequency spacing ``2 pi / (n_fft dt)``. [rad s⁻¹]"""
        return 2.0 * np.pi / (self.n_fft * self.dt_s)

    @property
    def omega_e(self) -> np.ndarray:
        """Encounter frequency of the bins, ``j * d_omega_e``, j = 0..n_bins-1.  Bin 0 holds the
        waves that travel with the ship (following seas, ``omega ~ g/(U cos mu)``): a steady
        pattern along the hull. [rad s⁻¹]"""
        return self.d_omega_e * np.arange(self.n_bins)

    @property
    def omega_e_signed(self) -> np.ndarray:
        """Signed encounter frequency of each component. [rad s⁻¹]"""
        return encounter_mod.encounter_frequency_signed(self.omega, self.speed_m_s[self.case], self.mu)

    @cached_property
    def _bins(self):
        """(signed encounter frequency, nearest bin, below Nyquist) of every component."""
        we = self.omega_e_signed
        b = np.rint(np.abs(we) / self.d_omega_e).astype(np.int64)
        return we, b, b < self.n_fft // 2

    @cached_property
    def _active(self):
        """(case, flat (case, bin) cell, a e^{-i s eps}, k, s, mu) of the components kept.

        s is the sign of the component's signed encounter frequency (-1: the ship overtakes the
        waves); every series is built from these entries only.
        """
        we, b, keep = self._bins
        s = np.where(we < 0, -1.0, 1.0)
        c = self.case[keep]
        cell = c * self.n_bins + b[keep]
        ph = self.amplitude[keep] * np.exp(-1j * s[keep] * self.phase[keep])
        return c, cell, ph, self.k[keep], s[keep], self.mu[keep]

    @cached_property
    def n_bins(self) -> int:
        """Encounter bins up to the highest occupied one (at most n_fft/2)."""
        _, b, keep = self._bins
        return int(b[keep].max()) + 1 if keep.any() else 1

    @property
    def cell_shape(self) -> tuple[int, ...]:
        """Shape of the bin-coefficient array: (n_case, n_bins), (n_bins,) for one realisation."""
        return (self.n_bins,) if self.single else (self.n_case, self.n_bins)

    @property
    def variance_m2(self) -> np.ndarray:
        """Variance carried by the components of each case, ``sum a^2 / 2``; compare with
        ``(Hs/4)^2``. [m²]"""
        # float even without components (bincount of nothing is integer)
        v = np.bincount(self.case, 0.5 * self.amplitude**2, self.n_case).astype(float)
        return v[0] if self.single else v

    def component_case_values(self, per_case: ArrayLike) -> np.ndarray:
        """A per-case value broadcast to the kept components."""
        c = self._active[0]
        return np.broadcast_to(np.asarray(per_case, float), (self.n_case,))[c]


ComponentSea = SeaRealisation
"""The sea as components; the name the short-crested synthesis gives it."""


def _fft_length(duration_s, dt_s):
    n_t = int(np.floor(duration_s / dt_s + 1e-9)) + 1
    return n_t, _fft.next_fast_len(max(n_t, 16), real=True)


def _check_run(duration_s, dt_s):
    if not (np.isfinite(dt_s) and dt_s > 0):
        raise InputError("must be finite and > 0", field="dt_s", value=dt_s)
    if not (np.isfinite(duration_s) and duration_s >= dt_s):
        raise InputError("must be finite and >= dt_s", field="duration_s", value=duration_s)


# ------------------------------------------------------------------------------------------------
# components on the encounter grid (one long-crested system per case)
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
    """Roots and the exact wave-frequency interval of each root of each encounter bin.

    Returns ``omega`` (NaN where no root), ``lo`` and ``hi`` (interval ends, 0 where no root), each
    shaped like ``broadcast(c, we) + (3,)``.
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
    return omega, lo_w, hi_w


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


def _grid_components(hs, tp, speed, heading, seeds, duration_s, dt_s, spectrum, gamma,
                     omega_max_factor):
    """The components on the encounter grid of :func:`irregular_sea_batch` (1-D case arrays)."""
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
    om_p, lo, hi = _roots_and_intervals(c[ci, None], (dwe * np.arange(n_bins))[bi, None], dwe)
    om_p, lo, hi = om_p.reshape(-1, 3), lo.reshape(-1, 3), hi.reshape(-1, 3)
    # components in (case, bin, root) order: the order of the bin sums
    valid = np.isfinite(om_p) & (om_p <= omega_cut[ci, None])
    vi, vs = np.nonzero(valid)
    case = ci[vi]
    # a^2/2 = the spectrum integrated over the root's interval (= S(omega_r) d_omega_r to first order;
    # exact in the variance even where a few wide bins at the fold span the spectral peak)
    g_eff = 1.0 if spectrum == "bretschneider" else float(gamma)
    wp = 2.0 * np.pi / tp[case]
    share = (_cumulative_shape(hi[vi, vs] / wp, g_eff) - _cumulative_shape(lo[vi, vs] / wp, g_eff))
    amplitude = np.sqrt(2.0 * (hs[case] / 4.0) ** 2 * np.maximum(share, 0.0))
    phase = np.empty((n, n_bins, 3))
    for i, seed in enumerate(seeds):
        # filled bin by bin in order, so bin j gets the same phases whatever n_bins the batch needs
        phase[i] = np.random.default_rng(seed).uniform(0.0, 2.0 * np.pi, (n_bins, 3))
    on = amplitude > 0
    case = case[on]
    omega = om_p[vi, vs][on]
    return SeaRealisation(
        case=case, omega=omega, k=omega**2 / G, amplitude=amplitude[on],
        phase=phase[case, bi[vi][on], vs[on]], mu=heading[case],
        system=np.zeros(case.size, np.int64), n_case=n, dt_s=float(dt_s), n_t=n_t, n_fft=n_fft,
        speed_m_s=speed)


def irregular_sea(hs_m: float, tp_s: float | None, speed_m_s: float, heading_rad: float,
                  duration_s: float, dt_s: float, seed: int | Sequence[int],
                  spectrum: str = "jonswap", gamma: float = 3.3, tz_s: float | None = None,
                  omega_max_factor: float = 8.0) -> SeaRealisation:
    """A seeded realisation of a long-crested irregular sea, its components on the encounter grid.

    Each encounter bin ``omega_e = j d_omega_e`` carries one component per root ``omega_r`` of
    ``|omega - omega^2 U cos(mu)/g| = omega_e``.  Its share of the spectrum is the exact
    wave-frequency interval that maps into the bin, of length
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
        One realisation (series without a case axis); feed it to :func:`elevation`,
        :func:`effective_wave` and :func:`wave_slope_midship`.
    """
    real = irregular_sea_batch(hs_m, tp_s, speed_m_s, heading_rad, [seed], duration_s, dt_s,
                               spectrum=spectrum, gamma=gamma, tz_s=tz_s,
                               omega_max_factor=omega_max_factor)
    return dataclasses.replace(real, single=True)


def irregular_sea_batch(hs_m: ArrayLike, tp_s: ArrayLike | None, speed_m_s: ArrayLike,
                        heading_rad: ArrayLike, seeds: Sequence[int | Sequence[int]],
                        duration_s: float, dt_s: float, spectrum: str = "jonswap",
                        gamma: ArrayLike = 3.3, tz_s: ArrayLike | None = None,
                        omega_max_factor: float = 8.0) -> SeaRealisation:
    """Many long-crested realisations at once (different seeds and/or sea states, speeds, headings).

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
        ``n_case = len(seeds)``.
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
    return _grid_components(hs, tp, speed, heading, seeds, duration_s, dt_s, spectrum, gamma,
                            omega_max_factor)


# ------------------------------------------------------------------------------------------------
# equal-energy components (any spreading, any number of systems)
def _inverse_cdf(x, density, u):
    cdf = np.concatenate([[0.0], np.cumsum(0.5 * (density[1:] + density[:-1]) * np.diff(x))])
    cdf /= cdf[-1]
    return np.interp(u, cdf, x)


def _frequency_quantiles(hs, tp, gamma, spectrum, u):
    wp = 2 * np.pi / tp
    om = np.linspace(OMEGA_MIN_FACTOR * wp, OMEGA_MAX_FACTOR * wp, _N_CDF)
    s = (spectra.jonswap(om, hs, tp, gamma) if spectrum == "jonswap"
         else spectra.bretschneider(om, hs, tp))
    return _inverse_cdf(om, s, u)


def _direction_quantiles(s, u):
    if math.isinf(s):
        return np.zeros_like(u)
    # the spread of cos-2s is about sqrt(2/(s+1)) rad: a fine grid over +-pi resolves every s used
    th = np.linspace(-np.pi, np.pi, _N_CDF)
    return _inverse_cdf(th, cos2s(th, s), u)


def short_crested_sea_batch(systems: Sequence[Sequence[WaveSystem]], speed_m_s: ArrayLike,
                            seeds: Sequence[int | Sequence[int]], duration_s: float, dt_s: float,
                            *, spectrum: str = "jonswap", n_components: int = N_COMPONENTS,
                            series_dtype: str = "float64") -> SeaRealisation:
    """Realisations of multi-system, short-crested seas for a batch of cases (equal-energy
    components).

    Parameters
    ----------
    systems : sequence of sequence of WaveSystem
        The wave systems of each case (``systems[i]`` for case i); a flat sequence of
        WaveSystem is one sea state for every case.
    speed_m_s : array_like
        Ship speed of each case (or one for all). [m s⁻¹]
    seeds : sequence
        One :func:`numpy.random.default_rng` seed per case (int or sequence of int).
    duration_s, dt_s : float
        Record length and time step. [s]
    spectrum : {"jonswap", "bretschneider"}
    n_components : int
        Components per system and case. [-]
    series_dtype : {"float64", "float32"}
        Precision of the series synthesised from the sea (the bin sums are float64 either way).

    Returns
    -------
    SeaRealisation
    """
    _check_run(duration_s, dt_s)
    if series_dtype not in ("float64", "float32"):
        raise InputError("must be 'float64' or 'float32'", field="series_dtype",
                         value=series_dtype)
    seeds = list(seeds)
    n = len(seeds)
    if n and isinstance(systems[0], WaveSystem):
        systems = [list(systems)] * n
    if len(systems) != n:
        raise InputError(f"one list of wave systems per seed ({n}) is needed", field="systems",
                         value=len(systems))
    speed = np.broadcast_to(np.asarray(speed_m_s, float), (n,)).astype(float)
    if not np.all(np.isfinite(speed)) or np.any(speed < 0):
        raise InputError("must be finite and >= 0", field="speed_m_s", value=speed_m_s)
    n_t, n_fft = _fft_length(duration_s, dt_s)
    m = int(n_components)
    u_axis = np.linspace(0, 1, 20001)
    draws = []  # (case, system index, system, u_w, u_d, eps), in seed order
    for i, (seed, syst) in enumerate(zip(seeds, systems)):
        rng = np.random.default_rng(seed)
        for j, w in enumerate(syst):
            u_w = (np.arange(m) + rng.uniform(size=m)) / m
            u_d = (rng.permutation(m) + rng.uniform(size=m)) / m
            eps = rng.uniform(0.0, 2 * np.pi, m)
            draws.append((i, j, w, u_w, u_d, eps))
    # stratified draws map through the inverse CDFs, tabulated once per distinct system and
    # looked up in one call per table (the cube's cases share their system)
    omega = np.empty(len(draws) * m)
    theta = np.empty(len(draws) * m)
    groups: dict = {}
    for d, (_, _, w, *_rest) in enumerate(draws):
        groups.setdefault((w.tp_s, w.gamma, w.spreading), []).append(d)
    for (tp, gam, spread), members in groups.items():
        rows = (np.asarray(members)[:, None] * m + np.arange(m)).ravel()
        omega[rows] = np.interp(np.concatenate([draws[d][3] for d in members]), u_axis,
                                _frequency_quantiles(1.0, tp, gam, spectrum, u_axis))
        theta[rows] = np.interp(np.concatenate([draws[d][4] for d in members]), u_axis,
                                _direction_quantiles(spread, u_axis))
    n_d = len(draws)
    case = np.repeat(np.array([d[0] for d in draws], np.int64), m)
    system = np.repeat(np.array([d[1] for d in draws], np.int64), m)
    amp = np.repeat(np.array([np.sqrt(2.0 * (d[2].hs_m / 4.0) ** 2 / m) for d in draws]), m)
    heading = np.repeat(np.array([np.deg2rad(d[2].heading_deg) for d in draws]), m)
    eps = np.concatenate([d[5] for d in draws]) if n_d else np.zeros(0)
    if not n_d:
        omega, theta = np.zeros(0), np.zeros(0)
    return SeaRealisation(case=case, omega=omega, k=omega**2 / G, amplitude=amp, phase=eps,
                          mu=heading + theta, system=system, n_case=n, dt_s=float(dt_s),
                          n_t=n_t, n_fft=n_fft, speed_m_s=speed, series_dtype=series_dtype)


def directional_moments(sea: SeaRealisation, case: int = 0,
                        system: int | None = None) -> dict[str, float]:
    """Carried omnidirectional and directional moments of one case.

    Returns
    -------
    dict
        ``m0, m1, m2`` (``sum a^2/2 omega^n``) [m², m² s⁻¹, m² s⁻²] and ``a1, b1, a2, b2``
        (``sum a^2/2 cos(n theta)`` and ``sin(n theta)`` about the system's mean direction,
        over m0) [-].
    """
    sel = sea.case == case
    if system is not None:
        sel &= sea.system == system
    e = 0.5 * sea.amplitude[sel] ** 2
    om = sea.omega[sel]
    th = sea.mu[sel]
    m0 = e.sum()
    out = {f"m{n}": float(np.sum(e * om**n)) for n in range(3)}
    # directions relative to the energy-weighted circular mean
    mean = np.angle(np.sum(e * np.exp(1j * th)))
    for n in (1, 2):
        out[f"a{n}"] = float(np.sum(e * np.cos(n * (th - mean))) / m0)
        out[f"b{n}"] = float(np.sum(e * np.sin(n * (th - mean))) / m0)
    return out


# ------------------------------------------------------------------------------------------------
# series on the encounter grid
def _synthesise(sea, values):
    """Time series ``sum Re(C_j e^{i we_j t})`` of the kept components' complex ``values``.

    The bin coefficients ``C_j`` are the sums of ``values`` over the components of each bin; the
    last axis of ``values`` may carry extra series (e.g. points along the hull), which come out
    before time.  The series are float64, or float32 where the sea says so (``series_dtype``, the
    cube's heave-pitch path): the bin sums are float64 either way, then one single-precision FFT.
    """
    _, cell, *_ = sea._active
    shape = sea.cell_shape
    single = sea.series_dtype == "float32"
    values = np.asarray(values)
    extra = values.shape[1:]
    n_extra = int(np.prod(extra))
    v = np.ascontiguousarray(values.reshape(len(cell), n_extra), dtype=complex)
    n_bins = shape[-1]
    n_lead = int(np.prod(shape[:-1]))
    spec = np.zeros((n_lead, n_extra, sea.n_fft // 2 + 1), dtype=complex)
    if single:
        out = np.empty(spec.shape, np.complex64)  # bins below n_bins: written by _bin_spectrum
        out[..., n_bins:] = 0.0
    else:
        out = spec
    # the bins' sums times n / 2 (irfft divides by n and halves the pair), the DC term real times
    # n: one compiled pass instead of a bincount per series and part
    _bin_spectrum(np.ascontiguousarray(cell, dtype=np.int64), v, n_bins, sea.n_fft / 2.0,
                  float(sea.n_fft), spec, out)
    out = out.reshape(tuple(shape[:-1]) + tuple(extra) + (out.shape[-1],))
    return _fft.irfft(out, n=sea.n_fft, axis=-1, overwrite_x=True)[..., :sea.n_t]


def elevation(realisation: SeaRealisation, x_m: ArrayLike) -> np.ndarray:
    """Wave elevation at ship-fixed points along the centreline. [m]

    ``eta(xi, t) = sum a cos(k xi cos mu - omega_e,s t + eps)``: at mu = pi crests move from bow to stern.
    Bin coefficient ``C_j(xi) = sum_r a_r exp(-i s_r (k_r xi cos mu_r + eps_r))``, s_r the sign of the
    component's signed encounter frequency, then one irfft.

    Parameters
    ----------
    realisation : SeaRealisation
        From :func:`irregular_sea`, :func:`irregular_sea_batch` or :func:`short_crested_sea_batch`.
    x_m : array_like, (n_x,)
        Positions relative to the reference point (midship), positive forward. [m]

    Returns
    -------
    numpy.ndarray, (n_case, n_x, n_t)
        Elevation, positive up; (n_x, n_t) for one realisation. [m]
    """
    x = np.atleast_1d(np.asarray(x_m, dtype=float))
    _, _, ph, k, s, mu = realisation._active
    values = ph[:, None] * np.exp(-1j * (s * k * np.cos(mu))[:, None] * x[None, :])
    return _synthesise(realisation, values)


def effective_wave(realisation: SeaRealisation, lpp_m: ArrayLike) -> np.ndarray:
    """Time series of Grim's effective wave amplitude ``zeta_eff(t)``, positive = crest amidships. [m]

    Each component is weighted by ``rho(omega)`` of
    :func:`polarguide.sea.effective.effective_wave_ratio` with ``k -> k |cos mu|``:
    ``zeta_eff(t)`` is the least-squares amplitude of ``cos(2 pi xi / L)`` fitted to the elevation
    over ``-L/2 <= xi <= L/2`` (hull centred on the reference point).

    Parameters
    ----------
    realisation : SeaRealisation
        From :func:`irregular_sea`, :func:`irregular_sea_batch` or :func:`short_crested_sea_batch`.
    lpp_m : array_like
        Ship length, scalar or one per case. [m]

    Returns
    -------
    numpy.ndarray, (n_case, n_t)
        Effective wave amplitude; (n_t,) for one realisation. [m]
    """
    _, _, ph, k, _, mu = realisation._active
    lpp = realisation.component_case_values(lpp_m)
    return _synthesise(realisation, _rho_of_x(k * np.abs(np.cos(mu)) * lpp / 2.0) * ph)


def wave_slope_midship(realisation: SeaRealisation) -> np.ndarray:
    """Transverse wave slope ``d eta / d y`` at midship on the centreline (y to port). [rad]

    ``sum a k sin(mu) sin(omega_e,s t - eps)``; zero in long-crested head and following seas.  The
    slope variance grows with the frequency cut (the ``k^2 S`` spectrum decays only as omega^-1),
    so it depends on ``omega_max_factor`` and the time step; roll responds only near its natural
    frequency.

    Parameters
    ----------
    realisation : SeaRealisation
        From :func:`irregular_sea`, :func:`irregular_sea_batch` or :func:`short_crested_sea_batch`.

    Returns
    -------
    numpy.ndarray, (n_case, n_t)
        Wave slope; (n_t,) for one realisation. [rad]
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
    numpy.ndarray, (n_case, n_t)
        Hull-averaged slope; (n_t,) for one realisation. [rad]
    """
    _, _, ph, k, s, mu = realisation._active
    avg = (np.sinc(k * np.cos(mu) * lpp_m / (2.0 * np.pi))
           * np.sinc(k * np.sin(mu) * breadth_m / (2.0 * np.pi)))
    return _synthesise(realisation, -1j * s * k * np.sin(mu) * avg * ph)
