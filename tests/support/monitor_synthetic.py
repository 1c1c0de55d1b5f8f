"""Synthetic motion records from the project's own roll simulations, with sensor noise.

Used by the onset-detector benchmark (``benchmarks/bench_monitor.py``), the GM-check validation
and the tests. Nothing here changes the simulation modules; it calls their public functions.

Where the motions come from
---------------------------
* **Roll**: the 1.5-DOF model (:mod:`polarguide.roll.simulate`), regular waves or an irregular
  long-crested JONSWAP sea (Grim's effective wave plus the beam-sea slope moment), exactly as the
  cube uses it.
* **Pitch and heave** (the 1.5-DOF model gives none): *synthesised quasi-statically from the same
  wave*: heave is the mean elevation over the hull length and pitch the least-squares slope of the
  elevation along it (bow up positive), from :func:`polarguide.sea.realisation.elevation` of the very
  realisation that drives the roll (or :meth:`polarguide.sea.regular.RegularWave.elevation`). They carry
  the encounter frequency and phase of the wave but neither the dynamic amplification near the
  heave/pitch resonance nor the Smith effect; the detector uses only their frequency and phase.
* :func:`threedof_record` gives the 3-DOF model's own roll, pitch and heave (head and following
  seas) for a cross-check with dynamic pitch.
* **Sensor noise**: white Gaussian noise on each channel plus a constant roll offset (a list or a
  mounting error), at the simulation's step (4 Hz).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from polarguide.roll import simulate as S
from polarguide.sea import realisation as realisation_mod
from polarguide.sea import regular as regular_mod
from polarguide.constants import KNOT

N_HULL_POINTS = 25
"""Points along the hull for the quasi-static pitch and heave fit."""


@dataclass
class MotionRecord:
    """A motion record: time [s], roll and pitch [rad], heave [m], and what made it."""

    t_s: np.ndarray
    roll_rad: np.ndarray
    pitch_rad: np.ndarray
    heave_m: np.ndarray | None = None
    meta: dict = field(default_factory=dict)

    def with_noise(self, rng, roll_sd_deg=0.1, pitch_sd_deg=0.05, heave_sd_m=0.05,
                   roll_offset_deg=0.0) -> "MotionRecord":
        """A copy with white sensor noise and a roll offset (standard deviations in deg / m)."""
        n = self.t_s.size
        roll = self.roll_rad + np.deg2rad(roll_offset_deg + roll_sd_deg * rng.standard_normal(n))
        pitch = self.pitch_rad + np.deg2rad(pitch_sd_deg * rng.standard_normal(n))
        heave = None if self.heave_m is None else self.heave_m + heave_sd_m * rng.standard_normal(n)
        meta = dict(self.meta, noise=dict(roll_sd_deg=roll_sd_deg, pitch_sd_deg=pitch_sd_deg,
                                          heave_sd_m=heave_sd_m, roll_offset_deg=roll_offset_deg))
        return MotionRecord(self.t_s, roll, pitch, heave, meta)


def _fit_matrix(lpp_m: float):
    """Hull points relative to midship [m] and the least-squares rows for (heave, slope)."""
    xi = np.linspace(-0.5 * lpp_m, 0.5 * lpp_m, N_HULL_POINTS)
    a = np.column_stack([np.ones_like(xi), xi])
    return xi, np.linalg.pinv(a)          # (2, n_x)


def quasi_static_heave_pitch(elev: np.ndarray, lpp_m: float):
    """Heave [m] and pitch [rad, bow up] fitted to the elevation along the hull.

    Parameters
    ----------
    elev : numpy.ndarray, (..., n_x, n_t)
        Elevation at the points of :func:`_fit_matrix` (midship-relative, forward positive). [m]
    """
    _, pinv = _fit_matrix(lpp_m)
    coef = np.einsum("kx,...xt->...kt", pinv, elev)
    return coef[..., 0, :], np.arctan(coef[..., 1, :])


def irregular_records(ship, loading: str, gm_m: float | None, hs_m: float, tp_s: float,
                      speed_kn: float, heading_deg: float, seeds, duration_s: float,
                      dt_s: float = S.DT_S, warmup_s: float = 300.0) -> list[MotionRecord]:
    """1.5-DOF roll with quasi-static pitch and heave in one irregular sea, one per seed.

    Parameters
    ----------
    ship : polarguide.ship.model.Ship
    loading : str
    gm_m : float or None
        GM (None: the loading's). [m]
    hs_m, tp_s : float
        Significant wave height [m], peak period [s].
    speed_kn, heading_deg : float
        Ship speed [kn], wave heading (180 = head seas) [deg].
    seeds : sequence of int
    duration_s : float
        Length of each returned record, after the warm-up. [s]
    dt_s : float
        Time step. [s]
    warmup_s : float
        Simulated time discarded at the start (the initial roll seed dies out). [s]
    """
    from polarguide.ship import hydrostatics as H
    seeds = list(seeds)
    model = S.loading_model(ship, loading)
    gm = H.resolve_loading(ship, loading).gm_m if gm_m is None else float(gm_m)
    u, mu = speed_kn * KNOT, np.deg2rad(heading_deg)
    p = S.roll_parameters(ship, model, gm, u)
    total = duration_s + warmup_s
    real = realisation_mod.irregular_sea_batch(hs_m, tp_s, u, mu, seeds, total, dt_s)
    zeta_eff = realisation_mod.effective_wave(real, ship.lpp_m)
    slope = S.effective_slope(real, ship.lpp_m, ship.breadth_m)
    xi, _ = _fit_matrix(ship.lpp_m)
    heave, pitch = quasi_static_heave_pitch(realisation_mod.elevation(real, xi), ship.lpp_m)
    n = len(seeds)
    res = S.run_irregular([model] * 1, [p] * n, np.zeros(n, int), zeta_eff, slope, total, dt_s,
                          record=list(range(n)))
    k0 = int(round(warmup_s / dt_s))
    out = []
    for i, sd in enumerate(seeds):
        roll = res.history[i]
        m = min(roll.size, pitch.shape[-1])
        t = np.arange(m - k0) * dt_s
        out.append(MotionRecord(t, roll[k0:m].copy(), pitch[i, k0:m].copy(),
                                heave[i, k0:m].copy(), dict(
            kind="irregular 1.5dof", loading=loading, gm_m=gm, hs_m=hs_m, tp_s=tp_s,
            speed_kn=speed_kn, heading_deg=heading_deg, seed=sd,
            natural_roll_period_s=p.natural_period_s,
            encounter_period_s=float(S.peak_encounter_period(tp_s, u, mu)),
            capsized=bool(res.capsized[i]))))
    return out


def regular_record(ship, loading: str, gm_m: float | None, wave_height_m: float,
                   speed_kn: float, heading_deg: float, *, wave_period_s: float,
                   duration_s: float = 1200.0, dt_s: float = S.DT_S,
                   initial_roll_deg: float = 1.0) -> MotionRecord:
    """1.5-DOF roll in a regular wave with quasi-static pitch and heave of the same wave."""
    out = S.simulate_regular(ship, loading, gm_m, wave_height_m, speed_kn, heading_deg,
                             wave_period_s=wave_period_s, duration_s=duration_s, dt_s=dt_s,
                             initial_roll_deg=initial_roll_deg)
    t = np.asarray(out["time_s"])
    wave = regular_mod.regular_wave(wave_height_m, speed_kn * KNOT, np.deg2rad(heading_deg),
                              period_s=wave_period_s, crest_x0_m=0.0)
    xi, _ = _fit_matrix(ship.lpp_m)
    elev = wave.elevation(xi[:, None] + 0.5 * ship.lpp_m, t[None, :])
    heave, pitch = quasi_static_heave_pitch(elev, ship.lpp_m)
    roll = np.deg2rad(np.asarray(out["roll_deg"]))
    m = min(roll.size, t.size)
    return MotionRecord(t[:m], roll[:m], pitch[:m], heave[:m], dict(
        kind="regular 1.5dof", loading=loading, gm_m=out["gm_m"], wave_height_m=wave_height_m,
        wave_period_s=wave_period_s, speed_kn=speed_kn, heading_deg=heading_deg,
        natural_roll_period_s=out["natural_roll_period_s"],
        encounter_period_s=out["encounter_period_s"], capsized=out["capsized"]))


def threedof_record(ship, loading: str, gm_m: float | None, *, speed_kn: float,
                    heading_deg: float, hs_m=None, tp_s=None, seed: int = 1,
                    wave_height_m: float = 0.0, wave_period_s=None, duration_s: float = 1800.0,
                    dt_s: float = 0.1, warmup_s: float = 0.0) -> MotionRecord:
    """The 3-DOF model's own roll, pitch and heave (head and following seas)."""
    from polarguide.roll import threedof

    out = threedof.simulate_3dof(ship, loading, gm_m, wave_height_m=wave_height_m,
                                 wave_period_s=wave_period_s, hs_m=hs_m, tp_s=tp_s, seed=seed,
                                 speed_m_s=speed_kn * KNOT, heading_rad=np.deg2rad(heading_deg),
                                 duration_s=duration_s + warmup_s, dt_s=dt_s)
    t = np.asarray(out["time_s"])
    k0 = int(np.searchsorted(t, warmup_s))
    # pitch in the 3-DOF model is positive by the stern (trim convention): bow up
    pitch = np.asarray(out["pitch_rad"])
    return MotionRecord(t[k0:] - t[k0], np.asarray(out["roll_rad"])[k0:], pitch[k0:],
                        np.asarray(out["heave_m"])[k0:], dict(
        kind="3dof", loading=loading, gm_m=out["gm_m"], hs_m=hs_m, tp_s=tp_s, seed=seed,
        wave_height_m=wave_height_m, wave_period_s=wave_period_s, speed_kn=speed_kn,
        heading_deg=heading_deg, natural_roll_period_s=out["natural_roll_period_s"],
        encounter_period_s=out["encounter_period_s"], capsized=out["capsized"]))
