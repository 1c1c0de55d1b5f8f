"""Short-crested and multi-system irregular seas, synthesised on the ship's encounter FFT grid.

A sea state is one or more wave systems (a wind sea, a swell), each a JONSWAP (or Bretschneider)
spectrum with a cos-2s directional spreading about its mean direction:

    S(omega, theta) = S(omega) D(theta - theta0),
    D(theta) = C(s) cos^(2s)(theta / 2),  C(s) = Gamma(s + 1) / (2 sqrt(pi) Gamma(s + 1/2)),

on -pi..pi (Longuet-Higgins et al. 1963; Mitsuyasu et al. 1975). ``s = inf`` is long-crested.

Synthesis (single summation): each system is ``n_components`` waves of equal energy
``a^2 / 2 = m0 / n``. Wave frequencies are stratified in the spectrum's cumulative energy (one
random frequency inside each of ``n`` equal-energy slices), directions likewise in the spreading's
cumulative distribution, and the two are paired by a random permutation, so every component has
its own frequency and direction and no two share a phase relation. Each component lands in the
encounter-frequency bin nearest to its own signed encounter frequency
``omega - omega^2 U cos(mu) / g`` (mu = ship-relative direction of that component), and every
series of the ship (effective wave, hull-averaged slope, elevation) then comes from one inverse
FFT per series, as for the long-crested seas of :mod:`polarguide.sea.realisation`. Binning moves each
component's encounter frequency by at most half a bin, ``pi / (n_fft dt)``, so the record does not
repeat within the run and the spectrum is kept to that resolution.

The objects returned quack like :class:`polarguide.sea.realisation.SeaRealisation` for the functions
:func:`polarguide.sea.realisation.effective_wave`, :func:`polarguide.sea.realisation.wave_slope_hull_averaged` and
:func:`polarguide.sea.realisation.elevation`.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from functools import cached_property

import numpy as np
from numpy.typing import ArrayLike
from scipy import special

from polarguide.sea import encounter as encounter_mod
from polarguide.sea import realisation as realisation_mod
from polarguide.sea import spectra
from polarguide.constants import G
from polarguide.errors import InputError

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
"""Waves above this multiple of the peak frequency are left out (0.5 % of m0 for
Pierson-Moskowitz): the effective wave and the hull-averaged slope of waves that short cancel
along a ship. [-]"""

OMEGA_MIN_FACTOR = 0.3
"""Waves below this multiple of the peak frequency are left out (< 1e-8 of m0). [-]"""

_N_CDF = 4001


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


@dataclass(frozen=True)
class ComponentSea(realisation_mod.EncounterGrid):
    """A batch of realisations of (short-crested, possibly multi-system) seas as flat components.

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
    dt_s : float
    n_t, n_fft : int
    speed_m_s : numpy.ndarray, (n_case,)
    series_dtype : {"float64", "float32"}
        Precision of the series synthesised from it (:func:`polarguide.sea.realisation._synthesise`).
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

    @property
    def omega_e_signed(self) -> np.ndarray:
        """Signed encounter frequency of each component. [rad s⁻¹]"""
        return encounter_mod.encounter_frequency_signed(self.omega, self.speed_m_s[self.case], self.mu)

    @cached_property
    def _bins(self):
        we = self.omega_e_signed
        b = np.rint(np.abs(we) / self.d_omega_e).astype(np.int64)
        return we, b, b < self.n_fft // 2  # below Nyquist

    @cached_property
    def _active(self):
        """(case per component, flat (case, bin) cell, a e^{-i s eps}, k, s, mu) of the kept ones."""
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
    def cell_shape(self) -> tuple[int, int]:
        """Shape of the bin-coefficient array: (n_case, n_bins)."""
        return (self.n_case, self.n_bins)

    @property
    def variance_m2(self) -> np.ndarray:
        """Variance carried by the components of each case, ``sum a^2 / 2``. [m²]"""
        return np.bincount(self.case, 0.5 * self.amplitude**2, self.n_case)

    def component_case_values(self, per_case: ArrayLike) -> np.ndarray:
        """A per-case value broadcast to the kept components."""
        c = self._active[0]
        return np.broadcast_to(np.asarray(per_case, float), (self.n_case,))[c]


def short_crested_sea_batch(systems: Sequence[Sequence[WaveSystem]], speed_m_s: ArrayLike,
                            seeds: Sequence[int | Sequence[int]], duration_s: float, dt_s: float,
                            *, spectrum: str = "jonswap", n_components: int = N_COMPONENTS,
                            series_dtype: str = "float64") -> ComponentSea:
    """Realisations of multi-system, short-crested seas for a batch of cases.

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
    ComponentSea
    """
    realisation_mod._check_run(duration_s, dt_s)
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
    n_t, n_fft = realisation_mod._fft_length(duration_s, dt_s)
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
    return ComponentSea(case=case, omega=omega, k=omega**2 / G, amplitude=amp, phase=eps,
                        mu=heading + theta, system=system, n_case=n, dt_s=float(dt_s),
                        n_t=n_t, n_fft=n_fft, speed_m_s=speed, series_dtype=series_dtype)


def directional_moments(sea: ComponentSea, case: int = 0,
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


__all__ = ["WaveSystem", "ComponentSea", "short_crested_sea_batch", "cos2s",
           "cos2s_normalisation", "cos2s_moment", "directional_moments", "DEFAULT_SPREADING_S"]
