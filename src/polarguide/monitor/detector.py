"""Parametric-roll onset detector from roll and pitch (or heave) signals.

After the published approach of Galeazzi, Blanke and Poulsen (IEEE TCST 21(2), 2013: frequency
coupling and phase correlation between roll and pitch, turned into an alarm by a change
detector); the details here are this package's own (methods reference 12a.5, details RECALLED):

Every ``STEP_S`` the last ``WINDOW_S`` of roll ``phi`` and pitch ``theta`` (or heave; whichever
shows the more prominent encounter peak), resampled at ``FS_HZ``, give

1. **frequency coupling**: the encounter frequency ``f_e`` (spectral peak of pitch) and the share
   of the roll variance in the band ``f_e/2 (1 +/- HALF_BAND)`` (``half_share``);
2. **amplitude and growth**: the amplitude of that band-limited roll at the end of the window
   (``amp_deg``; analytic-signal envelope) and its ratio to the start of the window
   (``growth``);
3. **phase correlation**: the magnitude of the complex coherence, over the band
   ``f_e (1 +/- HALF_BAND)``, between ``phi^2`` and ``theta`` (``coherence``, 0..1): in parametric
   roll the roll phase locks to the stiffness variation, so ``phi^2`` (twice the roll frequency)
   follows pitch with a fixed lag; roll at its natural frequency excited at random, or
   synchronous roll at the encounter frequency, gives a small coherence.

The roll's dominant frequency ``f_r`` sets the bands (``f_e = 2 f_r``); further features are
``coupling`` (share of the pitch variance within ``f_e (1 +/- HALF_BAND)``), ``forced_share``
(share of the pitch variance near ``f_r`` itself: synchronous roll) and ``peak_ratio`` (pitch
peak frequency over ``f_e``). When the gates hold (``half_share >= MIN_HALF_SHARE``, ``amp_deg >=
MIN_AMP_DEG``, ``coupling >= MIN_COUPLING``, ``|peak_ratio - 1| <= PEAK_RATIO_TOL``,
``forced_share <= MAX_FORCED_SHARE``) the evidence is

    s_k = coupling + coherence + AMP_WEIGHT * clip(log2(amp_deg / MIN_AMP_DEG), 0, 2)
          - PEAK_RATIO_PENALTY * |peak_ratio - 1|

(else 0). It feeds a one-sided CUSUM ``g_k = max(0, g_{k-1} + s_k - CUSUM_DRIFT)``;
the alarm rises when ``g_k > CUSUM_THRESHOLD``. It clears itself when ``g_k`` has been 0 for
``CLEAR_S``; acknowledging silences it (state ``acknowledged``) until it clears, and a new
onset after clearing alarms again.

The thresholds were chosen on the benchmark's training seeds (``benchmarks/bench_monitor.py``
reports the figures on other seeds).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from numpy.lib.stride_tricks import sliding_window_view
from numpy.typing import ArrayLike

FS_HZ = 2.0
"""Resampling rate of the detector. [Hz]"""
WINDOW_S = 240.0
"""Analysis window (about 5 cycles of a 2 x 12 s parametric roll). [s]"""
STEP_S = 2.0
"""Evaluation interval. [s]"""
HALF_BAND = 0.25
"""Relative half-width of the bands about f_e/2 (roll) and f_e (phi^2, pitch). [-]"""
ENCOUNTER_BAND_S = (4.0, 30.0)
"""Encounter periods searched in pitch/heave. [s]"""
PEAK_RATIO_TOL = 0.25
"""Frequency coupling: the pitch peak within this fraction of twice the roll frequency. [-]"""
PEAK_RATIO_PENALTY = 4.0
"""Evidence taken off per unit of mistuning ``|f_pitch / (2 f_roll) - 1|``. [-]"""
MAX_FORCED_SHARE = 0.04
"""Most share of the pitch (or heave) variance near the roll frequency itself: more means the
roll is forced at the encounter frequency (synchronous), not parametric. [-]"""
ROLL_BAND_S = (8.0, 60.0)
"""Roll periods searched. [s]"""
MIN_COUPLING = 0.4
"""Least share of the pitch (or heave) variance near twice the roll frequency. [-]"""
MIN_HALF_SHARE = 0.5
"""Least share of the roll variance in the half-encounter-frequency band. [-]"""
MIN_AMP_DEG = 2.0
"""Least amplitude of the band-limited roll at the end of the window. [deg]"""
AMP_WEIGHT = 0.5
"""Evidence added per doubling of the half-frequency roll amplitude above MIN_AMP_DEG (at most
two doublings): a large roll at half the encounter frequency keeps the alarm on even when the
phase coherence of an irregular sea drops. [-]"""
CUSUM_DRIFT = 0.95
"""Drift (reference value) of the CUSUM, subtracted from the coherence evidence. [-]"""
CUSUM_THRESHOLD = 5.0
"""Decision threshold of the CUSUM. [-]"""
CUSUM_MAX = 10.0
"""Upper clamp of the CUSUM (so that it can clear in bounded time). [-]"""
CLEAR_S = 60.0
"""The alarm clears after the CUSUM has been zero this long. [s]"""

ALARM_STATES = ("normal", "alarm", "acknowledged")


@dataclass(frozen=True)
class Features:
    """Detector features of one or many windows (arrays of the same shape)."""

    f_e_hz: np.ndarray
    half_share: np.ndarray
    amp_deg: np.ndarray
    growth: np.ndarray
    coherence: np.ndarray
    coupling: np.ndarray
    f_pitch_hz: np.ndarray
    forced_share: np.ndarray

    @property
    def peak_ratio(self) -> np.ndarray:
        """Pitch (or heave) peak frequency over twice the roll frequency (1 = parametric). [-]"""
        return self.f_pitch_hz / self.f_e_hz

    def evidence(self) -> np.ndarray:
        """The CUSUM's input ``s_k``. [-]"""
        ok = (self.half_share >= MIN_HALF_SHARE) & (self.amp_deg >= MIN_AMP_DEG) & \
            (self.coupling >= MIN_COUPLING) & \
            (np.abs(np.nan_to_num(self.peak_ratio, nan=0.0) - 1.0) <= PEAK_RATIO_TOL) & \
            (self.forced_share <= MAX_FORCED_SHARE)
        size = AMP_WEIGHT * np.clip(np.log2(np.maximum(self.amp_deg, 1e-9) / MIN_AMP_DEG),
                                    0.0, 2.0)
        mis = np.abs(np.nan_to_num(self.peak_ratio, nan=1.0) - 1.0)
        s = np.nan_to_num(self.coupling) + np.nan_to_num(self.coherence) + size - \
            PEAK_RATIO_PENALTY * mis
        return np.where(ok, s, 0.0)


def _band_analytic(spec: np.ndarray, freqs: np.ndarray, lo: np.ndarray, hi: np.ndarray, n: int):
    """Analytic signal of the band lo..hi [Hz] (per row) from one-sided FFT rows."""
    m = (freqs[None, :] >= lo[:, None]) & (freqs[None, :] <= hi[:, None])
    full = np.zeros((spec.shape[0], n), dtype=complex)
    k = spec.shape[1]
    full[:, :k] = np.where(m, 2.0 * spec, 0.0)
    return np.fft.ifft(full, axis=1)


def _smooth(p: np.ndarray, width: int) -> np.ndarray:
    """Running mean over ``width`` bins along the last axis (spectral smoothing)."""
    if width <= 1:
        return p
    c = np.cumsum(np.pad(p, [(0, 0)] * (p.ndim - 1) + [(width // 2, width - 1 - width // 2)],
                         mode="edge"), axis=-1)
    c = np.concatenate([np.zeros(c.shape[:-1] + (1,)), c], axis=-1)
    return (c[..., width:] - c[..., :-width]) / width


def window_features(roll: np.ndarray, pitch: np.ndarray, fs_hz: float = FS_HZ) -> Features:
    """Features of windows of roll [rad] and pitch [rad] (or heave), shape (n_win, n) or (n,).

    ``f_e_hz`` is twice the roll's dominant frequency (the encounter frequency that would excite
    it parametrically); ``coupling`` the share of the pitch variance within
    ``f_e (1 +/- HALF_BAND)``.
    """
    roll = np.atleast_2d(np.asarray(roll, float))
    pitch = np.atleast_2d(np.asarray(pitch, float))
    n_win, n = roll.shape
    roll = roll - roll.mean(axis=1, keepdims=True)
    pitch = pitch - pitch.mean(axis=1, keepdims=True)
    freqs = np.fft.rfftfreq(n, 1.0 / fs_hz)
    # dominant roll frequency: peak of the smoothed, zero-padded Hann periodogram
    npad = 8 * int(2 ** math.ceil(math.log2(n)))
    fp = np.fft.rfftfreq(npad, 1.0 / fs_hz)
    hann = np.hanning(n)[None, :]
    pr = _smooth(np.abs(np.fft.rfft(roll * hann, n=npad, axis=1)) ** 2, 8)
    sel = (fp >= 1.0 / ROLL_BAND_S[1]) & (fp <= 1.0 / ROLL_BAND_S[0])
    pr[:, ~sel] = 0.0
    f_r = fp[np.argmax(pr, axis=1)]
    ok = pr.max(axis=1) > 0
    f_e = np.where(ok, 2.0 * f_r, np.nan)
    fe = np.nan_to_num(f_e, nan=1.0)
    # pitch variance near twice the roll frequency
    pp = np.abs(np.fft.rfft(pitch * hann, n=npad, axis=1)) ** 2
    inband = (fp[None, :] >= fe[:, None] * (1 - HALF_BAND)) & \
        (fp[None, :] <= fe[:, None] * (1 + HALF_BAND))
    tot = pp[:, 1:].sum(axis=1)
    coupling = np.where(tot > 0, (pp * inband).sum(axis=1) / np.maximum(tot, 1e-300), 0.0)
    # pitch variance near the roll frequency itself (forced, synchronous roll)
    atroll = (fp[None, :] >= 0.5 * fe[:, None] * (1 - HALF_BAND)) & \
        (fp[None, :] <= 0.5 * fe[:, None] * (1 + HALF_BAND))
    forced = np.where(tot > 0, (pp * atroll).sum(axis=1) / np.maximum(tot, 1e-300), 0.0)
    # peak of the (more strongly) smoothed pitch spectrum in the encounter band
    ps = _smooth(pp, 16)
    sel_e = (fp >= 1.0 / ENCOUNTER_BAND_S[1]) & (fp <= 1.0 / ENCOUNTER_BAND_S[0])
    ps[:, ~sel_e] = 0.0
    f_p = np.where(ps.max(axis=1) > 0, fp[np.argmax(ps, axis=1)], np.nan)
    # roll in the band about f_r
    rs = np.fft.rfft(roll, axis=1)
    phi_a = _band_analytic(rs, freqs, 0.5 * fe * (1 - HALF_BAND), 0.5 * fe * (1 + HALF_BAND), n)
    var_tot = np.mean(roll ** 2, axis=1)
    var_half = 0.5 * np.mean(np.abs(phi_a) ** 2, axis=1)
    half_share = np.where(var_tot > 0, var_half / np.maximum(var_tot, 1e-300), 0.0)
    env = np.abs(phi_a)
    q = max(4, n // 8)                      # away from the window's ends (FFT filter)
    a_end = env[:, -2 * q:-q].mean(axis=1)
    a_start = env[:, q:2 * q].mean(axis=1)
    amp_deg = np.degrees(a_end)
    growth = np.where(a_start > 0, a_end / np.maximum(a_start, 1e-300), np.inf)
    # phase correlation of phi^2 with pitch at f_e
    sq = roll ** 2
    sq = sq - sq.mean(axis=1, keepdims=True)
    lo, hi = fe * (1 - HALF_BAND), fe * (1 + HALF_BAND)
    qa = _band_analytic(np.fft.rfft(sq, axis=1), freqs, lo, hi, n)
    pa = _band_analytic(np.fft.rfft(pitch, axis=1), freqs, lo, hi, n)
    num = np.abs(np.sum(qa * np.conj(pa), axis=1))
    den = np.sqrt(np.sum(np.abs(qa) ** 2, axis=1) * np.sum(np.abs(pa) ** 2, axis=1))
    coh = np.where(den > 0, num / np.maximum(den, 1e-300), 0.0)
    return Features(f_e_hz=f_e, half_share=half_share, amp_deg=amp_deg, growth=growth,
                    coherence=coh, coupling=coupling, f_pitch_hz=f_p, forced_share=forced)


def _resample(t_s, x, t_new):
    return np.interp(t_new, t_s, x)


def _prominence(x_win: np.ndarray) -> np.ndarray:
    n = x_win.shape[1]
    p = np.abs(np.fft.rfft((x_win - x_win.mean(axis=1, keepdims=True)) * np.hanning(n),
                           axis=1)) ** 2
    med = np.median(p, axis=1)
    return np.where(med > 0, p.max(axis=1) / np.maximum(med, 1e-300), 0.0)


def features_series(t_s: ArrayLike, roll_rad: ArrayLike, pitch_rad: ArrayLike,
                    heave_m: ArrayLike | None = None, *, step_s: float = STEP_S,
                    window_s: float = WINDOW_S, fs_hz: float = FS_HZ,
                    chunk: int = 1500) -> tuple[np.ndarray, Features]:
    """Detector features at every ``step_s`` of a whole record, each from the past window only.

    Returns
    -------
    (numpy.ndarray, Features)
        Evaluation times (ends of the windows) [s] and their features.
    """
    t = np.asarray(t_s, float)
    tu = np.arange(t[0], t[-1] + 1e-9, 1.0 / fs_hz)
    r = _resample(t, np.asarray(roll_rad, float), tu)
    p = _resample(t, np.asarray(pitch_rad, float), tu)
    h = None if heave_m is None else _resample(t, np.asarray(heave_m, float), tu)
    n = int(round(window_s * fs_hz))
    stride = max(1, int(round(step_s * fs_hz)))
    if tu.size < n:
        return np.empty(0), Features(*(np.empty(0),) * 8)

    rw = sliding_window_view(r, n)[::stride]
    pw = sliding_window_view(p, n)[::stride]
    hw = None if h is None else sliding_window_view(h, n)[::stride]
    t_eval = tu[n - 1::stride][:rw.shape[0]]
    parts = []
    for a in range(0, rw.shape[0], chunk):
        x = pw[a:a + chunk]
        if hw is not None:
            use_h = _prominence(hw[a:a + chunk]) > _prominence(x)
            x = np.where(use_h[:, None], hw[a:a + chunk], x)
        parts.append(window_features(rw[a:a + chunk], x, fs_hz))
    feats = Features(*(np.concatenate([getattr(f, k) for f in parts])
                       for k in Features.__dataclass_fields__))
    return t_eval, feats


@dataclass
class AlarmLogic:
    """CUSUM change detector with self-clearing and acknowledgement (one stream).

    Attributes
    ----------
    state : str
        ``normal``, ``alarm`` (unacknowledged) or ``acknowledged``.
    cusum : float
    raised_at_s : float or None
        Time the current alarm rose. [s]
    """

    state: str = "normal"
    cusum: float = 0.0
    raised_at_s: float | None = None
    _zero_since: float | None = field(default=None, repr=False)
    _last_t: float | None = field(default=None, repr=False)

    def update(self, t_s: float, evidence: float, dt_s: float = STEP_S) -> str:
        """Feed one evidence value at time ``t_s`` [s]; returns the state."""
        if self._last_t is not None and t_s > self._last_t:
            dt_s = t_s - self._last_t
        self._last_t = t_s
        w = dt_s / STEP_S                     # CUSUM increments per nominal step
        self.cusum = min(CUSUM_MAX, max(0.0, self.cusum + w * (float(evidence) - CUSUM_DRIFT)))
        if self.cusum > CUSUM_THRESHOLD and self.state == "normal":
            self.state, self.raised_at_s = "alarm", t_s
        if self.cusum == 0.0:
            if self._zero_since is None:
                self._zero_since = t_s
            if self.state != "normal" and t_s - self._zero_since >= CLEAR_S:
                self.state, self.raised_at_s = "normal", None
        else:
            self._zero_since = None
        return self.state

    def acknowledge(self) -> str:
        """The officer acknowledges: an active alarm becomes ``acknowledged``."""
        if self.state == "alarm":
            self.state = "acknowledged"
        return self.state

    @property
    def active(self) -> bool:
        """An alarm (acknowledged or not) is on."""
        return self.state != "normal"


def alarm_series(t_eval: ArrayLike, evidence: ArrayLike) -> np.ndarray:
    """Alarm on/off (bool) at each evaluation time of a whole record (no acknowledgement)."""
    logic = AlarmLogic()
    out = np.zeros(len(t_eval), dtype=bool)
    for i, (t, e) in enumerate(zip(t_eval, evidence)):
        logic.update(float(t), float(e))
        out[i] = logic.active
    return out


def alarm_onsets(t_eval: ArrayLike, on: ArrayLike) -> np.ndarray:
    """Times at which the alarm rises. [s]"""
    on = np.asarray(on, bool)
    rise = on & ~np.concatenate([[False], on[:-1]])
    return np.asarray(t_eval)[rise]
